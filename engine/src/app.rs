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

use crate::anim::SourceError;
use crate::behaviour::Commands;
use crate::input::{Input, InputEvent};
use crate::profile::{GpuTiming, Profiler};
use crate::render::{Camera2d, Gpu, OFFSCREEN_FORMAT, Offscreen, RenderError, Renderer};
use crate::segment::DisplayFile;
use crate::time::{FixedClock, Tick};

/// A game the app module can run.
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

    /// What to draw: the display file and the camera.
    fn scene(&self) -> (&DisplayFile, &Camera2d);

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
    /// Write every tick's input to this file when the run ends, in the
    /// [`Commands`] format: what [`replay`](Self::replay) plays back.
    pub record: Option<PathBuf>,
    /// Blend in linear light (an sRGB target) instead of in display space
    /// (a linear target holding colours as authored, the default): see
    /// the [render module](crate::render) for what each means and costs.
    pub linear_blending: bool,
    /// Feed the game this recorded input instead of the window's (or,
    /// headless, instead of none): the run then repeats the recorded one
    /// tick for tick. The window still answers Esc, F10 and F11.
    pub replay: Option<Commands>,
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
        }
    }
}

/// Why a game could not run.
#[derive(Error)]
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
}

/// The command line every game gets, for [`RunOptions::run`]: play in a
/// window, or headless; replay recorded input; record this run's.
///
/// ```text
/// mygame                                   play in a window
/// mygame --record walk.replay              ... and record the input
/// mygame --headless --replay walk.replay   replay it offscreen, tick for tick
///        --frames N                        stop after N frames
///        --screenshot last.png             headless: save the last frame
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
    /// Stop after N frames (headless default: a second past the end of
    /// the replay, so what its last input set going can finish; 300
    /// frames without a replay)
    #[arg(long, value_name = "N")]
    pub frames: Option<u32>,
    /// Feed this recorded input to the game instead of the window's
    #[arg(long, value_name = "FILE")]
    pub replay: Option<PathBuf>,
    /// Record this run's input to FILE when it ends
    #[arg(long, value_name = "FILE")]
    pub record: Option<PathBuf>,
    /// Headless: save the last frame to this PNG
    #[arg(long, value_name = "PNG")]
    pub screenshot: Option<PathBuf>,
}

impl RunOptions {
    /// Runs `game` as the options say, with `config` for the rest; hands
    /// the game back when the run ends (for its score or report).
    pub fn run<G: Game>(&self, mut config: AppConfig, mut game: G) -> Result<G, AppError> {
        if let Some(path) = &self.replay {
            config.replay = Some(Commands::load(path)?);
        }
        config.record = self.record.clone().or(config.record);
        if !self.headless {
            return run_window(config, game);
        }
        let frames = self.frames.unwrap_or_else(|| match &config.replay {
            Some(r) => u32::try_from(r.end())
                .unwrap_or(u32::MAX)
                .saturating_add(config.step_hz),
            None => 300,
        });
        // One step a frame: rounded up, so no frame falls short of a step.
        let step =
            Duration::from_nanos(1_000_000_000u64.div_ceil(u64::from(config.step_hz.max(1))));
        let last = run_headless(&config, &mut game, frames, step)?;
        if let Some(path) = &self.screenshot {
            last.save(path).map_err(|e| {
                AppError::Render(RenderError::Readback(format!("{}: {e}", path.display())))
            })?;
        }
        Ok(game)
    }
}

/// The input side of a run: live events waiting for the next tick, or a
/// replay; the state the game sees; what is recorded.
struct Feed {
    input: Input,
    pending: Vec<InputEvent>,
    replay: Option<Commands>,
    record: Option<(PathBuf, Commands)>,
    /// The last tick sampled.
    tick: u64,
}

/// Live events kept for the next tick at most: a frame that takes long
/// while the mouse moves does not queue without bound.
const MAX_PENDING: usize = 4096;

