//! Running a game in a window: winit's event loop, the surface and its
//! configuration, and what desktops do to windows.

#[allow(clippy::wildcard_imports)]
use super::*;

/// Opens a window and runs `game` until the window is closed, Esc is
/// pressed or [`Game::finished`] says so, then hands the game back (for
/// its report). F11 toggles full screen, F10 toggles vsync.
pub fn run_window<G: Game>(config: AppConfig, game: G) -> Result<G, AppError> {
    prepare_driver_environment();
    let feed = InputFeed::new(&config, config.size, 1.0)?;
    let shots = Shots::new(&config)?;
    let event_loop =
        EventLoop::new().map_err(|e| AppError::Window(without_source_path(&e.to_string())))?;
    let mut app = WindowApp {
        clock: FixedClock::new(config.step_hz),
        feed,
        shots,
        profiler: app_profiler(&config),
        events_time: Duration::ZERO,
        config,
        game,
        state: None,
        last_frame: None,
        error: None,
        frames_drawn: 0,
    };
    let ran = event_loop
        .run_app(&mut app)
        .map_err(|e| AppError::Window(e.to_string()));
    // The recording is ended whatever happened, so a run that failed
    // leaves the replay that reproduces it.
    let recorded = app.feed.finish();
    ran?;
    if let Some(e) = app.error {
        return Err(e);
    }
    app.game.stopped(&app.profiler);
    recorded?;
    Ok(app.game)
}

/// A winit error without the source path its OS errors carry ("os error
/// at /home/…/winit-0.30/src/…/mod.rs:765: neither WAYLAND_DISPLAY nor
/// DISPLAY is set"): what a player needs is the reason.
pub(super) fn without_source_path(message: &str) -> String {
    match message.find(".rs:") {
        Some(at) => {
            let rest = &message[at + 4..];
            let rest = rest.trim_start_matches(|c: char| c.is_ascii_digit());
            rest.trim_start_matches(':').trim().to_owned()
        }
        None => message.to_owned(),
    }
}

pub(super) struct WindowState {
    pub(super) window: Arc<Window>,
    pub(super) surface: wgpu::Surface<'static>,
    /// What the surface should be configured as: the window's size and
    /// the present mode, as they last changed.
    pub(super) surface_config: wgpu::SurfaceConfiguration,
    /// The surface is not configured as `surface_config` says yet.
    /// Configuring waits for the start of a frame, when no frame's
    /// texture is held: wgpu forbids configuring while one is (and
    /// panicked, in a resize storm, on a suboptimal frame), and a storm
    /// of resize events between two frames costs one configuration.
    pub(super) stale: bool,
    pub(super) gpu: Gpu,
    pub(super) renderer: Renderer,
}

impl WindowState {
    /// Goes on with a new device after the old one was lost: the
    /// renderer moved onto it, a new surface for the window configured
    /// for it at the start of the next frame. (The old surface is not
    /// kept: a frame presented with a lost device is never released, and
    /// the surface would refuse every frame after it.)
    fn replace_lost_device(&mut self) -> Result<(), AppError> {
        let surface = self
            .gpu
            .instance
            .create_surface(self.window.clone())
            .map_err(RenderError::from)?;
        let gpu = replace_lost_device(&self.gpu, Some(&surface), &mut self.renderer)?;
        gpu.survive_errors();
        // The old surface, and its swap chain, go before the new one is
        // configured.
        self.surface = surface;
        let caps = self.surface.get_capabilities(&gpu.adapter);
        if !caps.formats.contains(&self.surface_config.format) {
            return Err(AppError::Window(format!(
                "the new GPU device cannot draw {:?} into the window",
                self.surface_config.format
            )));
        }
        self.gpu = gpu;
        self.stale = true;
        Ok(())
    }

    /// Configures the surface if it is stale and the window has an area
    /// (a minimised window has none: it waits until it has).
    fn configure_if_stale(&mut self) {
        let c = &mut self.surface_config;
        if !self.stale || c.width == 0 || c.height == 0 {
            return;
        }
        // A window larger than the device's textures (a huge screen, a
        // window manager's odd size) draws at the largest it can.
        let max = self.gpu.device.limits().max_texture_dimension_2d;
        c.width = c.width.min(max);
        c.height = c.height.min(max);
        self.surface.configure(&self.gpu.device, c);
        self.stale = false;
    }
}

pub(super) struct WindowApp<G> {
    pub(super) config: AppConfig,
    pub(super) game: G,
    pub(super) clock: FixedClock,
    pub(super) feed: InputFeed,
    pub(super) shots: Shots,
    pub(super) profiler: Profiler,
    /// Time the game spent on window events since the last frame.
    pub(super) events_time: Duration,
    pub(super) state: Option<WindowState>,
    pub(super) last_frame: Option<Instant>,
    pub(super) error: Option<AppError>,
    /// Frames drawn so far, for [`AppConfig::frames`].
    pub(super) frames_drawn: u32,
}

