//! CPU cost of turning the display file into GPU instance data: N sprites
//! from one image in 100-sprite segments, encoded as a frame would be.

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use zoetrope::glam::{UVec2, Vec2};
use zoetrope::{Camera2d, DisplayFile, Gpu, Primitive, Renderer, Sprite};

const SIZE: UVec2 = UVec2::new(1280, 720);

fn encode(c: &mut Criterion) {
    let gpu = Gpu::headless().expect("a graphics adapter (install mesa-vulkan-drivers)");
    let mut renderer = Renderer::new(&gpu, zoetrope::render::OFFSCREEN_FORMAT);
    let image = renderer
        .add_image(&[255; 32 * 32 * 4], UVec2::splat(32))
        .unwrap();
    let camera = Camera2d::new(SIZE.x as f32, SIZE.y as f32);
    let mut group = c.benchmark_group("encode");
    group.sample_size(20);
    for n in [1_000usize, 10_000, 100_000] {
        let mut file = DisplayFile::new();
        for s in 0..n / 100 {
            file.create(&format!("s{s}")).unwrap();
            file.extend((0..100).map(|i| {
                let k = s * 100 + i;
                let pos = Vec2::new((k % 1248) as f32, (k / 1248 % 688) as f32);
                Primitive::Sprite(Sprite::new(image, pos, Vec2::splat(32.0)))
            }))
            .unwrap();
            file.close().unwrap();
        }
        group.throughput(Throughput::Elements(n as u64));
        group.bench_function(BenchmarkId::new("encode", n), |b| {
            b.iter(|| renderer.encode(&file).sprites().len())
        });
        // The same, then occlusion culling for a 1280x720 target, as a
        // frame is drawn (these rows overlap: most sprites are hidden).
        group.bench_function(BenchmarkId::new("encode+cull", n), |b| {
            b.iter(|| renderer.encode_for(&file, &camera, SIZE).sprites().len())
        });
    }
    group.finish();
}

/// The retained display list: 100,000 static sprites under 1,000 moving
/// ones, against the 1,000 moving ones alone. Occlusion culling is off: it
/// rewrites the instance list every frame (see benches/README.md).
///
/// - `display list`: what the engine's CPU does for a frame's picture —
///   the moving segment replaced, the frame encoded and its changed bytes
///   picked out (`Renderer::encode`) — with nothing else running.
/// - `frame`: the moving segment replaced and `Renderer::render` (encode,
///   upload, record, submit) timed; the GPU's work is waited for outside
///   the timing. Here the GPU is the CPU: lavapipe drawing 101,000
///   sprites between two timed frames leaves both cores' caches cold,
///   which a real GPU would not, so this one measures the machine as
///   much as the engine.
fn retained(c: &mut Criterion) {
    let gpu = Gpu::headless().expect("a graphics adapter (install mesa-vulkan-drivers)");
    let mut renderer = Renderer::new(&gpu, zoetrope::render::OFFSCREEN_FORMAT);
    renderer.occlusion_culling = false;
    let image = renderer
        .add_image(&[255; 4 * 4 * 4], UVec2::splat(4))
        .unwrap();
    let camera = Camera2d::new(SIZE.x as f32, SIZE.y as f32);
    let target = zoetrope::Offscreen::new(&gpu, SIZE);
    let moving = |frame: u32| {
        (0..1_000u32).map(move |k| {
            let x = ((k * 37 + frame * 3) % 1270) as f32;
            let y = ((k * 53 + frame) % 710) as f32;
            Primitive::Sprite(Sprite::new(image, Vec2::new(x, y), Vec2::splat(4.0)))
        })
    };
    let mut group = c.benchmark_group("retained");
    group.sample_size(20);
    for (name, statics, per_segment) in [
        ("1k moving", 0usize, 1usize),
        ("100k static in 100 segments + 1k moving", 100_000, 1_000),
        ("100k static in 1000 segments + 1k moving", 100_000, 100),
    ] {
        let mut file = DisplayFile::new();
        for s in 0..statics / per_segment {
            file.create(&format!("static{s}")).unwrap();
            file.extend((0..per_segment).map(|i| {
                let k = s * per_segment + i;
                let pos = Vec2::new((k % 1276) as f32, (k / 1276 % 716) as f32);
                Primitive::Sprite(Sprite::new(image, pos, Vec2::splat(4.0)))
            }))
            .unwrap();
            file.close().unwrap();
        }
        file.replace_with("moving", moving(0)).unwrap();
        let mut frame = 0;
        group.bench_function(format!("display list, {name}"), |b| {
            b.iter(|| {
                frame += 1;
                file.replace_with("moving", moving(frame)).unwrap();
                renderer.encode(&file).sprites().len()
            })
        });
        group.bench_function(format!("frame, {name}"), |b| {
            b.iter_custom(|iters| {
                let mut cpu = std::time::Duration::ZERO;
                for _ in 0..iters {
                    frame += 1;
                    let start = std::time::Instant::now();
                    file.replace_with("moving", moving(frame)).unwrap();
                    renderer.render(&file, &camera, target.view(), SIZE);
                    cpu += start.elapsed();
                    gpu.device
                        .poll(wgpu::PollType::wait_indefinitely())
                        .expect("the GPU finishes the frame");
                }
                cpu
            })
        });
        file.replace_with("moving", moving(frame + 1)).unwrap();
        let stats = renderer.render(&file, &camera, target.view(), SIZE);
        eprintln!(
            "{name}: {} instances, {} bytes uploaded a frame",
            stats.instances, stats.bytes_uploaded
        );
    }
    group.finish();
}

