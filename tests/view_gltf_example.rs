//! The glTF viewer (engine/examples/view_gltf.rs) as a user runs it:
//! headless screenshots of the crate model at tick 0, the orbit a
//! recorded drag gives, the zoom the wheel gives, and a missing or
//! malformed file as one line naming it.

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
