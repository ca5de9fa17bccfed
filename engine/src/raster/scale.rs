//! Scaling a block by area: each destination pixel is the mean of the
//! source over the rectangle it covers, partial pixels weighted by the
//! part covered.

use glam::UVec2;
use image::RgbaImage;

use super::Rect;
use super::area::{AreaImage, premultiplied};

/// Scales the block `from` of `src` (clipped to `src`) to `to` pixels,
/// each the area-weighted mean (in premultiplied colour, so transparent
/// pixels lend no colour) of the source under it.
pub fn scale(src: &RgbaImage, from: Rect, to: UVec2) -> RgbaImage {
    scale_area(src, from, to).to_rgba()
}

/// As [`scale`], keeping the means unrounded.
pub fn scale_area(src: &RgbaImage, from: Rect, to: UVec2) -> AreaImage {
    let (from, _) = from.clip_to(src.width(), src.height());
    let mut out = AreaImage::new(to);
    if from.is_empty() || to.x == 0 || to.y == 0 {
        return out;
    }
    // Separable: a destination pixel's overlap with a source pixel is
    // the product of their overlaps along x and along y.
    let xs = weights(from.size.x, to.x);
    let ys = weights(from.size.y, to.y);
    for (y, row) in ys.iter().enumerate() {
        for (x, column) in xs.iter().enumerate() {
            let mut sum = [0.0f64; 4];
            for &(j, wy) in row {
                for &(i, wx) in column {
                    let px = src.get_pixel(from.origin.x as u32 + i, from.origin.y as u32 + j);
                    for (s, c) in sum.iter_mut().zip(premultiplied(px)) {
                        *s += c * wx * wy;
                    }
                }
            }
            out.pixels[y * to.x as usize + x] = sum.map(|v| v as f32);
        }
    }
    out
}

/// For each of `to` destination pixels along an axis of `from` source
/// pixels, the source pixels it overlaps and the fraction of it each
/// covers (they sum to 1).
fn weights(from: u32, to: u32) -> Vec<Vec<(u32, f64)>> {
    let step = f64::from(from) / f64::from(to);
    (0..to)
        .map(|d| {
            let (lo, hi) = (f64::from(d) * step, f64::from(d + 1) * step);
            let first = lo.floor() as u32;
            let last = (hi.ceil() as u32).min(from);
            (first..last)
                .filter_map(|s| {
                    let overlap = hi.min(f64::from(s + 1)) - lo.max(f64::from(s));
                    (overlap > 0.0).then_some((s, overlap / step))
                })
                .collect()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Three source pixels onto two: each destination takes one and a
    /// half, the middle one shared.
    #[test]
    fn fractional_weights() {
        let w = weights(3, 2);
        assert_eq!(w[0], vec![(0, 2.0 / 3.0), (1, 1.0 / 3.0)]);
        assert_eq!(w[1], vec![(1, 1.0 / 3.0), (2, 2.0 / 3.0)]);
        // Enlarging: two destination pixels a source pixel.
        assert_eq!(weights(1, 2), vec![vec![(0, 1.0)], vec![(0, 1.0)]]);
    }
}
