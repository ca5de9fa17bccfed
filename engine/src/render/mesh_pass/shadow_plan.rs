//! Where a frame's 3D shadow maps look (the `shadows` feature): the
//! layers each light gets and their world-to-clip matrices, worked out
//! on the CPU from the camera, the lights and the casters' bounds. No
//! GPU here, so the fitting is tested without a device.
//!
//! A directional light gets a cascade of orthographic maps, each fitted
//! round a slice of the camera's view by a sphere (so turning the camera
//! does not resize it) and moved in whole texels (so moving the camera
//! does not make its edges crawl). A spot light gets one perspective
//! map over its cone, a point light six, one per cube face.

use bytemuck::{Pod, Zeroable};
use glam::camera::rh::proj::directx;
use glam::camera::rh::view::look_to_mat4;
use glam::{Mat4, UVec2, Vec3};

use super::MAX_LIGHTS;
use crate::mesh::Aabb;
use crate::primitive::LightKind;
use crate::render::batch::LightDraw;
use crate::view::Camera3d;
use crate::view::Projection;

/// Shadow-map layers a frame has at most (lights past them cast none).
pub const MAX_SHADOW_MAPS: usize = 16;

/// How the 3D pass shadows a frame: [`Renderer::shadows_3d`](crate::Renderer::shadows_3d).
///
/// Every light of the frame (up to [`MAX_SHADOW_MAPS`] maps: a
/// directional light takes one a cascade, a spot one, a point light six)
/// casts shadows of every opaque and cut-out mesh (cut-outs as whole
/// triangles); blended meshes cast none. Penumbrae widen with the
/// light's [`radius`](crate::primitive::Light::radius) and the distance from
/// blocker to receiver (PCSS).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Shadows3d {
    /// Shadow maps at all (on by default).
    pub enabled: bool,
    /// Each map's side in texels (1024 by default; 64 to 4096). A frame
    /// of more than [`FULL_SIZE_MAPS`] maps draws them all at half this
    /// side: sixteen maps then take the texels (and about the time) of
    /// four.
    pub map_size: u32,
    /// A directional light's cascades (4 by default; 1 to 4).
    pub cascades: u32,
    /// How far from the camera directional shadows reach, world units
    /// (40 by default; the camera's far plane if nearer).
    pub distance: f32,
    /// Screen-space contact shadows: a short march towards each light
    /// against a depth prepass, for the contacts maps are too coarse to
    /// see (costs a depth-only draw of the scene and the march). On by
    /// default; a renderer on a software rasterizer (lavapipe, llvmpipe)
    /// starts with them off, as they cost it about as much as the rest of
    /// a small scene's frame: 16-36 ms of the walk3d example's 82-95 at
    /// 1280x720 (benches/README.md, `walk3d`).
    pub contact: bool,
    /// How far the contact march goes, world units (0.25 by default).
    pub contact_length: f32,
}

impl Default for Shadows3d {
    fn default() -> Self {
        Shadows3d {
            enabled: true,
            map_size: 1024,
            cascades: 4,
            distance: 40.0,
            contact: true,
            contact_length: 0.25,
        }
    }
}

impl Shadows3d {
    /// The settings with every number in range.
    pub(crate) fn clamped(&self) -> Shadows3d {
        let finite_or = |v: f32, d: f32| if v.is_finite() { v } else { d };
        Shadows3d {
            map_size: self.map_size.clamp(64, 4096),
            cascades: self.cascades.clamp(1, 4),
            distance: finite_or(self.distance, 40.0).max(0.1),
            contact_length: finite_or(self.contact_length, 0.25).max(0.0),
            ..*self
        }
    }
}

/// How many shadow maps a frame draws at [`Shadows3d::map_size`] (a
/// sun's four cascades); with more, each is half as wide. Drawing and
/// reading maps is a software rasterizer's largest shadow cost, and it
/// grows with their texels: eight 1024² spot maps took 4.1 times one,
/// eight 512² ones 3.1 times (where each light's lookups cost the rest).
pub const FULL_SIZE_MAPS: usize = 4;

