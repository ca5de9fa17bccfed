//! Orchard headless: the shipped walkthrough wins (the apple reached and
//! taken, given, the gate opened, the way home, the end), its frames at
//! the start, the reach and the end match their references, two runs
//! draw the same frames, a recording replays the same story, the end
//! screen plays again, a walk past the shut gate says why, broken files
//! are errors naming them, and the models are the generator's.

// The engine's golden-image comparison, shared (references in game/tests/golden).
#[path = "../../tests/support/mod.rs"]
mod support;

use std::path::{Path, PathBuf};
use std::process::Command;

/// Runs `orchard` in `dir` with `args`: its exit code, stdout (with the
/// story's steps, one a line) and stderr.
fn orchard(dir: &Path, args: &[&str]) -> (i32, String, String) {
    support::run_logged(env!("CARGO_BIN_EXE_orchard"), dir, args, "ORCHARD_LOG")
}

fn scratch(name: &str) -> PathBuf {
    support::scratch_dir("orchard", name)
}

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// The story's steps: the log lines without their ticks.
fn story(out: &str) -> Vec<&str> {
    out.lines()
        .filter_map(|l| l.strip_prefix("orchard: "))
        .filter_map(|l| l.split_once(' '))
        .filter(|(tick, _)| tick.parse::<u64>().is_ok())
        .map(|(_, what)| what)
        .collect()
}

