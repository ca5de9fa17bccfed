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
    let mut feed = InputFeed::new(config, config.size, 1.0)?;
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