#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub(crate) struct ShadowLightGpu {
    /// First layer, kind (0 none, 1 directional, 2 spot, 3 point), layers,
    /// a sun's cascades no shadow falls in (a bit each, set by the 3D
    /// pass).
    pub index: [u32; 4],
    /// tan of a directional light's angular radius; a positional light's
    /// radius.
    pub size: [f32; 4],
}

#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub(crate) struct LayerGpu {
    pub clip_from_world: [[f32; 4]; 4],
    /// World units a uv unit covers at depth d: x + y·d (y 0 for an
    /// orthographic map); near, far.
    pub params: [f32; 4],
}

/// What mesh_shadow.wgsl's `Shadows` holds.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub(crate) struct ShadowsGpu {
    pub lights: [ShadowLightGpu; MAX_LIGHTS],
    pub layers: [LayerGpu; MAX_SHADOW_MAPS],
    pub splits: [f32; 4],
    pub view_row: [f32; 4],
    pub depth_from_ndc: [f32; 4],
    pub contact: [f32; 4],
    pub map: [f32; 4],
}

/// A frame's shadow maps: what the shader reads and how many layers to
/// draw (the first `layers` of `gpu.layers`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct ShadowPlan {
    pub gpu: ShadowsGpu,
    pub layers: usize,
    /// The layers no pixel reads this frame, a bit each (set by the 3D
    /// pass, see `shadow_reach`): their maps are not drawn.
    pub unread: u32,
}

/// Plans the maps of `lights` (the first [`MAX_LIGHTS`]) for `camera` on
/// a `size` target; `casters` bounds everything that casts, in world
/// space (its depth range sets the maps').
pub(crate) fn plan(
    settings: &Shadows3d,
    camera: &Camera3d,
    size: UVec2,
    lights: &[LightDraw],
    casters: Aabb,
) -> ShadowPlan {
    let mut s = settings.clamped();
    if layers_wanted(&s, lights) > FULL_SIZE_MAPS {
        s.map_size = (s.map_size / 2).max(64);
    }
    let aspect = size.x as f32 / size.y.max(1) as f32;
    let view = camera.view();
    let view_row = -view.row(2);
    let inv = camera.clip_from_view(aspect).inverse();
    // View depth from reversed ndc z: −(view z) of the unprojected point.
    let depth_from_ndc = [-inv.z_axis.z, -inv.w_axis.z, inv.z_axis.w, inv.w_axis.w];
    let mut gpu = ShadowsGpu {
        lights: [ShadowLightGpu::default(); MAX_LIGHTS],
        layers: [LayerGpu::default(); MAX_SHADOW_MAPS],
        splits: [f32::MAX; 4],
        view_row: view_row.to_array(),
        depth_from_ndc,
        contact: [
            s.contact_length,
            s.contact_length * 0.5,
            // Contact shadows darken only lights: none, no prepass.
            if s.contact && !lights.is_empty() {
                1.0
            } else {
                0.0
            },
            0.0,
        ],
        map: [
            s.map_size as f32,
            1.0 / s.map_size as f32,
            size.x as f32,
            size.y as f32,
        ],
    };
    let mut used = 0;
    if !s.enabled {
        return ShadowPlan {
            gpu,
            layers: 0,
            unread: 0,
        };
    }
    let slices = cascade_slices(&s, camera);
    for (i, l) in lights.iter().take(MAX_LIGHTS).enumerate() {
        let radius = if l.light.radius.is_finite() {
            l.light.radius.max(0.0)
        } else {
            0.0
        };
        let pos = l.position();
        let dir = l.direction();
        let (kind, layers) = match l.light.kind {
            LightKind::Directional => {
                let tan = radius.min(1.2).tan();
                gpu.lights[i].size = [tan, 0.0, 0.0, 0.0];
                let layers: Vec<LayerGpu> = slices
                    .iter()
                    .map(|&(near, far)| cascade(camera, aspect, near, far, dir, casters, &s))
                    .collect();
                (1, layers)
            }
            LightKind::Spot { outer, .. } => {
                gpu.lights[i].size = [0.0, radius, 0.0, 0.0];
                let half = (outer.clamp(0.01, 1.45) * 1.05 + 0.02).min(1.5);
                let (near, far) = positional_range(pos, l.light.range, casters);
                (2, vec![perspective(pos, dir, half.tan(), near, far)])
            }
            LightKind::Point => {
                gpu.lights[i].size = [0.0, radius, 0.0, 0.0];
                let (near, far) = positional_range(pos, l.light.range, casters);
                // A little wider than 90°, so filter taps near a face's
                // edge still land inside it.
                let faces = [
                    Vec3::X,
                    Vec3::NEG_X,
                    Vec3::Y,
                    Vec3::NEG_Y,
                    Vec3::Z,
                    Vec3::NEG_Z,
                ];
                (
                    3,
                    faces
                        .iter()
                        .map(|&f| perspective(pos, f, 1.1, near, far))
                        .collect(),
                )
            }
        };
        if !pos.is_finite() || !dir.is_finite() || used + layers.len() > MAX_SHADOW_MAPS {
            continue;
        }
        gpu.lights[i].index = [used as u32, kind, layers.len() as u32, 0];
        gpu.layers[used..used + layers.len()].copy_from_slice(&layers);
        used += layers.len();
    }
    for (k, &(_, far)) in slices.iter().enumerate() {
        gpu.splits[k] = far;
    }
    ShadowPlan {
        gpu,
        layers: used,
        unread: 0,
    }
}

