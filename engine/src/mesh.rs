//! Mesh geometry on the CPU, below the scene graph and the loaders: an
//! axis-aligned box, the positions and triangles of every registered mesh
//! by [`MeshId`](crate::MeshId), and the ray test picking runs against
//! them. The display file picks with it, glTF models fill it and the
//! renderer keeps the one its meshes are registered in; none of those is
//! needed to use it.

mod store;

use glam::{Affine3A, Vec3};

pub(crate) use store::ray_mesh;
pub use store::{MeshGeometry, MeshStore};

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
}
