//! Where a frame's shadows can fall, worked out on the CPU before the 3D
//! pass: the pixels outside are drawn by a pipeline without the shadow
//! maps' code, and casters that shadow nothing are left out of the maps.
//!
//! On a software rasterizer the map lookup's code costs every pixel it is
//! compiled for, run or not (benches/README.md, `walk3d`): a sun over a
//! lawn paid for it at every pixel of the lawn, though only the crate's
//! shadow needed it. Each caster's shadow lies in a volume — its box
//! swept away from the light until it leaves the box round every mesh —
//! and nothing outside every caster's volume is in shadow. The pixels
//! those volumes cover are one rectangle (a game's casters mostly stand
//! together); a flat caster swept nowhere (a ground at the bottom of the
//! scene) cannot shadow even itself, and casts nothing: it is left out of
//! the maps and of the box the maps are fitted to.

use glam::{Mat4, UVec2, Vec3, Vec4};

use super::tiles::pixel_rect;
use crate::mesh::Aabb;
use crate::primitive::LightKind;
use crate::render::batch::LightDraw;

/// One caster: its box in the world, whether its mesh is flat (all in
/// one plane, see [`crate::mesh::is_flat`]) and whether it can shadow
/// itself (not when flat, nor when a one-sided convex solid).
#[derive(Clone, Copy, Debug)]
pub(super) struct Caster {
    pub bounds: Aabb,
    pub flat: bool,
    pub shadows_itself: bool,
}

/// Above this many casters the 3D pass does not test each mesh against
/// every other's shadow (every mesh then reads the maps in the shadowed
/// tiles): the test is a few boxes each, but the pass's CPU time at
/// 10,000 cubes is 3-4 ms all told.
const RECEIVER_TEST_LIMIT: usize = 1024;

/// What a caster can shadow for one light.
enum Volume {
    /// Nothing (a flat caster at the scene's edge).
    Nothing,
    /// What lies in the hull of these points.
    Hull([Vec3; 16]),
    /// It cannot be bounded (the light inside the caster's box, a box
    /// that is not finite).
    Everything,
}

/// How far from `p` along `dir` the ray leaves `scene`.
fn exit(p: Vec3, dir: Vec3, scene: Aabb) -> f32 {
    let mut t = f32::INFINITY;
    for i in 0..3 {
        let d = dir[i];
        if d.abs() > 1e-12 {
            let wall = if d > 0.0 { scene.max[i] } else { scene.min[i] };
            t = t.min((wall - p[i]) / d);
        }
    }
    t.max(0.0)
}

/// The volume `light` can be hidden from behind `caster`, within
/// `scene`.
fn volume(light: &LightDraw, caster: Caster, scene: Aabb) -> Volume {
    let b = caster.bounds;
    if !(b.min.is_finite() && b.max.is_finite() && scene.min.is_finite() && scene.max.is_finite()) {
        return Volume::Everything;
    }
    let corners = b.corners();
    let mut hull = [Vec3::ZERO; 16];
    hull[..8].copy_from_slice(&corners);
    match light.light.kind {
        LightKind::Directional => {
            let l = light.direction();
            let t = corners
                .iter()
                .map(|&c| exit(c, l, scene))
                .fold(0.0, f32::max);
            if !t.is_finite() {
                return Volume::Everything;
            }
            if caster.flat && t <= (scene.max - scene.min).max_element() * 1e-5 {
                return Volume::Nothing;
            }
            for (h, &c) in hull[8..].iter_mut().zip(&corners) {
                *h = c + l * t;
            }
        }
        LightKind::Spot { .. } | LightKind::Point => {
            // The box scaled from the light by m holds every point behind
            // it as far as the scene reaches (the copies scaled by 1 to m
            // fill the hull of the first and the last).
            let p = light.position();
            let d = p.distance(p.clamp(b.min, b.max));
            let reach = (scene.max - scene.min).length();
            if d.is_nan() || d <= 1e-3 || !p.is_finite() {
                return Volume::Everything;
            }
            let m = 1.0 + reach / d;
            for (h, &c) in hull[8..].iter_mut().zip(&corners) {
                *h = p + (c - p) * m;
            }
        }
    }
    Volume::Hull(hull)
}

