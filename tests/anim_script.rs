//! Linear-list scripts played on a display file: poses at given frames,
//! the ordering rules, events, reloading, and a parser that never panics.

use std::time::{Duration, SystemTime};

use proptest::prelude::*;
use zoetrope::anim::{AnimSet, Script, ScriptEvent, ScriptPlayer, ScriptWatcher};
use zoetrope::glam::{Affine3A, Vec2, Vec3};
use zoetrope::{Camera2d, Color, DisplayFile, Primitive};

/// A 20x20 square centred on (50, 50), in segment `name`.
fn square(file: &mut DisplayFile, name: &str) {
    file.create(name).unwrap();
    file.append(Primitive::rect(
        Vec2::splat(40.0),
        Vec2::splat(20.0),
        Color::rgb(0, 120, 0),
    ))
    .unwrap();
    file.close().unwrap();
}

fn transform_of(file: &DisplayFile, name: &str) -> Affine3A {
    file.row(name).unwrap().attributes.transform
}

fn at(t: Affine3A, x: f32, y: f32) -> Vec2 {
    t.transform_point3(Vec3::new(x, y, 0.0)).truncate()
}

fn close(a: Vec2, b: Vec2) -> bool {
    a.distance(b) < 1e-3
}

fn play(text: &str, frames: &[u32]) -> Vec<Affine3A> {
    let mut file = DisplayFile::new();
    square(&mut file, "TREE");
    let mut camera = Camera2d::new(320.0, 180.0);
    let mut player = ScriptPlayer::new(Script::parse("t.script", text).unwrap());
    frames
        .iter()
        .map(|&f| {
            player.apply(f, &mut file, &mut camera);
            transform_of(&file, "TREE")
        })
        .collect()
}

/// A move then a rotation about the moved centre, at given frames.
#[test]
fn positions_at_frames() {
    let poses = play(
        "0, 10 MOVE \"TREE\" BY 100, 0\n10, 20 ROTATE \"TREE\", 3 BY 90\n",
        &[0, 5, 10, 15, 20, 99],
    );
    let centre = |t| at(t, 50.0, 50.0);
    let corner = |t| at(t, 60.0, 40.0);
    assert!(close(centre(poses[0]), Vec2::new(50.0, 50.0)));
    assert!(close(centre(poses[1]), Vec2::new(100.0, 50.0)));
    assert!(close(centre(poses[2]), Vec2::new(150.0, 50.0)));
    // Rotating about its own (moved) centre: the centre stays put and the
    // top-right corner turns 45 degrees by frame 15, 90 by frame 20 (y down:
    // +90 about z turns +x towards +y).
    assert!(close(centre(poses[3]), Vec2::new(150.0, 50.0)));
    let r = 200f32.sqrt();
    assert!(
        close(corner(poses[3]), Vec2::new(150.0 + r, 50.0)),
        "{}",
        corner(poses[3])
    );
    assert!(
        close(corner(poses[4]), Vec2::new(160.0, 60.0)),
        "{}",
        corner(poses[4])
    );
    assert_eq!(poses[4], poses[5]);
}

/// Statements at different times may come in any order; two on the same
/// object starting together compose in file order.
#[test]
fn ordering_rules() {
    let a = "0, 10 MOVE \"TREE\" BY 100, 0\n10, 20 EASE ROTATE \"TREE\", 3 BY 90\n";
    let b = "10, 20 EASE ROTATE \"TREE\", 3 BY 90\n0, 10 MOVE \"TREE\" BY 100, 0\n";
    let frames = [3, 10, 14, 25];
    assert_eq!(play(a, &frames), play(b, &frames));

    // Turning and stretching do not commute: file order decides.
    let turn_then_stretch = "0, 10 ROTATE \"TREE\", 3 BY 90\n0, 10 SCALE \"TREE\" BY 2, 1\n";
    let stretch_then_turn = "0, 10 SCALE \"TREE\" BY 2, 1\n0, 10 ROTATE \"TREE\", 3 BY 90\n";
    let (t, s) = (
        play(turn_then_stretch, &[10])[0],
        play(stretch_then_turn, &[10])[0],
    );
    // The corner 10 right and 10 up of the centre: turned to 10 right, 10
    // down, then stretched in x; or stretched to 20 right, then turned.
    assert!(
        close(at(t, 60.0, 40.0), Vec2::new(70.0, 60.0)),
        "{}",
        at(t, 60.0, 40.0)
    );
    assert!(
        close(at(s, 60.0, 40.0), Vec2::new(60.0, 70.0)),
        "{}",
        at(s, 60.0, 40.0)
    );
}

