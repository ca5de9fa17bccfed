//! Raster operations against references computed another way: block
//! transfers pixel by pixel, rotation against a brute-force supersampled
//! integral, coverage sums against areas.

use proptest::prelude::*;
use zoetrope::glam::{DVec2, IVec2, UVec2};
use zoetrope::image::{Rgba, RgbaImage};
use zoetrope::raster::{self, RasterOp, Rect};

fn noise(w: u32, h: u32, seed: u32) -> RgbaImage {
    let mut state = seed.wrapping_mul(2_654_435_761).max(1);
    RgbaImage::from_fn(w, h, |_, _| {
        let mut byte = || {
            state ^= state << 13;
            state ^= state >> 17;
            state ^= state << 5;
            (state >> 24) as u8
        };
        Rgba([byte(), byte(), byte(), byte()])
    })
}

/// The same transfer done the obvious way: every source pixel of the
/// rectangle, if it lands inside both images, combined into its place.
fn blit_by_hand(dst: &mut RgbaImage, to: IVec2, src: &RgbaImage, from: Rect, op: RasterOp) {
    for j in 0..from.size.y as i64 {
        for i in 0..from.size.x as i64 {
            let (sx, sy) = (from.origin.x as i64 + i, from.origin.y as i64 + j);
            let (dx, dy) = (to.x as i64 + i, to.y as i64 + j);
            let inside = |x: i64, y: i64, img: &RgbaImage| {
                x >= 0 && y >= 0 && x < img.width() as i64 && y < img.height() as i64
            };
            if !inside(sx, sy, src) || !inside(dx, dy, dst) {
                continue;
            }
            let s = *src.get_pixel(sx as u32, sy as u32);
            let d = dst.get_pixel_mut(dx as u32, dy as u32);
            let both = |f: fn(u8, u8) -> u8| Rgba(std::array::from_fn(|c| f(d.0[c], s.0[c])));
            *d = match op {
                RasterOp::Copy => s,
                RasterOp::And => both(|a, b| a & b),
                RasterOp::Or => both(|a, b| a | b),
                RasterOp::Xor => both(|a, b| a ^ b),
                RasterOp::Keyed(k) if s == k => *d,
                RasterOp::Keyed(_) => s,
            };
        }
    }
}

fn op_strategy() -> impl Strategy<Value = RasterOp> {
    prop_oneof![
        Just(RasterOp::Copy),
        Just(RasterOp::And),
        Just(RasterOp::Or),
        Just(RasterOp::Xor),
        any::<[u8; 4]>().prop_map(|k| RasterOp::Keyed(Rgba(k))),
    ]
}

proptest! {
    /// Any rectangle, anywhere (off either image, larger than both),
    /// any mode: the same pixels as doing it by hand.
    #[test]
    fn blit_clips_and_combines_like_by_hand(
        sw in 1u32..20, sh in 1u32..20, dw in 1u32..20, dh in 1u32..20,
        fx in -25i32..25, fy in -25i32..25, fw in 0u32..30, fh in 0u32..30,
        tx in -25i32..25, ty in -25i32..25, seed in any::<u32>(), op in op_strategy(),
    ) {
        let src = noise(sw, sh, seed);
        let mut dst = noise(dw, dh, seed ^ 0xA5A5);
        let mut want = dst.clone();
        let from = Rect::new(fx, fy, fw, fh);
        let written = raster::blit(&mut dst, IVec2::new(tx, ty), &src, from, op);
        blit_by_hand(&mut want, IVec2::new(tx, ty), &src, from, op);
        prop_assert_eq!(&dst, &want);
        // What it says it wrote lies inside the destination.
        prop_assert!(written.is_empty() || (written.origin.x >= 0 && written.origin.y >= 0
            && written.origin.x as u32 + written.size.x <= dw
            && written.origin.y as u32 + written.size.y <= dh));
    }
}

