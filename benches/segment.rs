//! Display-file operations on files of 1k, 100k and 1M primitives, held in
//! segments of 10 sprites. The touched segment always has 10 primitives, so
//! flat times across sizes mean the cost does not grow with the file.

use std::hint::black_box;
use std::time::{Duration, Instant};

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use zoetrope::glam::Vec2;
use zoetrope::{DisplayFile, ImageId, Primitive, Sprite};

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

        let mut p = 0usize;
        group.bench_function(BenchmarkId::new("pick", n), |b| {
            b.iter(|| {
                p = (p + 104_729) % n;
                let at = Vec2::new((p % 1000) as f32 * 4.0 + 1.5, (p / 1000) as f32 * 4.0 + 1.5);
                black_box(file.pick(at));
            })
        });
    }
    group.finish();
}

criterion_group!(benches, segment_ops);
criterion_main!(benches);
