//! Orchard, Zoetrope's 3D demo game: play it in a window, or run its
//! walkthrough headless (`orchard --help` lists the options).
//!
//! Left click walks (twice quickly runs), reaches for the apple, gives
//! it to the farmer, goes through the gate; right click looks;
//! right-drag or Q and E turn the camera, the wheel zooms. Esc quits, F3
//! frame times, F12 screenshot, L shadows, M mute.

mod character;
mod game;
mod hud;
mod scene;
mod story;
mod verbs;

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::Parser;
use zoetrope::app::{AppConfig, AppError, RunOptions};
use zoetrope::behaviour::Commands;

use game::Orchard;

/// Orchard, the 3D demo game of the Zoetrope framework. Without options
/// it plays in a window (or, with no display, runs the walkthrough
/// headless).
#[derive(Debug, Parser)]
#[command(
    version,
    after_help = "Left click walks (twice quickly runs), reaches, gives, opens; right click \
                  looks; right-drag or Q/E turn the camera, the wheel zooms. Esc quits, F3 \
                  frame times, F10 vsync, F11 full screen, F12 screenshot (into screenshots/), \
                  L shadows, M mute."
)]
struct Options {
    #[command(flatten)]
    run: RunOptions,
    /// Draw the sun's light without shadows (L toggles them in the game)
    #[arg(long)]
    no_shadows: bool,
    /// With --frames: keep drawing after the end and print the resident
    /// memory every 1,000 frames
    #[arg(long, requires = "frames")]
    soak: bool,
    /// Write one row of phase times per frame
    #[arg(long, value_name = "PATH")]
    profile_csv: Option<PathBuf>,
}

/// Orchard's files: `assets/` under the working directory, else the
/// repository's.
fn assets() -> PathBuf {
    let here = Path::new("assets");
    if here.join("orchard").is_dir() {
        here.to_owned()
    } else {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets")
    }
}

fn run(mut o: Options) -> Result<ExitCode, String> {
    let root = assets();
    // Headless without a replay plays the walkthrough.
    if o.run.headless && o.run.replay.is_none() {
        o.run.replay = Some(root.join("orchard/walkthrough.replay"));
    }
    let replay = match &o.run.replay {
        Some(p) => Commands::load(p).map_err(|e| e.to_string())?,
        None => Commands::default(),
    };
    let mut game = Orchard::load(&root.join("orchard"), replay.clone())?;
    game.shadows = !o.no_shadows;
    game.soak = o.soak;
    // A run cut short by --frames is not expected to reach the end.
    let cut_short = o.run.frames.is_some();
    if o.run.headless && o.run.frames.is_none() {
        // Long enough for the story to end after the last input.
        o.run.frames = Some(u32::try_from(game.patience).unwrap_or(u32::MAX));
    }
    let config = AppConfig {
        title: "Orchard".into(),
        size: zoetrope::glam::UVec2::new(1280, 720),
        profile: o.profile_csv.is_some(),
        ..Default::default()
    };
    let game = match o.run.run(config.clone(), game) {
        Ok(game) => game,
        Err(AppError::Window(why)) => {
            println!("orchard: no display ({why}); running the headless walkthrough instead");
            o.run.headless = true;
            return run(o);
        }
        Err(e) => return Err(e.to_string()),
    };
    if let (Some(path), Some((_, csv))) = (&o.profile_csv, game.profile()) {
        zoetrope::app::write_file(path, csv.as_bytes()).map_err(|e| e.to_string())?;
    }
    match game.times.summary() {
        Some(s) => println!("orchard: {s} on {}", game.adapter()),
        None => println!("orchard: no frames drawn on {}", game.adapter()),
    }
    let replaying = !replay.input.is_empty() || !replay.list.is_empty();
    match game.check_expectations() {
        Err(failures) if replaying && !cut_short => {
            for f in failures {
                eprintln!("orchard: {f}");
            }
            eprintln!("orchard: what happened: {}", game.log.join("; "));
            Ok(ExitCode::FAILURE)
        }
        _ => Ok(ExitCode::SUCCESS),
    }
}

fn main() -> ExitCode {
    env_logger::Builder::from_env(env_logger::Env::default().default_filter_or("warn")).init();
    match run(Options::parse()) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("orchard: {e}");
            ExitCode::FAILURE
        }
    }
}
