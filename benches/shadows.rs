//! The 2D shadow pass (the `shadows` feature), headless on lavapipe at
//! 1280x720, each iteration waiting for the GPU:
//!
//! - `shadow_pass/{off,on}/N`: N small occluders on a floor and a point
//!   light; every iteration moves the light and one occluder, so the
//!   mask, the jump-flooded field and the light map are all made anew
//!   (the worst case: nothing kept). `off` is the same frame with the
//!   pass off; the pass costs the difference. `dim` is `on` under a
//!   light too dim to light anything fully, so every pixel is shaded
//!   and composited whatever the occluders: it parts what the occluders
//!   cost from what the shade they cast costs (the composite skips lit
//!   ground, which one occluder leaves nearly all of).
//! - `spots_3d/{ring,lamps}/{off,on}/N`: a 3D scene of 64 cubes turning
//!   on a ground slab, lit by N spot lights (1 or 8), ringed over the
//!   middle or hung as lamps each over its own patch; `on` draws each
//!   spot's shadow map (1024²) every frame and filters it by PCSS, with
//!   contact shadows; `off` is the same frame with 3D shadows off.
//! - `walk3d/{off,on}`: the walk3d example's scene (a 24x24 lawn, the
//!   crate, a sun) as it plays: every iteration the crate walks a step
//!   round a circle, turning, and the follow camera moves after it, so
//!   the sun's cascades follow the view. `off` is the frame with 3D
//!   shadows off.
//! - `cubes_3d/{off,on}`: the viewer's `--cubes 100` (100 unit cubes on
//!   a grid in the air, each turning a step a frame, its sun), with 3D
//!   shadows off and on.
//! - `brute_field/N`: the baseline, a distance field made per texel from
//!   every one of N discs (the way per-occluder 2D lighting crates do), at
//!   the pass's field size.

mod brute_field;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use zoetrope::Camera3d;
use zoetrope::glam::{Affine3A, Quat, UVec2, Vec2, Vec3, Vec4, vec2};
use zoetrope::model::{Material, MeshPart, Model};
use zoetrope::render::{Shadows2d, Shadows3d};
use zoetrope::{Camera2d, Color, DisplayFile, Gpu, Offscreen, Primitive, Renderer};
use zoetrope::{Light, LightKind};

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

fn scene(n: usize, intensity: f32) -> DisplayFile {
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
    let mut l = Light::new(LightKind::Point, intensity);
    l.radius = 10.0;
    file.put("light", [Primitive::Light(l)]);
    file
}

/// A light that leaves every pixel below full light over the default
/// ambient (0.4 + 0.5 < 1).
const DIM: f32 = 0.5;