/// How many layers `lights` would take (the plan keeps to
/// [`MAX_SHADOW_MAPS`]).
fn layers_wanted(s: &Shadows3d, lights: &[LightDraw]) -> usize {
    if !s.enabled {
        return 0;
    }
    lights
        .iter()
        .take(MAX_LIGHTS)
        .map(|l| match l.light.kind {
            LightKind::Directional => s.cascades as usize,
            LightKind::Spot { .. } => 1,
            LightKind::Point => 6,
        })
        .sum()
}

/// The view-depth ranges of a directional light's cascades: half way
/// between even and logarithmic splits of [near, distance].
fn cascade_slices(s: &Shadows3d, camera: &Camera3d) -> Vec<(f32, f32)> {
    let (near, far) = match camera.projection {
        Projection::Perspective { near, far, .. } => (near.max(1e-3), far.unwrap_or(f32::MAX)),
        Projection::Orthographic { near, far, .. } => (near.max(1e-3), far),
    };
    let end = s.distance.min(far).max(near * 2.0);
    let n = s.cascades as usize;
    let split = |k: usize| {
        if k == 0 {
            return near;
        }
        let f = k as f32 / n as f32;
        let log = near * (end / near).powf(f);
        let even = near + (end - near) * f;
        0.5 * (log + even)
    };
    (0..n).map(|k| (split(k), split(k + 1))).collect()
}

/// An orthographic map round the camera's view between view depths
/// `near` and `far`, looking down `dir`.
fn cascade(
    camera: &Camera3d,
    aspect: f32,
    near: f32,
    far: f32,
    dir: Vec3,
    casters: Aabb,
    s: &Shadows3d,
) -> LayerGpu {
    // The slice's half diagonal at a view depth.
    let half = |d: f32| match camera.projection {
        Projection::Perspective {
            yfov, aspect: a, ..
        } => {
            let t = (yfov * 0.5).tan();
            d * t * (1.0 + a.unwrap_or(aspect).powi(2)).sqrt()
        }
        Projection::Orthographic { xmag, ymag, .. } => (xmag * aspect).hypot(ymag).max(xmag),
    };
    let (h0, h1) = (half(near), half(far));
    // The sphere through both ends' corners, centred on the view axis.
    let c = ((far * far + h1 * h1 - near * near - h0 * h0) / (2.0 * (far - near))).clamp(near, far);
    let radius = ((far - c).hypot(h1)).max((c - near).hypot(h0));
    let forward = (camera.target - camera.eye).normalize_or(Vec3::NEG_Z);
    let centre = camera.eye + forward * c;

    // Snapped to whole texels in the light's view, so the map's grid
    // stays put under the scene while the camera moves.
    let basis = look_to_mat4(Vec3::ZERO, dir, up_for(dir));
    let texel = 2.0 * radius / s.map_size as f32;
    let local = basis.transform_point3(centre);
    let snapped = Vec3::new(
        (local.x / texel).round() * texel,
        (local.y / texel).round() * texel,
        local.z,
    );
    let centre = basis.inverse().transform_point3(snapped);
    // Back far enough towards the light to take in every caster.
    let behind = if casters.is_empty() {
        radius
    } else {
        let c = (casters.min + casters.max) * 0.5;
        let e = (casters.max - casters.min) * 0.5;
        (c - centre).dot(-dir) + e.dot(dir.abs())
    };
    let back = behind.max(radius) + texel;
    let eye = centre - dir * back;
    let view = look_to_mat4(eye, dir, up_for(dir));
    let depth = back + radius;
    let proj = directx::orthographic(-radius, radius, -radius, radius, 0.0, depth);
    layer(proj * view, [2.0 * radius, 0.0, 0.0, depth])
}

