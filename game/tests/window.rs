//! Meadow in a real window under Xvfb: a click (sent with xdotool) on the
//! meadow walks the hero there, F12 saves a screenshot of the window, and
//! Esc ends the run with the profile written and the summary printed; and
//! the window's frames are the headless frames, pixel for pixel.
//! Needs Xvfb and xdotool (.ci/setup.sh installs them); without them it
//! fails under CI (`CI=true`) and is skipped elsewhere.

// The engine's test helpers: Xvfb process handling.
#[path = "../../tests/support/mod.rs"]
mod support;

use std::io::{BufRead, BufReader};
use std::process::{Command, Stdio};

use std::sync::mpsc;
use std::time::{Duration, Instant};
use support::{Killed, window_tools, xvfb};

/// One Meadow window at a time: three at once on two cores (and a
/// software rasterizer) starve each other's start-up past the tests'
/// deadlines.
static ONE_WINDOW: std::sync::Mutex<()> = std::sync::Mutex::new(());

fn one_window() -> std::sync::MutexGuard<'static, ()> {
    ONE_WINDOW
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner())
}

#[test]
fn a_click_walks_the_hero() {
    if !window_tools(&["Xvfb", "xdotool"]) {
        return;
    }
    let _one = one_window();
    let (display, _xvfb) = xvfb(80, "1280x720x24");
    let work = std::env::temp_dir().join(format!("meadow-window-{}", std::process::id()));
    std::fs::create_dir_all(&work).unwrap();
    let (_app, stdout) = meadow(&display, &work, &["--profile-csv", "frames.csv"]);
    let rx = lines(stdout);
    // The window fills the screen's top-left 1280x720 (no window manager):
    // world point (320, 280) of the 640x360 screen is pixel (640, 560).
    let deadline = Instant::now() + Duration::from_secs(60);
    let mut seen = Vec::new();
    let mut clicked = Instant::now() - Duration::from_secs(10);
    let mut pressed = false;
    while Instant::now() < deadline {
        if clicked.elapsed() > Duration::from_secs(3)
            && !seen.iter().any(|l: &String| l.contains("click at"))
        {
            let _ = Command::new("xdotool")
                .env("DISPLAY", &display)
                .args(["mousemove", "640", "560", "click", "1"])
                .status();
            clicked = Instant::now();
        }
        while let Ok(line) = rx.try_recv() {
            seen.push(line);
        }
        // The intro zooms the camera, so the click lands near (320, 280).
        let near = |l: &String| {
            l.split("arrived at [").nth(1).and_then(|r| {
                let (x, y) = r.trim_end_matches(']').split_once(", ")?;
                Some(
                    (x.parse::<f32>().ok()? - 320.0).abs() < 8.0
                        && (y.parse::<f32>().ok()? - 280.0).abs() < 8.0,
                )
            }) == Some(true)
        };
        if seen.iter().any(near) && !pressed {
            press(&display, "F12");
            pressed = true;
        }
        if let Some(line) = seen.iter().find(|l| l.contains(" saved ")) {
            let name = line.rsplit(' ').next().unwrap();
            let shot = image::open(work.join(name))
                .expect("the screenshot is a PNG")
                .to_rgba8();
            assert_eq!(shot.dimensions(), (1280, 720));
            // The river along the bottom is blue, the meadow above it green.
            let river = shot.get_pixel(640, 700).0;
            let grass = shot.get_pixel(100, 600).0;
            assert!(
                river[2] > river[1] && river[2] > river[0],
                "river {river:?}"
            );
            assert!(
                grass[1] > grass[0] && grass[1] > grass[2],
                "grass {grass:?}"
            );
            // Esc closes the window; the game comes back to `main`, which
            // writes the profile and prints the summary line.
            press(&display, "Escape");
            let until = Instant::now() + Duration::from_secs(20);
            let summary = std::iter::from_fn(|| {
                rx.recv_timeout(until.saturating_duration_since(Instant::now()))
                    .ok()
            })
            .find(|l| l.starts_with("meadow: frames "))
            .expect("a summary line within 20 s of Esc");
            let rows = std::fs::read_to_string(work.join("frames.csv")).unwrap();
            assert!(rows.starts_with("frame,total_ms,"), "{rows}");
            assert!(rows.lines().count() > 10, "{summary}");
            std::fs::remove_dir_all(&work).ok();
            return;
        }
        std::thread::sleep(Duration::from_millis(200));
    }
    panic!("the hero never arrived, or no screenshot was saved; meadow said: {seen:?}");
}

