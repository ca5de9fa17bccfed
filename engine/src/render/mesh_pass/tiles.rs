//! Which lights can reach which part of the target: the 3D pass is drawn
//! tile by tile (a scissor each), each tile's shader looping over only
//! the lights whose bounds overlap it.
//!
//! On a software rasterizer every branch of a shader runs under a mask,
//! so a light that reaches a tenth of the screen still costs its whole
//! shading (and shadow lookups) at every pixel; a loop whose count is a
//! uniform is compiled for that count, so a tile no light reaches pays
//! nothing for lights at all. Lights without bounds (the sun, a point or
//! spot light without a range) overlap every tile; a frame whose lights
//! all do is one tile.

use bytemuck::{Pod, Zeroable};
use glam::{Mat4, UVec2, Vec2, Vec3, Vec4};

use super::MAX_LIGHTS;
use crate::mesh::Aabb;
use crate::primitive::LightKind;
use crate::render::batch::LightDraw;

/// Tile columns and rows when some light has bounds.
const COLUMNS: u32 = 8;
const ROWS: u32 = 4;
/// Tiles a frame has at most.
pub(super) const MAX_TILES: usize = (COLUMNS * ROWS) as usize;

/// mesh.wgsl's `Tile`: how many lights and which.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Pod, Zeroable)]
pub(super) struct TileGpu {
    pub count: [u32; 4],
    pub lights: [u32; MAX_LIGHTS],
}

/// A part of the target and the lights that reach it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) struct Tile {
    /// Pixels: x, y, width, height.
    pub rect: [u32; 4],
    pub gpu: TileGpu,
    /// A shadow may fall in it (see `shadow_reach`): its pixels read the
    /// shadow maps. Elsewhere the pipeline has no map code at all.
    pub shadowed: bool,
}

/// The pixel rectangle `light` can reach through `clip` (world to clip)
/// on a `size` target, where `scene` bounds every mesh: `Some(None)` when
/// it has no bounds, `None` when it reaches no pixel.
fn reach(light: &LightDraw, clip: &Mat4, size: UVec2, scene: Aabb) -> Option<Option<[f32; 4]>> {
    let pos = light.position();
    let dir = light.direction();
    let Some(range) = light.light.range.filter(|r| r.is_finite() && *r > 0.0) else {
        return Some(None);
    };
    let mut points = Vec::with_capacity(9);
    match light.light.kind {
        LightKind::Directional => return Some(None),
        LightKind::Point => points.extend(
            Aabb {
                min: pos - range,
                max: pos + range,
            }
            .corners(),
        ),
        LightKind::Spot { outer, .. } => {
            if outer >= 1.2 {
                return Some(None);
            }
            // The cone cut at the range along its axis holds the lit
            // region; an octagon round its base circle holds the circle.
            let radius = range * outer.max(0.0).tan() / (std::f32::consts::PI / 8.0).cos();
            let u = dir.any_orthonormal_vector();
            let v = dir.cross(u);
            points.push(pos);
            for k in 0..8 {
                let a = k as f32 * std::f32::consts::FRAC_PI_4;
                points.push(pos + dir * range + (u * a.cos() + v * a.sin()) * radius);
            }
        }
    }
    // What it lights is in its box and in the meshes' box.
    let b = Aabb::of(&points);
    let b = Aabb {
        min: b.min.max(scene.min),
        max: b.max.min(scene.max),
    };
    if b.is_empty() {
        return None;
    }
    pixel_rect(b.corners(), clip, size)
}

/// The pixel rectangle round `points` seen through `clip` on a `size`
/// target, clipped to it: `Some(None)` when a point is behind the eye
/// (no bounds worth having), `None` when the rectangle misses the target.
pub(super) fn pixel_rect(
    points: impl IntoIterator<Item = Vec3>,
    clip: &Mat4,
    size: UVec2,
) -> Option<Option<[f32; 4]>> {
    let (mut lo, mut hi) = (Vec2::splat(f32::MAX), Vec2::splat(f32::MIN));
    for p in points {
        let c: Vec4 = *clip * p.extend(1.0);
        if !c.is_finite() || c.w <= 1e-4 {
            return Some(None);
        }
        let ndc = c.truncate() / c.w;
        let px = Vec2::new((ndc.x + 1.0) * 0.5, (1.0 - ndc.y) * 0.5) * size.as_vec2();
        lo = lo.min(px);
        hi = hi.max(px);
    }
    let lo = lo.max(Vec2::ZERO);
    let hi = hi.min(size.as_vec2());
    if lo.x >= hi.x || lo.y >= hi.y {
        return None;
    }
    Some(Some([lo.x, lo.y, hi.x, hi.y]))
}