/// Tables space the amount: the script's own table and a built-in one.
#[test]
fn tables_space_the_motion() {
    let poses = play(
        "TABLE A = 1, 2, 1\n0, 4 A MOVE \"TREE\" BY 60, 0\n",
        &[1, 2, 3],
    );
    let x: Vec<f32> = poses.iter().map(|t| at(*t, 0.0, 0.0).x).collect();
    assert!(
        (x[0] - 10.0).abs() < 1e-4 && (x[1] - 30.0).abs() < 1e-4 && (x[2] - 50.0).abs() < 1e-4,
        "{x:?}"
    );
    let eased = play("0, 10 EASEIN MOVE \"TREE\" BY 100, 0\n", &[5]);
    let want = 100.0 * (1.0 - (std::f32::consts::FRAC_PI_4).cos());
    assert!((at(eased[0], 0.0, 0.0).x - want).abs() < 1e-3);
}

/// Fades, visibility, the camera and events.
#[test]
fn fade_show_camera_events() {
    let text = "\
0, 10 FADE \"TREE\" TO 0
20, 20 HIDE \"TREE\"
30, 30 SHOW \"TREE\"
0, 10 PAN BY 20, -10
0, 10 ZOOM BY 3
0, 10 TILT BY 90
5, 5 SOUND \"chirp\"
5, 40 PLAY \"TREE\", \"sway\"
";
    let mut file = DisplayFile::new();
    square(&mut file, "TREE");
    let mut camera = Camera2d::new(320.0, 180.0);
    let base = camera;
    let mut player = ScriptPlayer::new(Script::parse("t.script", text).unwrap());
    assert!(player.apply(0, &mut file, &mut camera).is_empty());
    let events = player.apply(5, &mut file, &mut camera);
    assert_eq!(
        events,
        [
            ScriptEvent::Sound {
                name: "chirp".into()
            },
            ScriptEvent::Play {
                object: "TREE".into(),
                clip: "sway".into()
            }
        ]
    );
    assert_eq!(file.row("TREE").unwrap().attributes.tint.a, 128);
    assert_eq!(camera.center, base.center + Vec2::new(10.0, -5.0));
    assert_eq!(camera.zoom, 2.0);
    assert!((camera.tilt - std::f32::consts::FRAC_PI_4).abs() < 1e-6);
    player.apply(10, &mut file, &mut camera);
    assert_eq!(file.row("TREE").unwrap().attributes.tint.a, 0);
    player.apply(25, &mut file, &mut camera);
    assert!(!file.row("TREE").unwrap().attributes.visible);
    player.apply(30, &mut file, &mut camera);
    assert!(file.row("TREE").unwrap().attributes.visible);
    assert!(!player.finished());
    player.apply(40, &mut file, &mut camera);
    assert!(player.finished());
}

/// MORPH replaces the object's polygon by the equalised in-between.
#[test]
fn morph_statement() {
    let mut file = DisplayFile::new();
    file.create("a").unwrap();
    file.append(Primitive::polygon(
        vec![
            Vec2::new(0.0, 0.0),
            Vec2::new(30.0, 0.0),
            Vec2::new(0.0, 30.0),
        ],
        Color::rgb(200, 0, 0),
    ))
    .unwrap();
    file.close().unwrap();
    square(&mut file, "b");
    let mut camera = Camera2d::new(320.0, 180.0);
    let mut player =
        ScriptPlayer::new(Script::parse("m.script", "0, 10 MORPH \"a\" TO \"b\"\n").unwrap());
    player.apply(5, &mut file, &mut camera);
    let Primitive::Polygon { points, color, .. } = &file.primitives("a").unwrap()[0] else {
        panic!("a polygon")
    };
    assert_eq!(points.len(), 4);
    assert_eq!(points[0], Vec2::new(20.0, 20.0)); // halfway from (0,0) to (40,40)
    assert_eq!(*color, Color::rgb(100, 60, 0));
    player.apply(10, &mut file, &mut camera);
    let Primitive::Polygon { points, .. } = &file.primitives("a").unwrap()[0] else {
        panic!()
    };
    assert_eq!(points[2], Vec2::new(60.0, 60.0));
}

