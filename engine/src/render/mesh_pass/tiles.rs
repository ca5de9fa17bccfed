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
        LightKind::Point => {
            for k in 0..8 {
                let corner = Vec3::new(
                    if k & 1 == 0 { -1.0 } else { 1.0 },
                    if k & 2 == 0 { -1.0 } else { 1.0 },
                    if k & 4 == 0 { -1.0 } else { 1.0 },
                );
                points.push(pos + corner * range);
            }
        }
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
    let corners = (0..8).map(|k| {
        Vec3::new(
            if k & 1 == 0 { b.min.x } else { b.max.x },
            if k & 2 == 0 { b.min.y } else { b.max.y },
            if k & 4 == 0 { b.min.z } else { b.max.z },
        )
    });
    let (mut lo, mut hi) = (Vec2::splat(f32::MAX), Vec2::splat(f32::MIN));
    for p in corners {
        let c: Vec4 = *clip * p.extend(1.0);
        if !c.is_finite() || c.w <= 1e-4 {
            // Behind the eye: no bounds worth having.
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

/// The tiles of a `size` target for `lights` (the first [`MAX_LIGHTS`])
/// seen through `clip`, `scene` bounding every mesh: one tile when no
/// light has bounds, else a grid whose tiles each list the lights
/// overlapping them, neighbours in a row with the same list joined.
pub(super) fn tiles(lights: &[LightDraw], clip: &Mat4, size: UVec2, scene: Aabb) -> Vec<Tile> {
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
    let bounded = reaches.iter().any(|r| !matches!(r, Some(None)));
    if !bounded || size.x < COLUMNS || size.y < ROWS {
        return vec![Tile {
            rect: [0, 0, size.x, size.y],
            gpu: list(&|_| true),
        }];
    }
    let edge = |k: u32, n: u32, side: u32| k * side / n;
    let mut out: Vec<Tile> = Vec::new();
    for row in 0..ROWS {
        let (y0, y1) = (edge(row, ROWS, size.y), edge(row + 1, ROWS, size.y));
        for col in 0..COLUMNS {
            let (x0, x1) = (edge(col, COLUMNS, size.x), edge(col + 1, COLUMNS, size.x));
            let gpu = list(&|r: &[f32; 4]| {
                r[0] < x1 as f32 && r[2] > x0 as f32 && r[1] < y1 as f32 && r[3] > y0 as f32
            });
            match out.last_mut() {
                Some(t) if col > 0 && t.gpu == gpu => t.rect[2] = x1 - t.rect[0],
                _ => out.push(Tile {
                    rect: [x0, y0, x1 - x0, y1 - y0],
                    gpu,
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
        let lit_tiles = tiles(&[spot_at(-4.0, Some(4.0))], &clip, size, everything());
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
        let none = tiles(&[spot_at(-4.0, Some(4.0))], &clip, size, ground);
        assert!(none.iter().all(|t| t.gpu.count[0] == 0), "{none:?}");
        for unbounded in [spot_at(-4.0, None), spot_at(-4.0, Some(f32::NAN))] {
            let alone = tiles(&[unbounded], &clip, size, everything());
            assert_eq!(alone.len(), 1);
            assert_eq!(alone[0].gpu.count[0], 1);
            let mixed = tiles(
                &[unbounded, spot_at(4.0, Some(4.0))],
                &clip,
                size,
                everything(),
            );
            assert!(mixed.len() > 1);
            assert!(
                mixed
                    .iter()
                    .all(|t| t.gpu.count[0] >= 1 && t.gpu.lights[0] == 0)
            );
        }
    }
}