/// The frame a run saved at `path`.
fn frame(path: &Path) -> image::RgbaImage {
    image::open(path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .to_rgba8()
}

#[test]
fn walkthrough_wins_and_its_frames_match() {
    let dir = scratch("walk");
    let shot = |t: u32| format!("{t}:{}", dir.join(format!("shot{t}.png")).display());
    let csv = dir.join("frames.csv");
    let (code, out, err) = orchard(
        &repo(),
        &[
            "--headless",
            "--screenshot",
            &shot(10),
            "--screenshot",
            &shot(258),
            "--screenshot",
            &shot(1246),
            "--profile-csv",
            csv.to_str().unwrap(),
        ],
    );
    assert_eq!(code, 0, "{out}\n{err}");
    let milestones: Vec<&str> = story(&out)
        .into_iter()
        .filter(|s| {
            [
                "took",
                "on the hill",
                "gave",
                "the gate",
                "on the way",
                "the end",
                "hero says: The farmer",
            ]
            .iter()
            .any(|m| s.starts_with(m))
        })
        .collect();
    assert_eq!(
        milestones,
        [
            "took the apple",
            "hero says: The farmer. He looks hungry.",
            "on the hill, 0.4 m up",
            "gave the apple",
            "the gate opened",
            "on the way home",
            "the end"
        ],
        "{out}"
    );
    // The click on the apple was a click on the apple (3D picking), and
    // the one on the farmer on him.
    assert!(out.contains("30 click on Some(\"apple\")"), "{out}");
    assert!(out.contains("340 click on Some(\"farmer\")"), "{out}");
    for (t, name) in [
        (10, "orchard_start"),
        (258, "orchard_reach"),
        (1246, "orchard_end"),
    ] {
        support::check(name, &frame(&dir.join(format!("shot{t}.png"))));
    }
    // A row of phase times a frame, the game's own phases among them.
    let table = std::fs::read_to_string(&csv).unwrap();
    let header = table.lines().next().unwrap();
    for phase in ["animation", "behaviour", "skinning", "hud", "render"] {
        assert!(header.contains(phase), "{header}");
    }
    assert!(
        table.lines().count() > 1200,
        "{} rows",
        table.lines().count()
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// The same input draws the same frames, bit for bit: walking, reaching
/// and the farmer turning his head are all on the tick.
#[test]
fn two_runs_draw_the_same_frames() {
    let dir = scratch("twice");
    let run = |n: u32| {
        let shot = |t: u32| format!("{t}:{}", dir.join(format!("run{n}-{t}.png")).display());
        let (code, out, err) = orchard(
            &repo(),
            &[
                "--headless",
                "--frames",
                "560",
                "--screenshot",
                &shot(200),
                "--screenshot",
                &shot(555),
            ],
        );
        assert_eq!(code, 0, "{out}\n{err}");
    };
    run(1);
    run(2);
    for t in [200, 555] {
        let (a, b) = (
            frame(&dir.join(format!("run1-{t}.png"))),
            frame(&dir.join(format!("run2-{t}.png"))),
        );
        assert!(a == b, "the frames of tick {t} differ between two runs");
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_recording_replays_the_same_story() {
    let dir = scratch("record");
    let recorded = dir.join("walk.replay");
    let (code, first, err) = orchard(
        &repo(),
        &["--headless", "--record", recorded.to_str().unwrap()],
    );
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&recorded).unwrap();
    assert!(text.contains("\n340 press MouseLeft\n"), "{text}");
    // The recording has no `expect` lines: cut it where the first run
    // ended.
    let (code, again, err) = orchard(
        &repo(),
        &[
            "--headless",
            "--frames",
            "1248",
            "--replay",
            recorded.to_str().unwrap(),
        ],
    );
    assert_eq!(code, 0, "{err}");
    let first = story(&first);
    assert!(first.contains(&"the end"), "{first:?}");
    assert_eq!(story(&again)[..first.len()], first[..]);
    std::fs::remove_dir_all(&dir).ok();
}

/// The end screen waits for a click, which plays again from the start:
/// the apple back on its branch, the hero where he began.
#[test]
fn the_end_screen_plays_again() {
    let dir = scratch("again");
    let walkthrough =
        std::fs::read_to_string(repo().join("assets/orchard/walkthrough.replay")).unwrap();
    let input: String = walkthrough
        .lines()
        .filter(|l| !l.starts_with("expect"))
        .map(|l| format!("{l}\n"))
        .collect();
    let replay = dir.join("again.replay");
    std::fs::write(
        &replay,
        format!("{input}1300 press MouseLeft\n1301 release MouseLeft\n1400 cursor 800 194\n1400 press MouseLeft\n1401 release MouseLeft\n"),
    )
    .unwrap();
    let (code, out, err) = orchard(
        &repo(),
        &[
            "--headless",
            "--frames",
            "1700",
            "--replay",
            replay.to_str().unwrap(),
        ],
    );
    assert_eq!(code, 0, "{out}\n{err}");
    let steps = story(&out);
    let end = steps.iter().position(|s| *s == "the end").expect(&out);
    assert_eq!(steps[end + 1], "restart", "{steps:?}");
    // The apple hangs where it did: the same click reaches for it again.
    assert!(out.contains("1400 click on Some(\"apple\")"), "{out}");
    assert_eq!(
        steps.iter().filter(|s| **s == "took the apple").count(),
        2,
        "{steps:?}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// A walk past the shut gate goes as near as the fence lets it and
/// says why; looking at the gate says it is latched.
#[test]
fn the_shut_gate_is_found_shut() {
    let dir = scratch("shut");
    let replay = dir.join("shut.replay");
    std::fs::write(&replay, "0 window 1280 720 1\n20 hero walk 10 1\n").unwrap();
    let (code, out, err) = orchard(
        &repo(),
        &[
            "--headless",
            "--frames",
            "900",
            "--replay",
            replay.to_str().unwrap(),
        ],
    );
    assert_eq!(code, 0, "{out}\n{err}");
    let steps = story(&out);
    assert!(
        steps.contains(&"hero says: I can't get past the fence. The gate is latched."),
        "{steps:?}"
    );
    assert!(
        !steps.iter().any(|s| s.starts_with("on the way")),
        "{steps:?}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// A walkthrough whose expectations do not hold fails, saying which.
#[test]
fn unmet_expectations_fail() {
    let dir = scratch("unmet");
    let replay = dir.join("unmet.replay");
    std::fs::write(
        &replay,
        "0 window 1280 720 1\nexpect apple taken\nexpect ended\nexpect flying\n",
    )
    .unwrap();
    let (code, _, err) = orchard(
        &repo(),
        &["--headless", "--replay", replay.to_str().unwrap()],
    );
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("line 2: the apple was not taken"), "{err}");
    assert!(err.contains("line 3: the game did not end"), "{err}");
    assert!(
        err.contains("line 4: cannot check `expect flying`"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// A broken model or floor is an error naming the file, not a panic.
#[test]
fn broken_files_name_the_file() {
    for (file, bytes) in [
        ("hero.glb", &b"glTF\x02\x00\x00\x00garbage"[..]),
        ("orchard.floor", &b"box west 1 0 0 1 0\n"[..]),
    ] {
        let dir = scratch(&format!("broken-{file}"));
        let assets = dir.join("assets/orchard");
        std::fs::create_dir_all(&assets).unwrap();
        for entry in std::fs::read_dir(repo().join("assets/orchard")).unwrap() {
            let entry = entry.unwrap();
            std::fs::copy(entry.path(), assets.join(entry.file_name())).unwrap();
        }
        std::fs::create_dir_all(dir.join("assets/meadow")).unwrap();
        for entry in std::fs::read_dir(repo().join("assets/meadow")).unwrap() {
            let entry = entry.unwrap();
            std::fs::copy(
                entry.path(),
                dir.join("assets/meadow").join(entry.file_name()),
            )
            .unwrap();
        }
        std::fs::write(assets.join(file), bytes).unwrap();
        let (code, out, err) = orchard(&dir, &["--headless", "--frames", "5"]);
        assert_eq!(code, 1, "{out}\n{err}");
        assert!(err.contains(&format!("assets/orchard/{file}")), "{err}");
        assert!(!err.contains("panicked"), "{err}");
        std::fs::remove_dir_all(&dir).ok();
    }
}

/// The committed models are exactly what the generator writes, and the
/// engine reads them back: 22 joints a person, the clips the game plays,
/// a blink target, limits on the elbows.
#[test]
fn models_come_from_the_generator() {
    let dir = scratch("gen");
    let status = Command::new(env!("CARGO_BIN_EXE_orchard-assets"))
        .arg(&dir)
        .status()
        .unwrap();
    assert!(status.success());
    for name in ["hero", "farmer", "tree", "apple", "house", "gate"] {
        let file = format!("{name}.glb");
        let made = std::fs::read(dir.join(&file)).unwrap();
        let committed = std::fs::read(repo().join("assets/orchard").join(&file)).unwrap();
        assert!(
            made == committed,
            "{file} differs from the generator's output"
        );
    }
    let hero = zoetrope::model::Model::load(dir.join("hero.glb")).unwrap();
    assert_eq!(hero.skins.len(), 1);
    assert_eq!(hero.skins[0].joints.len(), 22);
    let clips: Vec<&str> = hero.animations.iter().map(|a| a.name.as_str()).collect();
    assert_eq!(
        clips,
        ["idle", "walk", "run", "reach", "pickup", "talk", "blink"]
    );
    assert_eq!(hero.meshes[0].weights, [0.0]);
    let elbow = hero
        .nodes
        .iter()
        .position(|n| n.name == "forearm_r")
        .unwrap();
    let limits = zoetrope::model::Limits::new(&hero);
    assert_eq!(
        limits.get(elbow),
        Some(zoetrope::model::Limit::Hinge {
            axis: zoetrope::glam::Vec3::X,
            min: -2.4,
            max: 0.0
        })
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// Memory stays flat once warm: the walkthrough, then its end screen
/// drawn on (the people still breathing and blinking), 3,000 frames.
#[test]
fn memory_stays_flat_in_a_long_run() {
    let (code, out, err) = orchard(
        &repo(),
        &["--headless", "--no-shadows", "--frames", "3000", "--soak"],
    );
    assert_eq!(code, 0, "{out}\n{err}");
    let rss = support::soak_lines("orchard", &out);
    assert_eq!(
        rss.iter().map(|r| r.0).collect::<Vec<_>>(),
        [1000, 2000, 3000],
        "{out}"
    );
    let (at_2000, at_3000) = (rss[1].1, rss[2].1);
    assert!(
        at_3000 * 100 <= at_2000 * 101,
        "resident memory grew from {at_2000} KiB to {at_3000} KiB"
    );
}
