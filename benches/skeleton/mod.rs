//! A skeleton for the animation benches: joints in five chains from a
//! root, three clips keying every joint, and a skin over all of them.

#![allow(dead_code)]

use zoetrope::glam::{Affine3A, Quat, Vec3};
use zoetrope::model::{Animation, Channel, Interpolation, Keys, Model, Node, Property, Skin};

/// A clip of one second keying every joint's translation, rotation and
/// scale 30 times; `phase` shifts its wave so clips differ.
pub fn clip(joints: usize, phase: f32) -> Animation {
    let mut channels = Vec::new();
    for j in 0..joints {
        let wave =
            |k: usize| ((k as f32 / 30.0 + phase + j as f32 * 0.1) * std::f32::consts::TAU).sin();
        // 31 keys of what `at` gives at key k.
        fn keys<T>(at: impl Fn(usize) -> T) -> Keys<T> {
            Keys {
                times: (0..=30).map(|k| k as f32 / 30.0).collect(),
                values: (0..=30).map(at).collect(),
                interpolation: Interpolation::Linear,
            }
        }
        for property in [
            Property::Translation(keys(|k| Vec3::new(0.0, 1.0, 0.05 * wave(k)))),
            Property::Rotation(keys(|k| Quat::from_rotation_z(0.3 * wave(k)))),
            Property::Scale(keys(|k| Vec3::splat(1.0 + 0.01 * wave(k)))),
        ] {
            channels.push(Channel { node: j, property });
        }
    }
    Animation {
        name: format!("clip{phase}"),
        channels,
        marks: Vec::new(),
    }
}

/// A skeleton of `joints` joints, five chains hanging from joint 0,
/// with three clips and a skin over every joint.
pub fn skeleton(joints: usize) -> Model {
    let chains = 5;
    let mut nodes: Vec<Node> = (0..joints)
        .map(|i| Node {
            name: format!("j{i}"),
            parent: None,
            children: Vec::new(),
            transform: Affine3A::from_translation(Vec3::Y),
            mesh: None,
            camera: None,
            light: None,
            skin: None,
            weights: None,
        })
        .collect();
    for i in 1..joints {
        // Joints 1..=5 hang from the root; each later one from the joint
        // five before it, so the chains grow side by side.
        let parent = i.saturating_sub(chains);
        nodes[i].parent = Some(parent);
        nodes[parent].children.push(i);
    }
    Model {
        path: "skeleton".into(),
        nodes,
        roots: vec![0],
        animations: vec![clip(joints, 0.0), clip(joints, 0.3), clip(joints, 0.6)],
        skins: vec![Skin {
            name: "all".into(),
            joints: (0..joints).collect(),
            inverse_binds: vec![Affine3A::from_translation(-Vec3::Y); joints],
        }],
        ..Model::default()
    }
}

/// The skeleton of `joints` with a body over it: a ball of about 2,000
/// vertices stretched along the chains, each vertex bound to the two
/// joints of the chain round it nearest its height (a character's mesh
/// for its weight, not its looks). The binds are the joints' own places.
pub fn character(joints: usize) -> Model {
    use zoetrope::glam::Vec4;
    use zoetrope::model::{Mesh, MeshPart};
    let mut model = skeleton(joints);
    // Joint 0 stands at y = 1; joint i > 0 at level (i - 1) / 5 + 2.
    let height = |i: usize| {
        if i == 0 {
            1.0
        } else {
            ((i - 1) / 5 + 2) as f32
        }
    };
    let top = height(joints - 1);
    let mut part = MeshPart::sphere(1.0, 62);
    for p in &mut part.positions {
        *p = Vec3::new(p.x * 2.0, (p.y + 1.0) * 0.5 * top, p.z * 2.0);
    }
    for p in &part.positions {
        let chain =
            ((p.z.atan2(p.x) + std::f32::consts::PI) / std::f32::consts::TAU * 5.0) as usize % 5;
        let level = p.y.clamp(1.0, top);
        let below = level.floor();
        let joint = |y: f32| {
            if y <= 1.0 {
                0
            } else {
                (((y as usize - 2) * 5 + 1 + chain).min(joints - 1)) as u16
            }
        };
        let f = level - below;
        part.joints
            .push([joint(below), joint((below + 1.0).min(top)), 0, 0]);
        part.weights.push(Vec4::new(1.0 - f, f, 0.0, 0.0));
    }
    part.bounds = zoetrope::mesh::Aabb::of(&part.positions);
    model.skins[0].inverse_binds = (0..joints)
        .map(|i| Affine3A::from_translation(Vec3::new(0.0, -height(i), 0.0)))
        .collect();
    model.meshes = vec![Mesh {
        name: "body".into(),
        parts: vec![part],
        weights: Vec::new(),
    }];
    model.nodes.push(Node {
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
    model.roots.push(joints);
    model
}
