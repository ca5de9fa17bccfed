//! Running a game: in a window (winit) or headless (offscreen frames).
//!
//! Both drive the same [`Game`] with the same [`FixedClock`] and draw with
//! the same [`Renderer`]; only the target differs. The window side copes
//! with what desktops do to windows: resizes, minimising to zero size,
//! scale-factor changes, lost or outdated surfaces (reconfigured), and a
//! close in the middle of a frame.

use std::path::PathBuf;
use std::sync::Arc;
use std::time::{Duration, Instant};

use glam::UVec2;
use thiserror::Error;
use winit::application::ApplicationHandler;
use winit::event::{ElementState, KeyEvent, WindowEvent};
use winit::event_loop::{ActiveEventLoop, EventLoop};
use winit::keyboard::{Key, NamedKey};
use winit::window::{Fullscreen, Window, WindowId};

mod headless;
mod input_feed;
mod screenshots;
mod window;

pub use headless::run_headless;
pub use screenshots::Screenshot;
use screenshots::Shots;
pub use window::run_window;

use crate::behaviour::Commands;
use crate::input::{Input, InputEvent};
use crate::profile::{GpuTiming, Profiler};
use crate::render::OFFSCREEN_FORMAT;
use crate::render::gpu::{Gpu, RenderError, prepare_driver_environment};
use crate::render::offscreen::Offscreen;
use crate::render::renderer::Renderer;
use crate::segment::DisplayFile;
use crate::source::SourceError;
use crate::time::{FixedClock, Tick};
use crate::view::{Camera2d, Camera3d};
use input_feed::InputFeed;

