//! Display-file operations on files of 1k, 100k and 1M primitives, held in
//! segments of 10 sprites. The touched segment always has 10 primitives, so
//! flat times across sizes mean the cost does not grow with the file.

use std::hint::black_box;
use std::time::{Duration, Instant};

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use zoetrope::glam::{Affine3A, Vec2, Vec3};
use zoetrope::{DisplayFile, ImageId, Primitive, SegmentId, Sprite};

const SEGMENT: usize = 10;
const SIZES: [usize; 3] = [1_000, 100_000, 1_000_000];

fn sprite(i: usize) -> Primitive {
    let pos = Vec2::new((i % 1000) as f32 * 4.0, (i / 1000) as f32 * 4.0);
    Primitive::Sprite(Sprite::new(ImageId(0), pos, Vec2::splat(3.0)))
}

fn fill(file: &mut DisplayFile, name: &str, first: usize) {
    file.create(name).unwrap();
    file.extend((first..first + SEGMENT).map(sprite)).unwrap();
    file.close().unwrap();
}

fn file_of(primitives: usize) -> (DisplayFile, Vec<String>) {
    let names: Vec<String> = (0..primitives / SEGMENT).map(|i| format!("s{i}")).collect();
    let mut file = DisplayFile::new();
    for (i, name) in names.iter().enumerate() {
        fill(&mut file, name, i * SEGMENT);
    }
    (file, names)
}

fn segment_ops(c: &mut Criterion) {
    let mut group = c.benchmark_group("segment");
    group
        .sample_size(20)
        .measurement_time(Duration::from_secs(2));
    for &n in &SIZES {
        let (mut file, names) = file_of(n);
        let extra: Vec<String> = (0..1024).map(|i| format!("new{i}")).collect();

        group.bench_function(BenchmarkId::new("create_close", n), |b| {
            b.iter_custom(|iters| {
                let mut total = Duration::ZERO;
                for i in 0..iters as usize {
                    let name = &extra[i % extra.len()];
                    let t = Instant::now();
                    fill(&mut file, name, i);
                    total += t.elapsed();
                    file.delete(name).unwrap();
                }
                total
            })
        });

        group.bench_function(BenchmarkId::new("delete", n), |b| {
            b.iter_custom(|iters| {
                let mut total = Duration::ZERO;
                for i in 0..iters as usize {
                    let name = &extra[i % extra.len()];
                    fill(&mut file, name, i);
                    let t = Instant::now();
                    file.delete(name).unwrap();
                    total += t.elapsed();
                }
                total
            })
        });

        let mut k = 0;
        group.bench_function(BenchmarkId::new("replace", n), |b| {
            b.iter(|| {
                k = (k + 7919) % names.len();
                file.begin_replace(&names[k]).unwrap();
                file.extend((k * SEGMENT..(k + 1) * SEGMENT).map(sprite))
                    .unwrap();
                file.close().unwrap();
            })
        });

        // The same through `replace_with`, which builds no temporary.
        group.bench_function(BenchmarkId::new("replace_with", n), |b| {
            b.iter(|| {
                k = (k + 7919) % names.len();
                file.replace_with(&names[k], (k * SEGMENT..(k + 1) * SEGMENT).map(sprite))
                    .unwrap();
            })
        });

        let mut p = 0usize;
        group.bench_function(BenchmarkId::new("pick", n), |b| {
            b.iter(|| {
                p = (p + 104_729) % n;
                let at = Vec2::new((p % 1000) as f32 * 4.0 + 1.5, (p / 1000) as f32 * 4.0 + 1.5);
                black_box(file.pick(at));
            })
        });

        // A random segment nudged (it stays in its fat box most times,
        // and leaves it now and then), by name and by handle; and empty
        // segments, which the spatial index does not hold, by handle:
        // the difference is the index's upkeep.
        let ids: Vec<SegmentId> = names.iter().map(|n| file.id(n).unwrap()).collect();
        let nudge = |i: usize| Affine3A::from_translation(Vec3::new((i % 5) as f32, 0.0, 0.0));
        let mut m = 0usize;
        group.bench_function(BenchmarkId::new("move_by_name", n), |b| {
            b.iter(|| {
                m = (m + 7919) % names.len();
                file.set_transform(&names[m], nudge(m)).unwrap();
            })
        });
        group.bench_function(BenchmarkId::new("move_by_handle", n), |b| {
            b.iter(|| {
                m = (m + 7919) % ids.len();
                file.set_transform(ids[m], nudge(m)).unwrap();
            })
        });
        // Far: each move leaves the fat box (a jump of up to 4,000 units,
        // different each time the segment's turn comes), so the leaf is
        // taken out of the tree and put back: the index's worst case.
        let mut jumps = vec![0usize; ids.len()];
        group.bench_function(BenchmarkId::new("move_far_by_handle", n), |b| {
            b.iter(|| {
                m = (m + 7919) % ids.len();
                jumps[m] += 1;
                let x = ((jumps[m] * 1237 + m * 131) % 4000) as f32;
                file.set_transform(ids[m], Affine3A::from_translation(Vec3::new(x, 0.0, 0.0)))
                    .unwrap();
            })
        });
        // Steady: each segment walks 3 units further each time its turn
        // comes, as actors and bullets do.
        let mut walked = vec![0u32; ids.len()];
        group.bench_function(BenchmarkId::new("move_steady_by_handle", n), |b| {
            b.iter(|| {
                m = (m + 7919) % ids.len();
                walked[m] += 1;
                let x = (walked[m] * 3 % 4000) as f32;
                file.set_transform(ids[m], Affine3A::from_translation(Vec3::new(x, 0.0, 0.0)))
                    .unwrap();
            })
        });
        let mut empty = DisplayFile::new();
        let empties: Vec<SegmentId> = names
            .iter()
            .map(|n| {
                let id = empty.create(n).unwrap();
                empty.close().unwrap();
                id
            })
            .collect();
        group.bench_function(BenchmarkId::new("move_unindexed_by_handle", n), |b| {
            b.iter(|| {
                m = (m + 7919) % empties.len();
                empty.set_transform(empties[m], nudge(m)).unwrap();
            })
        });
    }
    group.finish();
}

criterion_group!(benches, segment_ops);
criterion_main!(benches);
