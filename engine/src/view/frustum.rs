//! A camera's view volume as planes, for culling boxes: what a 3D view
//! can show, and, swept towards a light, what can throw a shadow into it.

use glam::{Mat4, Vec3, Vec4};

use crate::mesh::Aabb;

/// The volume a clip-from-world matrix sees: six planes, each kept as
/// `n·x + w ≥ 0` inside (wgpu's clip space: `−w ≤ x, y ≤ w`, `0 ≤ z ≤ w`,
/// so reversed and infinite depth alike).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frustum {
    planes: [Vec4; 6],
}

impl Frustum {
    /// The volume `clip_from_world` (as from
    /// [`Camera3d::clip_from_world`](super::Camera3d::clip_from_world))
    /// sees.
    pub fn from_clip(clip_from_world: Mat4) -> Frustum {
        let m = clip_from_world;
        let (x, y, z, w) = (m.row(0), m.row(1), m.row(2), m.row(3));
        Frustum {
            planes: [w + x, w - x, w + y, w - y, z, w - z],
        }
    }

    /// True unless `b` lies wholly outside one of the planes: every box
    /// the volume meets passes, and a few near its corners that it does
    /// not (the usual plane test; culling only needs it conservative).
    pub fn meets(&self, b: &Aabb) -> bool {
        self.meets_swept(b, Vec3::ZERO)
    }

    /// True unless `b`, moved any distance along `dir`, stays wholly
    /// outside one of the planes: the boxes that can throw a shadow into
    /// the volume from a light shining along `dir`.
    pub fn meets_swept(&self, b: &Aabb, dir: Vec3) -> bool {
        if b.is_empty() {
            return false;
        }
        self.planes.iter().all(|p| {
            let n = p.truncate();
            // The box's corner farthest along the plane's normal.
            let corner = Vec3::select(n.cmpge(Vec3::ZERO), b.max, b.min);
            // NaN planes or corners keep the box (never culled wrongly).
            let outside = n.dot(corner) + p.w < 0.0;
            !outside || n.dot(dir) > 0.0
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::view::Camera3d;
    use glam::UVec2;

    fn unit_at(c: Vec3) -> Aabb {
        Aabb {
            min: c - 0.5,
            max: c + 0.5,
        }
    }

    #[test]
    fn boxes_in_front_pass_and_behind_or_beside_do_not() {
        let cam = Camera3d::perspective(Vec3::new(0.0, 0.0, 10.0), Vec3::ZERO, 1.0);
        let f = Frustum::from_clip(cam.clip_from_world(UVec2::new(200, 100)));
        assert!(f.meets(&unit_at(Vec3::ZERO)));
        assert!(
            f.meets(&unit_at(Vec3::new(0.0, 0.0, -1000.0))),
            "no far plane"
        );
        assert!(
            !f.meets(&unit_at(Vec3::new(0.0, 0.0, 12.0))),
            "behind the eye"
        );
        // At 10 units the view is 2·10·tan(0.5) ≈ 10.9 high, 21.9 wide.
        assert!(f.meets(&unit_at(Vec3::new(10.5, 0.0, 0.0))));
        assert!(!f.meets(&unit_at(Vec3::new(12.0, 0.0, 0.0))));
        assert!(!f.meets(&unit_at(Vec3::new(0.0, 6.5, 0.0))));
        assert!(!f.meets(&Aabb::EMPTY));
    }

    #[test]
    fn a_box_beside_the_view_shadows_into_it_only_from_the_light_side() {
        let cam = Camera3d::perspective(Vec3::new(0.0, 10.0, 10.0), Vec3::ZERO, 1.0);
        let f = Frustum::from_clip(cam.clip_from_world(UVec2::new(100, 100)));
        let beside = unit_at(Vec3::new(30.0, 0.0, 0.0));
        assert!(!f.meets(&beside));
        // Light travelling towards −x carries its shadow into the view.
        assert!(f.meets_swept(&beside, Vec3::new(-1.0, -0.2, 0.0)));
        assert!(!f.meets_swept(&beside, Vec3::new(1.0, -0.2, 0.0)));
    }
}
