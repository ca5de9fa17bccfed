//! Rotating a block of pixels by any angle, each destination pixel the
//! area-weighted sum of the rotated source pixels over it.

use glam::{DVec2, UVec2, Vec2};
use image::RgbaImage;

use super::Rect;
use super::area::{AreaImage, Polygon, premultiplied};

/// A block turned by [`rotate`]: its pixels, and where the image's
/// top-left lies relative to the source block's top-left (the block
/// turns about its centre, so drawing the image there keeps the centre
/// in place).
#[derive(Clone, Debug, PartialEq)]
pub struct Rotated {
    /// The turned block, just large enough to hold it.
    pub image: RgbaImage,
    /// The image's top-left in the source block's pixel coordinates.
    pub origin: Vec2,
}

/// Turns the block `from` of `src` (clipped to `src`) by `angle` radians
/// about its centre, in the sense of a segment's rotation (+x towards
/// +y); a non-finite angle counts as 0. The result is just large enough
/// for the turned block. Quarter turns are exact: no pixel blurs.
pub fn rotate(src: &RgbaImage, from: Rect, angle: f32) -> Rotated {
    let (area, origin) = rotate_area(src, from, angle);
    Rotated {
        image: area.to_rgba(),
        origin,
    }
}

/// As [`rotate`], keeping the area sums (premultiplied, unrounded), with
/// the result's top-left in the source block's coordinates.
pub fn rotate_area(src: &RgbaImage, from: Rect, angle: f32) -> (AreaImage, Vec2) {
    let (from, _) = from.clip_to(src.width(), src.height());
    let turn = Turn::new(angle);
    let half = from.size.as_dvec2() / 2.0;
    // The turned block's bounds about its centre.
    let corners = [
        DVec2::new(-half.x, -half.y),
        DVec2::new(half.x, -half.y),
        DVec2::new(half.x, half.y),
        DVec2::new(-half.x, half.y),
    ]
    .map(|c| turn.apply(c));
    let lo = corners.iter().fold(DVec2::INFINITY, |m, &c| m.min(c));
    let hi = corners.iter().fold(DVec2::NEG_INFINITY, |m, &c| m.max(c));
    // A hair of slack so float noise in an exact fit adds no column.
    let size = (hi - lo - 1e-9).ceil().max(DVec2::ZERO).as_uvec2();
    let image = turned(src, from, turn, -lo, size);
    (image, (half + lo).as_vec2())
}

/// Turns the block `from` of `src` by `angle` (as [`rotate`]) into an
/// image of `size` with the block's centre at the image's centre; what
/// falls outside is cut off. For redrawing a turning sprite into an
/// image of fixed size every tick ([`Renderer::set_image`](crate::Renderer::set_image)):
/// a side of the block's diagonal holds every angle.
pub fn rotate_in(src: &RgbaImage, from: Rect, angle: f32, size: UVec2) -> RgbaImage {
    let (from, _) = from.clip_to(src.width(), src.height());
    turned(src, from, Turn::new(angle), size.as_dvec2() / 2.0, size).to_rgba()
}

/// A rotation's cosine and sine, exact for quarter turns.
#[derive(Clone, Copy, Debug)]
struct Turn {
    cos: f64,
    sin: f64,
}

impl Turn {
    fn new(angle: f32) -> Turn {
        let a = if angle.is_finite() {
            f64::from(angle)
        } else {
            0.0
        };
        let quarters = a / std::f64::consts::FRAC_PI_2;
        let nearest = quarters.round();
        // Within float noise of a quarter turn: the exact one, so a turn
        // by FRAC_PI_2 (an f32, a little off) moves whole pixels.
        if (quarters - nearest).abs() < 1e-6 {
            let (cos, sin) = match nearest.rem_euclid(4.0) as i32 {
                0 => (1.0, 0.0),
                1 => (0.0, 1.0),
                2 => (-1.0, 0.0),
                _ => (0.0, -1.0),
            };
            return Turn { cos, sin };
        }
        Turn {
            cos: a.cos(),
            sin: a.sin(),
        }
    }

    fn apply(&self, p: DVec2) -> DVec2 {
        DVec2::new(
            p.x * self.cos - p.y * self.sin,
            p.x * self.sin + p.y * self.cos,
        )
    }
}

/// The block turned about its centre, which lands on `centre` in an
/// image of `size`: each source pixel's square, turned, is clipped to
/// each destination pixel it overlaps, and its premultiplied colour added
/// times the overlap's area.
fn turned(src: &RgbaImage, from: Rect, turn: Turn, centre: DVec2, size: UVec2) -> AreaImage {
    let mut out = AreaImage::new(size);
    let half = from.size.as_dvec2() / 2.0;
    let (ex, ey) = (turn.apply(DVec2::X), turn.apply(DVec2::Y));
    let (w, h) = (f64::from(size.x), f64::from(size.y));
    for j in 0..from.size.y {
        for i in 0..from.size.x {
            let px = src.get_pixel(from.origin.x as u32 + i, from.origin.y as u32 + j);
            if px[3] == 0 {
                continue;
            }
            let colour = premultiplied(px);
            let corner = centre + turn.apply(DVec2::new(f64::from(i), f64::from(j)) - half);
            let quad = Polygon::quad([corner, corner + ex, corner + ex + ey, corner + ey]);
            let (x0, x1) = quad.span(0);
            let (y0, y1) = quad.span(1);
            let cols = (x0.floor().max(0.0) as u32)..(x1.ceil().min(w) as u32);
            let rows = y0.floor().max(0.0)..y1.ceil().min(h);
            for x in cols {
                let column = quad.slab(0, f64::from(x), f64::from(x + 1));
                for y in (rows.start as u32)..(rows.end as u32) {
                    let a = column.slab(1, f64::from(y), f64::from(y + 1)).area();
                    if a <= 0.0 {
                        continue;
                    }
                    let p = &mut out.pixels[y as usize * size.x as usize + x as usize];
                    for (p, c) in p.iter_mut().zip(colour) {
                        *p += (c * a) as f32;
                    }
                }
            }
        }
    }
    out
}