/// View culling: a world of 100,000 one-sprite segments over 10x10
/// screens with the camera over one (1% on screen), against the 1,000 on
/// that screen alone, the camera panning a pixel a frame. Whole frames
/// (render, then the GPU waited for), so what is timed is what a player
/// waits. And the big world with culling off, for scale.
fn view_culling(c: &mut Criterion) {
    let gpu = Gpu::headless().expect("a graphics adapter (install mesa-vulkan-drivers)");
    let mut renderer = Renderer::new(&gpu, zoetrope::render::OFFSCREEN_FORMAT);
    let image = renderer
        .add_image(&[255; 16 * 16 * 4], UVec2::splat(16))
        .unwrap();
    let target = zoetrope::Offscreen::new(&gpu, SIZE);
    let sprite = |k: usize, screens: usize| {
        // A 40x25 grid on each screen, offset a little per screen.
        let (sx, sy) = (k / 1000 % screens, k / 1000 / screens);
        let (gx, gy) = (k % 40, k / 40 % 25);
        let pos = Vec2::new(
            (sx as f32 + gx as f32 / 40.0) * SIZE.x as f32 + 8.0,
            (sy as f32 + gy as f32 / 25.0) * SIZE.y as f32 + 6.0,
        );
        Primitive::Sprite(Sprite::new(image, pos, Vec2::splat(16.0)))
    };
    let mut group = c.benchmark_group("view_culling");
    group.sample_size(20);
    for (name, n, screens, culling) in [
        ("1k on screen alone", 1_000usize, 1usize, true),
        ("100k, 1% on screen", 100_000, 10, true),
        ("100k, 1% on screen, culling off", 100_000, 10, false),
    ] {
        let mut file = DisplayFile::new();
        for k in 0..n {
            file.put(&format!("s{k}"), [sprite(k, screens)]);
        }
        renderer.view_culling = culling;
        let mut camera = Camera2d::new(SIZE.x as f32, SIZE.y as f32);
        let mut frame = 0u32;
        group.bench_function(name, |b| {
            b.iter(|| {
                frame += 1;
                camera.center.x = SIZE.x as f32 * 0.5 + (frame % 64) as f32;
                let stats = renderer.render(&file, &camera, target.view(), SIZE);
                gpu.device
                    .poll(wgpu::PollType::wait_indefinitely())
                    .expect("the GPU finishes the frame");
                stats.segments
            })
        });
        let stats = renderer.render(&file, &camera, target.view(), SIZE);
        eprintln!("{name}: {} segments encoded of {n}", stats.segments);
    }
    group.finish();
}

criterion_group!(benches, encode, retained, view_culling);
criterion_main!(benches);
