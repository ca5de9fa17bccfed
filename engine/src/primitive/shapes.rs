//! Shape constructors on [`Primitive`]: circles, ellipses, regular
//! polygons, rounded rectangles and arcs, as the polygons and polylines
//! the renderer already draws.

use std::f32::consts::TAU;

use glam::Vec2;

use super::{Color, Primitive};

/// How far, in local units, a curve's chords may stray from the true
/// curve. A quarter unit is invisible at the virtual screen's scale and
/// keeps a 100-unit circle to 45 sides.
const TOLERANCE: f32 = 0.25;
/// Bounds on the sides of a curve, so a tiny circle is still round and a
/// huge one does not tessellate into millions of triangles.
const MIN_SIDES: usize = 8;
const MAX_SIDES: usize = 512;

/// Chords a curve of `radius` needs over `turn` radians for
/// [`TOLERANCE`]: the sagitta of a chord of angle θ is r(1 − cos θ/2).
fn chords(radius: f32, turn: f32) -> usize {
    // In f64: for a huge radius 1 − tol/r rounds to 1 in f32.
    let r = f64::from(radius.abs().max(TOLERANCE));
    let step = 2.0 * (1.0 - f64::from(TOLERANCE) / r).clamp(-1.0, 1.0).acos();
    let full = if step > 0.0 && step.is_finite() {
        (std::f64::consts::TAU / step).ceil().min(MAX_SIDES as f64) as usize
    } else {
        MAX_SIDES
    };
    let full = full.clamp(MIN_SIDES, MAX_SIDES);
    ((full as f32 * turn.abs() / TAU).ceil() as usize).clamp(1, MAX_SIDES)
}

/// `n` points on the ellipse about `center` with `radii`, from angle
/// `start` (radians, clockwise on screen since y is down) through `turn`;
/// the end point is included when `closed` is false.
fn ellipse_points(
    center: Vec2,
    radii: Vec2,
    start: f32,
    turn: f32,
    n: usize,
    closed: bool,
) -> Vec<Vec2> {
    let count = if closed { n } else { n + 1 };
    (0..count)
        .map(|i| center + radii * Vec2::from_angle(start + turn * i as f32 / n as f32))
        .collect()
}

/// The backing of a [`Primitive::caption`]: a dark, mostly opaque blue.
const CAPTION_BACKING: Color = Color::rgba(20, 20, 30, 190);

impl Primitive {
    /// A filled circle about `center`, with as many sides as keep its
    /// outline within a quarter unit of round.
    ///
    /// ```
    /// use zoetrope::glam::Vec2;
    /// use zoetrope::{Color, Primitive};
    ///
    /// let sun = Primitive::circle(Vec2::new(50.0, 50.0), 20.0, Color::rgb(250, 214, 80));
    /// assert!(sun.contains(Vec2::new(50.0, 69.0)));
    /// assert!(!sun.contains(Vec2::new(64.5, 64.5))); // outside, by the corner
    /// ```
    pub fn circle(center: Vec2, radius: f32, color: Color) -> Primitive {
        Primitive::ellipse(center, Vec2::splat(radius), color)
    }

    /// A filled axis-aligned ellipse about `center` with half-widths `radii`.
    pub fn ellipse(center: Vec2, radii: Vec2, color: Color) -> Primitive {
        let n = chords(radii.max_element(), TAU);
        Primitive::polygon(ellipse_points(center, radii, 0.0, TAU, n, true), color)
    }

    /// A filled regular polygon of `sides` (at least 3) about `center`,
    /// its corners `radius` away, the first at angle `rotation` (radians;
    /// 0 points along +x). A triangle with `rotation` −τ/4 points up.
    pub fn regular_polygon(
        center: Vec2,
        radius: f32,
        sides: usize,
        rotation: f32,
        color: Color,
    ) -> Primitive {
        let n = sides.clamp(3, MAX_SIDES);
        Primitive::polygon(
            ellipse_points(center, Vec2::splat(radius), rotation, TAU, n, true),
            color,
        )
    }

