//! Ear-clipping triangulation, so concave polygons fill correctly.
//!
//! O(n²) in the vertex count, which is fine for the hand-made polygons of
//! a 2D scene. A polygon with no ear left (self-intersecting or
//! degenerate) is finished as a fan rather than dropped.

use glam::Vec2;

fn cross(o: Vec2, a: Vec2, b: Vec2) -> f32 {
    (a - o).perp_dot(b - o)
}

/// Twice the signed area: positive for counter-clockwise in a y-up space.
fn signed_area(points: &[Vec2]) -> f32 {
    let n = points.len();
    (0..n)
        .map(|i| points[i].perp_dot(points[(i + 1) % n]))
        .sum()
}

fn inside_triangle(p: Vec2, a: Vec2, b: Vec2, c: Vec2) -> bool {
    cross(a, b, p) >= 0.0 && cross(b, c, p) >= 0.0 && cross(c, a, p) >= 0.0
}

/// Fills `out` with triangles (indices into `points`) covering the polygon.
pub fn triangulate(points: &[Vec2], out: &mut Vec<[u32; 3]>) {
    out.clear();
    if points.len() < 3 {
        return;
    }
    let mut ring: Vec<u32> = (0..points.len() as u32).collect();
    if signed_area(points) < 0.0 {
        ring.reverse();
    }
    let p = |i: u32| points[i as usize];
    let mut i = 0;
    let mut since_ear = 0;
    while ring.len() > 3 && since_ear < ring.len() {
        let n = ring.len();
        let (a, b, c) = (ring[(i + n - 1) % n], ring[i % n], ring[(i + 1) % n]);
        let convex = cross(p(a), p(b), p(c)) > 0.0;
        let is_ear = convex
            && ring
                .iter()
                .all(|&k| k == a || k == b || k == c || !inside_triangle(p(k), p(a), p(b), p(c)));
        if is_ear {
            out.push([a, b, c]);
            ring.remove(i % n);
            since_ear = 0;
        } else {
            i += 1;
            since_ear += 1;
        }
        i %= ring.len();
    }
    // Three left, or no ear found: fan what remains.
    for k in 1..ring.len().saturating_sub(1) {
        out.push([ring[0], ring[k], ring[k + 1]]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn area(points: &[Vec2], tris: &[[u32; 3]]) -> f32 {
        tris.iter()
            .map(|t| {
                cross(
                    points[t[0] as usize],
                    points[t[1] as usize],
                    points[t[2] as usize],
                )
                .abs()
                    / 2.0
            })
            .sum()
    }

    /// A concave L of area 3 becomes four triangles of total area 3.
    #[test]
    fn concave_l() {
        let l = [
            Vec2::new(0.0, 0.0),
            Vec2::new(2.0, 0.0),
            Vec2::new(2.0, 1.0),
            Vec2::new(1.0, 1.0),
            Vec2::new(1.0, 2.0),
            Vec2::new(0.0, 2.0),
        ];
        let mut tris = Vec::new();
        triangulate(&l, &mut tris);
        assert_eq!(tris.len(), 4);
        assert!((area(&l, &tris) - 3.0).abs() < 1e-5);
        let mut rev = l;
        rev.reverse();
        triangulate(&rev, &mut tris);
        assert!((area(&rev, &tris) - 3.0).abs() < 1e-5, "either winding");
    }

    /// A triangle is itself; fewer than three points give nothing.
    #[test]
    fn small_inputs() {
        let mut tris = Vec::new();
        triangulate(&[Vec2::ZERO, Vec2::X, Vec2::Y], &mut tris);
        assert_eq!(tris.len(), 1);
        triangulate(&[Vec2::ZERO, Vec2::X], &mut tris);
        assert!(tris.is_empty());
    }
}
