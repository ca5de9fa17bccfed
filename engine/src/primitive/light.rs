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
        }
    }
}
