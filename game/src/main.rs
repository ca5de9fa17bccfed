//! Meadow, the demo game of the Zoetrope framework: play it in a window,
//! or run its walkthrough headless (`meadow --help` lists the options).
//!
//! Keys: Esc quits, F3 frame-time overlay, F4 the intro's timeline, F10
//! vsync, F11 full screen, F12 screenshot (into `screenshots/` under the
//! working directory), L shadows, M mute.

mod meadow;

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Duration;

use clap::Parser;
use zoetrope::anim::{AnimSet, Script};
use zoetrope::app::{AppConfig, AppError, run_headless, run_window};
use zoetrope::behaviour::Commands;

use meadow::{Meadow, SCREEN};

/// Meadow, the demo game of the Zoetrope framework. Without options it
/// plays in a window (or, with no display, runs the walkthrough headless).
#[derive(Debug, Parser)]
#[command(
    version,
    after_help = "Keys: Esc quits, F3 frame-time overlay, F4 the intro's timeline (drag to \
                  scrub or retime, arrows step, Space plays), F10 vsync, F11 full screen, \
                  F12 screenshot (into screenshots/ under the working directory), L shadows, M mute.\n\
                  Set RUST_LOG=info to see what the engine says."
)]
struct Options {
    /// Render offscreen instead of in a window; without --frames, until
    /// the replay ends
    #[arg(long)]
    headless: bool,
    /// Stop after this many frames
    #[arg(long, value_name = "N")]
    frames: Option<u32>,
    /// Feed recorded input (default headless: assets/walkthrough.replay)
    #[arg(long, value_name = "FILE")]
    replay: Option<PathBuf>,
    /// Record this run's input to FILE, written as the run goes (replay
    /// it with --replay)
    #[arg(long, value_name = "FILE")]
    record: Option<PathBuf>,
    /// Save the frame at TICK to PATH (repeatable)
    #[arg(long, value_name = "TICK:PATH", value_parser = screenshot)]
    screenshot: Vec<(u64, PathBuf)>,
    /// Write a Chrome trace of every frame (opens in Perfetto)
    #[arg(long, value_name = "PATH.json")]
    profile: Option<PathBuf>,
    /// Write one row of phase times per frame
    #[arg(long, value_name = "PATH")]
    profile_csv: Option<PathBuf>,
    /// With --frames: keep drawing after the end and print the resident
    /// memory every 1,000 frames
    #[arg(long, requires = "frames")]
    soak: bool,
    /// Draw the sun's light without shadows (L toggles them in the game)
    #[arg(long)]
    no_shadows: bool,
    /// Advance 1/60 s every frame whatever the clock says, so a window
    /// shows exactly the headless frames, tick for tick
    #[arg(long)]
    fixed_frames: bool,
    /// Destroy the GPU device at TICK, to see the game survive it
    #[arg(long, value_name = "TICK")]
    lose_device: Option<u64>,
    /// Validate scripts and .anim files, print every error, and exit
    #[arg(long, value_name = "FILE", num_args = 1.., exclusive = true)]
    check_script: Vec<PathBuf>,
    /// Draw a script's timeline (a row per object, a bar per statement)
    /// into the PNG given by --out, and exit
    #[arg(long, value_name = "SCRIPT", requires = "out")]
    timeline: Option<PathBuf>,
    /// Where --timeline writes its picture
    #[arg(long, value_name = "PATH.png", requires = "timeline")]
    out: Option<PathBuf>,
    /// The frame --timeline's cursor marks
    #[arg(long, value_name = "N", default_value_t = 0, requires = "timeline")]
    cursor: u32,
}

