//! Meadow headless: the shipped walkthrough wins the game, screenshots at
//! three ticks match their references, the Chrome trace parses with an
//! event per phase, the summary line is printed, and a broken asset is an
//! error naming the file.

// The engine's golden-image comparison, shared (references in game/tests/golden).
#[path = "../../tests/support/mod.rs"]
mod support;

use std::path::{Path, PathBuf};
use std::process::Command;

fn meadow(dir: &Path, args: &[&str]) -> (i32, String, String) {
    support::run_logged(env!("CARGO_BIN_EXE_meadow"), dir, args, "MEADOW_LOG")
}

fn scratch(name: &str) -> PathBuf {
    support::scratch_dir("meadow", name)
}

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

#[test]
fn walkthrough_wins_with_screenshots_and_trace() {
    let dir = scratch("walk");
    let shot = |t: u32| format!("{t}:{}", dir.join(format!("shot{t}.png")).display());
    let trace = dir.join("trace.json");
    let csv = dir.join("frames.csv");
    let (code, out, err) = meadow(
        &repo(),
        &[
            "--headless",
            "--screenshot",
            &shot(120),
            "--screenshot",
            &shot(600),
            "--screenshot",
            &shot(700),
            "--profile",
            trace.to_str().unwrap(),
            "--profile-csv",
            csv.to_str().unwrap(),
        ],
    );
    assert_eq!(code, 0, "{out}\n{err}");
    // The chain of goals, in order: pick up, give, receive, use, walk home.
    let story: Vec<&str> = out
        .lines()
        .filter_map(|l| l.strip_prefix("meadow: "))
        .filter_map(|l| l.split_once(' ').map(|(_, what)| what))
        .filter(|what| {
            ["picked up", "gave", "got", "unlocked", "home", "the end"]
                .iter()
                .any(|s| what.starts_with(s))
        })
        .collect();
    assert_eq!(
        story,
        [
            "picked up apple",
            "gave the apple",
            "got the key",
            "unlocked the gate",
            "home",
            "the end"
        ]
    );
    // One summary line: frames, mean, p50, p99, max, 1% low, adapter.
    let summary = out
        .lines()
        .find(|l| l.starts_with("meadow: frames "))
        .expect(&out);
    for part in [" mean ", " p50 ", " p99 ", " max ", " 1% low ", " ms on "] {
        assert!(summary.contains(part), "{summary}");
    }
    for (t, name) in [
        (120, "meadow_120"),
        (600, "meadow_600"),
        (700, "meadow_700"),
    ] {
        let img = image::open(dir.join(format!("shot{t}.png")))
            .unwrap()
            .to_rgba8();
        support::check(name, &img);
    }
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&trace).unwrap()).unwrap();
    let events = json["traceEvents"].as_array().unwrap();
    let frames = events.iter().filter(|e| e["name"] == "frame").count();
    assert!(frames > 500, "{frames} frames");
    // The game's own phases, nested in update and prepare.
    for phase in ["animation", "behaviour", "palettes", "display list", "pick"] {
        let nested = events
            .iter()
            .filter(|e| e["name"] == phase && e["args"]["depth"] == 1)
            .count();
        assert!(nested >= frames - 1, "{phase}: {nested} of {frames}");
    }
    for phase in ["update", "prepare", "render", "gpu wait"] {
        let n = events
            .iter()
            .filter(|e| e["name"] == phase && e["ph"] == "X")
            .count();
        assert_eq!(n, frames, "{phase}");
    }
    assert_eq!(
        std::fs::read_to_string(&csv).unwrap().lines().count(),
        frames + 1
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// Replay lines for clicks at world points, after the intro's zoom (from
/// tick 240 the camera shows the 640x360 world at 2x in the 1280x720
/// window): `(tick, button, x, y)`.
fn clicks(list: &[(u64, &str, f32, f32)]) -> String {
    let mut out = String::from("0 window 1280 720 1\n");
    for (tick, button, x, y) in list {
        assert!(*tick >= 240, "the intro zooms before tick 240");
        out += &format!(
            "{tick} cursor {} {}\n{tick} press {button}\n{} release {button}\n",
            x * 2.0,
            y * 2.0,
            tick + 1
        );
    }
    out
}

/// `--record` writes the run's input; replaying the recording tells the
/// same story, step for step.
#[test]
fn a_recording_replays_the_same_story() {
    let dir = scratch("record");
    let recorded = dir.join("walk.replay");
    let story = |out: &str| -> Vec<String> {
        out.lines()
            .filter(|l| l.starts_with("meadow: ") && !l.contains(" mean "))
            .map(str::to_owned)
            .collect()
    };
    let (code, first, err) = meadow(
        &repo(),
        &["--headless", "--record", recorded.to_str().unwrap()],
    );
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&recorded).unwrap();
    assert!(text.contains("\n30 press MouseLeft\n"), "{text}");
    let (code, again, err) = meadow(
        &repo(),
        &["--headless", "--replay", recorded.to_str().unwrap()],
    );
    // The recording has no `expect` lines, so it runs out of patience
    // after the end; the story until then is the same.
    assert_eq!(code, 0, "{err}");
    assert!(
        story(&first).iter().any(|l| l.contains("the end")),
        "{first}"
    );
    assert_eq!(story(&again)[..story(&first).len()], story(&first)[..]);
    std::fs::remove_dir_all(&dir).ok();
}