/// XOR twice restores the picture exactly; a keyed copy leaves the key
/// colour's pixels alone.
#[test]
fn xor_twice_restores_and_keys_are_holes() {
    let picture = noise(40, 30, 7);
    let cursor = noise(12, 9, 8);
    let mut work = picture.clone();
    let at = IVec2::new(33, -3);
    raster::blit(&mut work, at, &cursor, Rect::of(&cursor), RasterOp::Xor);
    assert_ne!(work, picture);
    raster::blit(&mut work, at, &cursor, Rect::of(&cursor), RasterOp::Xor);
    assert_eq!(work, picture);

    let key = Rgba([255, 0, 255, 255]);
    let mut sprite = RgbaImage::from_pixel(4, 4, key);
    sprite.put_pixel(1, 2, Rgba([10, 20, 30, 255]));
    let mut work = picture.clone();
    let r = raster::blit(
        &mut work,
        IVec2::new(5, 6),
        &sprite,
        Rect::of(&sprite),
        RasterOp::Keyed(key),
    );
    assert_eq!(r, Rect::new(5, 6, 4, 4));
    for (x, y, p) in work.enumerate_pixels() {
        let want = if (x, y) == (6, 8) {
            Rgba([10, 20, 30, 255])
        } else {
            *picture.get_pixel(x, y)
        };
        assert_eq!(*p, want, "pixel {x},{y}");
    }
}

/// A quarter turn moves whole pixels: four of them give the block back,
/// and one is the block read column by column.
#[test]
fn quarter_turns_are_lossless() {
    // Alpha 255 so straight colour survives the premultiplied sums.
    let mut block = noise(13, 6, 3);
    block.pixels_mut().for_each(|p| p[3] = 255);
    let once = raster::rotate(&block, Rect::of(&block), std::f32::consts::FRAC_PI_2);
    assert_eq!(once.image.dimensions(), (6, 13));
    // +x turns towards +y: source (x, y) lands on (h - 1 - y, x).
    for (x, y, p) in block.enumerate_pixels() {
        assert_eq!(once.image.get_pixel(5 - y, x), p, "source pixel {x},{y}");
    }
    // The centre stays put: the 6x13 image's centre is the block's.
    assert_eq!(
        once.origin + zoetrope::glam::Vec2::new(3.0, 6.5),
        zoetrope::glam::Vec2::new(6.5, 3.0)
    );
    let mut turned = block.clone();
    for _ in 0..4 {
        turned = raster::rotate(&turned, Rect::of(&turned), std::f32::consts::FRAC_PI_2).image;
    }
    assert_eq!(turned, block);
    // A half turn, given as -pi, too.
    let half = raster::rotate(&block, Rect::of(&block), -std::f32::consts::PI);
    assert_eq!(half.image.get_pixel(12, 5), block.get_pixel(0, 0));
}

/// An opaque block turned by any angle covers exactly its own area, and
/// its colour is conserved: the area sums lose nothing.
#[test]
fn coverage_sums_are_exact() {
    for (w, h, angle) in [
        (256, 256, 0.3f32),
        (37, 23, 1.0),
        (5, 90, -2.2),
        (64, 64, std::f32::consts::FRAC_PI_4),
    ] {
        let mut block = noise(w, h, w ^ h);
        block.pixels_mut().for_each(|p| p[3] = 255);
        let (area, _) = raster::rotate_area(&block, Rect::of(&block), angle);
        let want = f64::from(w * h);
        let got = area.coverage();
        assert!(
            (got - want).abs() <= 1e-4 * want,
            "{w}x{h} by {angle}: alpha {got}, area {want}"
        );
        let red: f64 = block.pixels().map(|p| f64::from(p[0]) / 255.0).sum();
        let red_out: f64 = area.pixels.iter().map(|p| f64::from(p[0])).sum();
        assert!(
            (red - red_out).abs() <= 1e-4 * red,
            "{w}x{h}: red {red_out}, want {red}"
        );
    }
}

