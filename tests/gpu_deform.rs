//! Skinning and morphing on the GPU (`Renderer::gpu_deform`) against the
//! CPU's: a part bent by eight joints a vertex and morphed by three
//! targets at once, read back from its vertex buffer and held against
//! `MeshPart::morphed` and `MeshPart::skinned` within 1e-4; the two-joint
//! arm's quarter turn against positions worked out by hand; the picture
//! the same either way; and picking where the GPU drew.

#[path = "support/gltf.rs"]
mod gltf_writer;
mod support;

use gltf_writer::skinned_ball as ball;
use support::Scene;
use zoetrope::glam::{Affine3A, Quat, UVec2, Vec3};
use zoetrope::model::{Model, Pose};
use zoetrope::{Camera3d, Color, Light, LightKind, Primitive};

/// Each ring joint moved and turned its own way.
fn move_joints(s: &mut Scene, joints: usize) {
    for j in 0..joints {
        let a = j as f32 / joints as f32 * std::f32::consts::TAU;
        let at = Vec3::new(a.cos(), 0.3 * (3.0 * a).sin(), a.sin()) * 1.1;
        let turn = Quat::from_rotation_y(0.4 * (2.0 * a).cos()) * Quat::from_rotation_x(0.3);
        s.file
            .set_transform(
                format!("b/j{j}"),
                Affine3A::from_rotation_translation(turn, at),
            )
            .unwrap();
    }
}

fn lit(s: &mut Scene) {
    s.file.put(
        "sun",
        [Primitive::Light(Light::new(LightKind::Directional, 3.0))],
    );
    let sun = Quat::from_rotation_arc(Vec3::NEG_Z, Vec3::new(-0.4, -0.6, -1.0).normalize());
    s.file
        .set_transform("sun", Affine3A::from_quat(sun))
        .unwrap();
    s.renderer.camera_3d = Some(Camera3d::perspective(
        Vec3::new(0.0, 0.5, 4.5),
        Vec3::ZERO,
        45f32.to_radians(),
    ));
}

