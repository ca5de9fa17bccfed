//! The app's frame profiler: a headless run's Chrome trace parses as JSON
//! with a complete event for each phase of each frame, the update span
//! counts the fixed steps, and the CSV has a row per frame.

use std::time::Duration;

use zoetrope::Input;
use zoetrope::app::{AppConfig, Game, run_headless};
use zoetrope::glam::{UVec2, Vec2};
use zoetrope::profile::Profiler;
use zoetrope::{Camera2d, Color, DisplayFile, Primitive, Tick};

struct Probe {
    file: DisplayFile,
    camera: Camera2d,
    ticks: u64,
    trace: String,
    csv: String,
    overlay_ok: bool,
    frames_done: u32,
    stopped: u32,
}

impl Game for Probe {
    fn update(&mut self, _tick: Tick, _input: &Input) {
        self.ticks += 1;
    }
    fn scene(&self) -> (&DisplayFile, &Camera2d) {
        (&self.file, &self.camera)
    }
    fn frame_done(&mut self, profiler: &Profiler) {
        self.frames_done += 1;
        self.overlay_ok = profiler
            .overlay(
                &mut self.file,
                "overlay",
                Vec2::new(4.0, 4.0),
                Vec2::new(120.0, 40.0),
            )
            .is_ok();
    }
    fn stopped(&mut self, profiler: &Profiler) {
        // Once, after the last frame, with every frame kept.
        self.stopped += 1;
        assert_eq!(profiler.frames().len() as u32, self.frames_done);
        self.trace = profiler.chrome_trace();
        self.csv = profiler.csv();
    }
}

#[test]
fn headless_trace_and_csv() {
    let mut game = Probe {
        file: DisplayFile::new(),
        camera: Camera2d::new(160.0, 90.0),
        ticks: 0,
        trace: String::new(),
        csv: String::new(),
        overlay_ok: false,
        frames_done: 0,
        stopped: 0,
    };
    game.file.create("thing").unwrap();
    game.file
        .append(Primitive::rect(
            Vec2::splat(10.0),
            Vec2::splat(20.0),
            Color::WHITE,
        ))
        .unwrap();
    game.file.close().unwrap();
    let config = AppConfig {
        size: UVec2::new(160, 90),
        profile: true,
        ..Default::default()
    };
    // 20 ms frames at 60 Hz: 1 or 2 fixed steps a frame.
    run_headless(&config, &mut game, 12, Duration::from_millis(20)).unwrap();
    assert!(game.overlay_ok);
    assert_eq!((game.frames_done, game.stopped), (12, 1));
    // The graph is in the screen layer, with labelled guides, its scale
    // and the numbers.
    let overlay = game.file.row("overlay").unwrap();
    assert!(overlay.attributes.screen);
    let texts: Vec<&str> = game
        .file
        .primitives("overlay")
        .unwrap()
        .iter()
        .filter_map(|p| match p {
            Primitive::Text(t) => Some(t.string.as_str()),
            _ => None,
        })
        .collect();
    assert_eq!(texts[..3], ["16.7 ms 60 Hz", "33.3 ms 30 Hz", "50 ms"]);
    assert!(
        texts[3].contains(" ms  mean ") && texts[3].contains("  max "),
        "{texts:?}"
    );

    let json: serde_json::Value = serde_json::from_str(&game.trace).expect("the trace is JSON");
    let events = json["traceEvents"].as_array().unwrap();
    for phase in ["frame", "update", "prepare", "render", "gpu wait"] {
        let n = events
            .iter()
            .filter(|e| {
                e["name"] == phase && e["ph"] == "X" && e["dur"].as_f64().is_some_and(|d| d >= 0.0)
            })
            .count();
        assert_eq!(n, 12, "{phase}: {n} complete events");
    }
    let steps: u64 = events
        .iter()
        .filter(|e| e["name"] == "update")
        .map(|e| e["args"]["count"].as_u64().unwrap())
        .sum();
    assert_eq!(steps, game.ticks);
    assert_eq!(game.ticks, 14); // 240 ms of 16.67 ms steps
    // lavapipe and most GPUs have timestamp queries: then the 2D pass has
    // GPU times on their own track (a frame or two late, so not the first).
    let gpu = events
        .iter()
        .filter(|e| e["name"] == "gpu: 2d pass" && e["tid"] == 2)
        .count();
    match json["otherData"]["timing"].as_str() {
        Some("gpu-timestamps") => assert!(gpu >= 8, "{gpu} GPU pass times in 12 frames"),
        Some("cpu-only") => assert_eq!(gpu, 0),
        other => panic!("timing {other:?}"),
    }
    for e in events {
        assert!(e["ts"].as_f64().is_some() && e["pid"] == 1);
    }

    let rows: Vec<&str> = game.csv.lines().collect();
    let header = "frame,total_ms,update_ms,prepare_ms,render_ms,gpu wait_ms";
    assert!(
        rows[0] == header || rows[0] == format!("{header},gpu_pass_ms"),
        "{}",
        rows[0]
    );
    assert_eq!(rows.len(), 13);
}