    /// A line of text on a rounded dark backing, centred on `x` with its
    /// top at `y`, `height` units tall, moved sideways as little as keeps
    /// it 4 units inside a screen `width` wide: speech over a head, a
    /// label over a thing. The backing first, then the text.
    ///
    /// ```
    /// use zoetrope::{Color, Primitive};
    ///
    /// // Spoken at the screen's right edge: kept inside it.
    /// let [_, text] = Primitive::caption("Hello!", 318.0, 20.0, 8.0, Color::WHITE, 320.0);
    /// let Primitive::Text(t) = text else { unreachable!() };
    /// assert_eq!(t.transform.translation.x, 320.0 - 4.0 - 6.0 * 8.0);
    /// ```
    pub fn caption(
        text: &str,
        x: f32,
        y: f32,
        height: f32,
        color: Color,
        width: f32,
    ) -> [Primitive; 2] {
        let w = text.chars().count() as f32 * height;
        let left = (x - w / 2.0).clamp(4.0, (width - 4.0 - w).max(4.0));
        let pad = height / 2.0;
        [
            Primitive::rounded_rect(
                Vec2::new(left - pad, y - pad),
                Vec2::new(w + 2.0 * pad, height + 2.0 * pad),
                3.0,
                CAPTION_BACKING,
            ),
            Primitive::text(text, Vec2::new(left, y), height, color),
        ]
    }

    /// A filled rectangle (top-left `pos`, `size`) with corners rounded to
    /// `radius`, which is clamped to half the shorter side.
    pub fn rounded_rect(pos: Vec2, size: Vec2, radius: f32, color: Color) -> Primitive {
        let size = size.abs();
        let r = radius.clamp(0.0, size.min_element() / 2.0);
        if r <= 0.0 {
            return Primitive::rect(pos, size, color);
        }
        let n = chords(r, TAU / 4.0);
        let quarter = TAU / 4.0;
        // Corners clockwise from the top right (y down): each corner's
        // centre and the angle its quarter circle starts at.
        let corners = [
            (Vec2::new(pos.x + size.x - r, pos.y + r), -quarter),
            (pos + size - r, 0.0),
            (Vec2::new(pos.x + r, pos.y + size.y - r), quarter),
            (pos + r, 2.0 * quarter),
        ];
        let points: Vec<Vec2> = corners
            .iter()
            .flat_map(|&(c, start)| ellipse_points(c, Vec2::splat(r), start, quarter, n, false))
            .collect();
        Primitive::polygon(points, color)
    }

