//! The walk3d example (engine/examples/walk3d.rs), a first 3D game in 40
//! lines, replayed headless from its recorded input: the two clicks on
//! the ground walk the crate to where each ray met the ground, the HUD
//! counts them, the last frame is the reference image; and in a window
//! under Xvfb, one step a frame, its frame equals the headless one.

mod support;

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

use zoetrope::Input;
use zoetrope::behaviour::Commands;
use zoetrope::glam::Vec3;
use zoetrope::motion::{Follow, GroundMover};

const REPLAY: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/engine/examples/walk3d.replay");

fn walk3d(args: &[&str]) -> String {
    let out = Command::new(support::example("walk3d"))
        .args(args)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    String::from_utf8_lossy(&out.stdout).into_owned()
}

fn temp(name: &str) -> PathBuf {
    std::env::temp_dir().join(format!("walk3d-{}-{name}", std::process::id()))
}

/// The example's simulation rebuilt from the engine's parts, fed the
/// replay: where each click met the ground, and where the crate ends.
fn expected(ticks: u64) -> (Vec<Vec3>, GroundMover) {
    let replay = Commands::load(REPLAY).unwrap();
    let (mut input, mut walker, mut follow) = (
        Input::default(),
        GroundMover::new(Vec3::Y * 0.5, 3.0),
        Follow::default(),
    );
    let mut clicks = Vec::new();
    for tick in 0..ticks {
        input.begin_tick();
        replay.input_at(tick).for_each(|e| input.apply(e));
        if let Some(p) = input.clicked_ground(&follow.camera(1.0), 0.0) {
            walker.go_to(p);
            clicks.push(p);
        }
        follow.track(&walker.step(1.0 / 60.0), 1.0 / 60.0);
    }
    (clicks, walker)
}

/// The clicks walk the crate: it ends on the ground point of the second,
/// having turned to face the way it went, and the last frame is the
/// reference (one with the sun's shadows when the `shadows` feature is
/// on).
#[test]
fn the_recorded_clicks_walk_the_crate() {
    let shot = temp("last.png");
    let out = walk3d(&[
        "--headless",
        "--replay",
        REPLAY,
        "--screenshot",
        shot.to_str().unwrap(),
    ]);
    // The run lasts a second past the replay's end: 480 ticks.
    let (clicks, walker) = expected(480);
    assert_eq!(clicks.len(), 2);
    assert!(walker.arrived());
    assert_eq!(walker.position, Vec3::new(clicks[1].x, 0.5, clicks[1].z));
    // Both clicks landed on the lawn, well apart and off the start.
    assert!(
        clicks
            .iter()
            .all(|p| p.y == 0.0 && p.x.abs() < 12.0 && p.z.abs() < 12.0)
    );
    assert!(clicks[0].distance(clicks[1]) > 2.0 && clicks[0].length() > 2.0);
    assert_eq!(
        out.trim(),
        format!("clicks: 2, crate at {:.2}", walker.position)
    );
    let image = image::open(&shot).unwrap().to_rgba8();
    std::fs::remove_file(&shot).ok();
    let name = if cfg!(feature = "shadows") {
        "walk3d_shadows"
    } else {
        "walk3d"
    };
    support::check(name, &image);
    // Without the clicks it stays where it started.
    assert_eq!(
        walk3d(&["--headless", "--frames", "60"]).trim(),
        "clicks: 0, crate at [0.00, 0.50, 0.00]"
    );
}

/// `--screenshot TICK:PATH` into a folder that does not exist is an
/// error naming the path before the game runs, not after it has played.
#[test]
fn a_screenshot_into_a_missing_folder_fails_first() {
    let out = Command::new(support::example("walk3d"))
        .args(["--headless", "--screenshot", "150:/no/such/folder/x.png"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("/no/such/folder/x.png: cannot write the file: no such folder"),
        "{stderr}"
    );
    assert!(
        out.stdout.is_empty(),
        "it ran: {}",
        String::from_utf8_lossy(&out.stdout)
    );
}

/// In a real window (Xvfb), one step a frame (`--fixed-frames`), the
/// frame of tick 300 equals the headless frame of tick 300. Without Xvfb
/// it fails under CI and is skipped elsewhere.
#[test]
fn the_window_shows_the_headless_frames() {
    if !support::window_tools(&["Xvfb"]) {
        return;
    }
    let (window_shot, headless_shot) = (temp("window300.png"), temp("headless300.png"));
    let arg = |p: &Path| format!("300:{}", p.display());
    walk3d(&[
        "--headless",
        "--replay",
        REPLAY,
        "--screenshot",
        &arg(&headless_shot),
    ]);
    let (display, _xvfb) = support::xvfb(70, "1400x800x24");
    let _app = support::Killed(
        Command::new(support::example("walk3d"))
            .env("DISPLAY", &display)
            .env_remove("WAYLAND_DISPLAY")
            .args(["--replay", REPLAY, "--fixed-frames", "--screenshot"])
            .arg(arg(&window_shot))
            .spawn()
            .unwrap(),
    );
    let deadline = Instant::now() + Duration::from_secs(90);
    // Written beside and renamed: once it is there, it is whole.
    while !window_shot.exists() {
        assert!(
            Instant::now() < deadline,
            "no window frame of tick 300 in 90 s"
        );
        std::thread::sleep(Duration::from_millis(200));
    }
    let read = |p: &Path| image::open(p).unwrap().to_rgba8();
    let (window, headless) = (read(&window_shot), read(&headless_shot));
    assert_eq!(window.dimensions(), (1280, 720));
    let d = support::difference(&headless, &window);
    assert!(
        d.differing <= support::MAX_DIFFERING && d.unexplained <= support::MAX_UNEXPLAINED,
        "the window's frame of tick 300 differs from headless in {} pixels ({} not at an edge): {}",
        d.differing,
        d.unexplained,
        window_shot.display()
    );
    std::fs::remove_file(&window_shot).ok();
    std::fs::remove_file(&headless_shot).ok();
}