impl Feed {
    /// The feed for `config`, starting with the target's size.
    fn new(config: &AppConfig, size: UVec2, scale: f32) -> Feed {
        let mut feed = Feed {
            input: Input::default(),
            pending: Vec::new(),
            replay: config.replay.clone(),
            record: config.record.clone().map(|p| (p, Commands::default())),
            tick: 0,
        };
        feed.push(InputEvent::Window { size, scale });
        feed
    }

    /// A live event, for the next tick (ignored while replaying).
    fn push(&mut self, event: InputEvent) {
        if self.pending.len() < MAX_PENDING {
            self.pending.push(event);
        }
    }

    /// The input for `tick`: the live events since the last tick, then
    /// the replay's for this tick.
    fn sample(&mut self, tick: u64) -> &Input {
        self.tick = tick;
        self.input.begin_tick();
        for e in self.pending.drain(..) {
            self.input.apply(e);
        }
        if let Some(r) = &self.replay {
            for e in r.input_at(tick) {
                self.input.apply(e);
            }
        }
        if let Some((_, rec)) = &mut self.record {
            rec.input
                .extend(self.input.events().iter().map(|e| (tick, *e)));
        }
        &self.input
    }

    /// Writes the recording, if one was asked for.
    fn finish(&mut self) -> Result<(), AppError> {
        let Some((path, rec)) = &mut self.record else {
            return Ok(());
        };
        // A replay runs as long as the recorded run did.
        rec.stop = Some(self.tick);
        let text = format!(
            "# Input recorded by zoetrope {}: replay with AppConfig::replay.\n{}",
            env!("CARGO_PKG_VERSION"),
            rec.input_text()
        );
        std::fs::write(&*path, text).map_err(|source| AppError::Record {
            path: path.display().to_string(),
            source,
        })
    }
}

