//! Mesh geometry on the CPU, below the scene graph and the loaders: an
//! axis-aligned box, the positions and triangles of every registered mesh
//! by [`MeshId`](crate::MeshId), and the ray test picking runs against
//! them. The display file picks with it, glTF models fill it and the
//! renderer keeps the one its meshes are registered in; none of those is
//! needed to use it.

mod store;

use glam::{Affine3A, Vec3};

pub use store::{MeshGeometry, MeshStore};
pub(crate) use store::{ray_box, ray_mesh};

/// True when the triangles `indices` picks from `positions` bound a
/// convex solid (every point on or behind every triangle's plane, its
/// front the side its corners wind anticlockwise round): such a mesh
/// cannot shadow its own outside. A mesh too large to test cheaply
/// (over 262,144 point-plane tests: a reshaped mesh is tested again
/// each time) counts as not convex.
pub(crate) fn is_convex(positions: &[Vec3], indices: &[u32]) -> bool {
    let triangles = indices.len() / 3;
    if triangles == 0 || triangles.saturating_mul(positions.len()) > 1 << 18 {
        return false;
    }
    let size = Aabb::of(positions);
    let tolerance = (size.max - size.min).max_element() * 1e-5;
    indices.chunks_exact(3).all(|t| {
        let corner = |k: usize| positions.get(t[k] as usize).copied();
        let (Some(a), Some(b), Some(c)) = (corner(0), corner(1), corner(2)) else {
            return false;
        };
        let n = (b - a).cross(c - a);
        if n.length_squared() <= f32::MIN_POSITIVE {
            return true;
        }
        let n = n.normalize();
        positions.iter().all(|&p| (p - a).dot(n) <= tolerance)
    })
}

#[cfg(test)]
mod shape_tests {
    use super::*;

    /// A plane, turned, is flat; a cube, or a plane with one corner lifted
    /// by a thousandth, is not.
    #[test]
    fn flat_means_every_point_in_one_plane() {
        let square = [
            Vec3::new(-1.0, 0.0, -1.0),
            Vec3::new(1.0, 0.0, -1.0),
            Vec3::new(1.0, 0.0, 1.0),
            Vec3::new(-1.0, 0.0, 1.0),
        ];
        assert!(is_flat(&square));
        let turned = Affine3A::from_rotation_x(0.7) * Affine3A::from_translation(Vec3::ONE);
        let turned: Vec<Vec3> = square.iter().map(|&p| turned.transform_point3(p)).collect();
        assert!(is_flat(&turned));
        let mut lifted = square;
        lifted[2].y = 0.001;
        assert!(!is_flat(&lifted));
        let cube = Aabb {
            min: Vec3::splat(-1.0),
            max: Vec3::ONE,
        }
        .corners();
        assert!(!is_flat(&cube));
        assert!(is_flat(&[]) && is_flat(&square[..2]));
    }

    /// A box is convex; a box with a corner pushed in is not, nor is one
    /// whose triangles face inwards.
    #[test]
    fn convex_means_nothing_in_front_of_any_face() {
        let b = Aabb {
            min: Vec3::splat(-1.0),
            max: Vec3::ONE,
        };
        let p = b.corners();
        // Two triangles a face, anticlockwise seen from outside.
        let faces = [
            [0, 2, 3, 1], // -z
            [4, 5, 7, 6], // +z
            [0, 4, 6, 2], // -x
            [1, 3, 7, 5], // +x
            [0, 1, 5, 4], // -y
            [2, 6, 7, 3], // +y
        ];
        let indices: Vec<u32> = faces
            .iter()
            .flat_map(|f| [f[0], f[1], f[2], f[0], f[2], f[3]])
            .collect();
        assert!(is_convex(&p, &indices));
        let inward: Vec<u32> = indices.chunks(3).flat_map(|t| [t[0], t[2], t[1]]).collect();
        assert!(!is_convex(&p, &inward));
        let mut dented = p;
        dented[7] = Vec3::splat(0.5);
        assert!(!is_convex(&dented, &indices));
        assert!(!is_convex(&p, &[]));
    }

    #[test]
    fn a_box_swept_along_a_direction_meets_what_lies_that_way() {
        let unit = |x: f32, y: f32, z: f32| Aabb {
            min: Vec3::new(x, y, z),
            max: Vec3::new(x + 1.0, y + 1.0, z + 1.0),
        };
        let ground = Aabb {
            min: Vec3::new(-10.0, -1.0, -10.0),
            max: Vec3::new(10.0, 0.0, 10.0),
        };
        // A box high up to the left: light going down and right reaches.
        let up_left = unit(-15.0, 5.0, 0.0);
        assert!(up_left.meets_swept(Vec3::new(1.0, -1.0, 0.0), &ground));
        assert!(!up_left.meets_swept(Vec3::new(-1.0, -1.0, 0.0), &ground));
        assert!(!up_left.meets_swept(Vec3::new(0.0, -1.0, 0.0), &ground));
        assert!(!up_left.meets_swept(Vec3::new(1.0, 1.0, 0.0), &ground));
        // Already overlapping counts at distance 0.
        assert!(unit(0.0, -0.5, 0.0).meets_swept(Vec3::Y, &ground));
        assert!(!Aabb::EMPTY.meets_swept(Vec3::Y, &ground));
    }
}