/// `casters` (each mesh's, `None` for a mesh that casts none) less those
/// that shadow nothing within `scene` under any of `lights`: a flat
/// caster that every light sweeps out of the scene at once (a ground
/// under everything), and every caster when there is no light.
pub(super) fn casting(
    lights: &[LightDraw],
    casters: &[Option<Caster>],
    scene: Aabb,
) -> Vec<Option<Caster>> {
    casters
        .iter()
        .map(|c| {
            c.filter(|&c| {
                lights
                    .iter()
                    .any(|l| !c.flat || !matches!(volume(l, c, scene), Volume::Nothing))
            })
        })
        .collect()
}

/// Where a frame's shadows can fall.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct Reach {
    /// The pixel rectangle they may fall in (`None`: nowhere).
    pub rect: Option<[f32; 4]>,
    /// The camera's view depths they may fall between (`None`: any; near
    /// past far where they fall nowhere).
    pub depths: Option<(f32, f32)>,
    /// For each mesh, whether a shadow may fall on it: one no other
    /// caster's shadow reaches, and that cannot shadow itself, is drawn
    /// without the maps' code even where the rectangle covers it.
    pub receives: Vec<bool>,
}

/// The box round every point.
const EVERYWHERE: Aabb = Aabb {
    min: Vec3::NEG_INFINITY,
    max: Vec3::INFINITY,
};

/// Where the shadows of `lights` (those `mapped`, the ones with maps)
/// can fall on a `size` target seen through `clip`: `casters` holds each
/// mesh's caster (`None` for a mesh that casts none), `meshes` each
/// mesh's box, `scene` the box round them all; `view_row` gives a point's
/// view depth (`view_row · (p, 1)`).
#[allow(clippy::too_many_arguments)]
pub(super) fn reach(
    lights: &[LightDraw],
    mapped: &[bool],
    casters: &[Option<Caster>],
    meshes: &[Aabb],
    scene: Aabb,
    clip: &Mat4,
    view_row: Vec4,
    size: UVec2,
) -> Reach {
    let full = [0.0, 0.0, size.x as f32, size.y as f32];
    let mut rect: Option<[f32; 4]> = None;
    let mut depths = Some((f32::INFINITY, f32::NEG_INFINITY));
    let shining: Vec<&LightDraw> = lights
        .iter()
        .zip(mapped)
        .filter_map(|(l, &m)| m.then_some(l))
        .collect();
    let tested = casters.iter().flatten().count() <= RECEIVER_TEST_LIMIT;
    // Each caster's shadow volume, as a box.
    let mut volumes = vec![Aabb::EMPTY; if tested { casters.len() } else { 0 }];
    'casters: for (i, caster) in casters.iter().enumerate() {
        let Some(caster) = caster else { continue };
        for light in &shining {
            if !tested && rect == Some(full) && depths.is_none() {
                // Every pixel at every depth may be shadowed.
                break 'casters;
            }
            let (points, seen) = match volume(light, *caster, scene) {
                Volume::Nothing => continue,
                Volume::Everything => {
                    depths = None;
                    (None, Some(None))
                }
                Volume::Hull(points) => {
                    if let Some((near, far)) = &mut depths {
                        for p in points {
                            let d = view_row.dot(p.extend(1.0));
                            *near = near.min(d);
                            *far = far.max(d);
                        }
                    }
                    let seen = if rect == Some(full) {
                        None
                    } else {
                        pixel_rect(points, clip, size)
                    };
                    (Some(points), seen)
                }
            };
            if let Some(v) = volumes.get_mut(i) {
                *v = v.union(points.map_or(EVERYWHERE, |p| Aabb::of(&p)));
            }
            match seen {
                Some(None) => rect = Some(full),
                Some(Some(r)) => {
                    rect = Some(rect.map_or(r, |u| {
                        [
                            u[0].min(r[0]),
                            u[1].min(r[1]),
                            u[2].max(r[2]),
                            u[3].max(r[3]),
                        ]
                    }));
                }
                None => {}
            }
        }
    }
    // No volume leaves the range empty (near past far); one whose depths
    // are not numbers leaves no range at all.
    if rect.is_some()
        && depths.is_some_and(|(near, far)| near.is_nan() || far.is_nan() || near > far)
    {
        depths = None;
    }
    let receives = if tested {
        // What every caster before and after each one shadows.
        let mut after = vec![Aabb::EMPTY; volumes.len() + 1];
        for i in (0..volumes.len()).rev() {
            after[i] = after[i + 1].union(volumes[i]);
        }
        let mut before = Aabb::EMPTY;
        let mut receives = Vec::with_capacity(meshes.len());
        for (i, (mesh, caster)) in meshes.iter().zip(casters).enumerate() {
            let own = caster
                .filter(|c| c.shadows_itself)
                .map_or(Aabb::EMPTY, |_| volumes[i]);
            let others = before.union(after[i + 1]).union(own);
            let finite = mesh.min.is_finite() && mesh.max.is_finite();
            receives.push(!finite || (!others.is_empty() && others.overlaps(mesh)));
            before = before.union(volumes[i]);
        }
        receives
    } else {
        vec![rect.is_some(); meshes.len()]
    };
    Reach {
        rect,
        depths,
        receives,
    }
}