/// A resize storm, as a player dragging a window's corner or a tiling
/// window manager makes one: 124 sizes from 1x1 to the whole 1280x720
/// screen, 0 to 100 ms apart (a seeded sequence), while Meadow draws. It
/// stays up, a screenshot afterwards has the last size, and Esc still
/// ends it with its summary. (Before the surface was configured only at
/// the start of a frame, 2 runs of 5 crashed configuring it while a
/// suboptimal frame's texture was held.)
#[test]
fn meadow_survives_a_resize_storm() {
    if !window_tools(&["Xvfb", "xdotool"]) {
        return;
    }
    let _one = one_window();
    let (display, _xvfb) = xvfb(84, "1280x720x24");
    let work = std::env::temp_dir().join(format!("meadow-storm-{}", std::process::id()));
    std::fs::create_dir_all(&work).unwrap();
    let (mut app, stdout) = meadow(&display, &work, &[] as &[&str]);
    let rx = lines(stdout);
    let xdotool = |args: &[&str]| {
        Command::new("xdotool")
            .env("DISPLAY", &display)
            .args(args)
            .output()
            .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_owned())
            .unwrap_or_default()
    };
    let deadline = Instant::now() + Duration::from_secs(90);
    let id = loop {
        let found = xdotool(&["search", "--name", "Meadow"]);
        if let Some(id) = found.lines().next().filter(|l| !l.is_empty()) {
            break id.to_owned();
        }
        let said: Vec<String> = rx.try_iter().collect();
        let exited = app.0.try_wait().unwrap();
        assert!(
            exited.is_none(),
            "Meadow ended before its window came: {said:?}"
        );
        assert!(
            Instant::now() < deadline,
            "no Meadow window within 90 s: {said:?}"
        );
        std::thread::sleep(Duration::from_millis(200));
    };
    let mut seed = 0x5eed_u64;
    let mut next = move |below: u64| {
        seed = seed
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (seed >> 33) % below
    };
    let mut sizes = vec![(1, 1), (1280, 720), (1, 720), (1280, 1)];
    sizes.extend((0..116).map(|_| (1 + next(1280), 1 + next(720))));
    sizes.push((1280, 720));
    for (i, &(w, h)) in sizes.iter().enumerate() {
        xdotool(&["windowsize", &id, &w.to_string(), &h.to_string()]);
        std::thread::sleep(Duration::from_millis(next(101)));
        let exited = app.0.try_wait().unwrap();
        assert!(
            exited.is_none(),
            "Meadow ended at resize {i} ({w}x{h}): {exited:?}"
        );
    }
    std::thread::sleep(Duration::from_secs(1));
    press(&display, "F12");
    let until = Instant::now() + Duration::from_secs(30);
    let mut seen = Vec::new();
    let saved = std::iter::from_fn(|| {
        rx.recv_timeout(until.saturating_duration_since(Instant::now()))
            .ok()
    })
    .inspect(|l| seen.push(l.clone()))
    .find(|l| l.contains(" saved "));
    let saved = saved.unwrap_or_else(|| panic!("no screenshot after the storm: {seen:?}"));
    let name = saved.rsplit(' ').next().unwrap();
    let shot = image::open(work.join(name)).expect("the screenshot is a PNG");
    assert_eq!((shot.width(), shot.height()), (1280, 720));
    press(&display, "Escape");
    let until = Instant::now() + Duration::from_secs(20);
    let summary = std::iter::from_fn(|| {
        rx.recv_timeout(until.saturating_duration_since(Instant::now()))
            .ok()
    })
    .find(|l| l.starts_with("meadow: frames "))
    .expect("a summary line within 20 s of Esc");
    let frames: u64 = summary["meadow: frames ".len()..]
        .split(|c: char| !c.is_ascii_digit())
        .next()
        .and_then(|n| n.parse().ok())
        .unwrap_or(0);
    assert!(frames > 30, "{summary}");
    assert!(app.0.wait().unwrap().success());
    std::fs::remove_dir_all(&work).ok();
}