fn shadow_pass(c: &mut Criterion) {
    let gpu = Gpu::headless().expect("a graphics adapter (install mesa-vulkan-drivers)");
    let mut group = c.benchmark_group("shadow_pass");
    group.sample_size(20);
    let camera = Camera2d::new(SIZE.x as f32, SIZE.y as f32);
    let target = Offscreen::new(&gpu, SIZE);
    for n in [1usize, 1000] {
        for (name, on, intensity) in [("off", false, 1.0), ("on", true, 1.0), ("dim", true, DIM)] {
            let mut file = scene(n, intensity);
            let mut r = Renderer::new(&gpu, zoetrope::render::OFFSCREEN_FORMAT);
            r.shadows = Shadows2d {
                enabled: on,
                ..Default::default()
            };
            let mut k = 0u32;
            let id = BenchmarkId::new(name, n);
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

/// Where the spot lights of a [`spot_scene`] hang.
#[derive(Clone, Copy, Debug)]
enum Spots {
    /// In a ring, all aimed into the middle: every cone covers about
    /// half the ground, and the middle is under all of them.
    Ring,
    /// Lamps over a 4x2 grid, each straight down on its own patch (the
    /// cones meet at the edges); one lamp is the first of them.
    Lamps,
}

/// A renderer and file holding 64 cubes on a ground slab under `n`
/// spot lights hung as `spots`; returns them and the cubes' segment names
/// with their places.
fn spot_scene(
    gpu: &Gpu,
    n: usize,
    spots: Spots,
    on: bool,
) -> (Renderer, DisplayFile, Vec<(String, Affine3A)>) {
    let mut r = Renderer::new(gpu, zoetrope::render::OFFSCREEN_FORMAT);
    r.shadows_3d = Shadows3d {
        enabled: on,
        contact: on,
        ..Shadows3d::default()
    };
    let paint = |rgb: Vec3| Material {
        base_color: Vec4::from((rgb, 1.0)),
        roughness: 0.6,
        ..Material::default()
    };
    let cube = Model::of_parts(
        "cube",
        vec![MeshPart::cube(0.5)],
        paint(Vec3::new(0.8, 0.35, 0.2)),
    );
    let ground = Model::of_parts("ground", vec![MeshPart::cube(1.0)], paint(Vec3::splat(0.8)));
    let cubes = r.add_model(&cube).unwrap();
    let slab = r.add_model(&ground).unwrap();
    let mut file = DisplayFile::new();
    slab.instantiate(
        &ground,
        &mut file,
        "ground",
        Affine3A::from_scale_rotation_translation(
            Vec3::new(8.0, 0.05, 8.0),
            Quat::IDENTITY,
            Vec3::new(0.0, -0.05, 0.0),
        ),
    )
    .unwrap();
    let mut names = Vec::new();
    for i in 0..64 {
        let at = Vec3::new((i % 8) as f32 - 3.5, 0.5, (i / 8) as f32 - 3.5) * 1.6;
        let t = Affine3A::from_translation(at);
        for name in cubes
            .instantiate(&cube, &mut file, &format!("c{i}"), t)
            .unwrap()
        {
            names.push((name, t));
        }
    }
    for k in 0..n {
        let (at, to, outer, intensity) = match spots {
            Spots::Ring => {
                let a = k as f32 / n as f32 * std::f32::consts::TAU;
                let at = Vec3::new(a.cos() * 5.0, 6.0, a.sin() * 5.0);
                (
                    at,
                    Vec3::new(a.cos() * 2.5, 0.0, a.sin() * 2.5),
                    0.6,
                    60.0 / n as f32,
                )
            }
            Spots::Lamps => {
                let x = (k % 4) as f32 * 3.6 - 5.4;
                let z = (k / 4) as f32 * 5.0 - 2.5;
                (Vec3::new(x, 4.0, z), Vec3::new(x, 0.0, z), 0.45, 16.0)
            }
        };
        let mut l = Light::new(
            LightKind::Spot {
                inner: outer - 0.15,
                outer,
            },
            intensity,
        );
        l.radius = 0.1;
        l.range = Some(12.0);
        let name = format!("spot{k}");
        file.put(&name, [Primitive::Light(l)]);
        let turn = Quat::from_rotation_arc(Vec3::NEG_Z, (to - at).normalize());
        file.set_transform(&name, Affine3A::from_rotation_translation(turn, at))
            .unwrap();
    }
    r.camera_3d = Some(Camera3d::perspective(
        Vec3::new(0.0, 9.0, 13.0),
        Vec3::ZERO,
        60f32.to_radians(),
    ));
    (r, file, names)
}

fn spots_3d(c: &mut Criterion) {
    let gpu = Gpu::headless().expect("a graphics adapter (install mesa-vulkan-drivers)");
    let mut group = c.benchmark_group("spots_3d");
    group.sample_size(10);
    let camera = Camera2d::new(SIZE.x as f32, SIZE.y as f32);
    let target = Offscreen::new(&gpu, SIZE);
    for spots in [Spots::Ring, Spots::Lamps] {
        for n in [1usize, 8] {
            for on in [false, true] {
                let (mut r, mut file, names) = spot_scene(&gpu, n, spots, on);
                let mut k = 0u32;
                let name = format!("{spots:?}/{}", if on { "on" } else { "off" }).to_lowercase();
                group.bench_function(BenchmarkId::new(name, n), |b| {
                    b.iter(|| {
                        // Every cube turns a step: no map could be kept.
                        k += 1;
                        let turn = Affine3A::from_rotation_y(k as f32 * 0.01);
                        for (name, t) in &names {
                            file.set_transform(name, *t * turn).unwrap();
                        }
                        r.render(&file, &camera, target.view(), SIZE);
                        wait(&gpu);
                    })
                });
            }
        }
    }
    group.finish();
}

/// The walk3d example's scene: the lawn, the crate, the sun.
fn walk3d_scene(gpu: &Gpu, on: bool) -> (Renderer, DisplayFile) {
    let mut r = Renderer::new(gpu, zoetrope::render::OFFSCREEN_FORMAT);
    r.shadows_3d.enabled = on;
    r.clear_color = Color::rgb(130, 180, 230);
    let mut file = DisplayFile::new();
    let lawn = Model::of_part("lawn", MeshPart::plane(24.0, 24.0), Color::rgb(96, 150, 70));
    r.place_model(&lawn, &mut file, "lawn").unwrap();
    r.place_model_file(zoetrope::asset!("models/crate.glb"), &mut file, "crate")
        .unwrap();
    file.put(
        "sun",
        [Primitive::Light(Light::sun(Vec3::new(0.3, -1.0, 0.8)))],
    );
    (r, file)
}

fn walk3d(c: &mut Criterion) {
    use zoetrope::motion::{Follow, GroundMover};
    let gpu = Gpu::headless().expect("a graphics adapter (install mesa-vulkan-drivers)");
    let mut group = c.benchmark_group("walk3d");
    group.sample_size(20);
    let hud = Camera2d::new(320.0, 180.0);
    let target = Offscreen::new(&gpu, SIZE);
    for on in [false, true] {
        let (mut r, mut file) = walk3d_scene(&gpu, on);
        let (mut walker, mut follow) = (GroundMover::new(Vec3::Y * 0.5, 3.0), Follow::default());
        let mut k = 0u32;
        group.bench_function(if on { "on" } else { "off" }, |b| {
            b.iter(|| {
                // Round a circle of radius 4: it never arrives, it turns
                // a little every step, and the camera follows.
                k += 1;
                let a = k as f32 * 0.02;
                walker.go_to(Vec3::new(a.cos() * 4.0, 0.0, a.sin() * 4.0));
                follow.track(&walker.step(1.0 / 60.0), 1.0 / 60.0);
                file.set_transform("crate", walker.transform()).unwrap();
                r.camera_3d = Some(follow.camera(1.0));
                r.render(&file, &hud, target.view(), SIZE);
                wait(&gpu);
            })
        });
    }
    group.finish();
}

/// The viewer's `--cubes 100`: unit cubes 1.6 apart on a 10x10 grid,
/// each turning a step a frame, under its sun, seen as it frames them.
fn cubes_3d(c: &mut Criterion) {
    let gpu = Gpu::headless().expect("a graphics adapter (install mesa-vulkan-drivers)");
    let mut group = c.benchmark_group("cubes_3d");
    group.sample_size(20);
    let hud = Camera2d::new(320.0, 180.0);
    let target = Offscreen::new(&gpu, SIZE);
    let cube = Model::of_part("cube", MeshPart::cube(0.5), Color::rgb(200, 90, 50));
    for on in [false, true] {
        let mut r = Renderer::new(&gpu, zoetrope::render::OFFSCREEN_FORMAT);
        r.shadows_3d.enabled = on;
        let mut file = DisplayFile::new();
        let meshes = r.add_model(&cube).unwrap();
        let mut cubes = Vec::new();
        for i in 0..100 {
            let at =
                Vec3::new((i % 10) as f32, 0.0, (i / 10) as f32) * 1.6 - Vec3::new(7.2, 0.0, 7.2);
            let names = meshes
                .instantiate(
                    &cube,
                    &mut file,
                    &format!("cube{i}"),
                    Affine3A::from_translation(at),
                )
                .unwrap();
            cubes.extend(names.into_iter().map(|n| (n, at)));
        }
        let sun = Light {
            direction: Vec3::new(-0.4, -1.0, -0.6).normalize(),
            ..Light::new(LightKind::Directional, 3.0)
        };
        file.put("sun", [Primitive::Light(sun)]);
        r.camera_3d = Some(Camera3d::perspective(
            Vec3::new(0.0, 16.0 * 0.55, 16.0 * 0.95),
            Vec3::ZERO,
            60f32.to_radians(),
        ));
        let mut k = 0u32;
        group.bench_function(if on { "on" } else { "off" }, |b| {
            b.iter(|| {
                k += 1;
                for (name, at) in &cubes {
                    let turn = Affine3A::from_rotation_y(k as f32 * 0.02);
                    file.set_transform(name, Affine3A::from_translation(*at) * turn)
                        .unwrap();
                }
                r.render(&file, &hud, target.view(), SIZE);
                wait(&gpu);
            })
        });
    }
    group.finish();
}

criterion_group!(benches, shadow_pass, spots_3d, walk3d, cubes_3d, brute);
criterion_main!(benches);
