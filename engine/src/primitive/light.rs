//! Lights: punctual lights a segment carries (glTF's `KHR_lights_punctual`
//! is read into them), lighting 3D meshes and casting 2D and 3D shadows.

use glam::Vec3;

/// What kind of light, and its shape.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LightKind {
    /// Parallel rays down the light's −Z, like the sun.
    Directional,
    /// From a point in every direction.
    Point,
    /// From a point in a cone round −Z, full inside `inner`, fading to
    /// nothing at `outer` (half-angles, radians).
    Spot {
        /// Half-angle of the full cone.
        inner: f32,
        /// Half-angle where it has faded out.
        outer: f32,
    },
}

/// A punctual light (`KHR_lights_punctual`): it sits at its segment's
/// origin and shines down its −Z.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Light {
    /// Its shape.
    pub kind: LightKind,
    /// Linear RGB colour.
    pub color: Vec3,
    /// Intensity: lux for directional lights, candela for the others
    /// (the renderer's exposure maps it to the display).
    pub intensity: f32,
    /// Distance where point and spot lights end (`None`: inverse square
    /// forever in 3D, no falloff in 2D).
    pub range: Option<f32>,
    /// How big the light is, for soft shadows (the `shadows` feature): a
    /// point or spot light's radius in world units, a directional light's
    /// angular radius in radians (the sun's is about 0.0047). 0 casts
    /// hard shadows. glTF lights have none.
    pub radius: f32,
    /// The way it shines, in its segment's space: −Z unless set (glTF's
    /// lights shine so). [`Light::sun`] sets it, so a sun needs no
    /// rotated segment.
    pub direction: Vec3,
}

impl Light {
    /// A white light of `kind` and `intensity`.
    pub fn new(kind: LightKind, intensity: f32) -> Light {
        Light {
            kind,
            color: Vec3::ONE,
            intensity,
            range: None,
            radius: 0.0,
            direction: Vec3::NEG_Z,
        }
    }

    /// The turn from −Z to [`direction`](Self::direction), which the
    /// renderer puts after the segment's transform: downstream of it
    /// every light shines down its −Z.
    pub fn aim(&self) -> glam::Affine3A {
        let d = self.direction.normalize_or(Vec3::NEG_Z);
        if d == Vec3::NEG_Z {
            return glam::Affine3A::IDENTITY;
        }
        glam::Affine3A::from_quat(glam::Quat::from_rotation_arc(Vec3::NEG_Z, d))
    }

    /// A sun: white directional light shining along `direction` (in its
    /// segment's space; a segment with no transform makes it the world's),
    /// of intensity 3 — a face turned to it is lit nearly full under the
    /// default exposure — and of the real sun's angular radius (0.0047 rad),
    /// so its shadows are sharp near the caster and soften away from it.
    ///
    /// ```
    /// use zoetrope::glam::Vec3;
    /// use zoetrope::{DisplayFile, Light, Primitive};
    ///
    /// let mut file = DisplayFile::new();
    /// // From the upper left behind the viewer, down onto the scene.
    /// file.put("sun", [Primitive::Light(Light::sun(Vec3::new(0.5, -1.0, -0.6)))]);
    /// ```
    pub fn sun(direction: Vec3) -> Light {
        Light {
            radius: 0.0047,
            direction: direction.normalize_or(Vec3::NEG_Y),
            ..Light::new(LightKind::Directional, 3.0)
        }
    }
}