impl<G: Game> WindowApp<G> {
    pub(super) fn start(&mut self, event_loop: &ActiveEventLoop) -> Result<WindowState, AppError> {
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
        let instance =
            wgpu::Instance::new(wgpu::InstanceDescriptor::new_with_display_handle_from_env(
                Box::new(event_loop.owned_display_handle()),
            ));
        let surface = instance
            .create_surface(window.clone())
            .map_err(RenderError::from)?;
        let gpu = pollster::block_on(Gpu::with_instance(instance, Some(&surface)))?;
        gpu.survive_errors();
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
            stale: false,
            gpu,
            renderer,
        })
    }

    /// One frame: the ticks due, then the picture. An error (the game
    /// panicked, a lost device could not be replaced) ends the run.
    pub(super) fn frame(&mut self) -> Result<(), AppError> {
        let now = Instant::now();
        let measured = self.last_frame.map_or(Duration::ZERO, |t| now - t);
        let elapsed = self.config.frame_time.unwrap_or(measured);
        self.last_frame = Some(now);
        self.profiler.begin_frame();
        self.profiler
            .add_span("events", std::mem::take(&mut self.events_time));
        if let Some(state) = &self.state {
            self.feed.input.set_meshes(state.renderer.meshes().clone());
        }
        update(
            &mut self.profiler,
            &mut self.clock,
            elapsed,
            &mut self.feed,
            &mut self.game,
        )?;
        self.draw()?;
        self.profiler.end_frame();
        self.game.frame_done(&self.profiler);
        Ok(())
    }

    pub(super) fn draw(&mut self) -> Result<(), AppError> {
        let Some(state) = &mut self.state else {
            return Ok(());
        };
        if state.gpu.is_lost() {
            state.replace_lost_device()?;
            self.profiler
                .set_gpu_timing(gpu_timing(&self.config, &mut state.renderer));
        }
        let c = &state.surface_config;
        if c.width == 0 || c.height == 0 {
            return Ok(()); // minimised
        }
        state.configure_if_stale();
        let frame = match state.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(f) => f,
            // Drawn as it is; the surface is configured afresh next frame,
            // once this frame's texture has been presented.
            wgpu::CurrentSurfaceTexture::Suboptimal(f) => {
                state.stale = true;
                f
            }
            wgpu::CurrentSurfaceTexture::Timeout | wgpu::CurrentSurfaceTexture::Occluded => {
                return Ok(());
            }
            wgpu::CurrentSurfaceTexture::Outdated | wgpu::CurrentSurfaceTexture::Lost => {
                state.stale = true;
                return Ok(());
            }
            wgpu::CurrentSurfaceTexture::Validation => {
                log::error!("zoetrope: the window surface failed validation; skipping a frame");
                return Ok(());
            }
        };
        let view = frame.texture.create_view(&Default::default());
        let p = &mut self.profiler;
        state.renderer.alpha = self.clock.alpha();
        prepare(&self.feed, &mut self.game, &mut state.renderer, p)?;
        let at = &mut self.config.lose_device_at;
        lose_device_if_due(at, self.feed.tick, &state.renderer);
        let (file, camera) = self.game.scene();
        // The texture's own size: a suboptimal frame may still have the
        // size from before a resize.
        let size = UVec2::new(frame.texture.width(), frame.texture.height());
        p.scope("render", |_| {
            state.renderer.render(file, camera, &view, size)
        });
        if let Some(t) = state.renderer.gpu_time() {
            p.gpu_pass(t);
        }
        if self.shots.frame_wanted(&self.game, self.feed.tick) {
            if state
                .surface_config
                .usage
                .contains(wgpu::TextureUsages::COPY_SRC)
            {
                p.begin("readback");
                let read = crate::render::read_texture(&state.gpu, &frame.texture);
                p.end();
                match read {
                    Ok(image) => self.shots.deliver(&mut self.game, self.feed.tick, image)?,
                    Err(e) => log::warn!("zoetrope: screenshot failed: {e}"),
                }
            } else {
                log::warn!("zoetrope: this window surface cannot be read back for a screenshot");
            }
        }
        p.begin("present");
        state.window.pre_present_notify();
        state.gpu.queue.present(frame);
        p.end();
        Ok(())
    }

    pub(super) fn toggle_vsync(&mut self) {
        let Some(state) = &mut self.state else {
            return;
        };
        self.config.vsync = !self.config.vsync;
        state.surface_config.present_mode = present_mode(self.config.vsync);
        state.stale = true;
        log::info!(
            "zoetrope: vsync {}",
            if self.config.vsync { "on" } else { "off" }
        );
    }
}

pub(super) fn present_mode(vsync: bool) -> wgpu::PresentMode {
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
                    state.stale = true;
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
                if let Err(e) = self.frame() {
                    self.error = Some(e);
                    self.state = None;
                    event_loop.exit();
                } else {
                    self.frames_drawn = self.frames_drawn.saturating_add(1);
                    let enough = self.config.frames.is_some_and(|n| self.frames_drawn >= n);
                    if enough || self.game.finished() {
                        self.state = None;
                        event_loop.exit();
                    }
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

#[cfg(test)]
mod tests {
    /// The reason stays, the source path goes.
    #[test]
    fn window_errors_read_plainly() {
        assert_eq!(
            super::without_source_path(
                "os error at /root/.cargo/registry/src/x/winit-0.30.13/src/platform_impl/linux/mod.rs:765: neither WAYLAND_DISPLAY nor WAYLAND_SOCKET nor DISPLAY is set."
            ),
            "neither WAYLAND_DISPLAY nor WAYLAND_SOCKET nor DISPLAY is set."
        );
        assert_eq!(super::without_source_path("no display"), "no display");
    }
}
