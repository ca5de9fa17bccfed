//! Sizing a frame's shadow pass: the field's resolution and size, its
//! tiles, how many jumps the flood needs to reach as far as the march
//! looks, and the lights as the shaders read them.

#[allow(clippy::wildcard_imports)]
use super::*;

/// What a frame's shadow pass needs, worked out before drawing.
pub(crate) struct Plan {
    pub(super) viewport: Viewport,
    /// The occluders (or the view of them) changed: mask and field anew.
    pub(super) build_field: bool,
    /// The field or the lights changed: the light map anew.
    pub(super) relight: bool,
}

/// Which seeds texture a flood of `jumps` ends in: it starts in A and
/// each jump crosses over.
pub(super) fn flooded_into(jumps: u32) -> usize {
    jumps as usize % 2
}

/// A hash of `parts`.
pub(super) fn hash_of(parts: &[&[u8]]) -> u64 {
    use std::hash::{Hash, Hasher};
    let mut h = std::collections::hash_map::DefaultHasher::new();
    parts.hash(&mut h);
    h.finish()
}

/// A [`Shadows2d::resolution`] made usable: within 0.01 to 1, 0.5 for
/// one that is not a number.
pub(super) fn usable_resolution(resolution: f32) -> f32 {
    if resolution.is_finite() {
        resolution.clamp(0.01, 1.0)
    } else {
        0.5
    }
}

/// The field's size for a viewport: `resolution` of it, 1 texel at least,
/// [`MAX_FIELD_SIDE`] at most.
pub(crate) fn field_size(viewport: Vec2, resolution: f32) -> UVec2 {
    (viewport * usable_resolution(resolution))
        .ceil()
        .as_uvec2()
        .clamp(UVec2::ONE, UVec2::splat(MAX_FIELD_SIDE))
}

/// A composite tile's side in field texels for a field `resolution` of
/// the viewport: about [`TILE_PIXELS`], and 2 at least (the light pass
/// marks a texel's tiles by the corners one texel off).
pub(super) fn tile_texels(resolution: f32) -> u32 {
    ((TILE_PIXELS * usable_resolution(resolution)).round() as u32).max(2)
}

/// Composite tiles across and down a `field` of `tile`-texel tiles (the
/// last row and column may be cut short).
pub(super) fn tile_grid(field: UVec2, tile: u32) -> UVec2 {
    UVec2::new(field.x.div_ceil(tile), field.y.div_ceil(tile))
}

/// How many jump-flood steps a field whose longest side is `side` takes
/// to know clearances up to `reach` texels. The steps halve down to 1
/// (n of them, 2^(n-1) first, reach `2^n - 1`): as few as reach that, at
/// least one, and at most `floor(log2(side))` (the first at least half
/// the side). Each jump is a pass over the whole field, and the march
/// needs no more than that.
pub(crate) fn jumps(side: u32, reach: f32) -> u32 {
    let most = side.max(1).ilog2().min(MAX_JUMPS as u32);
    let reach = if reach.is_nan() {
        f32::MAX
    } else {
        reach.max(1.0)
    };
    (0..most)
        .find(|&n| ((1u32 << n) - 1) as f32 >= reach)
        .unwrap_or(most)
}

/// Ray-march steps a ray across the field takes at most where nothing is
/// near it: the field's reach is at least its diagonal over this.
pub(super) const OPEN_STEPS: f32 = 16.0;

/// The clearance a frame's field must know (texels): enough for a ray
/// across open ground in [`OPEN_STEPS`] steps, and at least the least
/// clearance that leaves each light whole in the penumbra estimate
/// (k·h/t with k = 1/spread): a point light's or spot's radius, a
/// directional light's spread over the longest ray. Below it, a clearance
/// cut short would dim open ground.
pub(super) fn reach_wanted(lights: &[GpuLight], longest: f32) -> f32 {
    lights
        .iter()
        .map(|l| {
            if l.at[3] == 2.0 {
                l.at[2] * longest
            } else {
                l.at[2]
            }
        })
        .fold(longest / OPEN_STEPS, f32::max)
}