    /// An arc of the circle about `center` of `radius`, stroked `width`
    /// wide with butt caps, from angle `start` through `sweep` radians
    /// (positive turns clockwise on screen, as y is down). A sweep of a
    /// whole turn or more draws a ring.
    pub fn arc(
        center: Vec2,
        radius: f32,
        start: f32,
        sweep: f32,
        width: f32,
        color: Color,
    ) -> Primitive {
        let sweep = sweep.clamp(-TAU, TAU);
        let n = chords(radius, sweep);
        let style = super::LineStyle {
            cap: super::LineCap::Butt,
            ..Default::default()
        };
        let mut points = ellipse_points(center, Vec2::splat(radius), start, sweep, n, false);
        if sweep.abs() >= TAU {
            // A closed ring: the last chord ends where the first began,
            // and one more point lets the join there be mitred too.
            points.push(points[1]);
        }
        Primitive::polyline_ex(points, width, color, style)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn points(p: &Primitive) -> &[Vec2] {
        match p {
            Primitive::Polygon { points, .. } | Primitive::Polyline { points, .. } => points,
            _ => panic!("not a polygon or polyline"),
        }
    }

    /// Every vertex is on the curve and every chord's middle within the
    /// tolerance of it; sides grow with the radius and stay bounded.
    #[test]
    fn circles_are_round_to_the_tolerance() {
        for r in [0.5, 4.0, 26.0, 100.0, 1e4, 1e9] {
            let c = Primitive::circle(Vec2::ZERO, r, Color::WHITE);
            let p = points(&c);
            assert!(
                (MIN_SIDES..=MAX_SIDES).contains(&p.len()),
                "{r}: {}",
                p.len()
            );
            for (i, a) in p.iter().enumerate() {
                let b = p[(i + 1) % p.len()];
                assert!((a.length() - r).abs() <= r * 1e-5, "{r}");
                if p.len() < MAX_SIDES {
                    let sag = r - ((*a + b) / 2.0).length();
                    assert!(sag <= TOLERANCE * 1.01, "{r}: sagitta {sag}");
                }
            }
        }
        assert_eq!(
            points(&Primitive::circle(Vec2::ZERO, 100.0, Color::WHITE)).len(),
            45
        );
    }

    #[test]
    fn ellipse_and_regular_polygon() {
        let e = Primitive::ellipse(Vec2::new(10.0, 10.0), Vec2::new(20.0, 5.0), Color::WHITE);
        assert!(e.contains(Vec2::new(29.0, 10.0)));
        assert!(!e.contains(Vec2::new(10.0, 16.0)));
        let tri = Primitive::regular_polygon(Vec2::ZERO, 10.0, 3, -TAU / 4.0, Color::WHITE);
        let p = points(&tri);
        assert_eq!(p.len(), 3);
        assert!(
            p[0].distance(Vec2::new(0.0, -10.0)) < 1e-4,
            "points up: {p:?}"
        );
        // Fewer than three sides is a triangle.
        assert_eq!(
            points(&Primitive::regular_polygon(
                Vec2::ZERO,
                1.0,
                1,
                0.0,
                Color::WHITE
            ))
            .len(),
            3
        );
    }

    /// Corners are cut and the sides stay straight; the radius is clamped.
    #[test]
    fn rounded_rect_corners() {
        let r = Primitive::rounded_rect(Vec2::ZERO, Vec2::new(100.0, 40.0), 10.0, Color::WHITE);
        assert!(r.contains(Vec2::new(50.0, 0.5)));
        assert!(r.contains(Vec2::new(0.5, 20.0)));
        assert!(!r.contains(Vec2::new(0.5, 0.5)), "the corner is cut");
        assert!(r.contains(Vec2::new(4.0, 4.0)));
        let clamped =
            Primitive::rounded_rect(Vec2::ZERO, Vec2::new(100.0, 40.0), 500.0, Color::WHITE);
        let p = points(&clamped);
        assert!(
            p.iter()
                .all(|q| q.y >= -1e-4 && q.y <= 40.0 + 1e-4 && q.x >= -1e-4)
        );
        assert_eq!(
            Primitive::rounded_rect(Vec2::ZERO, Vec2::ONE, 0.0, Color::WHITE),
            Primitive::rect(Vec2::ZERO, Vec2::ONE, Color::WHITE)
        );
    }

    /// An arc runs from its start angle through its sweep, clockwise for
    /// a positive sweep (y down); its stroke is picked along the curve.
    #[test]
    fn arc_ends_and_stroke() {
        let a = Primitive::arc(Vec2::ZERO, 10.0, 0.0, TAU / 4.0, 2.0, Color::WHITE);
        let p = points(&a);
        assert!(p[0].distance(Vec2::new(10.0, 0.0)) < 1e-4);
        assert!(
            p[p.len() - 1].distance(Vec2::new(0.0, 10.0)) < 1e-4,
            "clockwise, down"
        );
        assert!(a.contains(Vec2::new(7.07, 7.07)));
        assert!(!a.contains(Vec2::new(-7.07, -7.07)));
        assert!(!a.contains(Vec2::ZERO));
    }
}