/// A perspective map from `pos` down `dir` with a half-angle of
/// `atan(tan_half)`.
fn perspective(pos: Vec3, dir: Vec3, tan_half: f32, near: f32, far: f32) -> LayerGpu {
    let view = look_to_mat4(pos, dir, up_for(dir));
    let proj = directx::perspective(2.0 * tan_half.atan(), 1.0, near, far);
    layer(proj * view, [0.0, 2.0 * tan_half, near, far])
}

/// A positional light's map depths: from near it to past the farthest
/// caster (or its range, if nearer).
fn positional_range(pos: Vec3, range: Option<f32>, casters: Aabb) -> (f32, f32) {
    let farthest = if casters.is_empty() {
        10.0
    } else {
        let c = (casters.min + casters.max) * 0.5;
        (c - pos).length() + (casters.max - casters.min).length() * 0.5
    };
    let far = range
        .filter(|r| r.is_finite() && *r > 0.0)
        .map_or(farthest, |r| r.min(farthest));
    let near = (far * 1e-3).clamp(0.01, 0.1);
    (near, far.max(near * 4.0))
}

/// A map's layer. Its projection is symmetric, so the shader finds the
/// light view's axes in the clip matrix's first two rows (each word a
/// fragment shader reads from a uniform costs a fetch per lane on
/// llvmpipe: see mesh.wgsl's Material).
fn layer(clip: Mat4, params: [f32; 4]) -> LayerGpu {
    LayerGpu {
        clip_from_world: clip.to_cols_array_2d(),
        params,
    }
}

/// An up for looking down `dir`: any, but always the same for the same
/// direction (the map's grid must not turn).
fn up_for(dir: Vec3) -> Vec3 {
    if dir.y.abs() > 0.99 { Vec3::Z } else { Vec3::Y }
}

#[cfg(test)]
pub(super) mod tests {
    use super::*;
    use crate::primitive::Light;
    use glam::{Affine3A, Quat};

    /// A directional light shining along `dir`.
    pub(in crate::render::mesh_pass) fn sun(dir: Vec3) -> LightDraw {
        LightDraw {
            light: Light::new(LightKind::Directional, 1.0),
            world: Affine3A::from_quat(Quat::from_rotation_arc(Vec3::NEG_Z, dir.normalize())),
        }
    }

    fn bounds() -> Aabb {
        Aabb {
            min: Vec3::new(-10.0, -1.0, -10.0),
            max: Vec3::new(10.0, 2.0, 10.0),
        }
    }