/// A changed file is picked up, keeping the frame; a broken change is an
/// error and the old script stays.
#[test]
fn reload_while_running() {
    let dir = std::env::temp_dir().join(format!("zoetrope-reload-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("intro.script");
    std::fs::write(&path, "0, 10 MOVE \"TREE\" BY 100, 0\n").unwrap();
    let (mut watcher, script) = ScriptWatcher::load(&path).unwrap();
    let mut file = DisplayFile::new();
    square(&mut file, "TREE");
    let mut camera = Camera2d::new(320.0, 180.0);
    let mut player = ScriptPlayer::new(script);
    player.apply(5, &mut file, &mut camera);
    assert!(watcher.poll().is_none());

    let touch = |text: &str, secs: u64| {
        std::fs::write(&path, text).unwrap();
        let f = std::fs::File::options().write(true).open(&path).unwrap();
        f.set_modified(SystemTime::UNIX_EPOCH + Duration::from_secs(secs))
            .unwrap();
    };
    touch("0, 10 MOVE \"TREE\" BY 0, 40\n", 1_000_000);
    let new = watcher.poll().expect("a change").unwrap();
    player.replace_script(new);
    assert_eq!(player.frame(), 5);
    player.apply(player.frame(), &mut file, &mut camera);
    assert!(close(
        at(transform_of(&file, "TREE"), 50.0, 50.0),
        Vec2::new(50.0, 70.0)
    ));

    touch("0, 10 MOVE \"TREE\" BY\n", 2_000_000);
    let err = watcher.poll().expect("a change").unwrap_err();
    assert!(
        err.to_string()
            .contains("intro.script:1:21: expected an x amount"),
        "{err}"
    );
    assert!(watcher.poll().is_none());
    std::fs::remove_dir_all(&dir).ok();
}

/// Every example script and animation file in assets/ is valid.
#[test]
fn asset_files_parse() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets");
    let mut seen = 0;
    for entry in walk(&root) {
        match entry.extension().and_then(|e| e.to_str()) {
            Some("script") => {
                Script::load(&entry).unwrap_or_else(|e| panic!("{e}"));
                seen += 1;
            }
            Some("anim") => {
                AnimSet::load(&entry).unwrap_or_else(|e| panic!("{e}"));
                seen += 1;
            }
            _ => {}
        }
    }
    assert!(seen >= 1, "no scripts found under {}", root.display());
}

fn walk(dir: &std::path::Path) -> Vec<std::path::PathBuf> {
    let mut out = Vec::new();
    for e in std::fs::read_dir(dir).into_iter().flatten().flatten() {
        let p = e.path();
        if p.is_dir() {
            out.extend(walk(&p));
        } else {
            out.push(p);
        }
    }
    out
}

/// Pieces scripts are made of, so random lines are often nearly valid.
fn token() -> impl Strategy<Value = String> {
    prop_oneof![
        Just("ROTATE".to_string()),
        Just("MOVE".to_string()),
        Just("MORPH".to_string()),
        Just("CYCLE".to_string()),
        Just("TABLE".to_string()),
        Just("BY".to_string()),
        Just("TO".to_string()),
        Just(",".to_string()),
        Just("=".to_string()),
        Just("\"TREE\"".to_string()),
        Just("\"".to_string()),
        Just("#".to_string()),
        Just("\n".to_string()),
        Just("clip".to_string()),
        Just("frame".to_string()),
        Just("anim".to_string()),
        Just("costume".to_string()),
        Just("limb".to_string()),
        "-?[0-9]{1,12}(\\.[0-9]{0,3})?",
        "[A-Za-z_]{1,6}",
        any::<char>().prop_map(String::from),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    /// No input makes either parser panic, and every error points inside
    /// the text.
    #[test]
    fn parsers_never_panic(pieces in prop::collection::vec(token(), 0..40), raw in ".{0,80}") {
        let text = pieces.join(" ") + &raw;
        // Lines end at \n, \r\n or a lone \r.
        let lines = text.replace("\r\n", "\n").split(['\n', '\r']).count().max(1);
        let errors = [
            Script::parse("fuzz.script", &text).err(),
            AnimSet::parse("fuzz.anim", &text, std::path::Path::new("")).err(),
        ];
        for e in errors.into_iter().flatten() {
            let _ = e.to_string();
            for d in e.diagnostics() {
                prop_assert!(d.line >= 1 && d.line <= lines, "line {} of {}", d.line, lines);
                prop_assert!(d.column >= 1);
            }
        }
    }
}
