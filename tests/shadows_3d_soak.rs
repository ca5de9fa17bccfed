//! 3D shadows (the `shadows` feature) under lights and a camera that
//! move every frame: memory stays flat. lavapipe keeps a compiled variant
//! of a shader for each value its control flow reads from a uniform
//! buffer, so a per-frame value there would grow memory by megabytes a
//! frame. One test in its own binary, so no other test's memory counts.

#![cfg(feature = "shadows")]

mod support;

use support::Scene;
use support::lights::{aimed, spot, sun};
use zoetrope::Camera3d;
use zoetrope::glam::{Affine3A, Quat, UVec2, Vec3, Vec4};
use zoetrope::model::{Material, MeshPart, Model};
use zoetrope::{Color, Primitive};

fn resident_bytes() -> Option<u64> {
    let statm = std::fs::read_to_string("/proc/self/statm").ok()?;
    let pages: u64 = statm.split_whitespace().nth(1)?.parse().ok()?;
    Some(pages * 4096)
}

#[test]
fn moving_lights_and_camera_keep_memory_flat() {
    let mut s = Scene::new(Color::rgb(30, 40, 60));
    let paint = Material {
        base_color: Vec4::new(0.8, 0.4, 0.3, 1.0),
        ..Material::default()
    };
    let cube = Model::of_parts("cube", vec![MeshPart::cube(0.5)], paint);
    let meshes = s.renderer.add_model(&cube).unwrap();
    meshes
        .instantiate(
            &cube,
            &mut s.file,
            "box",
            Affine3A::from_translation(Vec3::Y * 0.5),
        )
        .unwrap();
    let ground = Affine3A::from_scale_rotation_translation(
        Vec3::new(8.0, 0.1, 8.0),
        Quat::IDENTITY,
        Vec3::new(0.0, -0.05, 0.0),
    );
    meshes
        .instantiate(&cube, &mut s.file, "ground", ground)
        .unwrap();
    let mut lamp = spot(0.15, 12.0);
    lamp.range = Some(10.0);
    s.segment("sun", vec![Primitive::Light(sun(0.03, 1.2))]);
    s.segment("spot", vec![Primitive::Light(lamp)]);
    let mut camera = Camera3d::perspective(Vec3::new(0.8, 2.6, 4.2), Vec3::ZERO, 0.8);
    let mut frame = |s: &mut Scene, k: u32| {
        let a = k as f32 * 0.02;
        let sun_at = Vec3::new(-3.0 * a.cos(), 4.0, 3.0 * a.sin());
        s.file
            .set_transform("sun", aimed(sun_at, Vec3::ZERO))
            .unwrap();
        let spot_at = Vec3::new(2.5 + 0.5 * a.sin(), 2.5, 2.0);
        s.file
            .set_transform("spot", aimed(spot_at, Vec3::new(-0.7, 0.0, -0.6)))
            .unwrap();
        camera.orbit(0.01, 0.0);
        s.renderer.camera_3d = Some(camera);
        s.render(UVec2::new(160, 120))
    };
    for k in 0..100 {
        frame(&mut s, k);
    }
    let Some(before) = resident_bytes() else {
        eprintln!("no /proc/self/statm: not measured");
        return;
    };
    for k in 100..300 {
        frame(&mut s, k);
    }
    let after = resident_bytes().unwrap();
    let grown = after.saturating_sub(before) as f64 / 1e6;
    println!(
        "resident {:.1} MB after 100 frames, {:.1} MB after 300",
        before as f64 / 1e6,
        after as f64 / 1e6
    );
    assert!(grown < 16.0, "grew {grown:.1} MB over 200 frames");
}
