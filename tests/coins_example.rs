//! The coins example (engine/examples/coins.rs), a whole game in 40
//! lines, replayed headless from its recorded input: the click at tick 30
//! walks the hero to the coin, the HUD counts it, and the last frame is
//! the reference image.

mod support;

use std::path::PathBuf;
use std::process::Command;

/// `cargo test` builds the examples beside the test binaries.
fn example() -> PathBuf {
    let deps = std::env::current_exe().unwrap();
    let dir = deps.parent().unwrap().parent().unwrap();
    let exe = dir
        .join("examples")
        .join(format!("coins{}", std::env::consts::EXE_SUFFIX));
    assert!(
        exe.exists(),
        "{} is not built; run `cargo test`",
        exe.display()
    );
    exe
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