/// The window shows what headless rendering shows: the walkthrough played
/// in a window, one 1/60 s step a frame, gives at ticks 120, 600 and 700
/// whole frames that match the headless references of the same ticks
/// (game/tests/golden, checked by the walkthrough test) within the golden
/// tolerance. On Mesa's llvmpipe the window surface is BGRA, whose linear
/// rasteriser once swapped red and blue in 64x64 tiles: one texel could
/// not see it, a whole frame does.
#[test]
fn window_frames_are_the_headless_frames() {
    if !window_tools(&["Xvfb", "xdotool"]) {
        return;
    }
    let _one = one_window();
    // The screen is larger than the window, and the pointer is parked
    // outside it, so no hover highlight appears that headless lacks.
    let (display, _xvfb) = xvfb(90, "1400x800x24");
    let _ = Command::new("xdotool")
        .env("DISPLAY", &display)
        .args(["mousemove", "1390", "790"])
        .status();
    let work = std::env::temp_dir().join(format!("meadow-frames-{}", std::process::id()));
    std::fs::create_dir_all(&work).unwrap();
    let replay = concat!(env!("CARGO_MANIFEST_DIR"), "/../assets/walkthrough.replay");
    let ticks = [120, 600, 700];
    let mut args = vec![
        "--replay".to_owned(),
        replay.to_owned(),
        "--fixed-frames".into(),
    ];
    for t in ticks {
        args.extend(["--screenshot".into(), format!("{t}:window{t}.png")]);
    }
    let (_app, stdout) = meadow(&display, &work, &args);
    let mut saved = Vec::new();
    let mut said = Vec::new();
    for line in BufReader::new(stdout).lines().map_while(Result::ok) {
        if line.contains(" saved window") {
            saved.push(line.clone());
        }
        said.push(line);
        if saved.len() == ticks.len() {
            break;
        }
    }
    assert_eq!(saved.len(), ticks.len(), "meadow said: {said:?}");
    for t in ticks {
        assert!(
            saved
                .iter()
                .any(|l| l.ends_with(&format!("meadow: {t} saved window{t}.png"))),
            "the frame of tick {t} was not the one saved: {saved:?}"
        );
        let shot = image::open(work.join(format!("window{t}.png")))
            .expect("the screenshot is a PNG")
            .to_rgba8();
        support::check(&format!("meadow_{t}"), &shot);
    }
    std::fs::remove_dir_all(&work).ok();
}

/// Meadow in a window on `display`, in `work` (where screenshots land;
/// the assets are found through the build's own path), logging its story
/// to the stdout handed back; killed when the first value is dropped.
fn meadow(
    display: &str,
    work: &std::path::Path,
    args: &[impl AsRef<std::ffi::OsStr>],
) -> (Killed, std::process::ChildStdout) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_meadow"))
        .current_dir(work)
        .args(args)
        .env("DISPLAY", display)
        .env("MEADOW_LOG", "1")
        .env_remove("WAYLAND_DISPLAY")
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .expect("start meadow");
    let stdout = child.stdout.take().unwrap();
    (Killed(child), stdout)
}

/// The lines Meadow prints, as they come, read on a thread of their own.
fn lines(stdout: std::process::ChildStdout) -> mpsc::Receiver<String> {
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        for line in BufReader::new(stdout).lines().map_while(Result::ok) {
            let _ = tx.send(line);
        }
    });
    rx
}

/// Presses `key` in Meadow's window. There is no window manager, so the
/// window is given the keyboard focus first.
fn press(display: &str, key: &str) {
    let _ = Command::new("xdotool")
        .env("DISPLAY", display)
        .args([
            "search",
            "--name",
            "Meadow",
            "windowfocus",
            "--sync",
            "key",
            key,
        ])
        .status();
}
