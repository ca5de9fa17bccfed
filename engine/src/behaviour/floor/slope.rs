//! A walk box's ground plane: the height under any point of it, from the
//! heights at its corners.

use glam::{Vec2, Vec3};

use super::WalkBox;

/// The plane a walk box's ground lies in: `height` at `at` (the box's
/// centre), rising by `rise` per world unit along the floor.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Slope {
    /// Where the plane is measured from (the corners' mean).
    pub at: Vec2,
    /// Its height there.
    pub height: f32,
    /// How much it rises per unit along floor x and floor y.
    pub rise: Vec2,
}

impl Slope {
    /// The plane of `b`'s heights: flat at 0 without any, flat at the one
    /// given, or through one height a corner, which must lie on one plane.
    /// The error says what is wrong with them.
    pub fn of(b: &WalkBox) -> Result<Slope, String> {
        let n = b.points.len();
        if n == 0 {
            return Ok(Slope::default());
        }
        let at = b.points.iter().copied().sum::<Vec2>() / n as f32;
        if let Some(h) = b.heights.iter().find(|h| !h.is_finite()) {
            return Err(format!("height {h} is not a finite number"));
        }
        match b.heights[..] {
            [] => return Ok(Slope::default()),
            [height] => {
                return Ok(Slope {
                    at,
                    height,
                    rise: Vec2::ZERO,
                });
            }
            _ if b.heights.len() != n => {
                return Err(format!(
                    "{} heights for {n} corners (give one for the whole box, or one a corner)",
                    b.heights.len()
                ));
            }
            _ => {}
        }
        // Newell's normal of the corners lifted to their heights, about
        // their mean so large coordinates keep their precision: exact for
        // a plane, and the best fit's when they are not on one.
        let height = b.heights.iter().sum::<f32>() / n as f32;
        let lifted = |i: usize| (b.points[i] - at).extend(b.heights[i] - height);
        let mut normal = Vec3::ZERO;
        for i in 0..n {
            let (p, q) = (lifted(i), lifted((i + 1) % n));
            normal += Vec3::new(
                (p.y - q.y) * (p.z + q.z),
                (p.z - q.z) * (p.x + q.x),
                (p.x - q.x) * (p.y + q.y),
            );
        }
        if normal.z.abs() <= f32::EPSILON {
            return Err("its corners enclose no area".into());
        }
        let slope = Slope {
            at,
            height,
            rise: Vec2::new(-normal.x / normal.z, -normal.y / normal.z),
        };
        if !(slope.rise.is_finite() && slope.height.is_finite()) {
            return Err("its heights are too large to work with".into());
        }
        let tolerance = slope.tolerance(b.points.iter().copied());
        for (i, (&p, &h)) in b.points.iter().zip(&b.heights).enumerate() {
            let off = (slope.at(p) - h).abs();
            if off > tolerance {
                return Err(format!(
                    "its corner heights are not on one plane (corner {} is {off} off it)",
                    i + 1
                ));
            }
        }
        Ok(slope)
    }

    /// The height at floor point `p`.
    pub fn at(&self, p: Vec2) -> f32 {
        self.height + self.rise.dot(p - self.at)
    }

    /// The plane's upward unit normal in the world, floor point (x, y) at
    /// height h being world (x, h, y).
    pub fn normal(&self) -> Vec3 {
        Vec3::new(-self.rise.x, 1.0, -self.rise.y).normalize()
    }

    /// Where along the shared edge `a`–`b` this plane and a neighbour's
    /// part by more than rounding: the point, this height and theirs.
    pub(super) fn step(&self, other: &Slope, a: Vec2, b: Vec2) -> Option<(Vec2, f32, f32)> {
        let tolerance = self.tolerance([a, b]).max(other.tolerance([a, b]));
        // Two planes part most at an end of the edge.
        [a, b]
            .into_iter()
            .map(|p| (p, self.at(p), other.at(p)))
            .filter(|&(_, h, k)| (h - k).abs() > tolerance)
            .max_by(|x, y| (x.1 - x.2).abs().total_cmp(&(y.1 - y.2).abs()))
    }

    /// How far apart two heights may be and still be the same: f32
    /// rounding of points and heights of this size, a thousandth of a unit
    /// for floors in metres.
    fn tolerance(&self, points: impl IntoIterator<Item = Vec2>) -> f32 {
        let size = points
            .into_iter()
            .map(|p| p.abs().max_element())
            .fold(self.height.abs(), f32::max);
        1e-4 * (10.0 + size)
    }
}