/// A game the app module can run: a simulation advanced a fixed step at
/// a time ([`update`](Self::update)) and the picture it keeps
/// ([`scene`](Self::scene)); every other method has a default.
///
/// A whole game, run headless for ten frames of 1/60 s: a square that
/// walks right two units a tick, and the frame it ends on.
///
/// ```
/// use std::time::Duration;
/// use zoetrope::app::{AppConfig, Game, run_headless};
/// use zoetrope::glam::{Affine3A, UVec2, Vec2, Vec3};
/// use zoetrope::{Camera2d, Color, DisplayFile, Input, Primitive, Tick};
///
/// struct Walker {
///     file: DisplayFile,
///     camera: Camera2d,
///     x: f32,
/// }
///
/// impl Game for Walker {
///     fn update(&mut self, _tick: Tick, _input: &Input) {
///         self.x += 2.0;
///         let at = Affine3A::from_translation(Vec3::new(self.x, 20.0, 0.0));
///         self.file.set_transform("square", at).unwrap();
///     }
///     fn scene(&self) -> (&DisplayFile, &Camera2d) {
///         (&self.file, &self.camera)
///     }
/// }
///
/// let mut file = DisplayFile::new();
/// file.put("square", [Primitive::rect(Vec2::ZERO, Vec2::splat(8.0), Color::WHITE)]);
/// let mut game = Walker { file, camera: Camera2d::new(80.0, 40.0), x: 0.0 };
/// let config = AppConfig { size: UVec2::new(80, 40), ..AppConfig::default() };
/// let frame = run_headless(&config, &mut game, 10, Duration::from_secs(1) / 60)?;
/// assert_eq!(game.x, 20.0); // ten ticks of 1/60 s
/// assert_eq!(frame.get_pixel(24, 24).0, [255, 255, 255, 255]); // the square, 20..28
/// assert_ne!(frame.get_pixel(18, 24).0, [255, 255, 255, 255]); // not yet here
/// # Ok::<(), zoetrope::app::AppError>(())
/// ```
///
/// A 3D game is the same, with its meshes in the display file and its
/// camera from [`camera_3d`](Self::camera_3d): a sun over a red cube that
/// a left click picks ([`Input::clicked_on_3d`]; the click here comes from
/// a replay), the 2D camera left for the HUD.
///
/// ```
/// use std::time::Duration;
/// use zoetrope::app::{AppConfig, Game, run_headless};
/// use zoetrope::behaviour::Commands;
/// use zoetrope::prelude::*;
///
/// const HUD: Camera2d = Camera2d::new(80.0, 60.0);
/// struct Picker(DisplayFile, Option<String>);
///
/// impl Game for Picker {
///     fn init(&mut self, r: &mut Renderer) -> Result<(), RenderError> {
///         let cube = Model::of_part("cube", MeshPart::cube(0.5), Color::rgb(200, 40, 30));
///         r.place_model(&cube, &mut self.0, "cube")?;
///         self.0.put("sun", [Primitive::Light(Light::sun(Vec3::new(-0.3, -1.0, -0.5)))]);
///         Ok(())
///     }
///     fn update(&mut self, _tick: Tick, input: &Input) {
///         if let Some(hit) = input.clicked_on_3d(&self.0, &self.camera_3d(1.0).unwrap()) {
///             self.1 = Some(hit.to_owned());
///         }
///     }
///     fn scene(&self) -> (&DisplayFile, &Camera2d) {
///         (&self.0, &HUD)
///     }
///     fn camera_3d(&self, _alpha: f32) -> Option<Camera3d> {
///         Some(Camera3d::perspective(Vec3::new(1.5, 1.5, 2.5), Vec3::ZERO, 1.0))
///     }
/// }
///
/// // A click in the middle of the 160x120 frame at tick 2.
/// let replay: Commands = "2 cursor 80 60\n2 press MouseLeft\n3 release MouseLeft".parse()?;
/// let config = AppConfig { size: UVec2::new(160, 120), replay: Some(replay), ..AppConfig::default() };
/// let mut game = Picker(DisplayFile::new(), None);
/// let frame = run_headless(&config, &mut game, 5, Duration::from_secs(1) / 60)?;
/// assert_eq!(game.1.as_deref(), Some("cube/cube"));
/// let [r, g, b, _] = frame.get_pixel(80, 60).0; // the cube, lit red
/// assert!(r > 100 && g < 60 && b < 60, "{r} {g} {b}");
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub trait Game {
    /// Called once, when the renderer exists: load images and palettes.
    fn init(&mut self, renderer: &mut Renderer) -> Result<(), RenderError> {
        let _ = renderer;
        Ok(())
    }

    /// Advances the simulation by one fixed step, with the input as it
    /// stood at the start of the step (the same whether live, recorded or
    /// replayed: see [`AppConfig::record`]). A game with
    /// [interpolated](crate::Attributes::interpolated) segments calls
    /// [`DisplayFile::begin_tick`] first.
    fn update(&mut self, tick: Tick, input: &Input);

    /// Called before each frame is drawn, to change palettes and the like.
    /// [`Renderer::alpha`] says how far the clock is between the last
    /// tick and the next: a game drawing its own in-between state (a
    /// camera, a particle) blends by it here.
    fn prepare(&mut self, renderer: &mut Renderer) {
        let _ = renderer;
    }

    /// [`update`](Self::update) with the app's profiler, for a game that
    /// times its own phases (behaviours, animation) as nested spans. The
    /// app calls this; the default just updates.
    fn update_profiled(&mut self, tick: Tick, input: &Input, profiler: &mut Profiler) {
        let _ = profiler;
        self.update(tick, input);
    }

    /// [`prepare`](Self::prepare) with the app's profiler (see
    /// [`update_profiled`](Self::update_profiled)).
    fn prepare_profiled(&mut self, renderer: &mut Renderer, profiler: &mut Profiler) {
        let _ = profiler;
        self.prepare(renderer);
    }

    /// What to draw: the display file and the 2D camera (of the world's
    /// 2D segments and the screen layer; a 3D game's HUD camera).
    fn scene(&self) -> (&DisplayFile, &Camera2d);

    /// The camera the 3D meshes are drawn through this frame, `alpha`
    /// ([`Renderer::alpha`]) of the way from the last tick to the next:
    /// asked every frame, after [`prepare`](Self::prepare). `None`, the
    /// default, leaves [`Renderer::camera_3d`] as it is (set there by
    /// hand, or no 3D at all).
    fn camera_3d(&self, alpha: f32) -> Option<Camera3d> {
        let _ = alpha;
        None
    }

    /// A window event, raw, before the app's own handling: for what
    /// [`Input`] does not sample (text entry, focus, dropped files). Not
    /// recorded, so a game that steers its simulation by these is not
    /// replayable.
    fn window_event(&mut self, event: &WindowEvent) {
        let _ = event;
    }

    /// Asked after every frame: true ends the run (the window closes).
    fn finished(&self) -> bool {
        false
    }

    /// Asked after every frame: true reads the frame back and hands it to
    /// [`captured`](Self::captured) (screenshots at chosen ticks, or on a
    /// key in a window).
    fn wants_capture(&self) -> bool {
        false
    }

    /// The frame asked for by [`wants_capture`](Self::wants_capture).
    fn captured(&mut self, image: image::RgbaImage) {
        let _ = image;
    }

    /// Called after every frame with the app's profiler (recording when
    /// [`AppConfig::profile`] is set), e.g. to draw an overlay from it.
    fn frame_done(&mut self, profiler: &Profiler) {
        let _ = profiler;
    }

    /// Called once when the run ends — the game finished, the frame count
    /// ran out or the window closed — with the profiler holding every
    /// frame when profiling: export the trace here.
    fn stopped(&mut self, profiler: &Profiler) {
        let _ = profiler;
    }
}