/// Every destination pixel against a brute-force integral: a 64x64 grid
/// of samples over the pixel, each looked up in the source through the
/// inverse rotation. A straight edge through a pixel moves a grid
/// estimate by at most one sample a column (64 of 4,096), and a pixel
/// holds at most a few edges, so 4/64 bounds the difference.
#[test]
fn rotation_matches_a_supersampled_integral() {
    let block = noise(9, 7, 11);
    let angle = 0.41f32;
    let (area, origin) = raster::rotate_area(&block, Rect::of(&block), angle);
    let (c, s) = (f64::from(angle).cos(), f64::from(angle).sin());
    let centre = DVec2::new(4.5, 3.5);
    let n = 64;
    let mut worst = 0.0f64;
    for y in 0..area.size.y {
        for x in 0..area.size.x {
            let mut sum = [0.0f64; 4];
            for sy in 0..n {
                for sx in 0..n {
                    // The sample in source-block coordinates, then turned back.
                    let p = DVec2::new(
                        f64::from(origin.x) + f64::from(x) + (f64::from(sx) + 0.5) / f64::from(n),
                        f64::from(origin.y) + f64::from(y) + (f64::from(sy) + 0.5) / f64::from(n),
                    ) - centre;
                    let q = DVec2::new(p.x * c + p.y * s, -p.x * s + p.y * c) + centre;
                    let (i, j) = (q.x.floor(), q.y.floor());
                    if i < 0.0 || j < 0.0 || i >= 9.0 || j >= 7.0 {
                        continue;
                    }
                    let px = block.get_pixel(i as u32, j as u32);
                    let a = f64::from(px[3]) / 255.0;
                    for k in 0..3 {
                        sum[k] += f64::from(px[k]) / 255.0 * a;
                    }
                    sum[3] += a;
                }
            }
            let got = area.pixels[(y * area.size.x + x) as usize];
            for k in 0..4 {
                let want = sum[k] / f64::from(n * n);
                worst = worst.max((f64::from(got[k]) - want).abs());
            }
        }
    }
    assert!(worst <= 4.0 / 64.0, "largest difference {worst}");
}

/// Halving by area: each pixel the premultiplied mean of its 2x2 block;
/// a third of a size: fractional pixels weighted, the total kept.
#[test]
fn scaling_by_area() {
    let mut img = RgbaImage::new(4, 2);
    img.put_pixel(0, 0, Rgba([255, 0, 0, 255]));
    img.put_pixel(1, 1, Rgba([0, 0, 255, 255]));
    // A transparent pixel lends no colour: (0, 1) is clear red.
    img.put_pixel(1, 0, Rgba([255, 255, 255, 255]));
    img.put_pixel(0, 1, Rgba([255, 0, 0, 0]));
    let half = raster::scale(&img, Rect::of(&img), UVec2::new(2, 1));
    // Three opaque pixels of four: alpha 191, colour their mean.
    assert_eq!(half.get_pixel(0, 0), &Rgba([170, 85, 170, 191]));
    assert_eq!(half.get_pixel(1, 0), &Rgba([0, 0, 0, 0]));

    let mut block = noise(30, 21, 5);
    block.pixels_mut().for_each(|p| p[3] = 255);
    let small = raster::scale_area(&block, Rect::of(&block), UVec2::new(7, 4));
    // Every destination pixel is a mean over its share of the source.
    let total = small.coverage() * (30.0 / 7.0) * (21.0 / 4.0);
    assert!((total - 630.0).abs() < 1e-6, "{total}");
}

#[path = "support/mod.rs"]
mod support;

/// A segment shows a raster-turned block: the block redrawn by the CPU,
/// handed to the renderer, drawn as a sprite. Rewriting the image turns
/// it on screen with no other change.
#[test]
fn a_segment_shows_a_raster_turned_block() {
    use zoetrope::glam::Vec2;
    use zoetrope::{Color, ImageId, Primitive, Sprite};
    let mut block = RgbaImage::from_pixel(24, 8, Rgba([230, 200, 40, 255]));
    for x in 0..24 {
        block.put_pixel(x, 0, Rgba([200, 40, 40, 255]));
    }
    // The block's diagonal, so every angle fits.
    let side = 26;
    let frame = |angle: f32| raster::rotate_in(&block, Rect::of(&block), angle, UVec2::splat(side));
    let mut s = support::Scene::new(Color::rgb(20, 30, 60));
    let first = frame(0.0);
    let id = s
        .renderer
        .add_image(first.as_raw(), UVec2::splat(side))
        .unwrap();
    s.segment(
        "turning",
        vec![Primitive::Sprite(Sprite::new(
            id,
            Vec2::new(35.0, 19.0),
            Vec2::splat(side as f32),
        ))],
    );
    let size = UVec2::new(support::W, support::H);
    let flat = s.render(size);
    s.renderer.set_image(id, frame(0.6).as_raw()).unwrap();
    let turned = s.render(size);
    support::check("raster_block_flat", &flat);
    support::check("raster_block_turned", &turned);
    // A wrong size or an unknown image is an error, and nothing changes.
    assert!(s.renderer.set_image(id, &[0; 16]).is_err());
    assert!(s.renderer.set_image(ImageId(999), first.as_raw()).is_err());
    assert_eq!(s.render(size), turned);
}