/// Runs `game` headless for `frames` frames of `frame_time` each (fewer
/// if [`Game::finished`] says so) and returns the last frame as an image.
/// Each frame waits for the GPU, so a game timing its frames measures
/// what a frame costs.
pub fn run_headless<G: Game>(
    config: &AppConfig,
    game: &mut G,
    frames: u32,
    frame_time: Duration,
) -> Result<image::RgbaImage, AppError> {
    let gpu = Gpu::headless()?;
    let format = if config.linear_blending {
        wgpu::TextureFormat::Rgba8UnormSrgb
    } else {
        OFFSCREEN_FORMAT
    };
    let mut renderer = Renderer::new(&gpu, format);
    game.init(&mut renderer)?;
    let target = Offscreen::with_format(&gpu, config.size, format);
    let mut clock = FixedClock::new(config.step_hz);
    let mut profiler = app_profiler(config);
    profiler.set_gpu_timing(gpu_timing(config, &mut renderer));
    let mut feed = Feed::new(config, config.size, 1.0);
    for _ in 0..frames {
        profiler.begin_frame();
        update(&mut profiler, &mut clock, frame_time, &mut feed, game);
        renderer.alpha = clock.alpha();
        profiler.scope("prepare", |p| game.prepare_profiled(&mut renderer, p));
        let (file, camera) = game.scene();
        profiler.scope("render", |_| {
            renderer.render(file, camera, target.view(), target.size())
        });
        if let Some(t) = renderer.gpu_time() {
            profiler.gpu_pass(t);
        }
        profiler.begin("gpu wait");
        gpu.device
            .poll(wgpu::PollType::wait_indefinitely())
            .map_err(|e| RenderError::Readback(e.to_string()))?;
        profiler.end();
        if game.wants_capture() {
            profiler.begin("readback");
            game.captured(target.read(&gpu)?);
            profiler.end();
        }
        profiler.end_frame();
        game.frame_done(&profiler);
        if game.finished() {
            break;
        }
    }
    game.stopped(&profiler);
    feed.finish()?;
    Ok(target.read(&gpu)?)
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

/// The frame's fixed updates, timed as one span counting them.
fn update<G: Game>(
    profiler: &mut Profiler,
    clock: &mut FixedClock,
    elapsed: Duration,
    feed: &mut Feed,
    game: &mut G,
) {
    profiler.begin("update");
    let mut steps = 0;
    for tick in clock.advance(elapsed) {
        let input = feed.sample(tick.index);
        game.update_profiled(tick, input, profiler);
        steps += 1;
    }
    profiler.end_with_count(steps);
}

/// Opens a window and runs `game` until the window is closed, Esc is
/// pressed or [`Game::finished`] says so, then hands the game back (for
/// its report). F11 toggles full screen, F10 toggles vsync.
pub fn run_window<G: Game>(config: AppConfig, game: G) -> Result<G, AppError> {
    let event_loop = EventLoop::new().map_err(|e| AppError::Window(plain(&e.to_string())))?;
    let mut app = WindowApp {
        clock: FixedClock::new(config.step_hz),
        feed: Feed::new(&config, config.size, 1.0),
        profiler: app_profiler(&config),
        events_time: Duration::ZERO,
        config,
        game,
        state: None,
        last_frame: None,
        error: None,
    };
    event_loop
        .run_app(&mut app)
        .map_err(|e| AppError::Window(e.to_string()))?;
    if let Some(e) = app.error {
        return Err(e);
    }
    app.game.stopped(&app.profiler);
    app.feed.finish()?;
    Ok(app.game)
}

/// A winit error without the source path its OS errors carry ("os error
/// at /home/…/winit-0.30/src/…/mod.rs:765: neither WAYLAND_DISPLAY nor
/// DISPLAY is set"): what a player needs is the reason.
fn plain(message: &str) -> String {
    match message.find(".rs:") {
        Some(at) => {
            let rest = &message[at + 4..];
            let rest = rest.trim_start_matches(|c: char| c.is_ascii_digit());
            rest.trim_start_matches(':').trim().to_owned()
        }
        None => message.to_owned(),
    }
}

struct WindowState {
    window: Arc<Window>,
    surface: wgpu::Surface<'static>,
    surface_config: wgpu::SurfaceConfiguration,
    gpu: Gpu,
    renderer: Renderer,
}

struct WindowApp<G> {
    config: AppConfig,
    game: G,
    clock: FixedClock,
    feed: Feed,
    profiler: Profiler,
    /// Time the game spent on window events since the last frame.
    events_time: Duration,
    state: Option<WindowState>,
    last_frame: Option<Instant>,
    error: Option<AppError>,
}

impl<G: Game> WindowApp<G> {
    fn start(&mut self, event_loop: &ActiveEventLoop) -> Result<WindowState, AppError> {
        let mut attributes = Window::default_attributes()
            .with_title(self.config.title.clone())
            .with_inner_size(winit::dpi::LogicalSize::new(
                self.config.size.x,
                self.config.size.y,
            ));
        if self.config.fullscreen {
            attributes = attributes.with_fullscreen(Some(Fullscreen::Borderless(None)));
        }
        let window = Arc::new(
            event_loop
                .create_window(attributes)
                .map_err(|e| AppError::Window(e.to_string()))?,
        );
        crate::render::avoid_driver_faults();
        let instance =
            wgpu::Instance::new(wgpu::InstanceDescriptor::new_with_display_handle_from_env(
                Box::new(event_loop.owned_display_handle()),
            ));
        let surface = instance
            .create_surface(window.clone())
            .map_err(RenderError::from)?;
        let gpu = pollster::block_on(Gpu::with_instance(instance, Some(&surface)))?;
        let caps = surface.get_capabilities(&gpu.adapter);
        // An 8-bit format, linear unless linear-light blending is asked
        // for: colours are then stored as authored, and blending is half
        // the cost of an sRGB target on software rasterizers.
        let want_srgb = self.config.linear_blending;
        let format = caps
            .formats
            .iter()
            .copied()
            .find(|f| {
                matches!(
                    f,
                    wgpu::TextureFormat::Bgra8Unorm
                        | wgpu::TextureFormat::Rgba8Unorm
                        | wgpu::TextureFormat::Bgra8UnormSrgb
                        | wgpu::TextureFormat::Rgba8UnormSrgb
                ) && f.is_srgb() == want_srgb
            })
            .or(caps.formats.first().copied())
            .ok_or_else(|| AppError::Window("the window surface offers no format".into()))?;
        let size = window.inner_size();
        // Copying frames out (screenshots) needs COPY_SRC where offered.
        let usage =
            wgpu::TextureUsages::RENDER_ATTACHMENT | (caps.usages & wgpu::TextureUsages::COPY_SRC);
        let surface_config = wgpu::SurfaceConfiguration {
            usage,
            format,
            width: size.width.max(1),
            height: size.height.max(1),
            present_mode: present_mode(self.config.vsync),
            desired_maximum_frame_latency: 2,
            alpha_mode: caps.alpha_modes.first().copied().unwrap_or_default(),
            view_formats: vec![],
            color_space: wgpu::SurfaceColorSpace::Auto,
        };
        surface.configure(&gpu.device, &surface_config);
        let mut renderer = Renderer::new(&gpu, format);
        self.game.init(&mut renderer)?;
        self.profiler
            .set_gpu_timing(gpu_timing(&self.config, &mut renderer));
        // The first tick sees the real size, not the configured one.
        self.feed.pending.clear();
        self.feed
            .push(InputEvent::window(size, window.scale_factor()));
        log::info!(
            "zoetrope: window {}x{} (scale {}), {:?}",
            size.width,
            size.height,
            window.scale_factor(),
            format
        );
        Ok(WindowState {
            window,
            surface,
            surface_config,
            gpu,
            renderer,
        })
    }

    fn frame(&mut self) {
        let now = Instant::now();
        let measured = self.last_frame.map_or(Duration::ZERO, |t| now - t);
        let elapsed = self.config.frame_time.unwrap_or(measured);
        self.last_frame = Some(now);
        self.profiler.begin_frame();
        self.profiler
            .add_span("events", std::mem::take(&mut self.events_time));
        update(
            &mut self.profiler,
            &mut self.clock,
            elapsed,
            &mut self.feed,
            &mut self.game,
        );
        self.draw();
        self.profiler.end_frame();
        self.game.frame_done(&self.profiler);
    }

    fn draw(&mut self) {
        let Some(state) = &mut self.state else {
            return;
        };
        let c = &state.surface_config;
        if c.width == 0 || c.height == 0 {
            return; // minimised
        }
        let frame = match state.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(f) => f,
            wgpu::CurrentSurfaceTexture::Suboptimal(f) => {
                state
                    .surface
                    .configure(&state.gpu.device, &state.surface_config);
                f
            }
            wgpu::CurrentSurfaceTexture::Timeout | wgpu::CurrentSurfaceTexture::Occluded => return,
            wgpu::CurrentSurfaceTexture::Outdated | wgpu::CurrentSurfaceTexture::Lost => {
                state
                    .surface
                    .configure(&state.gpu.device, &state.surface_config);
                return;
            }
            wgpu::CurrentSurfaceTexture::Validation => {
                log::error!("zoetrope: the window surface failed validation; skipping a frame");
                return;
            }
        };
        let view = frame.texture.create_view(&Default::default());
        let p = &mut self.profiler;
        state.renderer.alpha = self.clock.alpha();
        p.scope("prepare", |p| {
            self.game.prepare_profiled(&mut state.renderer, p)
        });
        let (file, camera) = self.game.scene();
        let size = UVec2::new(state.surface_config.width, state.surface_config.height);
        p.scope("render", |_| {
            state.renderer.render(file, camera, &view, size)
        });
        if let Some(t) = state.renderer.gpu_time() {
            p.gpu_pass(t);
        }
        if self.game.wants_capture() {
            if state
                .surface_config
                .usage
                .contains(wgpu::TextureUsages::COPY_SRC)
            {
                p.begin("readback");
                match crate::render::read_texture(&state.gpu, &frame.texture) {
                    Ok(img) => self.game.captured(img),
                    Err(e) => log::warn!("zoetrope: screenshot failed: {e}"),
                }
                p.end();
            } else {
                log::warn!("zoetrope: this window surface cannot be read back for a screenshot");
            }
        }
        p.begin("present");
        state.window.pre_present_notify();
        state.gpu.queue.present(frame);
        p.end();
    }

    fn toggle_vsync(&mut self) {
        let Some(state) = &mut self.state else {
            return;
        };
        self.config.vsync = !self.config.vsync;
        state.surface_config.present_mode = present_mode(self.config.vsync);
        if state.surface_config.width > 0 && state.surface_config.height > 0 {
            state
                .surface
                .configure(&state.gpu.device, &state.surface_config);
        }
        log::info!(
            "zoetrope: vsync {}",
            if self.config.vsync { "on" } else { "off" }
        );
    }
}