/// How to run a game. Fill with `..Default::default()`.
#[derive(Clone, Debug)]
pub struct AppConfig {
    /// Window title.
    pub title: String,
    /// Initial window size in logical pixels, and the headless frame size.
    pub size: UVec2,
    /// Wait for the display's refresh (no tearing, less power).
    pub vsync: bool,
    /// Start borderless full screen (F11 toggles it).
    pub fullscreen: bool,
    /// Fixed steps per second.
    pub step_hz: u32,
    /// Keep every frame's phase times for export, and time the GPU pass
    /// (see [`Game::frame_done`]). Off, the profiler still times the last
    /// few hundred frames, for an on-screen graph.
    pub profile: bool,
    /// Advance the clock by this much every window frame instead of by the
    /// wall-clock time between frames: the window then steps exactly as a
    /// headless run with this frame time does, tick for tick (recording a
    /// video, comparing a window with headless frames). `None`, the
    /// default, plays in real time.
    pub frame_time: Option<Duration>,
    /// Write every tick's input to this file, in the [`Commands`] format:
    /// what [`replay`](Self::replay) plays back. It is written as the run
    /// goes (the header at the start, each tick's events as they are
    /// sampled, an `end` line when the run stops), so a run that crashes
    /// or is killed leaves a recording up to its last event.
    pub record: Option<PathBuf>,
    /// Blend in linear light (an sRGB target) instead of in display space
    /// (a linear target holding colours as authored, the default): see
    /// the [render module](crate::render) for what each means and costs.
    pub linear_blending: bool,
    /// Feed the game this recorded input instead of the window's (or,
    /// headless, instead of none): the run then repeats the recorded one
    /// tick for tick. The window still answers Esc, F10 and F11.
    pub replay: Option<Commands>,
    /// Destroy the GPU device once, in the first frame at or after this
    /// tick, as a driver reset or an unplugged GPU would: the run goes on
    /// on a new device, with everything the game registered uploaded
    /// again ([`Renderer::move_to`]). For testing that a game survives
    /// it; `None`, the default, never does.
    pub lose_device_at: Option<u64>,
    /// Save the frame of each tick listed to its PNG: the first frame
    /// drawn after that tick's update, in a window or headless
    /// (`--screenshot TICK:PATH`). A path whose folder does not exist is
    /// an error before the run starts.
    pub screenshots: Vec<(u64, PathBuf)>,
    /// In a window, stop after this many frames (`--frames N`; headless
    /// runs take their count from [`RunOptions::frames`]). `None`, the
    /// default, plays until the window closes or the game is finished.
    pub frames: Option<u32>,
}

impl Default for AppConfig {
    fn default() -> Self {
        AppConfig {
            title: "Zoetrope".into(),
            size: UVec2::new(1280, 720),
            vsync: true,
            fullscreen: false,
            step_hz: crate::time::DEFAULT_STEP_HZ,
            profile: false,
            frame_time: None,
            record: None,
            replay: None,
            linear_blending: false,
            lose_device_at: None,
            screenshots: Vec::new(),
            frames: None,
        }
    }
}