/// A first-time player's game: a click beyond the locked gate walks as
/// near as the floor allows and says why; the fed farmer is looked at as
/// fed; the end screen waits, and a click plays again from the start.
#[test]
fn beyond_the_gate_fed_farmer_end_screen_and_again() {
    let dir = scratch("again");
    let replay = dir.join("again.replay");
    let text = clicks(&[
        (250, "MouseLeft", 610.0, 280.0),   // beyond the gate
        (700, "MouseLeft", 162.0, 246.0),   // the apple
        (1050, "MouseLeft", 430.0, 250.0),  // the farmer: apple for key
        (1450, "MouseRight", 430.0, 250.0), // look at him, fed
        (1500, "MouseLeft", 560.0, 270.0),  // the gate, with the key
        (1700, "MouseLeft", 610.0, 280.0),  // home
        (2100, "MouseLeft", 320.0, 180.0),  // the end screen: again
    ]) + "expect carrying nothing\n";
    std::fs::write(&replay, text).unwrap();
    let (code, out, err) = meadow(
        &repo(),
        &["--headless", "--replay", replay.to_str().unwrap()],
    );
    assert_eq!(code, 0, "{err}\n{out}");
    let has = |s: &str| out.lines().any(|l| l.contains(s));
    assert!(has("failed: stopped short: no way from walk box"), "{out}");
    assert!(has("hero: I can't get past the locked gate."), "{out}");
    assert!(has("hero: The farmer, fed and smiling."), "{out}");
    assert!(!has("He looks hungry"), "{out}");
    assert!(has("the end"), "{out}");
    assert!(has("2100 restart"), "{out}");
    // After the end the game waited for the click, not closing.
    let end: u64 = out
        .lines()
        .find(|l| l.ends_with(" the end"))
        .and_then(|l| l.split_whitespace().nth(1)?.parse().ok())
        .unwrap();
    assert!(end < 2100, "{out}");
    std::fs::remove_dir_all(&dir).ok();
}

/// A first run on a machine with no display, no sound card and no
/// runtime folder (a plain shell, a container) says so in at most three
/// lines before the summary: no ALSA noise, no source paths, no driver
/// complaining that `XDG_RUNTIME_DIR` is not set (the engine gives it one).
#[test]
fn a_quiet_first_run() {
    let out = Command::new(env!("CARGO_BIN_EXE_meadow"))
        .current_dir(repo())
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .env_remove("XDG_RUNTIME_DIR")
        .env_remove("MEADOW_LOG")
        .output()
        .expect("meadow runs");
    assert!(out.status.success());
    let text =
        String::from_utf8_lossy(&out.stderr).into_owned() + &String::from_utf8_lossy(&out.stdout);
    let before: Vec<&str> = text.lines().filter(|l| !l.contains(" mean ")).collect();
    assert!(before.len() <= 3, "{text}");
    assert!(
        text.lines().any(|l| l.starts_with("meadow: frames ")),
        "{text}"
    );
    assert!(!text.contains(".rs:"), "a source path: {text}");
    assert!(!text.contains("ALSA lib"), "{text}");
    assert!(!text.contains("XDG_RUNTIME_DIR"), "{text}");
}

