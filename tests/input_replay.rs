//! Input sampled per tick, recorded and replayed through the app: the
//! game sees the recorded window size, cursor, buttons, keys and wheel at
//! their ticks, and a recording of a replayed run replays the same.

use std::time::Duration;

use zoetrope::app::{AppConfig, Game, run_headless};
use zoetrope::behaviour::Commands;
use zoetrope::glam::{UVec2, Vec2};
use zoetrope::{Camera2d, DisplayFile, Input, Tick};
use zoetrope::{KeyCode, MouseButton};

/// Logs what it sees: clicks as world points, ticks with Space held,
/// wheel turns, window sizes.
struct Probe {
    file: DisplayFile,
    camera: Camera2d,
    log: Vec<String>,
}

impl Game for Probe {
    fn update(&mut self, tick: Tick, input: &Input) {
        let t = tick.index;
        if t == 0 {
            self.log.push(format!("0 window {}", input.window_size()));
        }
        if input.pressed(MouseButton::Left) {
            self.log
                .push(format!("{t} click {}", input.cursor_world(&self.camera)));
        }
        if input.released(MouseButton::Left) {
            self.log.push(format!("{t} up"));
        }
        if input.down(KeyCode::Space) {
            self.log.push(format!("{t} space"));
        }
        if input.wheel() != Vec2::ZERO {
            self.log.push(format!("{t} wheel {}", input.wheel()));
        }
    }

    fn scene(&self) -> (&DisplayFile, &Camera2d) {
        (&self.file, &self.camera)
    }
}

fn probe() -> Probe {
    Probe {
        file: DisplayFile::new(),
        camera: Camera2d::new(64.0, 36.0),
        log: Vec::new(),
    }
}

const FRAME: Duration = Duration::from_nanos(16_666_667);

fn run(config: &AppConfig, frames: u32) -> Vec<String> {
    let mut game = probe();
    run_headless(config, &mut game, frames, FRAME).expect("a headless run");
    game.log
}

const RECORDED: &str = "\
0 window 128 72 1
3 cursor 32 18
3 press MouseLeft
5 release MouseLeft
6 press Space
8 release Space
9 wheel 0 -2
9 wheel 0 -1
";

#[test]
fn a_replay_is_seen_tick_for_tick_and_records_the_same() {
    let replay = Commands::parse("probe.replay", RECORDED).unwrap();
    let config = AppConfig {
        size: UVec2::new(64, 36),
        replay: Some(replay.clone()),
        ..Default::default()
    };
    let log = run(&config, 12);
    assert_eq!(
        log,
        [
            "0 window [128, 72]", // the recorded size, not the headless one
            "3 click [16, 9]",    // the middle of the 2x window
            "5 up",
            "6 space",
            "7 space",
            "9 wheel [0, -3]",
        ]
    );
    // Record the replayed run, then replay the recording: the same.
    let path = std::env::temp_dir().join(format!("zoetrope-record-{}.replay", std::process::id()));
    let recording = AppConfig {
        record: Some(path.clone()),
        ..config.clone()
    };
    assert_eq!(run(&recording, 12), log);
    let recorded = Commands::load(&path).unwrap();
    std::fs::remove_file(&path).ok();
    // The headless size comes first at tick 0; the replay's follows it.
    assert_eq!(recorded.input[1..], replay.input[..]);
    let again = AppConfig {
        replay: Some(recorded),
        ..config
    };
    assert_eq!(run(&again, 12), log);
}

/// Without a replay, a headless game sees the frame size and no input.
#[test]
fn headless_input_is_the_frame_size() {
    let config = AppConfig {
        size: UVec2::new(64, 36),
        ..Default::default()
    };
    assert_eq!(run(&config, 3), ["0 window [64, 36]"]);
}

/// Input lines with errors are reported at their line and column.
#[test]
fn bad_input_lines_are_reported() {
    let err = Commands::parse(
        "bad.replay",
        "1 press Hyper\n2 window 0 10 1\n3 cursor 1\n4 window 10 10 0\nexpect\n",
    )
    .unwrap_err();
    let at = err.places();
    assert_eq!(at, [(1, 9), (2, 10), (3, 11), (4, 16), (5, 1)], "{err}");
    assert!(
        err.to_string().contains("`Hyper` is not a button or key"),
        "{err}"
    );
}
