//! Meadow, the demo game of the Zoetrope framework.
//!
//! ```text
//! meadow                          play in a window (headless walkthrough if there is no display);
//!                                 --profile, --profile-csv and --replay work here too
//! meadow --headless [--frames N]  render offscreen; without --frames, until the replay ends
//!        --replay FILE            feed recorded input (default in headless: assets/walkthrough.replay)
//!        --screenshot TICK:PATH   save the frame at TICK (repeatable)
//!        --profile PATH.json      write a Chrome trace (opens in Perfetto)
//!        --profile-csv PATH       write one row of phase times per frame
//!        --soak                   with --frames: keep drawing after the end, print memory every 1,000 frames
//!        --fixed-frames           advance 1/60 s every frame, whatever the clock says, so a
//!                                 window shows exactly the headless frames, tick for tick
//! meadow --check-script FILE...   validate scripts and .anim files
//! ```
//!
//! Keys: Esc quits, F3 frame-time overlay, F10 vsync, F11 full screen, F12 screenshot, M mute.

mod meadow;
mod replay;

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Duration;

use zoetrope::anim::{AnimSet, Script};
use zoetrope::app::{AppConfig, AppError, run_headless, run_window};

use meadow::{Meadow, SCREEN};
use replay::Replay;

/// Options from the command line.
#[derive(Debug, Default)]
struct Options {
    headless: bool,
    frames: Option<u32>,
    replay: Option<PathBuf>,
    screenshots: Vec<(u64, PathBuf)>,
    profile: Option<PathBuf>,
    profile_csv: Option<PathBuf>,
    fixed_frames: bool,
    soak: bool,
}

fn parse(args: &[String]) -> Result<Options, String> {
    let mut o = Options::default();
    let mut it = args.iter();
    while let Some(a) = it.next() {
        let mut value = |name: &str| it.next().cloned().ok_or(format!("{name} needs a value"));
        match a.as_str() {
            "--headless" => o.headless = true,
            "--frames" => {
                o.frames = Some(
                    value("--frames")?
                        .parse()
                        .map_err(|_| "--frames needs a whole number")?,
                )
            }
            "--replay" => o.replay = Some(value("--replay")?.into()),
            "--screenshot" => {
                let v = value("--screenshot")?;
                let (tick, path) = v.split_once(':').ok_or("--screenshot needs TICK:PATH")?;
                let tick = tick
                    .parse()
                    .map_err(|_| format!("--screenshot: `{tick}` is not a tick"))?;
                o.screenshots.push((tick, path.into()));
            }
            "--profile" => o.profile = Some(value("--profile")?.into()),
            "--profile-csv" => o.profile_csv = Some(value("--profile-csv")?.into()),
            "--fixed-frames" => o.fixed_frames = true,
            "--soak" => o.soak = true,
            other => return Err(format!("unknown option {other}; see `meadow --help`")),
        }
    }
    Ok(o)
}

/// Meadow's files: `assets/` under the working directory, else the
/// repository's.
fn assets() -> PathBuf {
    let here = Path::new("assets");
    if here.join("meadow").is_dir() {
        here.to_owned()
    } else {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets")
    }
}

/// The headless frame time, and the window's with `--fixed-frames`.
const FRAME_TIME: Duration = Duration::from_nanos(16_666_667);

fn config(o: &Options) -> AppConfig {
    AppConfig {
        title: "Meadow".into(),
        size: SCREEN.as_uvec2() * 2,
        profile: o.profile.is_some() || o.profile_csv.is_some(),
        frame_time: o.fixed_frames.then_some(FRAME_TIME),
        ..Default::default()
    }
}

fn headless(mut o: Options) -> Result<ExitCode, String> {
    let root = assets();
    let replay_path = o
        .replay
        .clone()
        .unwrap_or_else(|| root.join("walkthrough.replay"));
    let replay = Replay::load(&replay_path).map_err(|e| e.to_string())?;
    let mut game = Meadow::load(&root.join("meadow"), replay).map_err(|e| e.to_string())?;
    game.screenshots = std::mem::take(&mut o.screenshots);
    game.soak = o.soak;
    if o.soak && o.frames.is_none() {
        return Err("--soak needs --frames N".into());
    }
    let frames = o.frames.unwrap_or(u32::MAX);
    let config = config(&o);
    run_headless(&config, &mut game, frames, FRAME_TIME).map_err(|e| e.to_string())?;
    report(&game, &o)?;
    match game.check_expectations() {
        Ok(()) => Ok(ExitCode::SUCCESS),
        Err(failures) if o.frames.is_none() => {
            for f in failures {
                eprintln!("meadow: {}: {f}", replay_path.display());
            }
            eprintln!("meadow: what happened: {}", game.log.join("; "));
            Ok(ExitCode::FAILURE)
        }
        // A run cut short by --frames is not expected to reach the end.
        Err(_) => Ok(ExitCode::SUCCESS),
    }
}

/// Writes the profile files asked for and prints the summary line.
fn report(game: &Meadow, o: &Options) -> Result<(), String> {
    if let Some((trace, csv)) = game.profile() {
        if let Some(p) = &o.profile {
            std::fs::write(p, trace).map_err(|e| format!("{}: {e}", p.display()))?;
        }
        if let Some(p) = &o.profile_csv {
            std::fs::write(p, csv).map_err(|e| format!("{}: {e}", p.display()))?;
        }
    }
    match game.times.summary() {
        Some(s) => println!("meadow: {s} on {}", game.adapter()),
        None => println!("meadow: no frames drawn on {}", game.adapter()),
    }
    Ok(())
}

fn windowed(o: Options) -> Result<ExitCode, String> {
    let root = assets();
    let replay = match &o.replay {
        Some(p) => Replay::load(p).map_err(|e| e.to_string())?,
        None => Replay::default(),
    };
    let mut game = Meadow::load(&root.join("meadow"), replay).map_err(|e| e.to_string())?;
    game.screenshots = o.screenshots.clone();
    let config = config(&o);
    game.set_window(config.size);
    match run_window(config, game) {
        Ok(game) => {
            report(&game, &o)?;
            Ok(ExitCode::SUCCESS)
        }
        Err(AppError::Window(why)) => {
            println!("meadow: no display ({why}); running the headless walkthrough instead");
            headless(Options {
                headless: true,
                ..o
            })
        }
        Err(e) => Err(e.to_string()),
    }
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
    // Before the audio threads start (see its docs).
    zoetrope::render::avoid_driver_faults();
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.first().map(String::as_str) {
        Some("--check-script") => return check_scripts(&args[1..]),
        Some("--help" | "-h") => {
            println!(
                "{}",
                // The usage block and the keys from this file's own docs.
                include_str!("main.rs")
                    .lines()
                    .map_while(|l| l.strip_prefix("//!"))
                    .skip(3)
                    .filter(|l| !l.contains("```") && !l.is_empty())
                    .map(|l| l.strip_prefix(" ").unwrap_or(l))
                    .collect::<Vec<_>>()
                    .join("\n")
            );
            return ExitCode::SUCCESS;
        }
        _ => {}
    }
    let result = parse(&args).and_then(|o| if o.headless { headless(o) } else { windowed(o) });
    match result {
        Ok(code) => code,
        Err(e) => {
            eprintln!("meadow: {e}");
            ExitCode::FAILURE
        }
    }
}
