//! The coins example (engine/examples/coins.rs), a whole game in 40
//! lines, replayed headless from its recorded input: the click at tick 30
//! walks the hero to the coin, the HUD counts it, and the last frame is
//! the reference image.

mod support;

use std::path::PathBuf;
use std::process::Command;

/// One window at a time: two games starting at once on two cores (and a
/// software rasterizer) can miss each other's clicks' timing.
static ONE_WINDOW: std::sync::Mutex<()> = std::sync::Mutex::new(());

fn example() -> PathBuf {
    support::example("coins")
}

fn coins(args: &[&str]) -> String {
    let out = Command::new(example()).args(args).output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    String::from_utf8_lossy(&out.stdout).into_owned()
}

#[test]
fn the_recorded_click_picks_up_the_coin() {
    let replay = concat!(env!("CARGO_MANIFEST_DIR"), "/engine/examples/coins.replay");
    let shot = std::env::temp_dir().join(format!("coins-{}.png", std::process::id()));
    let shot_arg = shot.to_str().unwrap();
    let out = coins(&["--headless", "--replay", replay, "--screenshot", shot_arg]);
    assert_eq!(out.trim(), "coins: 1");
    let image = image::open(&shot).unwrap().to_rgba8();
    std::fs::remove_file(&shot).ok();
    support::check("coins", &image);
    // Without the click nothing is picked up.
    assert_eq!(coins(&["--headless", "--frames", "120"]).trim(), "coins: 0");
}

/// The usage every game gets from RunOptions.
#[test]
fn the_command_line_is_documented() {
    let help = coins(&["--help"]);
    for option in [
        "--headless",
        "--frames",
        "--replay",
        "--record",
        "--screenshot",
    ] {
        assert!(help.contains(option), "{help}");
    }
}

/// The coins example playing in a window under Xvfb, recording its
/// input, its coin clicked a few times while the window comes up.
struct RecordedRun {
    app: support::Killed,
    recording: PathBuf,
    display: String,
    _xvfb: support::Killed,
}

impl RecordedRun {
    /// Starts it on display `first` (see `support::xvfb`), recording to
    /// `NAME-PID.replay` in the temporary folder.
    fn start(first: u32, name: &str, stdout: std::process::Stdio) -> RecordedRun {
        let (display, xvfb) = support::xvfb(first, "1280x720x24");
        let recording = std::env::temp_dir().join(format!("{name}-{}.replay", std::process::id()));
        let child = Command::new(example())
            .env("DISPLAY", &display)
            .args(["--record", recording.to_str().unwrap()])
            .stdout(stdout)
            .spawn()
            .unwrap();
        let run = RecordedRun {
            app: support::Killed(child),
            recording,
            display,
            _xvfb: xvfb,
        };
        // The window fills the screen's top-left (no window manager): the
        // coin at world (290, 150) of the 320x180 screen is pixel (1160, 600).
        for _ in 0..4 {
            std::thread::sleep(std::time::Duration::from_millis(1500));
            run.xdotool(&["mousemove", "1160", "600", "click", "1"]);
        }
        run
    }

    /// Runs xdotool on the run's display.
    fn xdotool(&self, args: &[&str]) {
        let _ = Command::new("xdotool")
            .env("DISPLAY", &self.display)
            .args(args)
            .status();
    }
}

/// As a player would: in a real window (Xvfb), a click on the coin, Esc;
/// the game says it got the coin, and the input it recorded replays
/// headless to the same end. Without Xvfb or xdotool it fails under CI
/// and is skipped elsewhere.
#[test]
fn played_in_a_window_recorded_and_replayed() {
    if !support::window_tools(&["Xvfb", "xdotool"]) {
        return;
    }
    let _one = ONE_WINDOW.lock().unwrap_or_else(|p| p.into_inner());
    let mut run = RecordedRun::start(60, "coins-window", std::process::Stdio::piped());
    // Give the hero time to walk to the coin, then Esc.
    std::thread::sleep(std::time::Duration::from_secs(6));
    run.xdotool(&[
        "search",
        "--name",
        "Zoetrope",
        "windowfocus",
        "--sync",
        "key",
        "Escape",
    ]);
    let out = std::io::read_to_string(run.app.0.stdout.take().unwrap()).unwrap();
    assert_eq!(out.trim(), "coins: 1");
    let text = std::fs::read_to_string(&run.recording).unwrap();
    assert!(
        text.contains(" press MouseLeft\n") && text.contains(" end\n"),
        "{text}"
    );
    let replayed = coins(&["--headless", "--replay", run.recording.to_str().unwrap()]);
    assert_eq!(replayed.trim(), "coins: 1", "{text}");
    std::fs::remove_file(&run.recording).ok();
}

/// A run killed outright (SIGKILL: a crash, a frozen machine) still
/// leaves its recording: the header, every event up to the kill, and it
/// replays headless to the same end. The mouse keeps moving until the
/// kill, so the recording reaches past the hero picking the coin up.
#[test]
fn a_killed_run_leaves_a_recording_that_replays() {
    if !support::window_tools(&["Xvfb", "xdotool"]) {
        return;
    }
    let _one = ONE_WINDOW.lock().unwrap_or_else(|p| p.into_inner());
    let mut run = RecordedRun::start(64, "coins-killed", std::process::Stdio::null());
    for i in 0..28 {
        std::thread::sleep(std::time::Duration::from_millis(250));
        let x = if i % 2 == 0 { "600" } else { "700" };
        run.xdotool(&["mousemove", x, "300"]);
    }
    run.app.0.kill().unwrap();
    let status = run.app.0.wait().unwrap();
    assert!(!status.success(), "{status:?}");
    let text = std::fs::read_to_string(&run.recording).unwrap();
    assert!(text.starts_with("# Input recorded by zoetrope"), "{text}");
    assert!(text.contains(" press MouseLeft\n"), "{text}");
    assert!(
        !text.contains(" end\n"),
        "a killed run writes no end: {text}"
    );
    let replayed = coins(&["--headless", "--replay", run.recording.to_str().unwrap()]);
    assert_eq!(replayed.trim(), "coins: 1", "{text}");
    std::fs::remove_file(&run.recording).ok();
}

/// A screenshot that cannot be written is an error naming its path (not
/// the GPU), and nothing half-written is left: into a missing folder,
/// and onto a full device, which stays a device.
#[test]
fn a_screenshot_that_cannot_be_written_names_its_path() {
    let mut paths = vec!["/no/such/folder/last.png"];
    if std::path::Path::new("/dev/full").exists() {
        paths.push("/dev/full");
    }
    for path in paths {
        let out = Command::new(example())
            .args(["--headless", "--frames", "2", "--screenshot", path])
            .output()
            .unwrap();
        assert!(!out.status.success(), "{path}");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(
            stderr.contains(&format!("{path}: cannot write the file: ")),
            "{stderr}"
        );
        assert!(!stderr.contains("read back"), "{stderr}");
    }
    assert!(!std::path::Path::new("/no/such/folder").exists());
    #[cfg(target_os = "linux")]
    if std::path::Path::new("/dev/full").exists() {
        use std::os::unix::fs::FileTypeExt;
        let meta = std::fs::metadata("/dev/full").unwrap();
        assert!(meta.file_type().is_char_device());
    }
}