    /// Moving the camera moves each cascade by whole texels: a world
    /// point lands at the same fraction of a texel before and after.
    #[test]
    fn cascades_move_in_whole_texels() {
        let s = Shadows3d::default();
        let size = UVec2::new(640, 360);
        let light = [sun(Vec3::new(-0.3, -1.0, -0.5))];
        let probe = Vec3::new(0.3, 0.0, 0.2);
        let frac = |eye: Vec3| {
            let cam = Camera3d::perspective(eye, eye + Vec3::new(0.0, -0.5, -1.0), 1.0);
            let p = plan(&s, &cam, size, &light, bounds());
            assert_eq!(p.layers, 4);
            (0..4)
                .map(|k| {
                    let m = Mat4::from_cols_array_2d(&p.gpu.layers[k].clip_from_world);
                    let ndc = m.project_point3(probe);
                    let t = (ndc.truncate() * 0.5 + 0.5) * s.map_size as f32;
                    t - t.floor()
                })
                .collect::<Vec<_>>()
        };
        let a = frac(Vec3::new(0.0, 3.0, 6.0));
        for step in [0.013, 0.37, 1.1] {
            let b = frac(Vec3::new(step, 3.0, 6.0 + step * 0.5));
            for (x, y) in a.iter().zip(&b) {
                assert!((*x - *y).abs().max_element() < 2e-2, "{x} vs {y} at {step}");
            }
        }
    }

    /// Every point of a cascade's slice of the view lies in its map.
    #[test]
    fn cascades_cover_their_slices() {
        let s = Shadows3d::default();
        let size = UVec2::new(640, 360);
        let cam = Camera3d::perspective(Vec3::new(0.0, 3.0, 6.0), Vec3::ZERO, 1.0);
        let p = plan(
            &s,
            &cam,
            size,
            &[sun(Vec3::new(-0.3, -1.0, -0.5))],
            bounds(),
        );
        let slices = cascade_slices(&s, &cam);
        let inv = cam.clip_from_world(size).inverse();
        let view = cam.view();
        for (k, &(near, far)) in slices.iter().enumerate() {
            let m = Mat4::from_cols_array_2d(&p.gpu.layers[k].clip_from_world);
            for &(x, y) in &[
                (-1.0, -1.0),
                (1.0, -1.0),
                (-1.0, 1.0),
                (1.0, 1.0),
                (0.0, 0.0),
            ] {
                for d in [near, far] {
                    // The point at view depth d through this ndc corner.
                    let on_ray = inv.project_point3(Vec3::new(x, y, 0.5));
                    let eye = cam.eye;
                    let dir = (on_ray - eye).normalize();
                    let along = -view.transform_vector3(dir).z;
                    let q = eye + dir * (d / along);
                    let ndc = m.project_point3(q);
                    assert!(
                        ndc.x.abs() <= 1.0 + 1e-4 && ndc.y.abs() <= 1.0 + 1e-4,
                        "cascade {k}: {q} at {ndc}"
                    );
                    assert!((0.0..=1.0).contains(&ndc.z), "cascade {k}: depth {}", ndc.z);
                }
            }
        }
        assert!(p.gpu.splits[3] <= s.distance + 1e-3);
    }

    /// Settings out of range or not numbers, and lights with NaN sizes,
    /// still plan finite maps.
    #[test]
    fn hostile_settings_plan_finite_maps() {
        let cam = Camera3d::perspective(Vec3::new(0.0, 3.0, 6.0), Vec3::ZERO, 1.0);
        let s = Shadows3d {
            map_size: 0,
            cascades: 99,
            distance: f32::NAN,
            contact_length: f32::NEG_INFINITY,
            ..Shadows3d::default()
        };
        let mut sick = sun(Vec3::new(0.2, -1.0, 0.1));
        sick.light.radius = f32::NAN;
        let p = plan(&s, &cam, UVec2::new(0, 0), &[sick], Aabb::EMPTY);
        assert_eq!(p.layers, 4);
        assert_eq!(p.gpu.map[0], 64.0);
        assert_eq!(p.gpu.contact[0], 0.25);
        assert_eq!(p.gpu.lights[0].size[0], 0.0);
        for l in &p.gpu.layers[..4] {
            assert!(
                l.clip_from_world.iter().flatten().all(|v| v.is_finite()),
                "{l:?}"
            );
        }
        assert!(p.gpu.splits.iter().all(|v| v.is_finite()));
    }