/// An axis-aligned box.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb {
    /// The least corner.
    pub min: Vec3,
    /// The greatest corner.
    pub max: Vec3,
}

impl Default for Aabb {
    fn default() -> Self {
        Aabb::EMPTY
    }
}

impl Aabb {
    /// The box holding nothing: any point grows it to itself.
    pub const EMPTY: Aabb = Aabb {
        min: Vec3::splat(f32::INFINITY),
        max: Vec3::splat(f32::NEG_INFINITY),
    };

    /// The box round `points`.
    pub fn of(points: &[Vec3]) -> Aabb {
        points.iter().fold(Aabb::EMPTY, |b, &p| b.grow(p))
    }

    /// This box grown to hold `p`.
    pub fn grow(self, p: Vec3) -> Aabb {
        Aabb {
            min: self.min.min(p),
            max: self.max.max(p),
        }
    }

    /// The box holding both.
    pub fn union(self, o: Aabb) -> Aabb {
        Aabb {
            min: self.min.min(o.min),
            max: self.max.max(o.max),
        }
    }

    /// True when the two share a point (touching counts).
    pub fn overlaps(&self, o: &Aabb) -> bool {
        self.min.cmple(o.max).all() && o.min.cmple(self.max).all()
    }

    /// True when the box, carried any distance (0 included) along `dir`,
    /// meets `other`: whether a caster here can shadow `other` under
    /// light travelling along `dir`.
    pub fn meets_swept(&self, dir: Vec3, other: &Aabb) -> bool {
        if self.is_empty() || other.is_empty() {
            return false;
        }
        // The distances along `dir` at which the two overlap, axis by
        // axis, cut down to those where they overlap on all three.
        let (mut from, mut to) = (0.0f32, f32::INFINITY);
        for a in 0..3 {
            let d = dir[a];
            let (lo, hi) = (other.min[a] - self.max[a], other.max[a] - self.min[a]);
            if d == 0.0 {
                if lo > 0.0 || hi < 0.0 {
                    return false;
                }
                continue;
            }
            let (t0, t1) = if d > 0.0 {
                (lo / d, hi / d)
            } else {
                (hi / d, lo / d)
            };
            from = from.max(t0);
            to = to.min(t1);
        }
        from <= to
    }

    /// Where the two overlap (empty when they do not).
    pub fn intersection(&self, o: &Aabb) -> Aabb {
        Aabb {
            min: self.min.max(o.min),
            max: self.max.min(o.max),
        }
    }

    /// True when it holds no point.
    pub fn is_empty(&self) -> bool {
        self.min.cmpgt(self.max).any()
    }

    /// The box round this one carried by `t`: its centre carried, its
    /// half-extent spread along each axis by the size of the matrix's
    /// entries (the same box as round the eight corners carried, for a
    /// quarter of the work: the 3D pass does this for every mesh, every
    /// frame).
    pub fn transformed(&self, t: &Affine3A) -> Aabb {
        if self.is_empty() {
            return *self;
        }
        let c = t.transform_point3(self.center());
        let e = (self.max - self.min) * 0.5;
        let m = t.matrix3;
        let r = Vec3::from(m.x_axis).abs() * e.x
            + Vec3::from(m.y_axis).abs() * e.y
            + Vec3::from(m.z_axis).abs() * e.z;
        Aabb {
            min: c - r,
            max: c + r,
        }
    }

    /// The centre.
    pub fn center(&self) -> Vec3 {
        (self.min + self.max) * 0.5
    }

    /// The eight corners, the least first; bit 0 of the index picks
    /// max x, bit 1 max y, bit 2 max z.
    pub fn corners(&self) -> [Vec3; 8] {
        std::array::from_fn(|k| {
            Vec3::new(
                if k & 1 == 0 { self.min.x } else { self.max.x },
                if k & 2 == 0 { self.min.y } else { self.max.y },
                if k & 4 == 0 { self.min.z } else { self.max.z },
            )
        })
    }
}

/// True when every one of `positions` lies in one plane (within a
/// millionth of their extent): such a mesh cannot shadow itself, whatever
/// affine transform places it. Fewer than four points are flat.
pub(crate) fn is_flat(positions: &[Vec3]) -> bool {
    let Some(&a) = positions.first() else {
        return true;
    };
    let size = Aabb::of(positions);
    let tolerance = (size.max - size.min).max_element() * 1e-6;
    // The plane through the first point and the two that span the most.
    let Some(&b) = positions.iter().max_by(|p, q| {
        (**p - a)
            .length_squared()
            .total_cmp(&(**q - a).length_squared())
    }) else {
        return true;
    };
    let normal = positions
        .iter()
        .map(|&c| (b - a).cross(c - a))
        .max_by(|m, n| m.length_squared().total_cmp(&n.length_squared()))
        .unwrap_or(Vec3::ZERO);
    if normal.length_squared() <= f32::MIN_POSITIVE {
        // All on one line (or one point).
        return true;
    }
    let normal = normal.normalize();
    positions
        .iter()
        .all(|&p| (p - a).dot(normal).abs() <= tolerance)
}
