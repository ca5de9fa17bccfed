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

/// Resize storms, as a player dragging a window's corner or a tiling
/// window manager makes them: each 200 sizes, seeded, from 1x1 to the
/// whole 1400x800 screen (both among them), 0 to 100 ms apart, while
/// Meadow draws one 1/60 s step a frame and records its input. Meadow
/// stays up through each; after the last resize (back to 1280x720) F12
/// still saves a frame, and that frame equals, within the golden
/// tolerance, the frame of the same tick of the recording replayed
/// headless; Esc ends the run with its summary. Three storms (seeds 1 to
/// 3) by default; `MEADOW_STORMS=20` runs twenty. (Before the surface was
/// configured only at the start of a frame, 2 runs of 5 crashed
/// configuring it while a suboptimal frame's texture was held.)
#[test]
fn meadow_survives_resize_storms() {
    if !window_tools(&["Xvfb", "xdotool"]) {
        return;
    }
    let storms: u64 = std::env::var("MEADOW_STORMS")
        .ok()
        .and_then(|n| n.parse().ok())
        .unwrap_or(3);
    let _one = one_window();
    let (display, _xvfb) = xvfb(120, "1400x800x24");
    for seed in 1..=storms {
        let started = Instant::now();
        let tick = resize_storm(&display, seed);
        eprintln!(
            "storm {seed} of {storms}: survived, frame of tick {tick} equal to headless, {:.1} s",
            started.elapsed().as_secs_f64()
        );
    }
}

/// One storm of [`meadow_survives_resize_storms`], seeded by `seed`;
/// returns the tick whose frames were compared.
fn resize_storm(display: &str, seed: u64) -> u64 {
    let work = std::env::temp_dir().join(format!("meadow-storm-{}-{seed}", std::process::id()));
    let (window_dir, headless_dir) = (work.join("window"), work.join("headless"));
    std::fs::create_dir_all(&window_dir).unwrap();
    std::fs::create_dir_all(&headless_dir).unwrap();
    let recording = work.join("storm.replay");
    let args = ["--fixed-frames", "--record", recording.to_str().unwrap()];
    let (mut app, stdout) = meadow(display, &window_dir, &args);
    let rx = lines(stdout);
    let xdotool = |args: &[&str]| {
        Command::new("xdotool")
            .env("DISPLAY", display)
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
            "storm {seed}: Meadow ended before its window came: {said:?}"
        );
        assert!(
            Instant::now() < deadline,
            "storm {seed}: no Meadow window within 90 s: {said:?}"
        );
        std::thread::sleep(Duration::from_millis(200));
    };
    let mut state = seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) | 1;
    let mut next = move |below: u64| {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (state >> 33) % below
    };
    let mut sizes = vec![(1, 1), (1400, 800), (1, 800), (1400, 1)];
    sizes.extend((0..195).map(|_| (1 + next(1400), 1 + next(800))));
    sizes.push((1280, 720));
    assert_eq!(sizes.len(), 200);
    for (i, &(w, h)) in sizes.iter().enumerate() {
        xdotool(&["windowsize", &id, &w.to_string(), &h.to_string()]);
        std::thread::sleep(Duration::from_millis(next(101)));
        let exited = app.0.try_wait().unwrap();
        assert!(
            exited.is_none(),
            "storm {seed}: Meadow ended at resize {i} ({w}x{h}): {exited:?}"
        );
    }
    // The pointer off the window, so no hover differs from what the
    // recording says (it says everything, but a still frame is clearer).
    xdotool(&["mousemove", "1390", "790"]);
    std::thread::sleep(Duration::from_secs(1));
    press(display, "F12");
    let until = Instant::now() + Duration::from_secs(30);
    let mut seen = Vec::new();
    let saved = std::iter::from_fn(|| {
        rx.recv_timeout(until.saturating_duration_since(Instant::now()))
            .ok()
    })
    .inspect(|l| seen.push(l.clone()))
    .find(|l| l.starts_with("meadow: saved "));
    let saved = saved.unwrap_or_else(|| panic!("storm {seed}: no frame after it: {seen:?}"));
    let name = saved["meadow: saved ".len()..].to_owned();
    let tick: u64 = name
        .trim_start_matches("screenshots/meadow-")
        .trim_end_matches(".png")
        .parse()
        .unwrap_or_else(|_| panic!("storm {seed}: no tick in {saved}"));
    press(display, "Escape");
    let until = Instant::now() + Duration::from_secs(20);
    let summary = std::iter::from_fn(|| {
        rx.recv_timeout(until.saturating_duration_since(Instant::now()))
            .ok()
    })
    .find(|l| l.starts_with("meadow: frames "))
    .unwrap_or_else(|| panic!("storm {seed}: no summary line within 20 s of Esc"));
    let frames: u64 = summary["meadow: frames ".len()..]
        .split(|c: char| !c.is_ascii_digit())
        .next()
        .and_then(|n| n.parse().ok())
        .unwrap_or(0);
    assert!(frames > 30, "storm {seed}: {summary}");
    assert!(app.0.wait().unwrap().success(), "storm {seed}");
    // The same tick of the recording, replayed headless: F12 is in the
    // recording, so the headless run saves the same screenshot.
    let replayed = Command::new(env!("CARGO_BIN_EXE_meadow"))
        .current_dir(&headless_dir)
        .args(["--headless", "--replay", recording.to_str().unwrap()])
        .args(["--frames", &(tick + 10).to_string()])
        .output()
        .expect("run meadow headless");
    assert!(
        replayed.status.success(),
        "storm {seed}: {}",
        String::from_utf8_lossy(&replayed.stderr)
    );
    let read = |dir: &std::path::Path| {
        image::open(dir.join(&name))
            .unwrap_or_else(|e| panic!("storm {seed}: {}: {e}", dir.join(&name).display()))
            .to_rgba8()
    };
    let (window, headless) = (read(&window_dir), read(&headless_dir));
    assert_eq!(window.dimensions(), (1280, 720), "storm {seed}");
    assert_eq!(window.dimensions(), headless.dimensions(), "storm {seed}");
    let d = support::difference(&headless, &window);
    assert!(
        d.differing <= support::MAX_DIFFERING && d.unexplained <= support::MAX_UNEXPLAINED,
        "storm {seed}: the window's frame of tick {tick} differs from headless in {} pixels \
         ({} not at an edge); both are in {}",
        d.differing,
        d.unexplained,
        work.display()
    );
    std::fs::remove_dir_all(&work).ok();
    tick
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
    window_frames_match(90, "frames", &[120, 600, 700], &[]);
}