/// "The gate is locked." is said at the gate, after walking there, not
/// across the meadow.
#[test]
fn the_gate_is_found_locked_at_the_gate() {
    let dir = scratch("locked");
    let replay = dir.join("locked.replay");
    std::fs::write(&replay, clicks(&[(240, "MouseLeft", 560.0, 270.0)])).unwrap();
    let (code, out, err) = meadow(
        &repo(),
        &[
            "--headless",
            "--frames",
            "900",
            "--replay",
            replay.to_str().unwrap(),
        ],
    );
    assert_eq!(code, 0, "{err}");
    let tick_of = |s: &str| -> u64 {
        let line = out
            .lines()
            .find(|l| l.contains(s))
            .unwrap_or_else(|| panic!("{s}: {out}"));
        line.split_whitespace().nth(1).unwrap().parse().unwrap()
    };
    let arrived = tick_of("arrived at [530, 280]");
    let said = tick_of("hero says: The gate is locked.");
    assert!(
        arrived > 400 && said >= arrived && said <= arrived + 2,
        "{out}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// Keys say on screen (and in the log) what they did; F12 writes into
/// `screenshots/` under the working directory and says where.
#[test]
fn keys_say_what_they_did() {
    let dir = scratch("keys");
    let replay = dir.join("keys.replay");
    let press = |tick: u64, key: &str| format!("{tick} press {key}\n{} release {key}\n", tick + 1);
    let text = String::from("0 window 1280 720 1\n")
        + &press(10, "KeyM")
        + &press(20, "F10")
        + &press(30, "F12")
        + "90 end\n";
    std::fs::write(&replay, text).unwrap();
    let (code, out, err) = meadow(
        &dir,
        &[
            "--headless",
            "--frames",
            "60",
            "--replay",
            replay.to_str().unwrap(),
        ],
    );
    assert_eq!(code, 0, "{err}");
    let has = |s: &str| out.lines().any(|l| l.contains(s));
    // No sound card here: M says so instead of muting nothing.
    assert!(has("10 no sound device") || has("10 sound off"), "{out}");
    assert!(has("20 vsync off"), "{out}");
    assert!(has("30 screenshot: screenshots/meadow-30.png"), "{out}");
    assert!(has("saved screenshots/meadow-30.png"), "{out}");
    let shot = image::open(dir.join("screenshots/meadow-30.png")).unwrap();
    assert_eq!((shot.width(), shot.height()), (1280, 720));
    std::fs::remove_dir_all(&dir).ok();
}

/// The command line is clap's: --help and --version work, a bad option
/// or an argument that is not UTF-8 is an error with a status, not a panic.
#[test]
fn the_command_line_answers() {
    let (code, out, _) = meadow(&repo(), &["--help"]);
    assert_eq!(code, 0);
    assert!(
        out.contains("--replay <FILE>") && out.contains("screenshots/"),
        "{out}"
    );
    let (code, out, _) = meadow(&repo(), &["--version"]);
    assert_eq!((code, out.trim()), (0, "meadow 0.1.0"));
    let (code, _, err) = meadow(&repo(), &["--fly"]);
    assert_eq!(code, 2, "{err}");
    #[cfg(unix)]
    {
        use std::os::unix::ffi::OsStrExt;
        let bad = std::ffi::OsStr::from_bytes(b"--frames=\xff");
        let out = Command::new(env!("CARGO_BIN_EXE_meadow"))
            .arg(bad)
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(2), "{out:?}");
        assert!(!String::from_utf8_lossy(&out.stderr).contains("panicked"));
    }
}

/// A replay whose expected end is not reached fails the run.
#[test]
fn unmet_expectations_fail() {
    let dir = scratch("unmet");
    let replay = dir.join("short.replay");
    std::fs::write(
        &replay,
        clicks(&[(240, "MouseLeft", 162.0, 246.0)]) + "expect carrying apple\nexpect ended\n",
    )
    .unwrap();
    let (code, _, err) = meadow(
        &repo(),
        &["--headless", "--replay", replay.to_str().unwrap()],
    );
    assert_eq!(code, 1);
    assert!(err.contains("the game did not end"), "{err}");
    assert!(
        !err.contains("the hero carries"),
        "the apple was picked up: {err}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// Clicking the farmer empty-handed walks the hero over and the farmer
/// names his price; the run ends unmet (no apple, no key).
#[test]
fn the_farmer_names_his_price() {
    let dir = scratch("price");
    let replay = dir.join("price.replay");
    std::fs::write(
        &replay,
        clicks(&[(240, "MouseLeft", 430.0, 250.0)]) + "expect ended\n",
    )
    .unwrap();
    let (code, out, err) = meadow(
        &repo(),
        &[
            "--headless",
            "--frames",
            "640",
            "--replay",
            replay.to_str().unwrap(),
        ],
    );
    assert_eq!(code, 0, "a run cut short by --frames passes: {err}");
    assert!(
        out.contains("240 farmer: \"I'd trade my gate key for an apple.\""),
        "{out}"
    );
    assert!(out.contains("arrived at [400, 270]"), "{out}");
    std::fs::remove_dir_all(&dir).ok();
}

/// A corrupt sprite sheet or a missing sound stops the game with one line
/// naming the file.
#[test]
fn broken_assets_name_the_file() {
    for (file, corrupt) in [("hero.png", true), ("step.wav", false)] {
        let dir = scratch(&format!("broken-{file}"));
        let assets = dir.join("assets/meadow");
        std::fs::create_dir_all(&assets).unwrap();
        for e in std::fs::read_dir(repo().join("assets/meadow"))
            .unwrap()
            .flatten()
        {
            std::fs::copy(e.path(), assets.join(e.file_name())).unwrap();
        }
        std::fs::copy(
            repo().join("assets/walkthrough.replay"),
            dir.join("assets/walkthrough.replay"),
        )
        .unwrap();
        if corrupt {
            std::fs::write(assets.join(file), b"\x89PNG\r\n\x1a\nbroken").unwrap();
        } else {
            std::fs::remove_file(assets.join(file)).unwrap();
        }
        let (code, _, err) = meadow(&dir, &["--headless", "--frames", "5"]);
        assert_eq!(code, 1, "{err}");
        // The last line is the error (a "no audio device" note may come first).
        let line = err.lines().last().expect(&err);
        assert!(line.starts_with("meadow: "), "{err}");
        assert!(line.contains(&format!("assets/meadow/{file}")), "{line}");
        std::fs::remove_dir_all(&dir).ok();
    }
}

/// The committed assets are exactly what the generator paints.
#[test]
fn assets_come_from_the_generator() {
    let dir = scratch("gen");
    let status = Command::new(env!("CARGO_BIN_EXE_meadow-assets"))
        .arg(&dir)
        .status()
        .unwrap();
    assert!(status.success());
    for name in [
        "hero.png",
        "farmer.png",
        "bird.png",
        "apple.png",
        "key.png",
        "sky.png",
        "river.png",
        "step.wav",
        "music.ogg",
    ] {
        let made = std::fs::read(dir.join(name)).unwrap();
        let committed = std::fs::read(repo().join("assets/meadow").join(name)).unwrap();
        assert!(
            made == committed,
            "{name} differs from the generator's output"
        );
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// With no display at all, plain `meadow` says so in one line and plays
/// the headless walkthrough instead of failing.
#[test]
fn no_display_falls_back_to_headless() {
    let out = Command::new(env!("CARGO_BIN_EXE_meadow"))
        .current_dir(repo())
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .output()
        .expect("meadow runs");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{stdout}");
    let first = stdout.lines().next().unwrap_or("");
    assert!(first.starts_with("meadow: no display ("), "{stdout}");
    assert!(
        first.ends_with("running the headless walkthrough instead"),
        "{first}"
    );
    assert!(
        stdout.lines().any(|l| l.starts_with("meadow: frames ")),
        "{stdout}"
    );
}

/// A run cut short by `--frames` (the game not ended) still writes its
/// profile: every frame, in the trace and the CSV.
#[test]
fn short_run_writes_its_profile() {
    let dir = scratch("short-profile");
    let (trace, csv) = (dir.join("t.json"), dir.join("f.csv"));
    let (code, out, err) = meadow(
        &repo(),
        &[
            "--headless",
            "--frames",
            "30",
            "--profile",
            trace.to_str().unwrap(),
            "--profile-csv",
            csv.to_str().unwrap(),
        ],
    );
    assert_eq!(code, 0, "{out}\n{err}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&trace).unwrap()).unwrap();
    let frames = json["traceEvents"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|e| e["name"] == "frame")
        .count();
    assert_eq!(frames, 30);
    assert_eq!(std::fs::read_to_string(&csv).unwrap().lines().count(), 31);
    std::fs::remove_dir_all(&dir).ok();
}

/// A short soak: the walkthrough played and its last scene drawn on, 4,000
/// frames, resident memory flat after the story (at most 2% growth from
/// frame 2,000 to 4,000). The long run, 100,000 frames, is in
/// benches/README.md.
#[test]
fn memory_stays_flat_in_a_long_run() {
    let (code, out, err) = meadow(&repo(), &["--headless", "--frames", "4000", "--soak"]);
    assert_eq!(code, 0, "{out}\n{err}");
    let rss = support::soak_lines("meadow", &out);
    assert_eq!(
        rss.iter().map(|r| r.0).collect::<Vec<_>>(),
        [1000, 2000, 3000, 4000],
        "{out}"
    );
    let (at_2000, at_4000) = (rss[1].1, rss[3].1);
    assert!(
        at_4000 * 100 <= at_2000 * 102,
        "resident memory grew from {at_2000} KiB to {at_4000} KiB"
    );
}
