//! The joint update on the CPU, per joint per tick (no GPU):
//!
//! - `update`: a skeleton of N joints (five chains from a root, as a
//!   figure's spine and limbs are) with a one-second clip keying every
//!   joint's translation, rotation and scale 30 times: one
//!   `Animator::tick` (sample every channel, blend), the world transforms
//!   composed (`Pose::world_into`) and the skin matrices made
//!   (`Skin::joint_matrices`): everything before the GPU's skinning.
//! - `blend`: the same with two such clips in a blend space and a third
//!   cross-fading in, so every joint blends three clips.
//! - `segments`: the clip's pose set on an instance's segments by name
//!   (`Animation::apply`), the path a game took before the animator,
//!   for scale.

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use zoetrope::DisplayFile;
use zoetrope::glam::{Affine3A, Quat, Vec3};
use zoetrope::model::{
    Animation, Animator, BlendSpace, Channel, Interpolation, Keys, Model, ModelMeshes, Node, Play,
    Pose, Property, Skin,
};

/// A clip of one second keying every joint's translation, rotation and
/// scale 30 times; `phase` shifts its wave so clips differ.
fn clip(joints: usize, phase: f32) -> Animation {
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
fn skeleton(joints: usize) -> Model {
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

/// One tick's update: sample and blend, compose, skin matrices.
fn update(a: &mut Animator, model: &Model, world: &mut Vec<Affine3A>) -> usize {
    a.tick(model);
    a.pose().world_into(model, Affine3A::IDENTITY, world);
    let matrices = model.skins[0].joint_matrices(Affine3A::IDENTITY, |j| world.get(j).copied());
    matrices.len()
}

fn joints(c: &mut Criterion) {
    let mut group = c.benchmark_group("joints");
    for n in [60usize, 10_000] {
        let model = skeleton(n);
        group.throughput(Throughput::Elements(n as u64));
        let mut world = Vec::new();
        let mut a = Animator::new(&model, 60);
        a.play(0, Play::clip(0), 0).unwrap();
        group.bench_function(BenchmarkId::new("update", n), |b| {
            b.iter(|| update(&mut a, &model, &mut world))
        });
        let mut a = Animator::new(&model, 60);
        a.play(0, BlendSpace::new(&[(0.0, 0), (1.0, 1)]).at(0.4), 0)
            .unwrap();
        a.play(0, Play::clip(2), 1_000_000_000).unwrap();
        a.tick(&model);
        group.bench_function(BenchmarkId::new("blend", n), |b| {
            b.iter(|| update(&mut a, &model, &mut world))
        });
        let mut file = DisplayFile::new();
        ModelMeshes::default()
            .instantiate(&model, &mut file, "s", Affine3A::IDENTITY)
            .unwrap();
        let mut t = 0.0f32;
        group.bench_function(BenchmarkId::new("segments", n), |b| {
            b.iter(|| {
                t = (t + 1.0 / 60.0) % 1.0;
                model.animations[0]
                    .apply(&model, &mut file, "s", Affine3A::IDENTITY, t)
                    .unwrap();
            })
        });
        // The pose alone, for the split of `update`.
        let mut pose = Pose::rest(&model);
        group.bench_function(BenchmarkId::new("sample", n), |b| {
            b.iter(|| {
                t = (t + 1.0 / 60.0) % 1.0;
                model.animations[0].sample(t, &mut pose);
            })
        });
    }
    group.finish();
}

criterion_group!(benches, joints);
criterion_main!(benches);
