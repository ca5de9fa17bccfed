//! Whole frames, headless at 1280x720: N 32x32 sprites from one image —
//! an opaque square, or the soft-edged disc real art is (alpha =
//! clamp(15.5 − d, 0, 1): transparent corners, a translucent rim) — drawn
//! by the engine (display file → encode → upload → draw) and, in the same
//! run, by a minimal hand-written wgpu renderer drawing the same sprites
//! (`minimal/`, always blending). Each iteration waits for the GPU, so the
//! time is what a frame costs, rasterizer included. The engine runs twice:
//! with occlusion culling (its default) and drawing every sprite.
//! `ZOETROPE_FRAME_50K=1` adds 50,000 sprites.

mod minimal;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use minimal::Minimal;
use zoetrope::glam::{UVec2, Vec2};
use zoetrope::{Camera2d, DisplayFile, Gpu, Offscreen, Primitive, Renderer, Sprite};

const SIZE: UVec2 = UVec2::new(1280, 720);
const SIDE: u32 = 32;

/// Deterministic, evenly spread top-left corners that keep every sprite
/// on screen.
fn positions(n: usize) -> Vec<Vec2> {
    let mut state = 0x9e37_79b9_u32;
    let mut next = move |range: u32| {
        state ^= state << 13;
        state ^= state >> 17;
        state ^= state << 5;
        (state % range) as f32
    };
    (0..n)
        .map(|_| Vec2::new(next(SIZE.x - SIDE), next(SIZE.y - SIDE)))
        .collect()
}

/// A 32x32 image with some texture to sample: opaque, or the disc.
fn image(disc: bool) -> Vec<u8> {
    (0..SIDE * SIDE)
        .flat_map(|i| {
            let (x, y) = (i % SIDE, i / SIDE);
            let d = (Vec2::new(x as f32, y as f32) + 0.5).distance(Vec2::splat(SIDE as f32 / 2.0));
            let alpha = if disc {
                ((15.5 - d).clamp(0.0, 1.0) * 255.0).round() as u8
            } else {
                255
            };
            [(x * 8) as u8, (y * 8) as u8, 160, alpha]
        })
        .collect()
}

fn wait(gpu: &Gpu) {
    gpu.device
        .poll(wgpu::PollType::wait_indefinitely())
        .expect("the GPU finishes the frame");
}

fn frame(c: &mut Criterion) {
    let gpu = Gpu::headless().expect("a graphics adapter (install mesa-vulkan-drivers)");
    eprintln!("frame bench on {}", gpu.adapter_summary());
    let mut renderer = Renderer::new(&gpu, zoetrope::render::OFFSCREEN_FORMAT);
    let target = Offscreen::new(&gpu, SIZE);
    let camera = Camera2d::new(SIZE.x as f32, SIZE.y as f32);

    let mut group = c.benchmark_group("frame");
    group.sample_size(10);
    let mut counts = vec![1_000usize, 10_000];
    if std::env::var_os("ZOETROPE_FRAME_50K").is_some() {
        counts.push(50_000);
    }
    for (art, disc) in [("square", false), ("disc", true)] {
        let sprite = renderer
            .add_image(&image(disc), UVec2::splat(SIDE))
            .expect("the image fits the atlas");
        for &n in &counts {
            let at = positions(n);
            let mut file = DisplayFile::new();
            for (s, chunk) in at.chunks(100).enumerate() {
                file.create(&format!("s{s}")).unwrap();
                file.extend(
                    chunk.iter().map(|&p| {
                        Primitive::Sprite(Sprite::new(sprite, p, Vec2::splat(SIDE as f32)))
                    }),
                )
                .unwrap();
                file.close().unwrap();
            }
            // "engine" culls sprites hidden behind nearer opaque ones (the
            // default); "engine_all" draws every sprite, as the minimal does.
            for (name, cull) in [("engine", true), ("engine_all", false)] {
                renderer.occlusion_culling = cull;
                group.bench_function(BenchmarkId::new(format!("{name}_{art}"), n), |b| {
                    b.iter(|| {
                        renderer.render(&file, &camera, target.view(), SIZE);
                        wait(&gpu);
                    })
                });
            }
            for (name, format) in [
                ("minimal_srgb", wgpu::TextureFormat::Rgba8UnormSrgb),
                ("minimal_linear", wgpu::TextureFormat::Rgba8Unorm),
            ] {
                let naive = Minimal::new(
                    &gpu.device,
                    &gpu.queue,
                    format,
                    SIZE,
                    &image(disc),
                    SIDE,
                    at.clone(),
                );
                group.bench_function(BenchmarkId::new(format!("{name}_{art}"), n), |b| {
                    b.iter(|| {
                        naive.frame(&gpu.device, &gpu.queue);
                        wait(&gpu);
                    })
                });
            }
        }
    }
    group.finish();
}

criterion_group!(benches, frame);
criterion_main!(benches);