/// True when the pixel rectangle `r` (x0, y0, x1, y1) overlaps the
/// pixels `x0..x1`, `y0..y1`.
pub(super) fn overlaps(r: &[f32; 4], [x0, y0, x1, y1]: [u32; 4]) -> bool {
    r[0] < x1 as f32 && r[2] > x0 as f32 && r[1] < y1 as f32 && r[3] > y0 as f32
}

/// The tiles of a `size` target for `lights` (the first [`MAX_LIGHTS`])
/// seen through `clip`, `scene` bounding every mesh, shadows falling
/// only inside the pixel rectangle `shadowed` (`None`: nowhere). With no
/// light that has bounds, the target is one tile, or five round the
/// shadowed rectangle (the bands above and below it, and left of, over
/// and right of it); else a grid whose tiles each list the lights
/// overlapping them, neighbours in a row alike joined.
pub(super) fn tiles(
    lights: &[LightDraw],
    clip: &Mat4,
    size: UVec2,
    scene: Aabb,
    shadowed: Option<[f32; 4]>,
) -> Vec<Tile> {
    let reaches: Vec<Option<Option<[f32; 4]>>> = lights
        .iter()
        .take(MAX_LIGHTS)
        .map(|l| reach(l, clip, size, scene))
        .collect();
    let list = |overlaps: &dyn Fn(&[f32; 4]) -> bool| {
        let mut gpu = TileGpu::default();
        let mut n = 0;
        for (i, r) in reaches.iter().enumerate() {
            let hit = match r {
                None => false,
                Some(None) => true,
                Some(Some(rect)) => overlaps(rect),
            };
            if hit {
                gpu.lights[n] = i as u32;
                n += 1;
            }
        }
        gpu.count[0] = n as u32;
        gpu
    };
    let in_shadow = |edges: [u32; 4]| shadowed.is_some_and(|r| overlaps(&r, edges));
    let bounded = reaches.iter().any(|r| !matches!(r, Some(None)));
    if !bounded || size.x < COLUMNS || size.y < ROWS {
        let gpu = list(&|_| true);
        let Some(r) = shadowed.filter(|_| size.x > 0 && size.y > 0) else {
            return vec![Tile {
                rect: [0, 0, size.x, size.y],
                gpu,
                shadowed: false,
            }];
        };
        // Whole pixels round the rectangle, within the target.
        let x0 = (r[0].floor().max(0.0) as u32).min(size.x);
        let y0 = (r[1].floor().max(0.0) as u32).min(size.y);
        let x1 = (r[2].ceil().max(0.0) as u32).clamp(x0, size.x);
        let y1 = (r[3].ceil().max(0.0) as u32).clamp(y0, size.y);
        let parts = [
            ([0, 0, size.x, y0], false),
            ([0, y0, x0, y1], false),
            ([x0, y0, x1, y1], true),
            ([x1, y0, size.x, y1], false),
            ([0, y1, size.x, size.y], false),
        ];
        return parts
            .iter()
            .filter(|([x0, y0, x1, y1], _)| x1 > x0 && y1 > y0)
            .map(|&([x0, y0, x1, y1], shadowed)| Tile {
                rect: [x0, y0, x1 - x0, y1 - y0],
                gpu,
                shadowed,
            })
            .collect();
    }
    let edge = |k: u32, n: u32, side: u32| k * side / n;
    let mut out: Vec<Tile> = Vec::new();
    for row in 0..ROWS {
        let (y0, y1) = (edge(row, ROWS, size.y), edge(row + 1, ROWS, size.y));
        for col in 0..COLUMNS {
            let (x0, x1) = (edge(col, COLUMNS, size.x), edge(col + 1, COLUMNS, size.x));
            let gpu = list(&|r: &[f32; 4]| overlaps(r, [x0, y0, x1, y1]));
            let shadowed = in_shadow([x0, y0, x1, y1]);
            match out.last_mut() {
                Some(t) if col > 0 && t.gpu == gpu && t.shadowed == shadowed => {
                    t.rect[2] = x1 - t.rect[0];
                }
                _ => out.push(Tile {
                    rect: [x0, y0, x1 - x0, y1 - y0],
                    gpu,
                    shadowed,
                }),
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::primitive::Light;
    use crate::view::Camera3d;
    use glam::{Affine3A, Quat};

    fn everything() -> Aabb {
        Aabb {
            min: Vec3::splat(-100.0),
            max: Vec3::splat(100.0),
        }
    }

    fn spot_at(x: f32, range: Option<f32>) -> LightDraw {
        let mut light = Light::new(
            LightKind::Spot {
                inner: 0.2,
                outer: 0.3,
            },
            1.0,
        );
        light.range = range;
        LightDraw {
            light,
            world: Affine3A::from_rotation_translation(
                Quat::from_rotation_arc(Vec3::NEG_Z, Vec3::NEG_Y),
                Vec3::new(x, 3.0, 0.0),
            ),
        }
    }

    /// A ranged spot to the left lists only in left tiles; one without a
    /// range, or a sun, makes the frame one tile; the tiles cover the
    /// target exactly.
    #[test]
    fn ranged_lights_list_only_where_they_reach() {
        let size = UVec2::new(800, 400);
        let cam = Camera3d::perspective(Vec3::new(0.0, 6.0, 8.0), Vec3::ZERO, 0.9);
        let clip = cam.clip_from_world(size);
        let lit_tiles = tiles(&[spot_at(-4.0, Some(4.0))], &clip, size, everything(), None);
        let area: u32 = lit_tiles.iter().map(|t| t.rect[2] * t.rect[3]).sum();
        assert_eq!(area, size.x * size.y);
        let lit: Vec<&Tile> = lit_tiles.iter().filter(|t| t.gpu.count[0] == 1).collect();
        assert!(!lit.is_empty());
        assert!(lit.iter().all(|t| t.rect[0] < size.x / 2), "{lit:?}");
        // The light's own pixel is in a lit tile.
        let p = clip.project_point3(Vec3::new(-4.0, 0.0, 0.0));
        let px = Vec2::new((p.x + 1.0) * 0.5 * 800.0, (1.0 - p.y) * 0.5 * 400.0);
        assert!(lit.iter().any(|t| {
            px.x >= t.rect[0] as f32
                && px.x < (t.rect[0] + t.rect[2]) as f32
                && px.y >= t.rect[1] as f32
                && px.y < (t.rect[1] + t.rect[3]) as f32
        }));
        // Over no mesh: in no tile.
        let ground = Aabb {
            min: Vec3::new(2.0, -0.1, -1.0),
            max: Vec3::new(6.0, 0.0, 1.0),
        };
        let none = tiles(&[spot_at(-4.0, Some(4.0))], &clip, size, ground, None);
        assert!(none.iter().all(|t| t.gpu.count[0] == 0), "{none:?}");
        for unbounded in [spot_at(-4.0, None), spot_at(-4.0, Some(f32::NAN))] {
            let alone = tiles(&[unbounded], &clip, size, everything(), None);
            assert_eq!(alone.len(), 1);
            assert_eq!(alone[0].gpu.count[0], 1);
            let mixed = tiles(
                &[unbounded, spot_at(4.0, Some(4.0))],
                &clip,
                size,
                everything(),
                None,
            );
            assert!(mixed.len() > 1);
            assert!(
                mixed
                    .iter()
                    .all(|t| t.gpu.count[0] >= 1 && t.gpu.lights[0] == 0)
            );
        }
    }

    /// Under a sun, a shadowed rectangle makes five tiles round it that
    /// cover the target once; only the one over it is shadowed. With a
    /// ranged light's grid, the grid's tiles over it are.
    #[test]
    fn shadowed_tiles_are_those_over_the_rectangle() {
        let size = UVec2::new(800, 400);
        let cam = Camera3d::perspective(Vec3::new(0.0, 6.0, 8.0), Vec3::ZERO, 0.9);
        let clip = cam.clip_from_world(size);
        let sun = LightDraw {
            light: Light::new(LightKind::Directional, 3.0),
            world: Affine3A::IDENTITY,
        };
        let five = tiles(
            &[sun],
            &clip,
            size,
            everything(),
            Some([100.5, 50.0, 300.0, 120.2]),
        );
        assert_eq!(five.len(), 5);
        let area: u32 = five.iter().map(|t| t.rect[2] * t.rect[3]).sum();
        assert_eq!(area, size.x * size.y);
        let shadowed: Vec<[u32; 4]> = five.iter().filter(|t| t.shadowed).map(|t| t.rect).collect();
        assert_eq!(shadowed, [[100, 50, 200, 71]]);
        assert!(five.iter().all(|t| t.gpu.count[0] == 1));
        // A rectangle over the whole target: one tile, shadowed.
        let all = tiles(
            &[sun],
            &clip,
            size,
            everything(),
            Some([0.0, 0.0, 800.0, 400.0]),
        );
        assert_eq!(all.len(), 1);
        assert!(all[0].shadowed && all[0].rect == [0, 0, 800, 400]);
        let none = tiles(&[sun], &clip, size, everything(), None);
        assert!(none.len() == 1 && !none[0].shadowed);
        let grid = tiles(
            &[sun, spot_at(-4.0, Some(4.0))],
            &clip,
            size,
            everything(),
            Some([0.0, 0.0, 90.0, 90.0]),
        );
        let area: u32 = grid.iter().map(|t| t.rect[2] * t.rect[3]).sum();
        assert_eq!(area, size.x * size.y);
        let shadowed: Vec<[u32; 4]> = grid.iter().filter(|t| t.shadowed).map(|t| t.rect).collect();
        assert_eq!(shadowed, [[0, 0, 100, 100]]);
    }
}
