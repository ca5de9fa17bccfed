//! A skinned character made in code (hips, chest, two legs of two
//! joints, one mesh over them) walking: golden images of it at three
//! ticks of its walk clip side by side, and halfway through a cross-fade
//! from the walk to standing; each checked against where its feet must
//! be.

mod support;

use support::Scene;
use zoetrope::glam::{Affine3A, Quat, UVec2, Vec3, Vec4};
use zoetrope::mesh::Aabb;
use zoetrope::model::{
    Animation, Animator, Channel, Interpolation, Keys, Material, Mesh, MeshPart, Model, Node, Play,
    Property, Skin,
};
use zoetrope::{Camera3d, Color, Light, LightKind, Primitive};

/// Joints: hips 0 (a metre up), thighs 1 and 3 (0.2 to each side), shins
/// 2 and 4 (half a metre below them), chest 5 (half a metre above).
const REST: [(Option<usize>, [f32; 3]); 6] = [
    (None, [0.0, 1.0, 0.0]),
    (Some(0), [-0.2, 0.0, 0.0]),
    (Some(1), [0.0, -0.5, 0.0]),
    (Some(0), [0.2, 0.0, 0.0]),
    (Some(3), [0.0, -0.5, 0.0]),
    (Some(0), [0.0, 0.5, 0.0]),
];

/// Where joint `j` stands at rest, in the model's space.
fn bind(j: usize) -> Vec3 {
    let (parent, at) = REST[j];
    Vec3::from(at) + parent.map_or(Vec3::ZERO, bind)
}

/// A ball of `radius` stretched `stretch` times along Y, at `centre`,
/// every vertex bound to `joint`.
fn limb(centre: Vec3, radius: f32, stretch: f32, joint: u16) -> MeshPart {
    let mut part = MeshPart::sphere(radius, 16);
    for p in &mut part.positions {
        *p = centre + Vec3::new(p.x, p.y * stretch, p.z);
    }
    part.joints = vec![[joint, 0, 0, 0]; part.positions.len()];
    part.weights = vec![Vec4::X; part.positions.len()];
    part
}

/// The limbs as one part (one mesh a skin bends).
fn body() -> MeshPart {
    let parts = [
        limb(bind(0) + Vec3::Y * 0.2, 0.22, 1.5, 0),
        limb(bind(5) + Vec3::Y * 0.2, 0.16, 1.0, 5),
        limb(bind(1) - Vec3::Y * 0.25, 0.09, 2.8, 1),
        limb(bind(2) - Vec3::Y * 0.25, 0.08, 3.0, 2),
        limb(bind(3) - Vec3::Y * 0.25, 0.09, 2.8, 3),
        limb(bind(4) - Vec3::Y * 0.25, 0.08, 3.0, 4),
    ];
    let mut out = MeshPart::default();
    for p in parts {
        let base = out.positions.len() as u32;
        out.indices.extend(p.indices.iter().map(|i| i + base));
        out.positions.extend(p.positions);
        out.normals.extend(p.normals);
        out.joints.extend(p.joints);
        out.weights.extend(p.weights);
    }
    out.bounds = Aabb::of(&out.positions);
    out
}

/// A clip of one second turning joints about +X, keyed eight times a
/// second by `angle(joint, t)` (none for joints it gives `None`).
fn clip(name: &str, angle: impl Fn(usize, f32) -> Option<f32>) -> Animation {
    let times: Vec<f32> = (0..=8).map(|k| k as f32 / 8.0).collect();
    let channels = (0..REST.len())
        .filter(|&j| angle(j, 0.0).is_some())
        .map(|j| Channel {
            node: j,
            property: Property::Rotation(Keys {
                times: times.clone(),
                values: times
                    .iter()
                    .map(|&t| Quat::from_rotation_x(angle(j, t).unwrap_or(0.0)))
                    .collect(),
                interpolation: Interpolation::Linear,
            }),
        })
        .collect();
    Animation {
        name: name.to_owned(),
        channels,
        marks: Vec::new(),
    }
}

fn walker() -> Model {
    let tau = std::f32::consts::TAU;
    let walk = clip("walk", |j, t| {
        let swing = (tau * t).sin() * 0.6;
        Some(match j {
            1 => swing,
            3 => -swing,
            // Knees bend on the way forward.
            2 => ((tau * t).cos() * 0.7).max(0.0),
            4 => (-(tau * t).cos() * 0.7).max(0.0),
            5 => (tau * 2.0 * t).sin() * 0.1,
            _ => 0.0,
        })
    });
    let stand = clip("stand", |_, _| Some(0.0));
    let names = ["hips", "thigh_l", "shin_l", "thigh_r", "shin_r", "chest"];
    let joints: Vec<_> = REST
        .iter()
        .enumerate()
        .map(|(j, (parent, at))| (names[j], *parent, Vec3::from(*at)))
        .collect();
    let mut nodes = Model::skeleton(&joints).nodes;
    nodes.push(Node {
        name: "body".into(),
        parent: None,
        children: Vec::new(),
        transform: Affine3A::IDENTITY,
        mesh: Some(0),
        camera: None,
        light: None,
        skin: Some(0),
        weights: None,
    });
    let paint = Material {
        base_color: Vec4::new(0.85, 0.55, 0.3, 1.0),
        metallic: 0.0,
        roughness: 0.6,
        ..Material::default()
    };
    Model {
        path: "walker".into(),
        meshes: vec![Mesh {
            name: "body".into(),
            parts: vec![MeshPart {
                material: Some(0),
                ..body()
            }],
            weights: Vec::new(),
        }],
        materials: vec![paint],
        roots: vec![0, REST.len()],
        nodes,
        animations: vec![walk, stand],
        skins: vec![Skin {
            name: "walker".into(),
            joints: (0..REST.len()).collect(),
            inverse_binds: (0..REST.len())
                .map(|j| Affine3A::from_translation(-bind(j)))
                .collect(),
        }],
        ..Model::default()
    }
}

