//! `meadow --timeline SCRIPT --out PATH`: the intro script's timeline,
//! cursor at frame 215, against its reference (game/tests/golden).

#[path = "../../tests/support/mod.rs"]
mod support;

use std::path::Path;
use std::process::Command;

#[test]
fn intro_timeline_png() {
    let dir = std::env::temp_dir().join(format!("meadow-timeline-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("intro-timeline.png");
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/meadow/intro.script");
    let run = Command::new(env!("CARGO_BIN_EXE_meadow"))
        .arg("--timeline")
        .arg(&script)
        .arg("--out")
        .arg(&out)
        .args(["--cursor", "215"])
        .output()
        .expect("meadow runs");
    assert!(
        run.status.success(),
        "meadow --timeline failed: {}",
        String::from_utf8_lossy(&run.stderr)
    );
    let image = zoetrope::image::open(&out).expect("a PNG").to_rgba8();
    assert_eq!(image.width(), 1280);
    support::check("timeline_intro", &image);
    // --out without --timeline is a usage error.
    let bad = Command::new(env!("CARGO_BIN_EXE_meadow"))
        .args(["--out", "x.png"])
        .output()
        .expect("meadow runs");
    assert_eq!(bad.status.code(), Some(2));
    let _ = std::fs::remove_dir_all(&dir);
}