/// Why a game could not run.
#[derive(Error)]
#[non_exhaustive]
pub enum AppError {
    /// The renderer failed.
    #[error(transparent)]
    Render(#[from] RenderError),
    /// No window system (no display, or no permission to use it).
    #[error("cannot open a window: {0}")]
    Window(String),
    /// The input to replay could not be read.
    #[error(transparent)]
    Replay(#[from] SourceError),
    /// The input recording could not be written.
    #[error("{path}: cannot write the input recording: {source}")]
    Record {
        /// The file.
        path: String,
        /// Why.
        source: std::io::Error,
    },
    /// The game's code panicked (in `update` or `prepare`): the run ends
    /// there, the recording, if one was asked for, ends at that tick, so
    /// replaying it reproduces the panic. (A game built with
    /// `panic = "abort"` ends at once instead.)
    #[error("the game panicked at tick {tick}: {message}{}", replay_hint(recording.as_deref()))]
    Panicked {
        /// The tick being updated (or, in `prepare`, the last one).
        tick: u64,
        /// What the panic said.
        message: String,
        /// Where the input up to that tick is recorded.
        recording: Option<PathBuf>,
    },
    /// A file the run writes (a screenshot, a profile) could not be
    /// written: a missing folder, a full disk. Nothing half-written is
    /// left under its name.
    #[error("{path}: cannot write the file: {source}")]
    Write {
        /// The file.
        path: String,
        /// Why.
        source: std::io::Error,
    },
}

/// The folder a game's files are in, found the same way wherever the game
/// is started from: the first that exists of
///
/// 1. the folder `ZOETROPE_ASSETS` names (a player's or packager's
///    choice),
/// 2. `assets/` beside the executable (a game shipped as a folder),
/// 3. `assets/` in `manifest_dir`, the game's source folder as built
///    (`cargo run` from anywhere),
/// 4. `assets/` in the working folder;
///
/// and `manifest_dir`'s when none does, so an error names a likely place.
/// The [`asset!`](crate::asset) macro passes the calling crate's manifest
/// folder.
pub fn asset_root(manifest_dir: &str) -> PathBuf {
    let beside_exe = std::env::current_exe()
        .ok()
        .and_then(|exe| exe.parent().map(|dir| dir.join("assets")));
    let manifest = std::path::Path::new(manifest_dir).join("assets");
    std::env::var_os("ZOETROPE_ASSETS")
        .map(PathBuf::from)
        .into_iter()
        .chain(beside_exe)
        .chain([manifest.clone(), PathBuf::from("assets")])
        .find(|dir| dir.is_dir())
        .unwrap_or(manifest)
}

/// Writes `bytes` to `path` whole or not at all, as the engine writes its
/// own files (screenshots, the timeline editor's scripts): into a file
/// beside it, synced, then renamed over it, so a full disk, a missing
/// folder or a crash part way leaves what `path` held before and nothing
/// half-written. The error names the path.
pub fn write_file(path: impl AsRef<std::path::Path>, bytes: &[u8]) -> Result<(), AppError> {
    let path = path.as_ref();
    crate::file::write_whole(path, bytes).map_err(|source| AppError::Write {
        path: path.display().to_string(),
        source,
    })
}

/// Writes `image` to `path` as a PNG, whole or not at all (as
/// [`write_file`] does).
pub fn write_png(
    path: impl AsRef<std::path::Path>,
    image: &image::RgbaImage,
) -> Result<(), AppError> {
    let path = path.as_ref();
    let mut bytes = std::io::Cursor::new(Vec::new());
    image
        .write_to(&mut bytes, image::ImageFormat::Png)
        .map_err(|e| AppError::Write {
            path: path.display().to_string(),
            source: std::io::Error::other(e),
        })?;
    write_file(path, &bytes.into_inner())
}

/// Saves `image` (the frame of `tick`) as every screenshot in `due`
/// whose tick has come, making their folders, and keeps the rest in
/// `due`: what a game's [`Game::captured`] does with the shots it asked
/// for (F12). Returns each saved path, or why it could not be.
pub fn save_due_screenshots(
    due: &mut Vec<(u64, PathBuf)>,
    tick: u64,
    image: &image::RgbaImage,
) -> Vec<Result<PathBuf, AppError>> {
    let (now, later): (Vec<_>, Vec<_>) = std::mem::take(due)
        .into_iter()
        .partition(|(t, _)| *t <= tick);
    *due = later;
    now.into_iter()
        .map(|(_, path)| {
            let folder = path.parent().filter(|p| !p.as_os_str().is_empty());
            folder
                .map_or(Ok(()), std::fs::create_dir_all)
                .map_err(|source| AppError::Write {
                    path: path.display().to_string(),
                    source,
                })
                .and_then(|()| write_png(&path, image))
                .map(|()| path)
        })
        .collect()
}

/// The command line every game gets, for [`RunOptions::run`]: play in a
/// window, or headless; replay recorded input; record this run's.
///
/// ```text
/// mygame                                   play in a window
/// mygame --record walk.replay              ... and record the input
/// mygame --headless --replay walk.replay   replay it offscreen, tick for tick
///        --frames N                        stop after N frames (a window too)
///        --screenshot 150:walk.png         save the frame of tick 150
///                                          (repeatable; window or headless)
///        --screenshot last.png             headless: save the last frame
///                                          (with --frames N: tick N-1)
/// mygame --replay walk.replay --fixed-frames  one step a frame: the window
///                                          shows the headless frames
///        --steps-per-frame 10              ... or ten (window or headless):
///                                          a long run fast-forwarded
/// mygame --lose-device 300                 destroy the GPU device at tick
///                                          300, to see the game survive it
/// ```
///
/// It is a `clap` parser: `RunOptions::parse()` reads the process's
/// arguments (printing usage and exiting on a bad one, as command lines
/// do); a game with options of its own flattens it into its parser with
/// `#[command(flatten)]`.
#[derive(Clone, Debug, Default, clap::Parser)]
#[command(version)]
pub struct RunOptions {
    /// Render offscreen instead of opening a window
    #[arg(long)]
    pub headless: bool,
    /// Stop after N frames, in a window too (headless default: a second past the end of
    /// the replay, so what its last input set going can finish; 300
    /// frames without a replay)
    #[arg(long, value_name = "N")]
    pub frames: Option<u32>,
    /// Feed this recorded input to the game instead of the window's
    #[arg(long, value_name = "FILE")]
    pub replay: Option<PathBuf>,
    /// Record this run's input to FILE, written as the run goes
    #[arg(long, value_name = "FILE")]
    pub record: Option<PathBuf>,
    /// Save the frame of TICK to PATH (repeatable); a PATH alone saves
    /// the last frame of a headless run (with --frames N, tick N-1)
    #[arg(long, value_name = "TICK:PATH")]
    pub screenshot: Vec<Screenshot>,
    /// Destroy the GPU device at TICK, to see the game survive it
    #[arg(long, value_name = "TICK")]
    pub lose_device: Option<u64>,
    /// In a window, advance one fixed step every frame whatever the
    /// clock says, so the window shows the headless frames tick for tick
    #[arg(long)]
    pub fixed_frames: bool,
    /// With `--fixed-frames`, and headless, advance N fixed steps a frame
    /// (default 1; at most the steps the clock's 250 ms frame cap holds,
    /// 15 at 60 Hz): a long run fast-forwarded, tick for tick the same
    #[arg(long, value_name = "N", default_value_t = 1)]
    pub steps_per_frame: u32,
}

impl RunOptions {
    /// Runs `game` as the options say, with `config` for the rest; hands
    /// the game back when the run ends (for its score or report).
    pub fn run<G: Game>(&self, mut config: AppConfig, mut game: G) -> Result<G, AppError> {
        prepare_driver_environment();
        if let Some(path) = &self.replay {
            config.replay = Some(Commands::load(path)?);
        }
        config.record = self.record.clone().or(config.record);
        config.lose_device_at = self.lose_device.or(config.lose_device_at);
        // One step a frame (or N): rounded up, so no frame falls short of
        // a step; N no more than the clock lets one frame take.
        let one = 1_000_000_000u64.div_ceil(u64::from(config.step_hz.max(1)));
        let most = (crate::time::DEFAULT_MAX_FRAME.as_nanos() as u64 / one).max(1);
        let steps = u64::from(self.steps_per_frame).clamp(1, most);
        let step = Duration::from_nanos(one * steps);
        if self.fixed_frames {
            config.frame_time = Some(step);
        }
        let mut last = Vec::new();
        for shot in &self.screenshot {
            match shot.tick {
                Some(t) => config.screenshots.push((t, shot.path.clone())),
                None if self.headless => last.push(shot.path.clone()),
                None => log::warn!(
                    "zoetrope: --screenshot {} needs a tick in a window (TICK:PATH)",
                    shot.path.display()
                ),
            }
        }
        for path in &last {
            screenshots::check_folder(path)?;
        }
        if !self.headless {
            config.frames = self.frames.or(config.frames);
            return run_window(config, game);
        }
        let frames = self.frames.unwrap_or_else(|| match &config.replay {
            Some(r) => u32::try_from(r.end())
                .unwrap_or(u32::MAX)
                .saturating_add(config.step_hz),
            None => 300,
        });
        let frame = run_headless(&config, &mut game, frames, step)?;
        for path in &last {
            write_png(path, &frame)?;
        }
        Ok(game)
    }
}

/// Turns GPU pass timing on when profiling, and says where times come from.
fn gpu_timing(config: &AppConfig, renderer: &mut Renderer) -> GpuTiming {
    renderer.set_gpu_timing(config.profile);
    if renderer.has_gpu_timing() {
        GpuTiming::Timestamps
    } else {
        GpuTiming::CpuOnly("the adapter has no timestamp queries".into())
    }
}

/// The recent frames are always timed (0.8 µs a frame), so a frame-time
/// overlay a player turns on has something to show; every frame is kept,
/// and GPU passes timed, only when profiling.
fn app_profiler(config: &AppConfig) -> Profiler {
    let p = Profiler::new(true);
    if config.profile { p.record_all() } else { p }
}

/// The frame's fixed updates, timed as one span counting them. A panic
/// in the game's `update` is caught and becomes [`AppError::Panicked`].
fn update<G: Game>(
    profiler: &mut Profiler,
    clock: &mut FixedClock,
    elapsed: Duration,
    feed: &mut InputFeed,
    game: &mut G,
) -> Result<(), AppError> {
    profiler.begin("update");
    let mut steps = 0;
    for tick in clock.advance(elapsed) {
        let input = feed.sample(tick.index);
        let updated = caught(|| game.update_profiled(tick, input, profiler));
        updated.map_err(|message| panicked(feed, message))?;
        steps += 1;
    }
    profiler.end_with_count(steps);
    Ok(())
}

/// The game's `prepare`, a panic in it caught as in [`update`].
fn prepare<G: Game>(
    feed: &InputFeed,
    game: &mut G,
    renderer: &mut Renderer,
    profiler: &mut Profiler,
) -> Result<(), AppError> {
    profiler.begin("prepare");
    let prepared = caught(|| {
        game.prepare_profiled(renderer, profiler);
        if let Some(camera) = game.camera_3d(renderer.alpha) {
            renderer.camera_3d = Some(camera);
        }
    });
    profiler.end();
    prepared.map_err(|message| panicked(feed, message))
}

/// Runs `f`, a call into the game's code, catching a panic: its message
/// comes back. The game is not used again after one (the run ends), so
/// what the panic left half-done is never seen.
fn caught(f: impl FnOnce()) -> Result<(), String> {
    std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)).map_err(|payload| {
        payload
            .downcast_ref::<&str>()
            .map(|s| (*s).to_owned())
            .or_else(|| payload.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "(a panic with no message)".to_owned())
    })
}

