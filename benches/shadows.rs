//! The 2D shadow pass (the `shadows` feature), headless on lavapipe at
//! 1280x720, each iteration waiting for the GPU:
//!
//! - `shadow_pass/{off,on}/N`: N small occluders on a floor and a point
//!   light; every iteration moves the light and one occluder, so the
//!   mask, the jump-flooded field and the light map are all made anew
//!   (the worst case: nothing kept). `off` is the same frame with the
//!   pass off; the pass costs the difference.
//! - `brute_field/N`: the baseline, a distance field made per texel from
//!   every one of N discs (the way per-occluder 2D lighting crates do), at
//!   the pass's field size.

mod brute_field;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use zoetrope::glam::{Affine3A, UVec2, Vec2, Vec3, vec2};
use zoetrope::model::{Light, LightKind};
use zoetrope::render::Shadows2d;
use zoetrope::{Camera2d, Color, DisplayFile, Gpu, Offscreen, Primitive, Renderer};

const SIZE: UVec2 = UVec2::new(1280, 720);

fn wait(gpu: &Gpu) {
    gpu.device
        .poll(wgpu::PollType::wait_indefinitely())
        .expect("the GPU finishes");
}

/// Where occluder `i` of `n` stands: a jittered grid over the screen.
fn spot(i: usize, n: usize) -> Vec2 {
    let side = (n as f32).sqrt().ceil() as usize;
    let cell = SIZE.as_vec2() / side as f32;
    let jitter = ((i * 7919) % 97) as f32 / 97.0;
    vec2(
        (i % side) as f32 + 0.3 + 0.4 * jitter,
        (i / side) as f32 + 0.5,
    ) * cell
}

fn scene(n: usize) -> DisplayFile {
    let mut file = DisplayFile::new();
    file.put(
        "floor",
        [Primitive::rect(
            Vec2::ZERO,
            SIZE.as_vec2(),
            Color::rgb(200, 196, 180),
        )],
    );
    for i in 0..n {
        let name = format!("o{i}");
        file.put(
            &name,
            [Primitive::rect(
                spot(i, n),
                Vec2::splat(8.0),
                Color::rgb(60, 60, 90),
            )],
        );
        file.set_casts_shadow(&name, true).unwrap();
    }
    let mut l = Light::new(LightKind::Point, 1.0);
    l.radius = 10.0;
    file.put("light", [Primitive::Light(l)]);
    file
}

fn shadow_pass(c: &mut Criterion) {
    let gpu = Gpu::headless().expect("a graphics adapter (install mesa-vulkan-drivers)");
    let mut group = c.benchmark_group("shadow_pass");
    group.sample_size(20);
    let camera = Camera2d::new(SIZE.x as f32, SIZE.y as f32);
    let target = Offscreen::new(&gpu, SIZE);
    for n in [1usize, 1000] {
        for on in [false, true] {
            let mut file = scene(n);
            let mut r = Renderer::new(&gpu, zoetrope::render::OFFSCREEN_FORMAT);
            r.shadows = Shadows2d {
                enabled: on,
                ..Default::default()
            };
            let mut k = 0u32;
            let id = BenchmarkId::new(if on { "on" } else { "off" }, n);
            group.bench_function(id, |b| {
                b.iter(|| {
                    k += 1;
                    let wobble = (k % 8) as f32;
                    let at = Vec3::new(500.0 + 10.0 * wobble, 300.0, 0.0);
                    file.set_transform("light", Affine3A::from_translation(at))
                        .unwrap();
                    let nudge = Affine3A::from_translation(Vec3::new(wobble, 0.0, 0.0));
                    file.set_transform("o0", nudge).unwrap();
                    r.render(&file, &camera, target.view(), SIZE);
                    wait(&gpu);
                })
            });
        }
    }
    group.finish();
}

fn brute(c: &mut Criterion) {
    let gpu = Gpu::headless().expect("a graphics adapter (install mesa-vulkan-drivers)");
    let mut group = c.benchmark_group("brute_field");
    group.sample_size(10);
    // The shadow pass's field at its default resolution: a quarter.
    let field = SIZE / 4;
    for n in [1usize, 100, 1000] {
        let discs: Vec<Vec3> = (0..n).map(|i| (spot(i, n) / 4.0).extend(1.5)).collect();
        let brute = brute_field::BruteField::new(&gpu.device, field, &discs);
        group.bench_function(BenchmarkId::from_parameter(n), |b| {
            b.iter(|| {
                brute.draw(&gpu.device, &gpu.queue);
                wait(&gpu);
            })
        });
    }
    group.finish();
}

criterion_group!(benches, shadow_pass, brute);
criterion_main!(benches);
