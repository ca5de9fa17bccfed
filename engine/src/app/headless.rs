//! Running a game headless: offscreen frames of a fixed frame time, the
//! same clock, game and renderer as in a window.

#[allow(clippy::wildcard_imports)]
use super::*;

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
    prepare_driver_environment();
    let mut feed = InputFeed::new(config, config.size, 1.0)?;
    let played = play_headless(config, game, frames, frame_time, &mut feed);
    // The recording is ended whatever happened, so a run that failed
    // leaves the replay that reproduces it.
    let recorded = feed.finish();
    let last = played?;
    recorded?;
    Ok(last)
}

/// The frames of [`run_headless`], fed by `feed`.
fn play_headless<G: Game>(
    config: &AppConfig,
    game: &mut G,
    frames: u32,
    frame_time: Duration,
    feed: &mut InputFeed,
) -> Result<image::RgbaImage, AppError> {
    let mut gpu = Gpu::headless()?;
    let format = if config.linear_blending {
        wgpu::TextureFormat::Rgba8UnormSrgb
    } else {
        OFFSCREEN_FORMAT
    };
    let mut renderer = Renderer::new(&gpu, format);
    game.init(&mut renderer)?;
    let mut target = Offscreen::with_format(&gpu, config.size, format);
    let mut clock = FixedClock::new(config.step_hz);
    let mut profiler = app_profiler(config);
    profiler.set_gpu_timing(gpu_timing(config, &mut renderer));
    let mut lose_at = config.lose_device_at;
    let mut shots = Shots::new(config)?;
    for _ in 0..frames {
        profiler.begin_frame();
        feed.input.set_meshes(renderer.meshes().clone());
        update(&mut profiler, &mut clock, frame_time, feed, game)?;
        renderer.alpha = clock.alpha();
        prepare(feed, game, &mut renderer, &mut profiler)?;
        lose_device_if_due(&mut lose_at, feed.tick, &renderer);
        let draw = |renderer: &mut Renderer, target: &Offscreen, gpu: &Gpu, p: &mut Profiler| {
            let (file, camera) = game.scene();
            p.scope("render", |_| {
                renderer.render(file, camera, target.view(), target.size())
            });
            p.begin("gpu wait");
            let waited = gpu.device.poll(wgpu::PollType::wait_indefinitely());
            p.end();
            waited
        };
        let mut waited = draw(&mut renderer, &target, &gpu, &mut profiler);
        if gpu.is_lost() {
            // What was drawn went nowhere: the frame is drawn again on a
            // new device, from the same state.
            gpu = replace_lost_device(&gpu, None, &mut renderer)?;
            target = Offscreen::with_format(&gpu, config.size, format);
            profiler.set_gpu_timing(gpu_timing(config, &mut renderer));
            waited = draw(&mut renderer, &target, &gpu, &mut profiler);
        }
        waited.map_err(|e| RenderError::Readback(e.to_string()))?;
        if let Some(t) = renderer.gpu_time() {
            profiler.gpu_pass(t);
        }
        if shots.frame_wanted(game, feed.tick) {
            profiler.begin("readback");
            let image = target.read(&gpu)?;
            profiler.end();
            shots.deliver(game, feed.tick, image)?;
        }
        profiler.end_frame();
        game.frame_done(&profiler);
        if game.finished() {
            break;
        }
    }
    game.stopped(&profiler);
    Ok(target.read(&gpu)?)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// When no new device can be had (here: an instance with no
    /// backends stands in for a machine whose only GPU went away), the
    /// lost device's replacement fails with an error that says so, and
    /// the renderer is left as it was.
    #[test]
    fn a_device_that_cannot_be_replaced_is_a_clear_error() {
        let mut gpu = Gpu::headless().expect("a graphics adapter (install mesa-vulkan-drivers)");
        let mut renderer = Renderer::new(&gpu, OFFSCREEN_FORMAT);
        renderer.lose_device();
        assert!(gpu.is_lost());
        let mut nothing = wgpu::InstanceDescriptor::new_without_display_handle_from_env();
        nothing.backends = wgpu::Backends::empty();
        gpu.instance = wgpu::Instance::new(nothing);
        let err = replace_lost_device(&gpu, None, &mut renderer).unwrap_err();
        assert!(
            matches!(&err, AppError::Render(RenderError::DeviceLost(e)) if matches!(**e, RenderError::NoAdapter)),
            "{err}"
        );
        assert!(
            err.to_string().starts_with(
                "the GPU device was lost and could not be replaced: no graphics adapter"
            ),
            "{err}"
        );
    }
}
