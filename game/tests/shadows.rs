//! Meadow's shadows: on by default (the walkthrough's goldens show them);
//! `--no-shadows` draws the sun's scene exactly as it was before there
//! were any (the reference is the unlit frame of tick 120).

#[path = "../../tests/support/mod.rs"]
mod support;

use std::path::Path;
use std::process::Command;

#[test]
fn no_shadows_draws_the_unlit_scene() {
    let dir = std::env::temp_dir().join(format!("meadow-no-shadows-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let shot = |name: &str| dir.join(name);
    let run = |extra: &[&str], name: &str| {
        let out = Command::new(env!("CARGO_BIN_EXE_meadow"))
            .current_dir(Path::new(env!("CARGO_MANIFEST_DIR")).join(".."))
            .args(["--headless", "--frames", "125", "--screenshot"])
            .arg(format!("120:{}", shot(name).display()))
            .args(extra)
            .output()
            .expect("meadow runs");
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        zoetrope::image::open(shot(name)).expect("a PNG").to_rgba8()
    };
    let unlit = run(&["--no-shadows"], "unlit.png");
    support::check("meadow_120_no_shadows", &unlit);
    // And on by default: the same tick differs where the shadows fall.
    let lit = run(&[], "lit.png");
    let d = support::difference(&unlit, &lit);
    assert!(
        d.unexplained > 10_000,
        "shadows changed only {} pixels",
        d.unexplained
    );
    let _ = std::fs::remove_dir_all(&dir);
}