/// A frame's lights in field texels. Lights at no finite place are
/// left out; a size, colour, intensity or range that is not a finite
/// number counts as none (so a bad value dims or hardens one light, never
/// the frame).
pub(super) fn gpu_lights(lights: &[LightDraw], to_field: &Affine2) -> Vec<GpuLight> {
    let scale = to_field.matrix2.x_axis.length();
    let finite = |v: f32| if v.is_finite() { v.max(0.0) } else { 0.0 };
    lights
        .iter()
        .filter_map(|d| {
            let l = &d.light;
            let at = to_field.transform_point2(d.world.translation.truncate());
            if !at.is_finite() {
                return None;
            }
            let down = d.world.transform_vector3(Vec3::Y).truncate();
            let dir = to_field.transform_vector2(down).normalize_or(Vec2::Y);
            let radius = finite(l.radius);
            let (kind, size, cone) = match l.kind {
                LightKind::Point => (0.0, radius * scale, [0.0, 1.0]),
                LightKind::Spot { inner, outer } => {
                    let (ci, co) = (finite(inner).cos(), finite(outer).cos());
                    (1.0, radius * scale, [co, 1.0 / (ci - co).max(1e-4)])
                }
                LightKind::Directional => (2.0, radius.min(1.5).tan(), [0.0, 1.0]),
            };
            let c = l.color.to_array().map(finite);
            let i = finite(l.intensity);
            let range = l.range.map_or(0.0, finite) * scale;
            Some(GpuLight {
                at: [at.x, at.y, finite(size), kind],
                dir: [dir.x, dir.y, cone[0], cone[1]],
                color: [c[0] * i, c[1] * i, c[2] * i, finite(range)],
            })
        })
        .take(MAX_LIGHTS_2D)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn jumps_halve_to_one_as_far_as_asked() {
        let all = f32::INFINITY;
        // 256 down to 1.
        assert_eq!(jumps(640, all), 9);
        assert_eq!(jumps(512, all), 9);
        assert_eq!(jumps(1, all), 0);
        for side in [2u32, 3, 100, 640, 1023, 4096] {
            let n = jumps(side, all);
            assert!(n as f32 <= (side as f32).log2());
            assert!((1u32 << n) > side / 2, "{side}");
        }
        // The fewest whose reach, 2^n - 1, is as far as asked: 16 down
        // to 1 reach 31.
        assert_eq!(jumps(320, 22.95), 5);
        assert_eq!(jumps(320, 31.0), 5);
        assert_eq!(jumps(320, 31.5), 6);
        assert_eq!(jumps(320, 0.0), 1, "one jump at least");
        assert_eq!(jumps(320, f32::NAN), 8);
    }

    #[test]
    fn reach_covers_open_ground_and_every_light() {
        let light = |size: f32, kind: f32| GpuLight {
            at: [0.0, 0.0, size, kind],
            dir: [0.0; 4],
            color: [1.0; 4],
        };
        // A 320x180 field: rays cross open ground in 16 steps.
        let longest = UVec2::new(320, 180).as_vec2().length();
        let open = longest / OPEN_STEPS;
        assert_eq!(reach_wanted(&[], longest), open);
        assert_eq!(reach_wanted(&[light(2.5, 0.0)], longest), open);
        // A spot of radius 40 texels, a sun 0.2 wide (tangent).
        assert_eq!(reach_wanted(&[light(40.0, 1.0)], longest), 40.0);
        let sun = reach_wanted(&[light(2.5, 0.0), light(0.2, 2.0)], longest);
        assert!((sun - 0.2 * longest).abs() < 1e-3, "{sun}");
    }

    #[test]
    fn bad_light_values_make_finite_lights() {
        use crate::primitive::Light;
        let mut bad = Light::new(
            LightKind::Spot {
                inner: f32::NAN,
                outer: 1.0,
            },
            f32::INFINITY,
        );
        bad.radius = f32::NAN;
        bad.range = Some(f32::NEG_INFINITY);
        bad.color = Vec3::new(f32::NAN, 1.0, -2.0);
        let at = |x: f32| LightDraw {
            light: bad,
            world: glam::Affine3A::from_translation(Vec3::new(x, 5.0, 0.0)),
        };
        let lights = gpu_lights(&[at(f32::NAN), at(3.0)], &Affine2::IDENTITY);
        assert_eq!(lights.len(), 1, "the light at no place is left out");
        let l = lights[0];
        for v in l.at.iter().chain(&l.dir).chain(&l.color) {
            assert!(v.is_finite(), "{l:?}");
        }
        assert_eq!(l.at[..3], [3.0, 5.0, 0.0]);
        // 65 lights: the first 64 are taken.
        let many: Vec<LightDraw> = (0..65).map(|i| at(i as f32)).collect();
        assert_eq!(gpu_lights(&many, &Affine2::IDENTITY).len(), MAX_LIGHTS_2D);
    }

    #[test]
    fn field_size_is_bounded() {
        assert_eq!(
            field_size(Vec2::new(1280.0, 720.0), 0.5),
            UVec2::new(640, 360)
        );
        assert_eq!(
            field_size(Vec2::new(1280.0, 720.0), f32::NAN),
            UVec2::new(640, 360)
        );
        assert_eq!(field_size(Vec2::new(1e6, 3.0), 1.0), UVec2::new(4096, 3));
        assert_eq!(field_size(Vec2::new(10.0, 10.0), 0.0), UVec2::ONE);
        // Tiles of about 32 pixels, 2 texels at least.
        assert_eq!(tile_texels(0.25), 8);
        assert_eq!(tile_texels(0.125), 4);
        assert_eq!(tile_texels(1.0), 32);
        assert_eq!(tile_texels(0.01), 2);
        assert_eq!(tile_texels(f32::NAN), 16);
    }
}
