//! Area sums: the pixels rotation and scaling accumulate into, and the
//! polygon clipping that measures how much of a source pixel falls in a
//! destination pixel.

use glam::{DVec2, UVec2};
use image::{Rgba, RgbaImage};

/// Pixels as area-weighted sums of premultiplied colour, each channel in
/// 0..=1: what [`rotate_area`](super::rotate_area) and
/// [`scale_area`](super::scale_area) compute before rounding to bytes, so
/// coverage can be checked exactly.
#[derive(Clone, Debug, PartialEq)]
pub struct AreaImage {
    /// Width and height in pixels.
    pub size: UVec2,
    /// Premultiplied RGBA, rows top to bottom.
    pub pixels: Vec<[f32; 4]>,
}

impl AreaImage {
    pub(super) fn new(size: UVec2) -> AreaImage {
        AreaImage {
            size,
            pixels: vec![[0.0; 4]; size.x as usize * size.y as usize],
        }
    }

    /// Total alpha: the area the image covers, in pixels.
    pub fn coverage(&self) -> f64 {
        self.pixels.iter().map(|p| f64::from(p[3])).sum()
    }

    /// As 8-bit straight-alpha RGBA, each channel rounded.
    pub fn to_rgba(&self) -> RgbaImage {
        let mut out = RgbaImage::new(self.size.x, self.size.y);
        for (o, p) in out.pixels_mut().zip(&self.pixels) {
            let a = p[3].clamp(0.0, 1.0);
            let straight = |c: f32| {
                if a > 0.0 {
                    (c / a).clamp(0.0, 1.0)
                } else {
                    0.0
                }
            };
            let byte = |v: f32| (v * 255.0).round() as u8;
            *o = Rgba([
                byte(straight(p[0])),
                byte(straight(p[1])),
                byte(straight(p[2])),
                byte(a),
            ]);
        }
        out
    }
}

/// A source pixel's colour, premultiplied, 0..=1.
pub(super) fn premultiplied(p: &Rgba<u8>) -> [f64; 4] {
    let a = f64::from(p[3]) / 255.0;
    let c = |v: u8| f64::from(v) / 255.0 * a;
    [c(p[0]), c(p[1]), c(p[2]), a]
}

/// A convex polygon of at most 8 corners: a quadrilateral clipped by the
/// four sides of a square gains at most one corner a side.
#[derive(Clone, Copy, Debug)]
pub(super) struct Polygon {
    corners: [DVec2; 8],
    len: usize,
}

impl Polygon {
    pub(super) fn quad(c: [DVec2; 4]) -> Polygon {
        let mut corners = [DVec2::ZERO; 8];
        corners[..4].copy_from_slice(&c);
        Polygon { corners, len: 4 }
    }

    /// The part with coordinate `axis` (0 x, 1 y) between `lo` and `hi`.
    pub(super) fn slab(&self, axis: usize, lo: f64, hi: f64) -> Polygon {
        self.clip(axis, lo, true).clip(axis, hi, false)
    }

    /// Sutherland–Hodgman against one axis-aligned line: keeps the side
    /// where the coordinate is at least (`above`) or at most `bound`.
    fn clip(&self, axis: usize, bound: f64, above: bool) -> Polygon {
        let inside = |p: DVec2| {
            if above {
                p[axis] >= bound
            } else {
                p[axis] <= bound
            }
        };
        let mut out = Polygon {
            corners: [DVec2::ZERO; 8],
            len: 0,
        };
        let mut push = |p: DVec2| {
            if out.len < 8 {
                out.corners[out.len] = p;
                out.len += 1;
            }
        };
        for i in 0..self.len {
            let (a, b) = (self.corners[i], self.corners[(i + 1) % self.len]);
            let (ia, ib) = (inside(a), inside(b));
            if ia {
                push(a);
            }
            if ia != ib {
                let t = (bound - a[axis]) / (b[axis] - a[axis]);
                let mut p = a + (b - a) * t;
                // Exactly on the line, so the next clip sees it inside.
                p[axis] = bound;
                push(p);
            }
        }
        out
    }

    /// The extent along `axis`.
    pub(super) fn span(&self, axis: usize) -> (f64, f64) {
        self.corners[..self.len]
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                (lo.min(p[axis]), hi.max(p[axis]))
            })
    }

    /// The area (shoelace formula; 0 for fewer than three corners).
    pub(super) fn area(&self) -> f64 {
        if self.len < 3 {
            return 0.0;
        }
        let twice: f64 = (0..self.len)
            .map(|i| {
                let (a, b) = (self.corners[i], self.corners[(i + 1) % self.len]);
                a.perp_dot(b)
            })
            .sum();
        twice.abs() / 2.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A unit square turned 45 degrees about (0.5, 0.5) overlaps the
    /// square it was in by 2(√2 − 1) = 0.8284: the octagon left after
    /// cutting four corner triangles.
    #[test]
    fn diamond_in_its_square() {
        let c = DVec2::splat(0.5);
        let r = std::f64::consts::FRAC_1_SQRT_2;
        let d = [
            c + DVec2::new(0.0, -r),
            c + DVec2::new(r, 0.0),
            c + DVec2::new(0.0, r),
            c + DVec2::new(-r, 0.0),
        ];
        let p = Polygon::quad(d);
        assert!((p.area() - 1.0).abs() < 1e-12);
        let inside = p.slab(0, 0.0, 1.0).slab(1, 0.0, 1.0);
        assert!((inside.area() - 2.0 * (2f64.sqrt() - 1.0)).abs() < 1e-12);
        // The part right of x = 1: one corner triangle, (r - 0.5)².
        let right = p.slab(0, 1.0, 2.0);
        assert!((right.area() - (r - 0.5).powi(2)).abs() < 1e-12);
    }
}