/// The error for a panic of the game's at the feed's tick.
fn panicked(feed: &InputFeed, message: String) -> AppError {
    AppError::Panicked {
        tick: feed.tick,
        message,
        recording: feed.record_path(),
    }
}

/// "; its input is recorded in F (replay it with --replay F)", or nothing.
fn replay_hint(recording: Option<&std::path::Path>) -> String {
    recording.map_or_else(String::new, |p| {
        format!(
            "; its input up to then is recorded in {0} (replay it with --replay {0})",
            p.display()
        )
    })
}

/// Destroys the device if `at` (taken when done) says this frame, the
/// one after `tick`'s update, is the one ([`AppConfig::lose_device_at`]).
fn lose_device_if_due(at: &mut Option<u64>, tick: u64, renderer: &Renderer) {
    if at.is_some_and(|at| tick >= at) {
        *at = None;
        log::warn!("zoetrope: losing the GPU device at tick {tick}, as asked");
        renderer.lose_device();
    }
}

/// A new device in place of `lost`'s (for `surface`, when drawing into a
/// window), with `renderer` moved onto it, everything the game
/// registered uploaded again.
fn replace_lost_device(
    lost: &Gpu,
    surface: Option<&wgpu::Surface<'_>>,
    renderer: &mut Renderer,
) -> Result<Gpu, AppError> {
    log::warn!("zoetrope: the GPU device was lost; making a new one");
    let fail = |e| AppError::Render(RenderError::DeviceLost(Box::new(e)));
    let gpu =
        pollster::block_on(Gpu::with_instance(lost.instance.clone(), surface)).map_err(fail)?;
    renderer.move_to(&gpu).map_err(fail)?;
    Ok(gpu)
}

/// The message itself, so `fn main() -> Result<(), Box<dyn Error>>`
/// (which prints errors with `Debug`) shows file, line and reason.
impl std::fmt::Debug for AppError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        std::fmt::Display::fmt(self, f)
    }
}