/// Posed both ways: the GPU's vertices against the CPU's within 1e-4,
/// places and normals; the two pictures alike; and a ray picks the ball
/// where the GPU drew it.
#[test]
fn the_gpu_poses_as_the_cpu_does() {
    let joints = 12;
    let model = Model::from_bytes(&ball(joints).glb(), "ball.glb", None).unwrap();
    let part = &model.meshes[0].parts[0];
    assert_eq!(
        (part.joints1.len(), part.targets.count),
        (part.positions.len(), 3)
    );
    let mut pose = Pose::rest(&model);
    let body = model.nodes.iter().position(|n| n.name == "body").unwrap();
    pose.weights_mut(body)
        .unwrap()
        .copy_from_slice(&[0.7, -0.3, 0.5]);
    let size = UVec2::new(96, 96);
    let shoot = |gpu: bool| {
        let mut s = Scene::new(Color::rgb(10, 10, 20));
        s.renderer.gpu_deform = gpu;
        let meshes = s.renderer.add_model(&model).unwrap();
        meshes
            .instantiate(&model, &mut s.file, "b", Affine3A::IDENTITY)
            .unwrap();
        move_joints(&mut s, joints);
        lit(&mut s);
        s.renderer
            .pose_model(&model, &meshes, &s.file, "b", &pose)
            .unwrap();
        let img = s.render(size);
        let id = meshes.parts[0][0];
        (s, img, id)
    };
    let (mut on, gpu_img, id) = shoot(true);
    let (off, cpu_img, _) = shoot(false);
    let gpu = on.renderer.read_deformed(id).unwrap();
    let cpu = off.renderer.meshes().get(id).unwrap().positions.clone();
    // The CPU's whole pose (normals too), made here as the renderer does.
    // (The joints are top nodes of an instance at the origin: their
    // segments' transforms are their world transforms.)
    let world = |n: usize| {
        let name = format!("b/{}", model.nodes[n].name);
        on.file.row(&name).map(|r| r.attributes.transform)
    };
    let matrices = model.skins[0].joint_matrices(Affine3A::IDENTITY, world);
    let want = part
        .morphed(pose.weights(body), &model.meshes[0].weights)
        .skinned(&matrices);
    assert_eq!(gpu.len(), want.positions.len());
    let mut worst = (0.0f32, 0.0f32);
    for (i, ((p, n), (wp, wn))) in gpu
        .iter()
        .zip(want.positions.iter().zip(&want.normals))
        .enumerate()
    {
        worst.0 = worst.0.max((*p - *wp).abs().max_element());
        worst.1 = worst.1.max((*n - *wn).abs().max_element());
        assert!(
            (*p - cpu[i]).abs().max_element() < 1e-4,
            "vertex {i}: picking's copy"
        );
    }
    assert!(
        worst.0 < 1e-4 && worst.1 < 1e-4,
        "GPU off the CPU by {worst:?}"
    );
    // It moved: the pose is not the bind pose.
    let moved = gpu
        .iter()
        .zip(&part.positions)
        .map(|((p, _), b)| p.distance(*b))
        .fold(0.0, f32::max);
    assert!(moved > 0.2, "{moved}");
    let d = support::difference(&cpu_img, &gpu_img);
    assert!(
        d.differing < 10 && d.unexplained == 0,
        "the pictures differ: {} pixels, {} unexplained",
        d.differing,
        d.unexplained
    );
    // Picked where the GPU drew it: down the middle of the frame.
    let (o, dir) = (
        Vec3::new(0.0, 0.5, 4.5),
        (Vec3::ZERO - Vec3::new(0.0, 0.5, 4.5)).normalize(),
    );
    let hit = on.file.pick_ray(o, dir, on.renderer.meshes());
    assert_eq!(hit.map(|h| h.0), Some("b/body"));
    drop(off);
}

/// The two-joint arm of `model_skin.rs` (support/gltf.rs), its elbow a quarter turn about
/// +Z, posed by the GPU: every vertex within 1e-5 of where the turn takes
/// it by hand.
#[test]
fn a_quarter_turned_elbow_on_the_gpu() {
    let w = gltf_writer::arm();
    let model = Model::from_bytes(&w.glb(), "arm.glb", None).unwrap();
    let mut s = Scene::new(Color::BLACK);
    // (Off by default where the rasterizer is the CPU.)
    s.renderer.gpu_deform = true;
    let meshes = s.renderer.add_model(&model).unwrap();
    meshes
        .instantiate(&model, &mut s.file, "arm", Affine3A::IDENTITY)
        .unwrap();
    let turn = Affine3A::from_translation(Vec3::Y)
        * Affine3A::from_rotation_z(std::f32::consts::FRAC_PI_2);
    s.file.set_transform("arm/elbow", turn).unwrap();
    s.renderer
        .pose_skins(&model, &meshes, &s.file, "arm")
        .unwrap();
    let got = s.renderer.read_deformed(meshes.parts[0][0]).unwrap();
    // In the space of the body's segment, 10 along +X (glTF places a
    // skinned mesh by its joints, not its node).
    let body = |x: f32, y: f32| Vec3::new(x - 10.0, y, 0.0);
    let want = [
        body(-0.5, 0.0),
        body(0.5, 0.0),
        body(-0.25, 0.75),
        body(0.25, 1.25),
        body(-1.0, 0.5),
        body(-1.0, 1.5),
    ];
    for (i, ((p, n), w)) in got.iter().zip(want).enumerate() {
        assert!(
            (*p - w).abs().max_element() < 1e-5,
            "vertex {i}: {p} for {w}"
        );
        assert!((*n - Vec3::Z).abs().max_element() < 1e-5, "normal {i}: {n}");
    }
}
