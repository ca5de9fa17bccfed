//! Picking: which segment a point or a ray hits, topmost first (GKS's
//! DETECTABILITY decides which segments take part).

use glam::Vec2;

use super::DisplayFile;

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
    /// length): the spatial index's boxes nearest first along the ray,
    /// then each mesh's triangles (either side), stopping at the first
    /// box beyond the best hit (segments whose mesh bounds the file does
    /// not know, see [`set_mesh_bounds`](Self::set_mesh_bounds), are all
    /// tried). Geometry comes from `meshes` (usually
    /// [`Renderer::meshes`](crate::Renderer::meshes)).
    pub fn pick_ray(
        &self,
        origin: glam::Vec3,
        dir: glam::Vec3,
        meshes: &crate::mesh::MeshStore,
    ) -> Option<(&str, f32)> {
        let (slot, t) = self.first_ray_hit((origin, dir), meshes)?;
        Some((&*self.seg(slot).name, t))
    }
}
