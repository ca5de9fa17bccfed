//! Which pixels of the target are already hidden behind opaque sprites:
//! one bit a pixel, filled nearest-first while culling.
//!
//! On a fill-bound rasterizer (software, or a small GPU) a sprite that
//! nearer opaque sprites cover entirely costs its whole area for nothing;
//! skipping it leaves the picture unchanged. Only fully hidden sprites are
//! dropped, so the test is exact, not a heuristic.

use glam::{UVec2, Vec2};

/// A rectangle of whole pixels, `min` inclusive, `max` exclusive.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PixelRect {
    pub min: UVec2,
    pub max: UVec2,
}

impl PixelRect {
    pub fn is_empty(&self) -> bool {
        self.min.x >= self.max.x || self.min.y >= self.max.y
    }

    /// Every pixel a shape with these float bounds may touch, clipped to
    /// `clip`.
    pub fn touched(lo: Vec2, hi: Vec2, clip: PixelRect) -> PixelRect {
        PixelRect {
            min: to_pixel(lo.floor()).max(clip.min),
            max: to_pixel(hi.ceil()).min(clip.max),
        }
    }

    /// The pixels whose centres lie inside these float bounds by a margin
    /// (so a rounding difference with the GPU never claims a pixel the
    /// shape does not cover), clipped to `clip`.
    pub fn inside(lo: Vec2, hi: Vec2, clip: PixelRect) -> PixelRect {
        const MARGIN: f32 = 1.0 / 64.0;
        PixelRect {
            min: to_pixel((lo + (MARGIN - 0.5)).ceil()).max(clip.min),
            max: to_pixel((hi - (MARGIN + 0.5)).floor() + 1.0).min(clip.max),
        }
    }
}

/// A float pixel coordinate as a whole pixel, negatives and NaN at 0.
fn to_pixel(v: Vec2) -> UVec2 {
    // `as` saturates: NaN → 0, beyond u32 → u32::MAX.
    UVec2::new(v.x.max(0.0) as u32, v.y.max(0.0) as u32)
}

/// One bit per pixel: set where a nearer opaque sprite covers it.
#[derive(Clone, Debug, Default)]
pub struct OcclusionMask {
    words_per_row: usize,
    size: UVec2,
    bits: Vec<u64>,
}

impl OcclusionMask {
    /// Clears the mask for a `size` target.
    pub fn reset(&mut self, size: UVec2) {
        self.size = size;
        self.words_per_row = (size.x as usize).div_ceil(64);
        self.bits.clear();
        self.bits.resize(self.words_per_row * size.y as usize, 0);
    }

    /// The whole target.
    pub fn bounds(&self) -> PixelRect {
        PixelRect {
            min: UVec2::ZERO,
            max: self.size,
        }
    }

    /// True when every pixel of `r` is covered (an empty `r` is).
    pub fn covered(&self, r: PixelRect) -> bool {
        if r.is_empty() {
            return true;
        }
        let span = Span::new(r.min.x, r.max.x);
        self.rows(r).all(|row| span.all_set(row))
    }

    /// Marks every pixel of `r` covered.
    pub fn cover(&mut self, r: PixelRect) {
        if r.is_empty() {
            return;
        }
        let span = Span::new(r.min.x, r.max.x);
        let (wpr, y0, y1) = (self.words_per_row, r.min.y as usize, r.max.y as usize);
        for row in self.bits[y0 * wpr..y1 * wpr].chunks_exact_mut(wpr) {
            span.set(row);
        }
    }

    fn rows(&self, r: PixelRect) -> std::slice::ChunksExact<'_, u64> {
        let (wpr, y0, y1) = (self.words_per_row, r.min.y as usize, r.max.y as usize);
        self.bits[y0 * wpr..y1 * wpr].chunks_exact(wpr)
    }
}

/// Pixels `x0..x1` of a row as words: the first and last word's masks,
/// whole words between. Worked out once a sprite, used on every row.
struct Span {
    first: usize,
    last: usize,
    first_mask: u64,
    last_mask: u64,
}

impl Span {
    fn new(x0: u32, x1: u32) -> Span {
        let (first, last) = ((x0 / 64) as usize, ((x1 - 1) / 64) as usize);
        let first_mask = u64::MAX << (x0 % 64);
        let last_mask = u64::MAX >> (63 - (x1 - 1) % 64);
        if first == last {
            let m = first_mask & last_mask;
            return Span {
                first,
                last,
                first_mask: m,
                last_mask: m,
            };
        }
        Span {
            first,
            last,
            first_mask,
            last_mask,
        }
    }

    /// The whole words between the first and the last (none when they
    /// are one word, or neighbours).
    fn middle(&self) -> std::ops::Range<usize> {
        self.first + 1..self.last.max(self.first + 1)
    }

    fn all_set(&self, row: &[u64]) -> bool {
        row[self.first] & self.first_mask == self.first_mask
            && row[self.last] & self.last_mask == self.last_mask
            && row[self.middle()].iter().all(|&w| w == u64::MAX)
    }

    fn set(&self, row: &mut [u64]) {
        row[self.first] |= self.first_mask;
        row[self.last] |= self.last_mask;
        for w in &mut row[self.middle()] {
            *w = u64::MAX;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rect(x0: u32, y0: u32, x1: u32, y1: u32) -> PixelRect {
        PixelRect {
            min: UVec2::new(x0, y0),
            max: UVec2::new(x1, y1),
        }
    }

    #[test]
    fn covering_across_word_boundaries() {
        let mut m = OcclusionMask::default();
        m.reset(UVec2::new(200, 10));
        assert!(!m.covered(rect(60, 2, 70, 3)));
        m.cover(rect(60, 2, 130, 5));
        assert!(m.covered(rect(60, 2, 130, 5)));
        assert!(m.covered(rect(63, 3, 65, 4)));
        assert!(!m.covered(rect(59, 2, 70, 3)), "one pixel left of it");
        assert!(!m.covered(rect(60, 2, 131, 3)), "one pixel right of it");
        assert!(!m.covered(rect(60, 4, 70, 6)), "one row below it");
        assert!(m.covered(rect(5, 5, 5, 9)), "empty");
        m.reset(UVec2::new(200, 10));
        assert!(!m.covered(rect(60, 2, 130, 5)), "reset clears");
    }

    #[test]
    fn pixels_touched_and_inside() {
        let clip = rect(0, 0, 100, 100);
        // A quad from 10.0 to 20.0 covers the centres 10.5 ..= 19.5.
        let (lo, hi) = (Vec2::splat(10.0), Vec2::splat(20.0));
        assert_eq!(PixelRect::touched(lo, hi, clip), rect(10, 10, 20, 20));
        assert_eq!(PixelRect::inside(lo, hi, clip), rect(10, 10, 20, 20));
        // Off the pixel grid, "touched" grows and "inside" shrinks.
        let (lo, hi) = (Vec2::splat(10.6), Vec2::splat(19.4));
        assert_eq!(PixelRect::touched(lo, hi, clip), rect(10, 10, 20, 20));
        assert_eq!(PixelRect::inside(lo, hi, clip), rect(11, 11, 19, 19));
        // Clipped to the target; wholly outside is empty.
        let t = PixelRect::touched(Vec2::splat(-5.0), Vec2::splat(3.0), clip);
        assert_eq!(t, rect(0, 0, 3, 3));
        assert!(PixelRect::inside(Vec2::splat(200.0), Vec2::splat(300.0), clip).is_empty());
        assert!(PixelRect::inside(Vec2::NAN, Vec2::NAN, clip).is_empty());
    }
}
