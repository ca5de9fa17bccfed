//! CPU cost of turning the display file into GPU instance data: N sprites
//! from one image in 100-sprite segments, encoded as a frame would be.

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use zoetrope::glam::{UVec2, Vec2};
use zoetrope::{Camera2d, DisplayFile, Gpu, Primitive, Renderer, Sprite};

const SIZE: UVec2 = UVec2::new(1280, 720);

fn encode(c: &mut Criterion) {
    let gpu = Gpu::headless().expect("a graphics adapter (install mesa-vulkan-drivers)");
    let mut renderer = Renderer::new(&gpu, zoetrope::render::OFFSCREEN_FORMAT);
    let image = renderer
        .add_image(&[255; 32 * 32 * 4], UVec2::splat(32))
        .unwrap();
    let camera = Camera2d::new(SIZE.x as f32, SIZE.y as f32);
    let mut group = c.benchmark_group("encode");
    group.sample_size(20);
    for n in [1_000usize, 10_000, 100_000] {
        let mut file = DisplayFile::new();
        for s in 0..n / 100 {
            file.create(&format!("s{s}")).unwrap();
            file.extend((0..100).map(|i| {
                let k = s * 100 + i;
                let pos = Vec2::new((k % 1248) as f32, (k / 1248 % 688) as f32);
                Primitive::Sprite(Sprite::new(image, pos, Vec2::splat(32.0)))
            }))
            .unwrap();
            file.close().unwrap();
        }
        group.throughput(Throughput::Elements(n as u64));
        group.bench_function(BenchmarkId::new("encode", n), |b| {
            b.iter(|| renderer.encode(&file).sprites.len())
        });
        // The same, then occlusion culling for a 1280x720 target, as a
        // frame is drawn (these rows overlap: most sprites are hidden).
        group.bench_function(BenchmarkId::new("encode+cull", n), |b| {
            b.iter(|| renderer.encode_for(&file, &camera, SIZE).sprites.len())
        });
    }
    group.finish();
}

criterion_group!(benches, encode);
criterion_main!(benches);
