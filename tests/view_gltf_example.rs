//! The glTF viewer (engine/examples/view_gltf.rs) as a user runs it:
//! headless screenshots of the crate model at tick 0, the orbit a
//! recorded drag gives, the zoom the wheel gives, the view through a
//! file's camera, and a missing or malformed file (or camera) as one line
//! naming it.

#[path = "support/gltf.rs"]
mod gltf_writer;
mod support;

use std::path::PathBuf;
use std::process::Command;

fn example() -> PathBuf {
    support::example("view_gltf")
}

const CRATE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/assets/models/crate.glb");

/// Runs the viewer headless on the crate with `replay` input (if any);
/// returns the screenshot at `tick`.
fn shot(name: &str, replay: Option<&str>, tick: u32) -> image::RgbaImage {
    let dir = std::env::temp_dir().join(format!("zoetrope-viewer-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let png = dir.join(format!("{name}.png"));
    let mut cmd = Command::new(example());
    cmd.args([CRATE, "--headless", "--screenshot", png.to_str().unwrap()])
        .args(["--tick", &tick.to_string()]);
    if let Some(r) = replay {
        let path = dir.join(format!("{name}.replay"));
        std::fs::write(&path, r).unwrap();
        cmd.arg("--replay")
            .arg(&path)
            .args(["--frames", &(tick + 1).to_string()]);
    }
    let out = cmd.output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    image::open(&png).unwrap().to_rgba8()
}

fn differing(a: &image::RgbaImage, b: &image::RgbaImage) -> usize {
    a.pixels().zip(b.pixels()).filter(|(p, q)| p != q).count()
}

#[test]
fn framed_then_orbited_then_zoomed() {
    let still = shot("still", None, 0);
    support::check("view_gltf_crate", &still);
    // A drag of 100 pixels to the right turns the view a radian round
    // the crate: most of the picture changes, but it is still framed.
    let drag = "0 window 1280 720 1\n1 cursor 640 360\n2 press MouseLeft\n3 cursor 740 360\n4 release MouseLeft\n";
    let turned = shot("turned", Some(drag), 6);
    assert!(
        differing(&still, &turned) > 50_000,
        "{}",
        differing(&still, &turned)
    );
    assert_ne!(
        turned.get_pixel(640, 360),
        turned.get_pixel(20, 700),
        "still in view"
    );
    // Wheel away: the crate shrinks, so a corner it covered is sky.
    let zoom = "0 window 1280 720 1\n1 wheel 0 -6\n";
    let far = shot("far", Some(zoom), 3);
    let sky = *still.get_pixel(1270, 710);
    assert_ne!(*still.get_pixel(420, 220), sky, "covered before");
    assert_eq!(*far.get_pixel(420, 220), sky, "sky once zoomed out");
}

#[test]
fn bad_files_are_one_line_naming_them() {
    let dir = std::env::temp_dir().join(format!("zoetrope-viewer-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let broken = dir.join("broken.gltf");
    std::fs::write(&broken, b"{\"asset\": {\"version\": \"2.0\"}, \"nodes\": [").unwrap();
    for path in [dir.join("absent.glb"), broken] {
        let out = Command::new(example())
            .arg(&path)
            .arg("--headless")
            .output()
            .unwrap();
        assert!(!out.status.success());
        let err = String::from_utf8_lossy(&out.stderr);
        let lines: Vec<&str> = err.lines().filter(|l| !l.trim().is_empty()).collect();
        assert_eq!(lines.len(), 1, "{err}");
        assert!(lines[0].contains(path.to_str().unwrap()), "{err}");
    }
}

/// `--camera N` looks through the file's camera N: here a narrow
/// perspective one straight in front of a cube, which then fills the
/// middle of the frame edge to edge (the framed view shows sky round
/// it); a camera the file lacks is one line naming the file.
#[test]
fn through_the_files_camera() {
    let dir = std::env::temp_dir().join(format!("zoetrope-viewer-cam-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut w = gltf_writer::Writer::new();
    let mesh = w.cube(0.5, None);
    w.doc["cameras"] = serde_json::json!([
        {"type": "perspective", "perspective": {"yfov": 0.12, "znear": 0.1, "zfar": 20}}
    ]);
    let cube = w.node(serde_json::json!({"name": "cube", "mesh": mesh}));
    let eye = w.node(serde_json::json!({"name": "eye", "camera": 0, "translation": [0, 0, 4]}));
    w.root(cube);
    w.root(eye);
    let path = dir.join("cam.gltf");
    std::fs::write(&path, w.embedded()).unwrap();
    let run = |extra: &[&str], png: &str| {
        let png = dir.join(png);
        let out = Command::new(example())
            .arg(&path)
            .args(["--headless", "--screenshot", png.to_str().unwrap()])
            .args(extra)
            .output()
            .unwrap();
        (out, png)
    };
    let (out, png) = run(&["--camera", "0"], "eye.png");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let through = image::open(&png).unwrap().to_rgba8();
    let (out, png) = run(&[], "framed.png");
    assert!(out.status.success());
    let framed = image::open(png).unwrap().to_rgba8();
    // Through 0.12 radians at 3.5 the frame is 0.42 units high and 0.75
    // wide: the cube's 1-unit face fills it, so the middle row is all
    // cube.
    let sky = *framed.get_pixel(1270, 710);
    assert!((0..1280).all(|x| *through.get_pixel(x, 360) != sky));
    assert_eq!(
        *framed.get_pixel(5, 360),
        sky,
        "the framed view has sky beside it"
    );
    let (out, _) = run(&["--camera", "3"], "none.png");
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    let lines: Vec<&str> = err.lines().filter(|l| !l.trim().is_empty()).collect();
    assert_eq!(lines.len(), 1, "{err}");
    assert!(
        lines[0].contains("cam.gltf") && lines[0].contains("no camera 3"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// The viewer run headless on `file` with `extra` arguments, its
/// screenshot written to `png`: what it said, and the image where it
/// succeeded.
fn screenshot(
    file: &str,
    png: &std::path::Path,
    extra: &[&str],
) -> (std::process::Output, Option<image::RgbaImage>) {
    let out = Command::new(example())
        .arg(file)
        .args(["--headless", "--screenshot", png.to_str().unwrap()])
        .args(extra)
        .output()
        .unwrap();
    let img = out
        .status
        .success()
        .then(|| image::open(png).unwrap().to_rgba8());
    (out, img)
}

/// The Khronos SimpleSkin: its animation swings the upper joint, and the
/// viewer bends the strip with it (a quarter turn one second in).
#[test]
fn a_skinned_file_bends_as_it_plays() {
    let dir = std::env::temp_dir().join(format!("zoetrope-viewer-skin-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/models/SimpleSkin.gltf");
    let run = |extra: &[&str], name: &str| {
        let (out, img) = screenshot(file, &dir.join(name), extra);
        img.unwrap_or_else(|| panic!("{}", String::from_utf8_lossy(&out.stderr)))
    };
    let straight = run(&["--tick", "60", "--still"], "still.png");
    let bent = run(&["--tick", "60"], "bent.png");
    let again = run(&["--tick", "0"], "t0.png");
    assert!(differing(&straight, &bent) > 5_000, "the strip bent");
    assert_eq!(differing(&straight, &again), 0, "at rest at the start");
    // `J` shows the two joints: yellow markers where there were none.
    let replay = dir.join("j.replay");
    std::fs::write(
        &replay,
        "0 window 1280 720 1\n1 press KeyJ\n2 release KeyJ\n",
    )
    .unwrap();
    let replay = replay.to_str().unwrap();
    let joints = run(
        &["--tick", "60", "--replay", replay, "--frames", "61"],
        "j.png",
    );
    let yellow = |img: &image::RgbaImage| {
        img.pixels()
            .filter(|p| p[0] > 200 && p[1] > 150 && p[2] < 120)
            .count()
    };
    assert_eq!(yellow(&bent), 0);
    assert!(yellow(&joints) > 20, "{} marker pixels", yellow(&joints));
    let _ = std::fs::remove_dir_all(&dir);
}

/// A file's first animation plays: the Khronos sample triangle has made
/// a quarter turn at tick 15 (a quarter second at 60 ticks a second),
/// and `--still` holds it as it stands; an animation the file lacks is
/// one line naming the file.
#[test]
fn the_files_animation_plays() {
    let dir = std::env::temp_dir().join(format!("zoetrope-viewer-anim-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/models/AnimatedTriangle.gltf"
    );
    let run = |extra: &[&str], name: &str| screenshot(file, &dir.join(name), extra);
    let (_, rest) = run(&["--tick", "0"], "t0.png");
    let (_, turned) = run(&["--tick", "15"], "t15.png");
    let (_, still) = run(&["--tick", "15", "--still"], "still.png");
    let (rest, turned, still) = (rest.unwrap(), turned.unwrap(), still.unwrap());
    assert!(differing(&rest, &turned) > 10_000, "the triangle turned");
    assert_eq!(differing(&rest, &still), 0, "held still");
    let (out, img) = run(&["--animation", "3"], "none.png");
    assert!(img.is_none());
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(
        err.contains("AnimatedTriangle.gltf: no animation 3"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// A file that splits one motion over two animations (one moves the
/// left cube up, the other the right one): the viewer plays both, as
/// glTF viewers do; `--clip NAME` plays one alone; a name the file
/// lacks is one line listing the names it has.
#[test]
fn split_animations_play_together() {
    use serde_json::json;
    let dir = std::env::temp_dir().join(format!("zoetrope-viewer-split-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut w = gltf_writer::Writer::new();
    let mesh = w.cube(0.4, None);
    let left = w.node(json!({"name": "left", "mesh": mesh, "translation": [-1.0, 0.0, 0.0]}));
    let right = w.node(json!({"name": "right", "mesh": mesh, "translation": [1.0, 0.0, 0.0]}));
    w.root(left);
    w.root(right);
    let times = w.floats(&[0.0, 1.0], "SCALAR");
    let rise = |w: &mut gltf_writer::Writer, x: f32| w.floats(&[x, 0.0, 0.0, x, 1.0, 0.0], "VEC3");
    let (up_left, up_right) = (rise(&mut w, -1.0), rise(&mut w, 1.0));
    let anim = |name: &str, node: usize, output: usize| {
        json!({"name": name, "samplers": [{"input": times, "output": output}],
            "channels": [{"sampler": 0, "target": {"node": node, "path": "translation"}}]})
    };
    w.doc["animations"] = json!([anim("lift", left, up_left), anim("raise", right, up_right)]);
    let path = dir.join("split.gltf");
    std::fs::write(&path, w.embedded()).unwrap();
    let file = path.to_str().unwrap();
    let run = |extra: &[&str], name: &str| {
        let (out, img) = screenshot(file, &dir.join(name), extra);
        img.unwrap_or_else(|| panic!("{}", String::from_utf8_lossy(&out.stderr)))
    };
    let still = run(&["--tick", "40", "--still"], "still.png");
    let both = run(&["--tick", "40"], "both.png");
    let lift = run(&["--tick", "40", "--clip", "lift"], "lift.png");
    let raise = run(&["--tick", "40", "--clip", "raise"], "raise.png");
    let half = (still.width() / 2) as usize;
    // Pixels that differ from the still frame, in the left and the right
    // half of the image.
    let moved = |img: &image::RgbaImage| {
        let mut sides = [0usize; 2];
        for (x, y, p) in img.enumerate_pixels() {
            if p != still.get_pixel(x, y) {
                sides[usize::from(x as usize >= half)] += 1;
            }
        }
        sides
    };
    let (b, l, r) = (moved(&both), moved(&lift), moved(&raise));
    assert!(b[0] > 1_000 && b[1] > 1_000, "both moved: {b:?}");
    assert!(l[0] > 1_000 && l[1] == 0, "only the left: {l:?}");
    assert!(r[0] == 0 && r[1] > 1_000, "only the right: {r:?}");
    // Key 2 cross-fades to the second clip alone: the left cube back at
    // rest, the right one raised.
    let replay = dir.join("two.replay");
    std::fs::write(
        &replay,
        "0 window 1280 720 1\n1 press Digit2\n2 release Digit2\n",
    )
    .unwrap();
    let keyed = run(
        &[
            "--tick",
            "40",
            "--replay",
            replay.to_str().unwrap(),
            "--frames",
            "41",
        ],
        "keyed.png",
    );
    let k = moved(&keyed);
    assert!(
        k[0] == 0 && k[1] > 1_000,
        "crossed to the right alone: {k:?}"
    );
    let (out, img) = screenshot(file, &dir.join("none.png"), &["--clip", "swim"]);
    assert!(img.is_none());
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(
        err.contains(r#"split.gltf: no clip "swim" (it has ["lift", "raise"])"#),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// `--check-limits FILE`: SimpleSkin's clip swings its upper joint a
/// quarter turn about +Z; a hinge of half a radian each way is left a
/// little after a quarter of the clip (exit 1, the joint and the time
/// named), one of two radians never.
#[test]
fn check_limits_names_where_a_clip_leaves_them() {
    let dir = std::env::temp_dir().join(format!("zoetrope-viewer-limits-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/models/SimpleSkin.gltf");
    let run = |range: &str| {
        let limits = dir.join(format!("{range}.limits"));
        std::fs::write(&limits, format!("hinge node2 axis 0 0 1 range {range}\n")).unwrap();
        Command::new(example())
            .arg(file)
            .arg("--check-limits")
            .arg(&limits)
            .output()
            .unwrap()
    };
    let tight = run("-0.5 0.5");
    assert!(!tight.status.success());
    let said = String::from_utf8_lossy(&tight.stdout);
    assert!(
        said.contains(r#"SimpleSkin.gltf: clip "animation0" holds "node2" outside its limit from"#),
        "{said}"
    );
    let loose = run("-2 2");
    assert!(
        loose.status.success(),
        "{}",
        String::from_utf8_lossy(&loose.stderr)
    );
    assert!(String::from_utf8_lossy(&loose.stdout).contains("every clip keeps its joints inside"));
    let _ = std::fs::remove_dir_all(&dir);
}

/// The skinned, morphing ball of `gpu_deform.rs` (twelve joints, eight a
/// vertex, three targets), with a clip turning and moving its joints and
/// one of its weights, of different lengths so their phases keep moving.
fn swaying_ball(dir: &std::path::Path) -> PathBuf {
    use gltf_writer::{Keyed, clip};
    let mut w = gltf_writer::skinned_ball(12);
    let q = |a: f32| [0.0, (a * 0.5).sin(), 0.0, (a * 0.5).cos()];
    let turn: Vec<f32> = [q(-0.4), q(0.5), q(-0.4)].concat();
    let lift = [0.0, 0.0, 0.0, 0.0, 0.3, 0.0, 0.0, 0.0, 0.0];
    let rot = |node| Keyed {
        node,
        path: "rotation",
        times: &[0.0, 0.65, 1.3],
        values: &turn,
        kind: "VEC4",
        interpolation: "LINEAR",
    };
    let mut sway = vec![rot(0), rot(3), rot(6)];
    sway.push(Keyed {
        node: 1,
        path: "translation",
        times: &[0.0, 0.35, 0.7],
        values: &lift,
        kind: "VEC3",
        interpolation: "LINEAR",
    });
    clip(&mut w, "sway", &sway);
    let body = w.doc["nodes"].as_array().unwrap().len() - 1;
    clip(
        &mut w,
        "breathe",
        &[Keyed {
            node: body,
            path: "weights",
            times: &[0.0, 0.45, 0.9],
            values: &[0.0, 0.25, 0.0, 1.0, 0.0, 0.5, 0.0, 0.25, 0.0],
            kind: "SCALAR",
            interpolation: "LINEAR",
        }],
    );
    let path = dir.join("ball.glb");
    std::fs::write(&path, w.glb()).unwrap();
    path
}

/// Determinism: the swaying ball played for 10,000 ticks hashes its
/// joint matrices and morph weights alike every tick, headless and in a
/// window (Xvfb), ten ticks a frame, and the hashes change as it plays.
/// Without Xvfb the window half fails under CI and is skipped elsewhere.
#[test]
fn ten_thousand_ticks_hash_alike_headless_and_in_a_window() {
    let dir = std::env::temp_dir().join(format!("zoetrope-viewer-hash-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let ball = swaying_ball(&dir);
    let (headless, window) = (dir.join("headless.txt"), dir.join("window.txt"));
    let out = Command::new(example())
        .arg(&ball)
        .args(["--headless", "--frames", "1000", "--steps-per-frame", "10"])
        .arg("--hash-ticks")
        .arg(&headless)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let lines = std::fs::read_to_string(&headless).unwrap();
    assert_eq!(lines.lines().count(), 10_000);
    let distinct: std::collections::HashSet<&str> = lines
        .lines()
        .map(|l| l.split(' ').nth(1).unwrap())
        .collect();
    assert!(distinct.len() > 500, "{} distinct hashes", distinct.len());
    if !support::window_tools(&["Xvfb"]) {
        return;
    }
    let (display, _xvfb) = support::xvfb(73, "1400x800x24");
    let mut app = support::Killed(
        Command::new(example())
            .env("DISPLAY", &display)
            .env_remove("WAYLAND_DISPLAY")
            .arg(&ball)
            .args([
                "--fixed-frames",
                "--steps-per-frame",
                "10",
                "--frames",
                "1000",
            ])
            .arg("--hash-ticks")
            .arg(&window)
            .spawn()
            .unwrap(),
    );
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(120);
    let status = loop {
        if let Some(status) = app.0.try_wait().unwrap() {
            break status;
        }
        assert!(
            std::time::Instant::now() < deadline,
            "the window ran past 120 s"
        );
        std::thread::sleep(std::time::Duration::from_millis(200));
    };
    assert!(status.success());
    let in_window = std::fs::read_to_string(&window).unwrap();
    assert_eq!(in_window.lines().count(), 10_000);
    let first_apart = lines.lines().zip(in_window.lines()).find(|(a, b)| a != b);
    assert_eq!(first_apart, None, "the window's ticks differ from headless");
    std::fs::remove_dir_all(&dir).ok();
}