/// A GPU device lost mid-run in a window (destroyed at tick 590, as a
/// driver reset would) is replaced: Meadow goes on, and its frames at
/// ticks 600 and 700 — the images and palettes uploaded again on the new
/// device — match the headless references.
#[test]
fn a_lost_device_in_a_window_is_replaced() {
    window_frames_match(110, "lost", &[600, 700], &["--lose-device", "590"]);
}

/// Orchard's window shows what its headless run shows: the walkthrough
/// in a 1280x720 window, one step a frame, gives at the start, the reach
/// for the apple and the end screen the frames of Orchard's headless
/// references (checked by game/tests/orchard.rs) within the golden
/// tolerance; and the run ends by itself at the end screen.
#[test]
fn orchard_window_frames_are_the_headless_frames() {
    if !window_tools(&["Xvfb", "xdotool"]) {
        return;
    }
    let _one = one_window();
    let (display, _xvfb) = xvfb(130, "1400x800x24");
    let _ = Command::new("xdotool")
        .env("DISPLAY", &display)
        .args(["mousemove", "1390", "790"])
        .status();
    let work = std::env::temp_dir().join(format!("orchard-window-{}", std::process::id()));
    std::fs::create_dir_all(&work).unwrap();
    let replay = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../assets/orchard/walkthrough.replay"
    );
    let ticks = [
        (10, "orchard_start"),
        (258, "orchard_reach"),
        (1246, "orchard_end"),
    ];
    let mut args = vec![
        "--replay".to_owned(),
        replay.to_owned(),
        "--fixed-frames".into(),
    ];
    for (t, _) in ticks {
        args.extend(["--screenshot".into(), format!("{t}:window{t}.png")]);
    }
    let mut app = Killed(
        Command::new(env!("CARGO_BIN_EXE_orchard"))
            .current_dir(&work)
            .args(&args)
            .env("DISPLAY", &display)
            .env_remove("WAYLAND_DISPLAY")
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()
            .expect("start orchard"),
    );
    let deadline = Instant::now() + Duration::from_secs(300);
    let status = loop {
        if let Some(status) = app.0.try_wait().unwrap() {
            break status;
        }
        assert!(
            Instant::now() < deadline,
            "orchard's window run did not end"
        );
        std::thread::sleep(Duration::from_millis(200));
    };
    let mut said = String::new();
    if let Some(mut out) = app.0.stdout.take() {
        let _ = std::io::Read::read_to_string(&mut out, &mut said);
    }
    assert!(status.success(), "{said}");
    // It ran in the window, not the headless fallback.
    assert!(!said.contains("no display"), "{said}");
    for (t, name) in ticks {
        let shot = image::open(work.join(format!("window{t}.png")))
            .unwrap_or_else(|e| panic!("tick {t}: {e}; orchard said: {said}"))
            .to_rgba8();
        support::check(name, &shot);
    }
    std::fs::remove_dir_all(&work).ok();
}

/// Plays the walkthrough in a window on display `:first` (or the next
/// free one), one 1/60 s step a frame, with `extra` options, and checks
/// its frames at `ticks` against the headless references.
fn window_frames_match(first: u32, name: &str, ticks: &[u64], extra: &[&str]) {
    if !window_tools(&["Xvfb", "xdotool"]) {
        return;
    }
    let _one = one_window();
    // The screen is larger than the window, and the pointer is parked
    // outside it, so no hover highlight appears that headless lacks.
    let (display, _xvfb) = xvfb(first, "1400x800x24");
    let _ = Command::new("xdotool")
        .env("DISPLAY", &display)
        .args(["mousemove", "1390", "790"])
        .status();
    let work = std::env::temp_dir().join(format!("meadow-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&work).unwrap();
    let replay = concat!(env!("CARGO_MANIFEST_DIR"), "/../assets/walkthrough.replay");
    let mut args = vec![
        "--replay".to_owned(),
        replay.to_owned(),
        "--fixed-frames".into(),
    ];
    args.extend(extra.iter().map(|&a| a.to_owned()));
    for &t in ticks {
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
    for &t in ticks {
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
