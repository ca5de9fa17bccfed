//! Raster operations on a 256x256 block, per destination pixel:
//!
//! - `rotate/area`: `raster::rotate_area` by 0.3 rad (exact area
//!   coverage, every source pixel's square clipped to the destination
//!   pixels it overlaps);
//! - `rotate/nearest`: the cheapest rotation there is, one inverse-mapped
//!   sample a destination pixel (aliased), as the floor to compare with;
//! - `rotate/supersampled_4x4`: 16 inverse-mapped samples a pixel, the
//!   usual way to anti-alias, and only an estimate;
//! - `blit/xor`: a 256x256 XOR transfer, per pixel.

use std::hint::black_box;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use zoetrope::glam::{IVec2, UVec2};
use zoetrope::image::{Rgba, RgbaImage};
use zoetrope::raster::{self, RasterOp, Rect};

const SIDE: u32 = 256;
const ANGLE: f32 = 0.3;

fn block() -> RgbaImage {
    RgbaImage::from_fn(SIDE, SIDE, |x, y| {
        Rgba([(x ^ y) as u8, x as u8, y as u8, 255])
    })
}

/// Inverse-mapped rotation with `n` x `n` samples a pixel, into the same
/// destination size as the area rotation.
fn sampled(src: &RgbaImage, size: UVec2, n: u32) -> RgbaImage {
    let (c, s) = (ANGLE.cos(), ANGLE.sin());
    let (cx, cy) = (src.width() as f32 / 2.0, src.height() as f32 / 2.0);
    let (ox, oy) = (size.x as f32 / 2.0, size.y as f32 / 2.0);
    RgbaImage::from_fn(size.x, size.y, |x, y| {
        let mut sum = [0u32; 4];
        for sy in 0..n {
            for sx in 0..n {
                let px = x as f32 + (sx as f32 + 0.5) / n as f32 - ox;
                let py = y as f32 + (sy as f32 + 0.5) / n as f32 - oy;
                let (qx, qy) = (px * c + py * s + cx, -px * s + py * c + cy);
                if qx >= 0.0 && qy >= 0.0 && qx < src.width() as f32 && qy < src.height() as f32 {
                    let p = src.get_pixel(qx as u32, qy as u32);
                    for k in 0..4 {
                        sum[k] += u32::from(p[k]);
                    }
                }
            }
        }
        Rgba(sum.map(|v| (v / (n * n)) as u8))
    })
}

fn rotate(c: &mut Criterion) {
    let src = block();
    let (area, _) = raster::rotate_area(&src, Rect::of(&src), ANGLE);
    let size = area.size;
    eprintln!("rotate: 256x256 by {ANGLE} rad into {}x{}", size.x, size.y);
    let mut group = c.benchmark_group("rotate");
    group.throughput(Throughput::Elements(u64::from(size.x * size.y)));
    group.bench_function("area", |b| {
        b.iter(|| {
            raster::rotate_area(black_box(&src), Rect::of(&src), ANGLE)
                .0
                .size
        })
    });
    group.bench_function("nearest", |b| b.iter(|| sampled(black_box(&src), size, 1)));
    group.bench_function("supersampled_4x4", |b| {
        b.iter(|| sampled(black_box(&src), size, 4))
    });
    group.finish();

    let mut group = c.benchmark_group("blit");
    group.throughput(Throughput::Elements(u64::from(SIDE * SIDE)));
    let mut dst = block();
    group.bench_function("xor", |b| {
        b.iter(|| {
            raster::blit(
                &mut dst,
                IVec2::ZERO,
                black_box(&src),
                Rect::of(&src),
                RasterOp::Xor,
            )
        })
    });
    group.finish();
}

criterion_group!(benches, rotate);
criterion_main!(benches);