#[cfg(test)]
mod tests {
    use super::super::shadow_plan::tests::sun;
    use super::*;
    use crate::primitive::Light;
    use crate::view::Camera3d;
    use glam::Affine3A;

    fn cube_at(p: Vec3) -> Caster {
        Caster {
            bounds: Aabb {
                min: p - 0.5,
                max: p + 0.5,
            },
            flat: false,
            shadows_itself: false,
        }
    }

    /// A sun straight down over a crate on a lawn: the lawn throws
    /// nothing, the crate's shadow falls in a rectangle round the crate
    /// and its foot, which holds the pixel under its centre and misses
    /// the lawn's corners; a light without maps, or none, shadows nowhere.
    #[test]
    fn shadows_fall_round_what_casts_them() {
        let size = UVec2::new(640, 360);
        let cam = Camera3d::perspective(Vec3::new(0.0, 6.0, 9.0), Vec3::ZERO, 0.9);
        let clip = cam.clip_from_world(size);
        let lawn = Caster {
            bounds: Aabb {
                min: Vec3::new(-12.0, 0.0, -12.0),
                max: Vec3::new(12.0, 0.0, 12.0),
            },
            flat: true,
            shadows_itself: false,
        };
        let crate_ = cube_at(Vec3::new(0.0, 0.5, 0.0));
        let scene = lawn.bounds.union(crate_.bounds);
        let lights = [sun(Vec3::NEG_Y)];
        let row = -cam.view().row(2);
        let cast = casting(&lights, &[Some(lawn), None, Some(crate_)], scene);
        assert_eq!(
            cast.iter().map(Option::is_some).collect::<Vec<_>>(),
            [false, false, true]
        );
        let both = [Some(lawn), Some(crate_)];
        let boxes = [lawn.bounds, crate_.bounds];
        let got = reach(
            &lights,
            &[true],
            &[None, Some(crate_)],
            &boxes,
            scene,
            &clip,
            row,
            size,
        );
        // The lawn is in the crate's shadow; the crate (convex) in none.
        assert_eq!(got.receives, [true, false]);
        let r = got.rect.expect("the crate shadows the lawn");
        // The crate's box (its centre 10.8 from the eye) swept down a
        // unit: from its nearest corner (0.97 nearer) to its swept
        // farthest (0.97 farther, the sweep's drop adding 0.5 more).
        let (near, far) = got.depths.unwrap();
        assert!(
            (near - 9.85).abs() < 0.01 && (far - 11.79).abs() < 0.01,
            "{near} {far}"
        );
        // Nothing casting: nowhere, at no depth.
        let bare = reach(
            &lights,
            &[true],
            &[None],
            &boxes[..1],
            scene,
            &clip,
            row,
            size,
        );
        assert!(bare.rect.is_none() && bare.depths.is_some_and(|(n, f)| n > f));
        let foot = clip.project_point3(Vec3::ZERO);
        let px = ((foot.x + 1.0) * 320.0, (1.0 - foot.y) * 180.0);
        assert!(
            r[0] < px.0 && px.0 < r[2] && r[1] < px.1 && px.1 < r[3],
            "{r:?}"
        );
        assert!(r[2] - r[0] < 200.0 && r[3] - r[1] < 200.0, "{r:?}");
        // A lawn tilted (not flat) may shadow itself: everywhere it is.
        let bumpy = Caster {
            flat: false,
            shadows_itself: true,
            ..lawn
        };
        let all = reach(
            &lights,
            &[true],
            &[Some(bumpy)],
            &boxes[..1],
            scene,
            &clip,
            row,
            size,
        );
        assert!(all.rect.is_some_and(|r| r[2] - r[0] > 600.0));
        assert_eq!(all.receives, [true]);
        let unmapped = reach(&lights, &[false], &both, &boxes, scene, &clip, row, size);
        assert_eq!(
            (unmapped.rect, unmapped.receives),
            (None, vec![false, false])
        );
        // A second crate under the first: in its shadow.
        let high = cube_at(Vec3::new(0.0, 2.5, 0.0));
        let stack = [Some(high), Some(crate_)];
        let got = reach(
            &lights,
            &[true],
            &stack,
            &[high.bounds, crate_.bounds],
            scene.union(high.bounds),
            &clip,
            row,
            size,
        );
        assert_eq!(got.receives, [false, true]);
        assert!(casting(&[], &[Some(crate_)], scene)[0].is_none());
        // A light inside the box: everything.
        let lamp = LightDraw {
            light: Light::new(LightKind::Point, 3.0),
            world: Affine3A::from_translation(Vec3::new(0.0, 0.5, 0.0)),
        };
        let inside = reach(
            &[lamp],
            &[true],
            &[Some(crate_)],
            &boxes[1..],
            scene,
            &clip,
            row,
            size,
        );
        let want = Reach {
            rect: Some([0.0, 0.0, 640.0, 360.0]),
            depths: None,
            receives: vec![false],
        };
        assert_eq!(inside, want);
    }

    /// A slanting sun sweeps the crate's box down to the lawn along its
    /// way: the rectangle reaches over where the shadow lands.
    #[test]
    fn a_slanting_sun_sweeps_to_the_ground() {
        let size = UVec2::new(640, 360);
        let cam = Camera3d::perspective(Vec3::new(0.0, 10.0, 12.0), Vec3::ZERO, 0.9);
        let clip = cam.clip_from_world(size);
        let crate_ = cube_at(Vec3::new(0.0, 2.5, 0.0));
        let scene = Aabb {
            min: Vec3::new(-12.0, 0.0, -12.0),
            max: Vec3::new(12.0, 3.0, 12.0),
        };
        let got = reach(
            &[sun(Vec3::new(1.0, -1.0, 0.0))],
            &[true],
            &[Some(crate_)],
            &[crate_.bounds],
            scene,
            &clip,
            -cam.view().row(2),
            size,
        );
        let r = got.rect.unwrap();
        // The shadow of the box's top corner lands at x = 3.0 on the lawn.
        let land = clip.project_point3(Vec3::new(2.9, 0.0, 0.0));
        assert!((land.x + 1.0) * 320.0 < r[2], "{r:?}");
    }
}
