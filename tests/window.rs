//! A real window under Xvfb: the hello_sprite example opens a winit window,
//! draws its sprite, and a screenshot of the X screen shows it.
//!
//! Needs Xvfb and ImageMagick's `import` (.ci/setup.sh installs both);
//! without them it fails under CI (`CI=true`) and is skipped elsewhere.

mod support;

use std::process::{Command, Stdio};

use std::time::{Duration, Instant};
use support::{Killed, example, window_tools, xvfb};

#[test]
fn hello_sprite_draws_in_a_window() {
    if !window_tools(&["Xvfb", "import"]) {
        return;
    }
    let (display, _xvfb) = xvfb(90, "800x600x24");
    let _app = Killed(
        Command::new(example("hello_sprite"))
            .env("DISPLAY", &display)
            .env_remove("WAYLAND_DISPLAY")
            .spawn()
            .expect("start the hello_sprite example (cargo test builds it)"),
    );
    let shot = std::env::temp_dir().join(format!("zoetrope-window-{}.png", std::process::id()));
    // The sprite's centre texel (8, 8) is colour (136, 119, 200); at 2x
    // scale it lands at window pixel (320, 180), the window at the origin.
    let expected = [136u8, 119, 200];
    let deadline = Instant::now() + Duration::from_secs(30);
    let mut last = None;
    while Instant::now() < deadline {
        std::thread::sleep(Duration::from_millis(500));
        let ok = Command::new("import")
            .args(["-display", &display, "-window", "root"])
            .arg(&shot)
            .stderr(Stdio::null())
            .status()
            .is_ok_and(|s| s.success());
        if !ok {
            continue;
        }
        if let Ok(img) = image::open(&shot) {
            let img = img.to_rgb8();
            let p = img.get_pixel(320, 180).0;
            let corner = img.get_pixel(10, 10).0;
            if p == expected && corner == [0, 0, 0] {
                let _ = std::fs::remove_file(&shot);
                return;
            }
            last = Some((p, corner));
        }
    }
    panic!(
        "the window never showed the sprite: centre and corner pixels were {last:?}; screenshot {}",
        shot.display()
    );
}
