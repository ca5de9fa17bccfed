//! The opaque interior of an image: the largest rectangle of fully opaque
//! texels that every cel shares.
//!
//! A soft-edged sprite (a disc with an antialiased rim, a character with
//! a feathered outline) is blended as a whole, yet its middle hides what
//! is under it as surely as an opaque square does. Occlusion culling
//! marks that rectangle, so sprites buried under the interiors of nearer
//! translucent sprites are dropped too, and the picture stays the same.

use glam::UVec2;

/// A rectangle of a cel as fractions of its sides in 1/255ths: `[x0, y0,
/// x1, y1]`, rounded inwards so it never claims a texel that is not
/// opaque. `[0; 4]` (empty) when the image has no opaque texel in common.
pub(crate) type Interior = [u8; 4];

/// The interior of an image that is opaque throughout.
pub(crate) const WHOLE: Interior = [0, 0, 255, 255];

/// True when the interior covers nothing.
pub(crate) fn is_empty(i: Interior) -> bool {
    i[0] >= i[2] || i[1] >= i[3]
}

/// The largest rectangle of texels with alpha 255 in every cel of an RGBA
/// sheet of `size` cut into `cel_size` cels (the cels that fit whole).
pub(crate) fn of_rgba(rgba: &[u8], size: UVec2, cel_size: UVec2) -> Interior {
    let cel = cel_size.clamp(UVec2::ONE, size.max(UVec2::ONE));
    let (columns, rows) = ((size.x / cel.x).max(1), (size.y / cel.y).max(1));
    let (w, h) = (cel.x.min(size.x) as usize, cel.y.min(size.y) as usize);
    if w == 0 || h == 0 || rgba.len() < size.x as usize * size.y as usize * 4 {
        return [0; 4];
    }
    // Column heights of opaque runs ending at the current row, in texels:
    // the classic largest-rectangle-under-a-histogram sweep, one row of
    // the cel at a time, a texel counting only if it is opaque in all cels.
    let mut heights = vec![0usize; w];
    let mut stack: Vec<usize> = Vec::with_capacity(w + 1);
    let mut best = (0usize, [0usize; 4]);
    for y in 0..h {
        for (x, height) in heights.iter_mut().enumerate() {
            let opaque = (0..rows).all(|r| {
                (0..columns).all(|c| {
                    let (tx, ty) = (c as usize * w + x, r as usize * h + y);
                    rgba[(ty * size.x as usize + tx) * 4 + 3] == 255
                })
            });
            *height = if opaque { *height + 1 } else { 0 };
        }
        stack.clear();
        for x in 0..=w {
            let here = if x < w { heights[x] } else { 0 };
            while let Some(&top) = stack.last() {
                if heights[top] < here {
                    break;
                }
                stack.pop();
                let left = stack.last().map_or(0, |&l| l + 1);
                let area = heights[top] * (x - left);
                if area > best.0 {
                    best = (area, [left, y + 1 - heights[top], x, y + 1]);
                }
            }
            stack.push(x);
        }
    }
    if best.0 == 0 {
        return [0; 4];
    }
    let [x0, y0, x1, y1] = best.1;
    // Inwards: the low edge rounds up, the high edge down.
    let up = |t: usize, n: usize| (t * 255).div_ceil(n).min(255) as u8;
    let down = |t: usize, n: usize| (t * 255 / n) as u8;
    [up(x0, w), up(y0, h), down(x1, w), down(y1, h)]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An RGBA sheet of `size` whose alpha is `alpha(x, y)`.
    fn sheet(size: UVec2, alpha: impl Fn(u32, u32) -> u8) -> Vec<u8> {
        let mut rgba = Vec::new();
        for y in 0..size.y {
            for x in 0..size.x {
                rgba.extend([9, 9, 9, alpha(x, y)]);
            }
        }
        rgba
    }

    /// The interior of a soft disc is the biggest opaque rectangle inside
    /// it, and every texel it claims is opaque.
    #[test]
    fn disc_interior() {
        let size = UVec2::splat(32);
        let disc = |x: u32, y: u32| {
            let d = ((x as f32 + 0.5 - 16.0).powi(2) + (y as f32 + 0.5 - 16.0).powi(2)).sqrt();
            ((15.5 - d).clamp(0.0, 1.0) * 255.0) as u8
        };
        let rgba = sheet(size, disc);
        let i = of_rgba(&rgba, size, size);
        let texel = |f: u8| f as f32 / 255.0 * 32.0;
        let (x0, y0, x1, y1) = (texel(i[0]), texel(i[1]), texel(i[2]), texel(i[3]));
        // Opaque where d <= 14.5: the inscribed square is 20.5 on a side.
        assert!((x1 - x0) * (y1 - y0) >= 400.0, "{i:?}");
        for y in 0..32 {
            for x in 0..32 {
                let c = (x as f32 + 0.5, y as f32 + 0.5);
                if c.0 > x0 && c.0 < x1 && c.1 > y0 && c.1 < y1 {
                    assert_eq!(disc(x, y), 255, "texel ({x}, {y}) is claimed");
                }
            }
        }
    }

    /// Opaque throughout is whole; transparent throughout is empty; only
    /// what all cels share counts.
    #[test]
    fn whole_empty_and_shared_by_cels() {
        let size = UVec2::new(8, 4);
        assert_eq!(of_rgba(&sheet(size, |_, _| 255), size, size), WHOLE);
        assert!(is_empty(of_rgba(&sheet(size, |_, _| 0), size, size)));
        // Two 4x4 cels: the left opaque in its left half, the right in its
        // right half: nothing in common.
        let halves = sheet(size, |x, _| if !(2..6).contains(&x) { 255 } else { 0 });
        assert!(is_empty(of_rgba(&halves, size, UVec2::splat(4))));
        // Both opaque in columns 1..3: that strip, as fractions.
        let strip = sheet(size, |x, _| if x % 4 == 1 || x % 4 == 2 { 255 } else { 0 });
        assert_eq!(
            of_rgba(&strip, size, UVec2::splat(4)),
            [64, 0, 191, 255],
            "1/4 rounded up, 3/4 rounded down"
        );
    }

    /// The largest all-opaque rectangle by brute force: every rectangle
    /// of a `w` x `h` cel tried against `opaque(x, y)`.
    fn largest(w: usize, h: usize, opaque: impl Fn(usize, usize) -> bool) -> usize {
        let mut best = 0;
        for y0 in 0..h {
            for x0 in 0..w {
                for y1 in y0 + 1..=h {
                    for x1 in x0 + 1..=w {
                        if (y0..y1).all(|y| (x0..x1).all(|x| opaque(x, y))) {
                            best = best.max((x1 - x0) * (y1 - y0));
                        }
                    }
                }
            }
        }
        best
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(256))]
        /// Over random alpha masks and cel grids, the interior never
        /// claims a texel that is not opaque in every cel (a pixel centre
        /// it holds samples an opaque texel, so hiding what lies under it
        /// drops nothing visible), and it is as large as any rectangle of
        /// opaque texels (before rounding to 1/255ths).
        #[test]
        fn interior_is_opaque_and_largest(
            cel in (1u32..9, 1u32..9),
            grid in (1u32..3, 1u32..3),
            alphas in proptest::collection::vec(
                proptest::prop_oneof![3 => proptest::strategy::Just(255u8), 1 => 0u8..255],
                324,
            ),
        ) {
            let cel = UVec2::new(cel.0, cel.1);
            let size = cel * UVec2::new(grid.0, grid.1);
            let alpha = |x: u32, y: u32| alphas[(y * size.x + x) as usize];
            let rgba = sheet(size, alpha);
            let (w, h) = (cel.x as usize, cel.y as usize);
            let opaque = |x: usize, y: usize| {
                (0..grid.1).all(|r| (0..grid.0).all(|c| {
                    alpha(c * cel.x + x as u32, r * cel.y + y as u32) == 255
                }))
            };
            let i = of_rgba(&rgba, size, cel);
            let f = |v: u8, n: usize| v as f32 / 255.0 * n as f32;
            let (x0, y0, x1, y1) = (f(i[0], w), f(i[1], h), f(i[2], w), f(i[3], h));
            for y in 0..h {
                for x in 0..w {
                    // Any point of the texel strictly inside the interior.
                    let overlaps = (x as f32) < x1 && (x as f32 + 1.0) > x0
                        && (y as f32) < y1 && (y as f32 + 1.0) > y0;
                    proptest::prop_assert!(
                        !overlaps || opaque(x, y),
                        "texel ({}, {}) claimed by {:?}", x, y, i
                    );
                }
            }
            // Rounding inwards loses less than a 255th of each side.
            let area = (x1 - x0).max(0.0) * (y1 - y0).max(0.0);
            let best = largest(w, h, opaque) as f32;
            let slack = 2.0 * (w + h) as f32 / 255.0 * (w.max(h) as f32);
            proptest::prop_assert!(
                area <= best + 1e-4 && area >= best - slack,
                "interior {:?} (area {}) against the largest {}", i, area, best
            );
        }
    }
}