    /// Lights take layers in order while they last; a light past them is
    /// left unshadowed, and a spot's map holds its cone.
    #[test]
    fn layers_run_out_in_order() {
        let s = Shadows3d::default();
        let cam = Camera3d::perspective(Vec3::new(0.0, 3.0, 6.0), Vec3::ZERO, 1.0);
        let point = |x: f32| LightDraw {
            light: Light::new(LightKind::Point, 1.0),
            world: Affine3A::from_translation(Vec3::new(x, 2.0, 0.0)),
        };
        let lights = [point(0.0), point(1.0), point(2.0), sun(Vec3::NEG_Y)];
        let p = plan(&s, &cam, UVec2::splat(100), &lights, bounds());
        let kinds: Vec<[u32; 4]> = p.gpu.lights[..4].iter().map(|l| l.index).collect();
        assert_eq!(
            kinds,
            vec![[0, 3, 6, 0], [6, 3, 6, 0], [0, 0, 0, 0], [12, 1, 4, 0]]
        );
        assert_eq!(p.layers, 16);

        let spot = LightDraw {
            light: Light::new(
                LightKind::Spot {
                    inner: 0.3,
                    outer: 0.5,
                },
                1.0,
            ),
            world: Affine3A::from_rotation_translation(
                Quat::from_rotation_arc(Vec3::NEG_Z, Vec3::NEG_Y),
                Vec3::new(0.0, 4.0, 0.0),
            ),
        };
        let p = plan(&s, &cam, UVec2::splat(100), &[spot], bounds());
        let m = Mat4::from_cols_array_2d(&p.gpu.layers[0].clip_from_world);
        // The cone's edge on the ground (half-angle 0.5 from 4 up).
        let edge = Vec3::new(4.0 * 0.5f32.tan(), 0.0, 0.0);
        let ndc = m.project_point3(edge);
        assert!(ndc.x.abs() < 1.0 && ndc.y.abs() < 1.0 && (0.0..1.0).contains(&ndc.z));
        let off = Shadows3d {
            enabled: false,
            ..Shadows3d::default()
        };
        assert_eq!(
            plan(&off, &cam, UVec2::splat(100), &[spot], bounds()).layers,
            0
        );
    }

    /// Up to four maps are drawn at the set side; a fifth halves them all
    /// (the sun's cascades, snapped to the texels they then have).
    #[test]
    fn more_than_four_maps_are_half_as_wide() {
        let s = Shadows3d::default();
        let cam = Camera3d::perspective(Vec3::new(0.0, 3.0, 6.0), Vec3::ZERO, 1.0);
        let spot = |x: f32| LightDraw {
            light: Light::new(
                LightKind::Spot {
                    inner: 0.3,
                    outer: 0.5,
                },
                1.0,
            ),
            world: Affine3A::from_translation(Vec3::new(x, 4.0, 0.0))
                * Affine3A::from_quat(Quat::from_rotation_arc(Vec3::NEG_Z, Vec3::NEG_Y)),
        };
        let side = |lights: &[LightDraw]| {
            let p = plan(&s, &cam, UVec2::splat(100), lights, bounds());
            (p.layers, p.gpu.map[0], p.gpu.map[1])
        };
        assert_eq!(side(&[sun(Vec3::NEG_Y)]), (4, 1024.0, 1.0 / 1024.0));
        let four: Vec<LightDraw> = (0..4).map(|k| spot(k as f32)).collect();
        assert_eq!(side(&four), (4, 1024.0, 1.0 / 1024.0));
        let eight: Vec<LightDraw> = (0..8).map(|k| spot(k as f32)).collect();
        assert_eq!(side(&eight), (8, 512.0, 1.0 / 512.0));
        assert_eq!(side(&[sun(Vec3::NEG_Y), spot(0.0)]).1, 512.0);
        // The smallest side stays the smallest.
        let tiny = Shadows3d { map_size: 64, ..s };
        let p = plan(&tiny, &cam, UVec2::splat(100), &eight, bounds());
        assert_eq!(p.gpu.map[0], 64.0);
    }
}
