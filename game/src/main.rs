//! Meadow, the demo game of the Zoetrope framework.
//!
//! This first version builds the textbook's scene — hills, sun, tree and a
//! bird, each a segment — flies the bird for two simulated seconds by
//! double-buffered segment replacement, and prints the segment table. The
//! window and the game itself come with the renderer.

use std::process::ExitCode;
use std::time::Duration;

use zoetrope::anim::{AnimSet, Script};
use zoetrope::glam::Vec2;
use zoetrope::{Color, DisplayFile, FixedClock, Primitive, SegmentError};

fn bird(at: Vec2, wings_up: bool) -> Vec<Primitive> {
    let tip = if wings_up { -6.0 } else { 6.0 };
    vec![Primitive::polyline(
        vec![at + Vec2::new(-8.0, tip), at, at + Vec2::new(8.0, tip)],
        2.0,
        Color::BLACK,
    )]
}

fn build_scene(file: &mut DisplayFile) -> Result<(), SegmentError> {
    file.create("hills")?;
    file.append(Primitive::polygon(
        vec![
            Vec2::new(0.0, 300.0),
            Vec2::new(120.0, 200.0),
            Vec2::new(260.0, 280.0),
            Vec2::new(400.0, 180.0),
            Vec2::new(640.0, 300.0),
            Vec2::new(640.0, 360.0),
            Vec2::new(0.0, 360.0),
        ],
        Color::rgb(70, 150, 60),
    ))?;
    file.close()?;
    file.create("sun")?;
    let sun: Vec<Vec2> = (0..16)
        .map(|i| {
            let a = i as f32 / 16.0 * std::f32::consts::TAU;
            Vec2::new(520.0, 70.0) + 30.0 * Vec2::from_angle(a)
        })
        .collect();
    file.append(Primitive::polygon(sun, Color::rgb(250, 210, 60)))?;
    file.close()?;
    file.create("tree")?;
    file.append(Primitive::rect(
        Vec2::new(150.0, 200.0),
        Vec2::new(10.0, 50.0),
        Color::rgb(110, 70, 30),
    ))?;
    file.append(Primitive::polygon(
        vec![
            Vec2::new(125.0, 205.0),
            Vec2::new(185.0, 205.0),
            Vec2::new(155.0, 140.0),
        ],
        Color::rgb(30, 110, 40),
    ))?;
    file.close()?;
    file.create("bird")?;
    file.extend(bird(Vec2::new(40.0, 100.0), true))?;
    file.close()
}

fn run() -> Result<(), SegmentError> {
    let mut file = DisplayFile::new();
    build_scene(&mut file)?;
    let mut clock = FixedClock::new(60);
    let mut x = 40.0;
    while clock.tick() < 120 {
        for tick in clock.advance(Duration::from_micros(16_667)) {
            x += 120.0 * tick.dt_secs();
            file.begin_replace("bird")?;
            file.extend(bird(Vec2::new(x, 100.0), tick.index / 8 % 2 == 0))?;
            file.close()?;
        }
    }
    println!("Meadow: {} ticks simulated; segment table:", clock.tick());
    println!("{:<8} {:>6} {:>5} visible", "name", "start", "size");
    for row in file.rows() {
        println!(
            "{:<8} {:>6} {:>5} {}",
            row.name, row.start, row.size, row.attributes.visible
        );
    }
    println!("free index {}", file.free_index());
    Ok(())
}

/// `meadow --check-script FILE...`: parses each script (or `.anim` file),
/// prints every error, and says whether all were valid.
fn check_scripts(files: &[String]) -> ExitCode {
    if files.is_empty() {
        eprintln!("meadow: --check-script needs one or more files");
        return ExitCode::from(2);
    }
    let mut ok = true;
    for file in files {
        let result = if file.ends_with(".anim") {
            AnimSet::load(file)
                .map(|set| format!("{} clips, {} costumes", set.clips.len(), set.costumes.len()))
        } else {
            Script::load(file).map(|s| format!("{} statements", s.statements.len()))
        };
        match result {
            Ok(summary) => println!("{file}: ok ({summary})"),
            Err(e) => {
                eprintln!("{e}");
                ok = false;
            }
        }
    }
    if ok {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    }
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.first().map(String::as_str) == Some("--check-script") {
        return check_scripts(&args[1..]);
    }
    if let Err(e) = run() {
        eprintln!("meadow: {e}");
        return ExitCode::FAILURE;
    }
    ExitCode::SUCCESS
}
