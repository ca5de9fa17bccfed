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

mod skeleton;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use skeleton::skeleton;
use zoetrope::DisplayFile;
use zoetrope::glam::Affine3A;
use zoetrope::model::{Animator, BlendSpace, Model, ModelMeshes, Play, Pose};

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
