//! 3D lights the shadow tests place: a sun or a spot of a given size,
//! and the transform that aims a light from one point at another.

use zoetrope::glam::{Affine3A, Quat, Vec3};
use zoetrope::{Light, LightKind};

/// A light at `at` shining towards `to` (lights shine down their -z).
pub fn aimed(at: Vec3, to: Vec3) -> Affine3A {
    Affine3A::from_rotation_translation(
        Quat::from_rotation_arc(Vec3::NEG_Z, (to - at).normalize()),
        at,
    )
}

/// A directional light of angular `radius`.
pub fn sun(radius: f32, intensity: f32) -> Light {
    let mut l = Light::new(LightKind::Directional, intensity);
    l.radius = radius;
    l
}

/// A spot light (cone 0.35 inner, 0.6 outer) of `radius`.
pub fn spot(radius: f32, intensity: f32) -> Light {
    let mut l = Light::new(
        LightKind::Spot {
            inner: 0.35,
            outer: 0.6,
        },
        intensity,
    );
    l.radius = radius;
    l
}
