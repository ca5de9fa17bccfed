//! The tiles example (engine/examples/tiles.rs) run headless on a small
//! map: it scrolls by itself, draws only the chunks in view, and its last
//! frame (81 frames in, the water's palette cycling) is the reference
//! image.

mod support;

use std::process::Command;

#[test]
fn the_tiles_example_scrolls_a_map_drawing_the_chunks_in_view() {
    let shot = std::env::temp_dir().join(format!("tiles-{}.png", std::process::id()));
    let out = Command::new(support::example("tiles"))
        .args([
            "--headless",
            "--frames",
            "20",
            "--width",
            "300",
            "--height",
            "200",
        ])
        .arg("--screenshot")
        .arg(&shot)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout.contains("tiles: 300 x 200 tiles, frames 20 mean"),
        "{stdout}"
    );
    // 1280x720 over 512-pixel chunks: at most 4 x 3 of the 10 x 7.
    let drawn: u32 = stdout
        .split(", ")
        .find_map(|part| part.strip_suffix(" segments drawn"))
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("no segment count in {stdout}"));
    assert!((4..=12).contains(&drawn), "{drawn} chunks drawn of 70");
    let frame = image::open(&shot).unwrap().to_rgba8();
    std::fs::remove_file(&shot).ok();
    support::check("tiles_example", &frame);
}
