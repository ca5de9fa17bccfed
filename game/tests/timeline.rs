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

/// Copies `from` into `to`, folders and all.
fn copy_tree(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap() {
        let entry = entry.unwrap();
        let target = to.join(entry.file_name());
        if entry.file_type().unwrap().is_dir() {
            copy_tree(&entry.path(), &target);
        } else {
            std::fs::copy(entry.path(), target).unwrap();
        }
    }
}

/// F4 in the game: the overlay opens, a drag on its ruler scrubs the
/// scene to the cursor's frame, and the sun bar's end dragged shorter is
/// written into (a copy of) `intro.script`, only that number changed.
#[test]
fn scrub_and_retime_in_the_game() {
    let dir = std::env::temp_dir().join(format!("meadow-timeline-edit-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let repo = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    // Meadow reads `assets/` under its working directory when there is one.
    copy_tree(&repo.join("assets"), &dir.join("assets"));
    let shot = dir.join("timeline-125.png");
    let run = Command::new(env!("CARGO_BIN_EXE_meadow"))
        .current_dir(&dir)
        .arg("--headless")
        .arg("--replay")
        .arg(Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/timeline_edit.replay"))
        .args(["--frames", "130", "--screenshot"])
        .arg(format!("125:{}", shot.display()))
        .output()
        .expect("meadow runs");
    assert!(
        run.status.success(),
        "meadow failed: {}",
        String::from_utf8_lossy(&run.stderr)
    );
    let original = std::fs::read_to_string(repo.join("assets/meadow/intro.script")).unwrap();
    let edited = std::fs::read_to_string(dir.join("assets/meadow/intro.script")).unwrap();
    let changed: Vec<(usize, &str)> = original
        .lines()
        .zip(edited.lines())
        .enumerate()
        .filter(|(_, (a, b))| a != b)
        .map(|(i, (_, b))| (i + 1, b))
        .collect();
    assert_eq!(
        changed,
        [(5, r#"0, 454 EASE MOVE "sun" BY 0, -70  # the sun rises"#)]
    );
    assert_eq!(original.lines().count(), edited.lines().count());
    // The overlay over the scene at the scrubbed frame, the sun's bar
    // shortened and the sun nearer its (now earlier) top.
    let image = zoetrope::image::open(&shot).expect("a PNG").to_rgba8();
    support::check("meadow_timeline_125", &image);
    let _ = std::fs::remove_dir_all(&dir);
}