fn present_mode(vsync: bool) -> wgpu::PresentMode {
    if vsync {
        wgpu::PresentMode::AutoVsync
    } else {
        wgpu::PresentMode::AutoNoVsync
    }
}

impl<G: Game> ApplicationHandler for WindowApp<G> {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.state.is_some() {
            return;
        }
        match self.start(event_loop) {
            Ok(state) => self.state = Some(state),
            Err(e) => {
                self.error = Some(e);
                event_loop.exit();
            }
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        let started = Instant::now();
        self.game.window_event(&event);
        if self.feed.replay.is_none() {
            let scale = self
                .state
                .as_ref()
                .map_or(1.0, |s| s.window.scale_factor() as f32);
            if let Some(e) = crate::input::from_window_event(&event, scale) {
                self.feed.push(e);
            }
            if let WindowEvent::ScaleFactorChanged { scale_factor, .. } = event
                && let Some(state) = &self.state
            {
                self.feed
                    .push(InputEvent::window(state.window.inner_size(), scale_factor));
            }
        }
        self.events_time += started.elapsed();
        match event {
            WindowEvent::CloseRequested => {
                // Drop the surface before the window goes, mid-frame or not.
                self.state = None;
                event_loop.exit();
            }
            WindowEvent::Resized(size) => {
                if let Some(state) = &mut self.state {
                    state.surface_config.width = size.width;
                    state.surface_config.height = size.height;
                    if size.width > 0 && size.height > 0 {
                        state
                            .surface
                            .configure(&state.gpu.device, &state.surface_config);
                    }
                }
            }
            WindowEvent::KeyboardInput {
                event:
                    KeyEvent {
                        logical_key,
                        state: ElementState::Pressed,
                        repeat: false,
                        ..
                    },
                ..
            } => match logical_key {
                Key::Named(NamedKey::Escape) => {
                    self.state = None;
                    event_loop.exit();
                }
                Key::Named(NamedKey::F10) => self.toggle_vsync(),
                Key::Named(NamedKey::F11) => {
                    if let Some(state) = &self.state {
                        let full = state.window.fullscreen().is_some();
                        state
                            .window
                            .set_fullscreen((!full).then_some(Fullscreen::Borderless(None)));
                    }
                }
                _ => {}
            },
            WindowEvent::RedrawRequested => {
                self.frame();
                if self.game.finished() {
                    self.state = None;
                    event_loop.exit();
                }
            }
            _ => {}
        }
    }

    fn about_to_wait(&mut self, _event_loop: &ActiveEventLoop) {
        if let Some(state) = &self.state {
            state.window.request_redraw();
        }
    }
}

/// The message itself, so `fn main() -> Result<(), Box<dyn Error>>`
/// (which prints errors with `Debug`) shows file, line and reason.
impl std::fmt::Debug for AppError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        std::fmt::Display::fmt(self, f)
    }
}

#[cfg(test)]
mod tests {
    /// The reason stays, the source path goes.
    #[test]
    fn window_errors_read_plainly() {
        assert_eq!(
            super::plain(
                "os error at /root/.cargo/registry/src/x/winit-0.30.13/src/platform_impl/linux/mod.rs:765: neither WAYLAND_DISPLAY nor WAYLAND_SOCKET nor DISPLAY is set."
            ),
            "neither WAYLAND_DISPLAY nor WAYLAND_SOCKET nor DISPLAY is set."
        );
        assert_eq!(super::plain("no display"), "no display");
    }
}
