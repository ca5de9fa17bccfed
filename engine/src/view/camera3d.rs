//! The 3D camera: where the eye is, what it looks at, and its lens.
//!
//! Depth is reversed (near plane at 1, far at 0, cleared to 0, nearer
//! wins with `Greater`): a float depth buffer then has about the same
//! relative precision at every distance, where the usual mapping spends
//! most of its bits just past the near plane and fights at a distance.

use glam::camera::rh::{proj::directx, view::look_at_mat4};
use glam::{Affine3A, Mat4, Quat, UVec2, Vec2, Vec3};

use super::Projection;
use crate::mesh::Aabb;

/// A look-at camera for meshes. Its pose can also come from a segment's
/// transform ([`Camera3d::from_transform`]), so key-frame tracks that move
/// a segment move the camera.
///
/// ```
/// use zoetrope::glam::Vec3;
/// use zoetrope::Camera3d;
///
/// let mut camera = Camera3d::perspective(Vec3::new(0.0, 0.0, 5.0), Vec3::ZERO, 60f32.to_radians());
/// camera.orbit(0.5, 0.0); // half a radian round the target
/// assert!((camera.eye.length() - 5.0).abs() < 1e-5);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera3d {
    /// Where the eye is.
    pub eye: Vec3,
    /// The point looked at.
    pub target: Vec3,
    /// Which way is up (need not be perpendicular to the view).
    pub up: Vec3,
    /// The lens. A perspective lens's aspect is the target's unless
    /// given.
    pub projection: Projection,
}

impl Camera3d {
    /// A perspective camera at `eye` looking at `target` with vertical
    /// field of view `yfov` (radians), near plane 0.05, no far plane.
    pub fn perspective(eye: Vec3, target: Vec3, yfov: f32) -> Camera3d {
        Camera3d {
            eye,
            target,
            up: Vec3::Y,
            projection: Projection::Perspective {
                yfov,
                aspect: None,
                near: 0.05,
                far: None,
            },
        }
    }

    /// An orthographic camera showing `half_height` above and below the
    /// view's centre (and as much across as the target's aspect gives).
    pub fn orthographic(eye: Vec3, target: Vec3, half_height: f32) -> Camera3d {
        let depth = (target - eye).length();
        Camera3d {
            eye,
            target,
            up: Vec3::Y,
            projection: Projection::Orthographic {
                xmag: half_height,
                ymag: half_height,
                near: 0.0,
                far: (depth * 4.0).max(1.0),
            },
        }
    }

    /// A camera posed by a world transform (at its origin, looking down
    /// its −Z with +Y up, as glTF cameras are) with `projection`.
    pub fn from_transform(t: &Affine3A, projection: Projection) -> Camera3d {
        let eye = Vec3::from(t.translation);
        let forward = t.transform_vector3(Vec3::NEG_Z).normalize_or(Vec3::NEG_Z);
        Camera3d {
            eye,
            target: eye + forward,
            up: t.transform_vector3(Vec3::Y).normalize_or(Vec3::Y),
            projection,
        }
    }

    /// World to view space (right-handed: the eye looks down −Z).
    pub fn view(&self) -> Mat4 {
        let up = if (self.target - self.eye).cross(self.up).length_squared() < 1e-12 {
            // Looking straight along `up`: any other up will do.
            self.up.any_orthonormal_vector()
        } else {
            self.up
        };
        look_at_mat4(self.eye, self.target, up)
    }

    /// View to clip space for a target of `aspect` (width over height),
    /// with reversed depth.
    pub fn clip_from_view(&self, aspect: f32) -> Mat4 {
        let aspect = if aspect.is_finite() && aspect > 0.0 {
            aspect
        } else {
            1.0
        };
        match self.projection {
            Projection::Perspective {
                yfov, near, far, ..
            } => match far {
                // Near and far swapped: the reversed mapping.
                Some(far) => directx::perspective(yfov, aspect, far, near),
                None => directx::perspective_infinite_reverse(yfov, aspect, near),
            },
            Projection::Orthographic {
                ymag, near, far, ..
            } => {
                let xmag = ymag * aspect;
                directx::orthographic(-xmag, xmag, -ymag, ymag, far, near)
            }
        }
    }

    /// World to clip space for a target of `size`.
    pub fn clip_from_world(&self, size: UVec2) -> Mat4 {
        self.clip_from_view(size.x as f32 / size.y.max(1) as f32) * self.view()
    }

    /// What the camera sees of the world on a target of `size`, for
    /// culling boxes.
    pub fn frustum(&self, size: UVec2) -> super::Frustum {
        super::Frustum::from_clip(self.clip_from_world(size))
    }

    /// The ray through pixel position `p` (window pixels, y down) of a
    /// `size` target: its origin on the near plane and unit direction.
    pub fn ray(&self, p: Vec2, size: UVec2) -> (Vec3, Vec3) {
        let size = size.max(UVec2::ONE).as_vec2();
        let ndc = Vec2::new(p.x / size.x * 2.0 - 1.0, 1.0 - p.y / size.y * 2.0);
        let inv = self.clip_from_world(size.as_uvec2()).inverse();
        // Reversed depth: 1 is the near plane, a small depth far along.
        let near = inv.project_point3(ndc.extend(1.0));
        let far = inv.project_point3(ndc.extend(1e-4));
        let dir = (far - near).normalize_or(self.target - self.eye);
        (near, dir)
    }

