//! Picking: which segment a point or a ray hits, topmost first (GKS's
//! DETECTABILITY decides which segments take part).

use glam::Vec2;

use super::DisplayFile;
use crate::primitive::Primitive;

impl DisplayFile {
    /// The topmost visible, detectable world segment with a primitive
    /// under the world point `p` (screen-layer segments are not in the
    /// world: see [`pick_screen`](Self::pick_screen)).
    pub fn pick(&self, p: Vec2) -> Option<&str> {
        self.pick_in(false, p)
    }

    /// The topmost visible, detectable [screen-layer](crate::Attributes::screen)
    /// segment with a primitive under the layer point `p` (from
    /// [`Camera2d::screen_to_layer`](crate::Camera2d::screen_to_layer)):
    /// a click on the HUD.
    pub fn pick_screen(&self, p: Vec2) -> Option<&str> {
        self.pick_in(true, p)
    }

    /// The visible, detectable segment whose meshes a ray from `origin`
    /// along `dir` (world space, from
    /// [`Camera3d::ray`](crate::view::Camera3d::ray)) hits first, with
    /// the distance along the ray to the hit (in units of `dir`'s
    /// length): a box test per mesh, then its triangles (either side).
    /// Geometry comes from `meshes` (usually
    /// [`Renderer::meshes`](crate::Renderer::meshes)).
    pub fn pick_ray(
        &self,
        origin: glam::Vec3,
        dir: glam::Vec3,
        meshes: &crate::mesh::MeshStore,
    ) -> Option<(&str, f32)> {
        let mut best: Option<(&str, f32)> = None;
        for &slot in self.order.values() {
            let seg = self.seg(slot);
            if !seg.attributes.detectable {
                continue;
            }
            let mut world = None;
            for prim in &seg.primitives {
                let Primitive::Mesh {
                    mesh, transform, ..
                } = prim
                else {
                    continue;
                };
                let Some(geometry) = meshes.get(*mesh) else {
                    continue;
                };
                // Visible and placed: computed once a segment, when it
                // has a mesh.
                let Some((seg_t, _, _)) = *world.get_or_insert_with(|| self.world(slot, 1.0))
                else {
                    break;
                };
                let to_local = (seg_t * *transform).inverse();
                let (o, d) = (
                    to_local.transform_point3(origin),
                    to_local.transform_vector3(dir),
                );
                if !o.is_finite() || !d.is_finite() {
                    continue;
                }
                // The same parameter t along the local ray is the same
                // point on the world ray: distances compare directly.
                let max = best.map_or(f32::INFINITY, |b| b.1);
                if let Some(t) = crate::mesh::ray_mesh(o, d, geometry, max)
                    && best.is_none_or(|b| t < b.1)
                {
                    best = Some((&*seg.name, t));
                }
            }
        }
        best
    }
}