fn screenshot(v: &str) -> Result<(u64, PathBuf), String> {
    let (tick, path) = v.split_once(':').ok_or("expected TICK:PATH")?;
    let tick = tick
        .parse()
        .map_err(|_| format!("`{tick}` is not a tick"))?;
    Ok((tick, path.into()))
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

fn config(o: &Options, replay: &Commands) -> AppConfig {
    let replaying = !replay.input.is_empty();
    AppConfig {
        title: "Meadow".into(),
        size: SCREEN.as_uvec2() * 2,
        profile: o.profile.is_some() || o.profile_csv.is_some(),
        frame_time: o.fixed_frames.then_some(FRAME_TIME),
        record: o.record.clone(),
        replay: replaying.then(|| replay.clone()),
        lose_device_at: o.lose_device,
        ..Default::default()
    }
}

fn load_replay(path: Option<&Path>) -> Result<Commands, String> {
    path.map_or(Ok(Commands::default()), |p| {
        Commands::load(p).map_err(|e| e.to_string())
    })
}

fn headless(o: &Options) -> Result<ExitCode, String> {
    let root = assets();
    let replay_path = o
        .replay
        .clone()
        .unwrap_or_else(|| root.join("walkthrough.replay"));
    let replay = load_replay(Some(&replay_path))?;
    let config = config(o, &replay);
    let mut game = Meadow::load(&root.join("meadow"), replay).map_err(|e| e.to_string())?;
    game.screenshots = o.screenshot.clone();
    game.soak = o.soak;
    game.shadows = !o.no_shadows;
    let frames = o.frames.unwrap_or(u32::MAX);
    run_headless(&config, &mut game, frames, FRAME_TIME).map_err(|e| e.to_string())?;
    report(&game, o)?;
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
            zoetrope::app::write_file(p, trace.as_bytes()).map_err(|e| e.to_string())?;
        }
        if let Some(p) = &o.profile_csv {
            zoetrope::app::write_file(p, csv.as_bytes()).map_err(|e| e.to_string())?;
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
    let replay = load_replay(o.replay.as_deref())?;
    let config = config(&o, &replay);
    let mut game = Meadow::load(&root.join("meadow"), replay).map_err(|e| e.to_string())?;
    game.screenshots = o.screenshot.clone();
    game.shadows = !o.no_shadows;
    match run_window(config, game) {
        Ok(game) => {
            report(&game, &o)?;
            Ok(ExitCode::SUCCESS)
        }
        Err(AppError::Window(why)) => {
            println!("meadow: no display ({why}); running the headless walkthrough instead");
            headless(&o)
        }
        Err(e) => Err(e.to_string()),
    }
}

/// `meadow --check-script FILE...`: parses each script (or `.anim` file),
/// prints every error, and says whether all were valid.
fn check_scripts(files: &[PathBuf]) -> ExitCode {
    let mut ok = true;
    for file in files {
        let result = if file.extension().is_some_and(|e| e == "anim") {
            AnimSet::load(file)
                .map(|set| format!("{} clips, {} costumes", set.clips.len(), set.costumes.len()))
        } else {
            Script::load(file).map(|s| format!("{} statements", s.statements.len()))
        };
        match result {
            Ok(summary) => println!("{}: ok ({summary})", file.display()),
            Err(e) => {
                // Each report ends its own last line, so two never run together.
                let report = e.to_string();
                eprintln!("{}", report.trim_end());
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

/// `meadow --timeline SCRIPT --out PATH`: the script's timeline, 1280
/// pixels wide, drawn offscreen and saved as a PNG.
fn timeline_png(script: &Path, out: &Path, cursor: u32) -> Result<ExitCode, String> {
    use zoetrope::anim::timeline::Timeline;
    use zoetrope::{Camera2d, DisplayFile, Gpu, Offscreen, Renderer};
    let s = Script::load(script).map_err(|e| e.to_string().trim_end().to_owned())?;
    let view = Timeline::layout(&s, 1280.0);
    let gpu = Gpu::headless().map_err(|e| e.to_string())?;
    let mut renderer = Renderer::new(&gpu, zoetrope::render::OFFSCREEN_FORMAT);
    let mut file = DisplayFile::new();
    file.put("timeline", view.primitives(&s, cursor));
    let size = view.size.ceil().as_uvec2();
    let target = Offscreen::new(&gpu, size);
    let camera = Camera2d::new(size.x as f32, size.y as f32);
    renderer.render(&file, &camera, target.view(), size);
    let image = target.read(&gpu).map_err(|e| e.to_string())?;
    zoetrope::app::write_png(out, &image).map_err(|e| e.to_string())?;
    println!("{}: the timeline of {}", out.display(), script.display());
    Ok(ExitCode::SUCCESS)
}

fn main() -> ExitCode {
    env_logger::Builder::from_env(env_logger::Env::default().default_filter_or("warn")).init();
    let o = Options::parse();
    if !o.check_script.is_empty() {
        return check_scripts(&o.check_script);
    }
    let result = if let (Some(script), Some(out)) = (&o.timeline, &o.out) {
        timeline_png(script, out, o.cursor)
    } else if o.headless {
        headless(&o)
    } else {
        windowed(o)
    };
    match result {
        Ok(code) => code,
        Err(e) => {
            eprintln!("meadow: {e}");
            ExitCode::FAILURE
        }
    }
}
