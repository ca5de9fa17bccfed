//! The CPU side of registered meshes: positions, triangles and bounds by
//! [`MeshId`], kept for picking (the GPU holds the drawing copy).

use std::sync::Arc;

use glam::Vec3;

use super::Aabb;
use crate::primitive::MeshId;

/// A registered mesh's geometry.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MeshGeometry {
    /// Positions in the mesh's space.
    pub positions: Vec<Vec3>,
    /// Three indices a triangle.
    pub indices: Vec<u32>,
    /// Bounds of the positions.
    pub bounds: Aabb,
}

/// Geometry by [`MeshId`]: what [`DisplayFile::pick_ray`](crate::DisplayFile::pick_ray)
/// tests rays against. A renderer keeps one
/// ([`Renderer::meshes`](crate::Renderer::meshes)); tests may fill their
/// own.
///
/// A clone is a snapshot that costs one reference count: the geometry is
/// shared until one side changes a mesh (then only that mesh is copied).
/// The app hands the renderer's to [`Input`](crate::Input) before every
/// frame's ticks, so a game picks in 3D where it handles input.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MeshStore {
    meshes: Arc<Vec<Arc<MeshGeometry>>>,
}

impl MeshStore {
    /// Registers a mesh; its id is the next free one.
    pub fn add(&mut self, mesh: MeshGeometry) -> MeshId {
        let meshes = Arc::make_mut(&mut self.meshes);
        meshes.push(Arc::new(mesh));
        MeshId(meshes.len() as u32 - 1)
    }

    /// A mesh's geometry.
    pub fn get(&self, id: MeshId) -> Option<&MeshGeometry> {
        self.meshes.get(id.0 as usize).map(|m| &**m)
    }

    /// A mesh's geometry, to change (its shape, kept in step with the
    /// GPU's copy by [`Renderer::reshape_mesh`](crate::Renderer::reshape_mesh)).
    pub(crate) fn get_mut(&mut self, id: MeshId) -> Option<&mut MeshGeometry> {
        let mesh = Arc::make_mut(&mut self.meshes).get_mut(id.0 as usize)?;
        Some(Arc::make_mut(mesh))
    }

    /// How many are registered.
    pub fn len(&self) -> usize {
        self.meshes.len()
    }

    /// True when none is.
    pub fn is_empty(&self) -> bool {
        self.meshes.is_empty()
    }
}

/// Where a ray from `o` along `d` enters the box, if it does within
/// `max` (slab test; a zero component of `d` is handled by infinities).
pub(crate) fn ray_box(o: Vec3, d: Vec3, b: &Aabb, max: f32) -> Option<f32> {
    if b.is_empty() {
        return None;
    }
    let inv = d.recip();
    let (t0, t1) = ((b.min - o) * inv, (b.max - o) * inv);
    let near = t0.min(t1).max_element().max(0.0);
    let far = t0.max(t1).min_element().min(max);
    // NaN (0 * inf on a face) compares false: counted as a miss only when
    // the box is truly missed; `near <= far` is false for NaN.
    (near <= far).then_some(near)
}

/// Where a ray from `o` along `d` hits triangle `a b c` (either side), as
/// the distance along `d` (Möller–Trumbore).
pub(crate) fn ray_triangle(o: Vec3, d: Vec3, a: Vec3, b: Vec3, c: Vec3) -> Option<f32> {
    let (e1, e2) = (b - a, c - a);
    let p = d.cross(e2);
    let det = e1.dot(p);
    if det.abs() < 1e-12 {
        return None;
    }
    let inv = 1.0 / det;
    let s = o - a;
    let u = s.dot(p) * inv;
    if !(0.0..=1.0).contains(&u) {
        return None;
    }
    let q = s.cross(e1);
    let v = d.dot(q) * inv;
    if v < 0.0 || u + v > 1.0 {
        return None;
    }
    let t = e2.dot(q) * inv;
    (t >= 0.0).then_some(t)
}

/// The nearest hit of a ray (in the mesh's space) on `mesh`, within `max`.
pub(crate) fn ray_mesh(o: Vec3, d: Vec3, mesh: &MeshGeometry, max: f32) -> Option<f32> {
    ray_box(o, d, &mesh.bounds, max)?;
    let mut best: Option<f32> = None;
    for tri in mesh.indices.chunks_exact(3) {
        let p = |i: u32| mesh.positions.get(i as usize).copied();
        let (Some(a), Some(b), Some(c)) = (p(tri[0]), p(tri[1]), p(tri[2])) else {
            continue;
        };
        if let Some(t) = ray_triangle(o, d, a, b, c)
            && t <= best.unwrap_or(max)
        {
            best = Some(t);
        }
    }
    best
}