    /// Where world point `p` shows in a `size` target, in window pixels
    /// (y down) — [`ray`](Self::ray)'s inverse: speech over a head, a
    /// label on a thing. `None` when `p` is behind the eye (or on its
    /// plane); a point off screen gives pixels outside the target.
    ///
    /// ```
    /// use zoetrope::glam::{UVec2, Vec2, Vec3};
    /// use zoetrope::Camera3d;
    ///
    /// let camera = Camera3d::perspective(Vec3::new(0.0, 0.0, 5.0), Vec3::ZERO, 1.0);
    /// let size = UVec2::new(200, 100);
    /// assert!((camera.project(Vec3::ZERO, size).unwrap() - Vec2::new(100.0, 50.0)).length() < 1e-3);
    /// assert_eq!(camera.project(Vec3::new(0.0, 0.0, 9.0), size), None);
    /// ```
    pub fn project(&self, p: Vec3, size: UVec2) -> Option<Vec2> {
        let clip = self.clip_from_world(size) * p.extend(1.0);
        if clip.w <= 1e-6 || !clip.is_finite() {
            return None;
        }
        let ndc = clip.truncate() / clip.w;
        let size = size.max(UVec2::ONE).as_vec2();
        Some(Vec2::new(
            (ndc.x + 1.0) * 0.5 * size.x,
            (1.0 - ndc.y) * 0.5 * size.y,
        ))
    }

    /// Turns the eye round the target: `yaw` about the up axis, `pitch`
    /// towards it (radians), keeping the distance. Pitch stops short of
    /// straight up or down.
    pub fn orbit(&mut self, yaw: f32, pitch: f32) {
        let offset = self.eye - self.target;
        let up = self.up.normalize_or(Vec3::Y);
        let turned = Quat::from_axis_angle(up, yaw) * offset;
        let right = turned.cross(up).normalize_or(Vec3::X);
        let angle = turned.angle_between(up);
        let pitch = pitch.clamp(-(angle - 0.01), std::f32::consts::PI - 0.01 - angle);
        self.eye = self.target + Quat::from_axis_angle(right, pitch) * turned;
    }

    /// Moves the eye towards the target by `factor` of the distance
    /// (below 1 nearer, above 1 farther); an orthographic lens scales.
    pub fn zoom(&mut self, factor: f32) {
        let factor = factor.clamp(0.01, 100.0);
        self.eye = self.target + (self.eye - self.target) * factor;
        if let Projection::Orthographic { xmag, ymag, .. } = &mut self.projection {
            *xmag *= factor;
            *ymag *= factor;
        }
    }

    /// Aims at `bounds` from the current direction, near enough that they
    /// fill the view, and sets the planes round them.
    pub fn frame(&mut self, bounds: &Aabb) {
        if bounds.is_empty() {
            return;
        }
        let radius = ((bounds.max - bounds.min).length() * 0.5).max(1e-3);
        let dir = (self.eye - self.target).normalize_or(Vec3::Z);
        self.target = bounds.center();
        match &mut self.projection {
            Projection::Perspective { yfov, near, .. } => {
                let distance = radius / (*yfov * 0.5).sin();
                self.eye = self.target + dir * distance;
                *near = (distance - radius).max(radius * 0.01);
            }
            Projection::Orthographic {
                xmag,
                ymag,
                near,
                far,
            } => {
                self.eye = self.target + dir * radius * 2.0;
                (*xmag, *ymag) = (radius, radius);
                (*near, *far) = (0.0, radius * 4.0);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Reversed depth: the near plane maps to 1, far away towards 0, and
    /// the centre pixel's ray runs down the view axis.
    #[test]
    fn reversed_depth_and_rays() {
        let c = Camera3d::perspective(Vec3::new(0.0, 0.0, 5.0), Vec3::ZERO, 1.0);
        let m = c.clip_from_world(UVec2::new(200, 100));
        let near = m.project_point3(Vec3::new(0.0, 0.0, 5.0 - 0.05));
        assert!((near.z - 1.0).abs() < 1e-4, "{near}");
        let far = m.project_point3(Vec3::new(0.0, 0.0, -1000.0));
        assert!(far.z > 0.0 && far.z < 1e-3, "{far}");
        let (o, d) = c.ray(Vec2::new(100.0, 50.0), UVec2::new(200, 100));
        assert!((d - Vec3::NEG_Z).length() < 1e-4, "{d}");
        assert!((o.z - 4.95).abs() < 1e-3, "{o}");
        // A pixel to the right looks to the right.
        let (_, d) = c.ray(Vec2::new(150.0, 50.0), UVec2::new(200, 100));
        assert!(d.x > 0.1 && d.y.abs() < 1e-5, "{d}");
    }

    /// A camera from a transform looks down its −Z.
    #[test]
    fn from_transform_looks_down_minus_z() {
        let t = Affine3A::from_rotation_translation(
            Quat::from_rotation_y(std::f32::consts::FRAC_PI_2),
            Vec3::new(1.0, 2.0, 3.0),
        );
        let c = Camera3d::from_transform(
            &t,
            Projection::Orthographic {
                xmag: 1.0,
                ymag: 1.0,
                near: 0.0,
                far: 10.0,
            },
        );
        assert_eq!(c.eye, Vec3::new(1.0, 2.0, 3.0));
        assert!((c.target - c.eye - Vec3::NEG_X).length() < 1e-6);
    }
}
