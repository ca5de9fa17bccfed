//! Drawing a segment between two ticks.
//!
//! A simulation that advances in fixed steps changes the picture only at
//! ticks; a display refreshing at 75, 120 or 144 Hz then shows ticks for
//! uneven numbers of frames (0, 1, 0, 1, ...) and motion judders. Fiedler's
//! fixed step ends by drawing the state interpolated between the last two
//! ticks by alpha, the fraction of a step the clock holds beyond the last
//! tick. Segments marked [`interpolated`](super::Attributes::interpolated)
//! get that for free: the display file remembers their transform at the
//! start of each tick ([`DisplayFile::begin_tick`](super::DisplayFile::begin_tick))
//! and the renderer draws the blend.

use glam::{Affine3A, Quat};

/// The transform `alpha` of the way from `from` to `to`: translations
/// and scales blend linearly, rotations along the shorter arc. `alpha`
/// is clamped to `[0, 1]`; its ends give `from` and `to` exactly.
pub fn lerp_transform(from: &Affine3A, to: &Affine3A, alpha: f32) -> Affine3A {
    if alpha >= 1.0 || from == to || alpha.is_nan() {
        return *to;
    }
    if alpha <= 0.0 {
        return *from;
    }
    if from.matrix3 == to.matrix3 {
        // Only moved (the common case): blend the translation alone, with
        // no decomposition to round the rest.
        let mut t = *to;
        t.translation = from.translation.lerp(to.translation, alpha);
        return t;
    }
    let (s0, r0, t0) = from.to_scale_rotation_translation();
    let (s1, r1, t1) = to.to_scale_rotation_translation();
    let blended = Affine3A::from_scale_rotation_translation(
        s0.lerp(s1, alpha),
        shortest(r0, r1).slerp(r1, alpha),
        t0.lerp(t1, alpha),
    );
    if blended.is_finite() { blended } else { *to }
}

/// `from`, or its negation, whichever is nearer `to` (the same rotation),
/// so a slerp takes the short way round.
fn shortest(from: Quat, to: Quat) -> Quat {
    if from.dot(to) < 0.0 { -from } else { from }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    /// Ends are exact; a translation blends linearly.
    #[test]
    fn translation() {
        let a = Affine3A::from_translation(Vec3::new(10.0, 0.0, 0.0));
        let b = Affine3A::from_translation(Vec3::new(20.0, 4.0, 0.0));
        assert_eq!(lerp_transform(&a, &b, 0.0), a);
        assert_eq!(lerp_transform(&a, &b, 1.0), b);
        let mid = lerp_transform(&a, &b, 0.25);
        assert_eq!(mid.translation, Vec3::new(12.5, 1.0, 0.0).into());
    }

    /// A turn from 350 to 10 degrees passes through 0, not 180.
    #[test]
    fn rotation_the_short_way() {
        let a = Affine3A::from_rotation_z(350f32.to_radians());
        let b = Affine3A::from_rotation_z(10f32.to_radians());
        let mid = lerp_transform(&a, &b, 0.5);
        let x = mid.transform_vector3(Vec3::X);
        assert!((x - Vec3::X).length() < 1e-5, "{x}");
    }

    /// Scale blends; a degenerate (zero-scale) end does not give NaN.
    #[test]
    fn scale_and_degenerate() {
        let a = Affine3A::from_scale(Vec3::splat(1.0));
        let b = Affine3A::from_scale(Vec3::new(3.0, 3.0, 1.0));
        let mid = lerp_transform(&a, &b, 0.5);
        assert!((mid.transform_vector3(Vec3::X).x - 2.0).abs() < 1e-5);
        let zero = Affine3A::from_scale(Vec3::ZERO);
        assert!(lerp_transform(&a, &zero, 0.5).is_finite());
    }
}