/// A scene lit from the front left and seen from the walker's right
/// (+X), so the legs swing across the picture.
fn scene() -> Scene {
    let mut s = Scene::new(Color::rgb(30, 36, 48));
    #[cfg(feature = "shadows")]
    {
        s.renderer.shadows_3d.enabled = false;
    }
    s.file.put(
        "sun",
        [Primitive::Light(Light::new(LightKind::Directional, 3.0))],
    );
    let sun = Quat::from_rotation_arc(Vec3::NEG_Z, Vec3::new(-0.6, -0.5, -0.4).normalize());
    s.file
        .set_transform("sun", Affine3A::from_quat(sun))
        .unwrap();
    s.renderer.camera_3d = Some(Camera3d::perspective(
        Vec3::new(5.0, 1.0, 0.0),
        Vec3::new(0.0, 0.85, 0.0),
        42f32.to_radians(),
    ));
    s
}

/// Where the left foot (the bottom of the left shin) is in `world`.
fn left_foot(world: &[Affine3A]) -> Vec3 {
    world[2].transform_point3(Vec3::new(0.0, -0.55, 0.0))
}

/// Three walkers side by side (z = 1.3, 0, -1.3, left to right as seen)
/// at ticks 1, 16 and 31 of the walk: its start, a quarter and half way.
#[test]
fn a_skinned_walker_at_three_ticks() {
    let model = walker();
    let mut s = scene();
    let mut feet = Vec::new();
    for (k, ticks) in [1usize, 16, 31].into_iter().enumerate() {
        let meshes = s.renderer.add_model(&model).unwrap();
        let root = Affine3A::from_translation(Vec3::new(0.0, 0.0, 1.3 - 1.3 * k as f32));
        let prefix = format!("w{k}");
        meshes
            .instantiate(&model, &mut s.file, &prefix, root)
            .unwrap();
        let mut a = Animator::new(&model, 60);
        a.play(0, Play::clip(0), 0).unwrap();
        for _ in 0..ticks {
            a.tick(&model);
        }
        a.pose().apply(&model, &mut s.file, &prefix, root).unwrap();
        s.renderer
            .pose_model(&model, &meshes, &s.file, &prefix, a.pose())
            .unwrap();
        feet.push(left_foot(&a.pose().world(&model)));
    }
    // At the start the left knee is bent 0.7 rad under a straight thigh;
    // a quarter in the thigh has swung 0.6 rad forward (towards -Z) on a
    // straight knee; half way the leg hangs straight (keys fall on these
    // times, so the values are exact).
    let (cos, sin) = (|a: f32| a.cos(), |a: f32| a.sin());
    let want = [
        Vec3::new(-0.2, 0.5 - 0.55 * cos(0.7), -0.55 * sin(0.7)),
        Vec3::new(-0.2, 1.0 - 1.05 * cos(0.6), -1.05 * sin(0.6)),
        Vec3::new(-0.2, -0.05, 0.0),
    ];
    for (got, want) in feet.iter().zip(want) {
        assert!((*got - want).abs().max_element() < 1e-4, "{got} for {want}");
    }
    let img = s.render(UVec2::new(160, 96));
    support::check("walker_three_ticks", &img);
}

/// Half way through a ten-tick cross-fade from the walk (a quarter in,
/// the left leg forward) to standing: the leg half way back, drawn so.
#[test]
fn a_walker_half_way_through_a_cross_fade() {
    let model = walker();
    let mut s = scene();
    let meshes = s.renderer.add_model(&model).unwrap();
    meshes
        .instantiate(&model, &mut s.file, "w", Affine3A::IDENTITY)
        .unwrap();
    let mut a = Animator::new(&model, 60);
    a.play(0, Play::clip(0).from(0.25).once(), 0).unwrap();
    a.tick(&model);
    let walking = left_foot(&a.pose().world(&model));
    a.play(0, Play::clip(1), 10).unwrap();
    for _ in 0..5 {
        a.tick(&model);
    }
    assert_eq!(a.run_weights(0), [0.5, 0.5]);
    let fading = left_foot(&a.pose().world(&model));
    // Standing holds the leg straight down; half of the walk (five ticks
    // on, its thigh at 0.6 sin(2π 0.333) and its knee straight) is left.
    let thigh = 0.5 * 0.6 * (std::f32::consts::TAU * (0.25 + 5.0 / 60.0)).sin();
    assert!(walking.z < -0.5, "{walking}");
    assert!(
        (fading.z + 1.05 * thigh.sin()).abs() < 0.02,
        "{walking} then {fading}"
    );
    a.pose()
        .apply(&model, &mut s.file, "w", Affine3A::IDENTITY)
        .unwrap();
    s.renderer
        .pose_model(&model, &meshes, &s.file, "w", a.pose())
        .unwrap();
    let img = s.render(UVec2::new(96, 96));
    support::check("walker_cross_fade_half", &img);
}
