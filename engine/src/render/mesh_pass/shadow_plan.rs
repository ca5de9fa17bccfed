//! Where a frame's 3D shadow maps look (the `shadows` feature): the
//! layers each light gets and their world-to-clip matrices, worked out
//! on the CPU from the camera, the lights and the casters' bounds. No
//! GPU here, so the fitting is tested without a device.
//!
//! A directional light gets a cascade of orthographic maps over the view
//! depths the scene's box spans, as few as give the nearest shadowed
//! pixels fine enough texels. Each is fitted round a slice of the
//! camera's view by a sphere (so turning the camera does not resize it),
//! cut to the casters' outline seen from the light (outside it no shadow
//! falls), sized in quarter-octave steps and moved in whole texels (so
//! moving the camera, or casters that turn, do not make its edges
//! crawl). A sun whose penumbra is under PCSS's narrowest filter is
//! marked hard ([`hard_sun`]): its map places are worked out per vertex.
//! A spot light gets one perspective map over its cone, a point light
//! six, one per cube face.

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
    /// A directional light's cascades at most (4 by default; 1 to 4).
    /// A frame uses fewer when fewer give its nearest shadowed pixels
    /// texels at most two pixels wide (a small scene seen whole, or a
    /// few casters: each cascade is cut to the casters' outline seen
    /// from the sun, so a crate on a lawn fits one fine map).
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
    /// The hard sun (see [`hard_sun`]): its place in the frame's lights,
    /// first layer, cascades, and those no shadow falls in (set by the 3D
    /// pass). All 0 without one.
    pub sun: [u32; 4],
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
/// space (the maps are fitted to it), `scene` every mesh (no shadow
/// falls outside it).
pub(crate) fn plan(
    settings: &Shadows3d,
    camera: &Camera3d,
    size: UVec2,
    lights: &[LightDraw],
    casters: Aabb,
    scene: Aabb,
) -> ShadowPlan {
    let mut s = settings.clamped();
    let aspect = size.x as f32 / size.y.max(1) as f32;
    let range = view_range(&s, camera, scene);
    // As few cascades as give every sun's nearest one the texels the view
    // needs (each costs a software rasterizer a clear and a draw).
    s.cascades = lights
        .iter()
        .take(MAX_LIGHTS)
        .filter(|l| l.light.kind == LightKind::Directional)
        .map(|l| {
            let dir = l.direction();
            let outline = Outline::of(casters, sun_tan(l), dir, scene);
            cascades_needed(&s, camera, size, range, dir, outline)
        })
        .max()
        .unwrap_or(s.cascades);
    if layers_wanted(&s, lights) > FULL_SIZE_MAPS {
        s.map_size = (s.map_size / 2).max(64);
    }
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
        sun: [0; 4],
    };
    let mut used = 0;
    if !s.enabled {
        return ShadowPlan {
            gpu,
            layers: 0,
            unread: 0,
        };
    }
    let slices = cascade_slices(range, s.cascades as usize);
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
                let tan = sun_tan(l);
                gpu.lights[i].size = [tan, 0.0, 0.0, 0.0];
                let outline = Outline::of(casters, tan, dir, scene);
                let layers: Vec<LayerGpu> = slices
                    .iter()
                    .map(|&(near, far)| {
                        cascade(camera, aspect, near, far, dir, outline, s.map_size)
                    })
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
    if let Some(i) = hard_sun(&gpu, lights, casters, scene) {
        let l = gpu.lights[i].index;
        gpu.sun = [i as u32, l[0], l[2], 0];
    }
    ShadowPlan {
        gpu,
        layers: used,
        unread: 0,
    }
}

/// The first sun with maps whose widest penumbra in the frame is no
/// wider than the narrowest PCSS draws (its filter's least radius, a
/// texel and a half of its finest cascade, each way): PCSS would draw
/// that one filter everywhere, and one bilinear comparison draws as
/// sharp an edge, with the vertex shader placing it (`ShadowsGpu::sun`).
/// A sun of radius 0, as `Light::new` makes, always is; the real sun's
/// quarter degree (`Light::sun`) is over a crate on a lawn.
pub(crate) fn hard_sun(
    gpu: &ShadowsGpu,
    lights: &[LightDraw],
    casters: Aabb,
    scene: Aabb,
) -> Option<usize> {
    let i = gpu
        .lights
        .iter()
        .take(lights.len().min(MAX_LIGHTS))
        .position(|l| l.index[1] == 1 && l.index[2] > 0)?;
    let tan = gpu.lights[i].size[0];
    if tan <= 0.0 {
        return Some(i);
    }
    let texel = gpu.layers[gpu.lights[i].index[0] as usize].params[0] * gpu.map[1];
    let width = tan * farthest_fall(lights[i].direction(), casters, scene);
    (width <= 3.0 * texel).then_some(i)
}

/// The tangent of a sun's angular radius (clamped to 1.2 radians).
fn sun_tan(l: &LightDraw) -> f32 {
    let r = l.light.radius;
    if r.is_finite() {
        r.clamp(0.0, 1.2).tan()
    } else {
        0.0
    }
}

/// The farthest a shadow falls from its caster along `dir`: from a
/// corner of the casters' box to where `scene`'s box ends that way
/// (infinite when either box is not a box).
fn farthest_fall(dir: Vec3, casters: Aabb, scene: Aabb) -> f32 {
    let boxed = |b: Aabb| !b.is_empty() && b.min.is_finite() && b.max.is_finite();
    if !boxed(casters) || !boxed(scene) {
        return f32::INFINITY;
    }
    let exit = |p: Vec3| {
        (0..3)
            .filter(|&a| dir[a].abs() > 1e-6)
            .map(|a| {
                let wall = if dir[a] > 0.0 {
                    scene.max[a]
                } else {
                    scene.min[a]
                };
                ((wall - p[a]) / dir[a]).max(0.0)
            })
            .fold(f32::INFINITY, f32::min)
    };
    casters.corners().into_iter().map(exit).fold(0.0, f32::max)
}

/// What a sun's cascades are cut to: the casters' box, and how far past
/// its outline their penumbrae spread (world units).
#[derive(Clone, Copy, Debug)]
struct Outline {
    casters: Aabb,
    spread: f32,
}

impl Outline {
    /// The outline of `casters` under a sun shining along `dir` whose
    /// angular radius has tangent `tan`, in `scene`.
    fn of(casters: Aabb, tan: f32, dir: Vec3, scene: Aabb) -> Outline {
        let fall = farthest_fall(dir, casters, scene);
        Outline {
            casters,
            spread: if fall.is_finite() { tan * fall } else { 0.0 },
        }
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

/// The view depths a sun's cascades cover: from the camera's near plane
/// to [`Shadows3d::distance`] (or its far plane), cut to the depths of
/// `scene`'s box, where every receiver is.
fn view_range(s: &Shadows3d, camera: &Camera3d, scene: Aabb) -> (f32, f32) {
    let (near, far) = match camera.projection {
        Projection::Perspective { near, far, .. } => (near.max(1e-3), far.unwrap_or(f32::MAX)),
        Projection::Orthographic { near, far, .. } => (near.max(1e-3), far),
    };
    let end = s.distance.min(far).max(near * 2.0);
    if scene.is_empty() || !scene.min.is_finite() || !scene.max.is_finite() {
        return (near, end);
    }
    let row = -camera.view().row(2);
    let depths = scene.corners().map(|c| row.dot(c.extend(1.0)));
    let nearest = depths.iter().copied().fold(f32::INFINITY, f32::min);
    let farthest = depths.iter().copied().fold(f32::NEG_INFINITY, f32::max);
    // In steps of a quarter octave, so a moving camera does not change
    // the cascades' size every frame (their edges would crawl).
    let (a, b) = (
        quarter_octave(nearest, f32::floor).max(near),
        quarter_octave(farthest, f32::ceil).min(end),
    );
    // A scene wholly behind the camera or past the end: nothing to fit.
    if a.is_finite() && b.is_finite() && b > a * 1.001 {
        (a, b)
    } else {
        (near, end)
    }
}

/// `x` (positive) rounded by `round` to a power of 2^(1/4); 0 or less
/// stays.
fn quarter_octave(x: f32, round: fn(f32) -> f32) -> f32 {
    if x > 0.0 {
        (round(x.log2() * 4.0) / 4.0).exp2()
    } else {
        x
    }
}

/// `range` cut into `n` cascades: half way between even and logarithmic
/// splits.
fn cascade_slices((near, end): (f32, f32), n: usize) -> Vec<(f32, f32)> {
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

/// How wide a pixel is in the world at view depth `d`.
fn pixel_at(camera: &Camera3d, size: UVec2, d: f32) -> f32 {
    let rows = size.y.max(1) as f32;
    match camera.projection {
        Projection::Perspective { yfov, .. } => 2.0 * d * (yfov * 0.5).tan() / rows,
        Projection::Orthographic { ymag, .. } => 2.0 * ymag / rows,
    }
}

/// The fewest cascades (up to `s.cascades`) whose first has texels at
/// most two pixels wide where it begins: a small scene seen whole, or
/// a few casters, fit one map.
fn cascades_needed(
    s: &Shadows3d,
    camera: &Camera3d,
    size: UVec2,
    range: (f32, f32),
    dir: Vec3,
    outline: Outline,
) -> u32 {
    let aspect = size.x as f32 / size.y.max(1) as f32;
    (1..s.cascades)
        .find(|&n| {
            let (near, far) = cascade_slices(range, n as usize)[0];
            let layer = cascade(camera, aspect, near, far, dir, outline, s.map_size);
            layer.params[0] / s.map_size as f32 <= 2.0 * pixel_at(camera, size, near)
        })
        .unwrap_or(s.cascades)
}

/// An orthographic map round the camera's view between view depths
/// `near` and `far`, looking down `dir`, cut to the casters' `outline`:
/// outside it seen from the light no shadow falls.
fn cascade(
    camera: &Camera3d,
    aspect: f32,
    near: f32,
    far: f32,
    dir: Vec3,
    outline: Outline,
    map_size: u32,
) -> LayerGpu {
    let casters = outline.casters;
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

    // The sphere's square in the light's view, cut to the casters'
    // outline (with a margin for filter taps near its edge).
    let basis = look_to_mat4(Vec3::ZERO, dir, up_for(dir));
    let local = basis.transform_point3(centre);
    let (mut lo, mut hi) = (local.truncate() - radius, local.truncate() + radius);
    let mut side = radius;
    if !casters.is_empty() && casters.min.is_finite() && casters.max.is_finite() {
        let seen = casters
            .corners()
            .map(|p| basis.transform_point3(p).truncate());
        let (cmin, cmax) = seen
            .iter()
            .fold((seen[0], seen[0]), |(a, b), &p| (a.min(p), b.max(p)));
        let pad = (cmax - cmin).max_element() * 0.02 + outline.spread + 1e-3;
        let (a, b) = (lo.max(cmin - pad), hi.min(cmax + pad));
        if a.cmplt(b).all() {
            (lo, hi) = (a, b);
            // In steps of a quarter octave, so casters that turn or walk
            // do not change the texels' size every frame.
            let need = ((b - a) * 0.5).max_element();
            side = quarter_octave(need, f32::ceil).min(radius).max(need);
        }
    }
    // Snapped to whole texels in the light's view, so the map's grid
    // stays put under the scene while the camera moves.
    let texel = 2.0 * side / map_size as f32;
    let mid = (lo + hi) * 0.5;
    let snapped = Vec3::new(
        (mid.x / texel).round() * texel,
        (mid.y / texel).round() * texel,
        local.z,
    );
    let centre = basis.inverse().transform_point3(snapped);
    // Back far enough towards the light to take in every caster, and no
    // farther: the map's near plane is then the casters' top, where
    // PCSS measures a receiver's depth from (a receiver above every
    // caster is lit, its depth under the plane's).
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
    let proj = directx::orthographic(-side, side, -side, side, 0.0, depth);
    layer(proj * view, [2.0 * side, 0.0, 0.0, depth])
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
            let p = plan(&s, &cam, size, &light, bounds(), bounds());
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

    /// Every point of the casters' box in a cascade's slice of the view
    /// lies in its map, and a small scene seen whole takes one cascade.
    #[test]
    fn cascades_cover_their_slices() {
        let s = Shadows3d::default();
        let size = UVec2::new(640, 360);
        let cam = Camera3d::perspective(Vec3::new(0.0, 3.0, 6.0), Vec3::ZERO, 1.0);
        let dir = Vec3::new(-0.3, -1.0, -0.5);
        let b = bounds();
        let p = plan(&s, &cam, size, &[sun(dir)], b, b);
        assert_eq!(
            p.layers, 4,
            "a camera inside the scene's reach needs them all"
        );
        let range = view_range(&s, &cam, b);
        let slices = cascade_slices(range, 4);
        let clip = cam.clip_from_world(size);
        let row = -cam.view().row(2);
        let mut seen = [0; 4];
        for i in 0..=20 {
            for j in 0..=6 {
                for k in 0..=20 {
                    let q = b.min
                        + (b.max - b.min) * Vec3::new(i as f32, j as f32, k as f32)
                            / Vec3::new(20.0, 6.0, 20.0);
                    let on_screen = clip.project_point3(q);
                    let d = row.dot(q.extend(1.0));
                    if on_screen.x.abs() > 1.0 || on_screen.y.abs() > 1.0 || d <= 0.0 {
                        continue;
                    }
                    let Some(c) = slices.iter().position(|&(n, f)| (n..=f).contains(&d)) else {
                        continue;
                    };
                    seen[c] += 1;
                    let m = Mat4::from_cols_array_2d(&p.gpu.layers[c].clip_from_world);
                    let ndc = m.project_point3(q);
                    assert!(
                        ndc.x.abs() <= 1.0 + 1e-4 && ndc.y.abs() <= 1.0 + 1e-4,
                        "cascade {c}: {q} at {ndc}"
                    );
                    assert!((0.0..=1.0).contains(&ndc.z), "cascade {c}: depth {}", ndc.z);
                }
            }
        }
        assert!(seen.iter().all(|&n| n > 0), "{seen:?}");
        assert!(p.gpu.splits[3] <= s.distance + 1e-3);

        // The same box farther off, a crate among it casting: one map,
        // cut to the crate's outline, is fine enough.
        let far = Camera3d::perspective(Vec3::new(0.0, 12.0, 24.0), Vec3::ZERO, 1.0);
        let crate_box = Aabb {
            min: Vec3::new(-0.5, 0.0, -0.5),
            max: Vec3::new(0.5, 1.0, 0.5),
        };
        let p = plan(&s, &far, size, &[sun(dir)], crate_box, b);
        assert_eq!(p.layers, 1);
        let side = p.gpu.layers[0].params[0];
        assert!((1.4..3.0).contains(&side), "a map {side} wide");
        let m = Mat4::from_cols_array_2d(&p.gpu.layers[0].clip_from_world);
        for c in crate_box.corners() {
            let ndc = m.project_point3(c);
            assert!(ndc.x.abs() < 1.0 && ndc.y.abs() < 1.0, "{c} at {ndc}");
        }
    }

    /// A shadow falls from a crate's top to the lawn under it; a sun of
    /// radius 0 is hard, the real sun's quarter degree over that crate
    /// (a penumbra of 5 mm, under three texels of a map cut to it) too,
    /// a wide sun is not; no sun, no hard sun.
    #[test]
    fn hard_suns_are_those_whose_penumbra_is_under_the_filter() {
        let crate_box = Aabb {
            min: Vec3::new(-0.5, 0.0, -0.5),
            max: Vec3::new(0.5, 1.0, 0.5),
        };
        let lawn = Aabb {
            min: Vec3::new(-12.0, -0.01, -12.0),
            max: Vec3::new(12.0, 1.0, 12.0),
        };
        assert!((farthest_fall(Vec3::NEG_Y, crate_box, lawn) - 1.01).abs() < 1e-5);
        let slant = Vec3::new(0.6, -0.8, 0.0);
        assert!((farthest_fall(slant, crate_box, lawn) - 1.01 / 0.8).abs() < 1e-4);
        assert_eq!(farthest_fall(slant, Aabb::EMPTY, lawn), f32::INFINITY);

        let s = Shadows3d::default();
        let cam = Camera3d::perspective(Vec3::new(0.0, 4.0, 6.0), Vec3::ZERO, 1.0);
        let size = UVec2::new(640, 360);
        let hard = |radius: f32| {
            let mut l = sun(slant);
            l.light.radius = radius;
            let p = plan(&s, &cam, size, &[l], crate_box, lawn);
            (p.gpu.sun[2] > 0).then_some(p.gpu.sun)
        };
        // The light first in the frame, its cascades from layer 0 (four:
        // the camera is over the lawn, its nearest pixels close).
        assert_eq!(hard(0.0), Some([0, 0, 4, 0]));
        assert!(hard(0.0047).is_some());
        assert_eq!(hard(0.1), None);
        let p = plan(&s, &cam, size, &[], crate_box, lawn);
        assert_eq!(p.gpu.sun, [0; 4]);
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
        let p = plan(
            &s,
            &cam,
            UVec2::new(0, 0),
            &[sick],
            Aabb::EMPTY,
            Aabb::EMPTY,
        );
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
        let p = plan(&s, &cam, UVec2::splat(100), &lights, bounds(), bounds());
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
        let p = plan(&s, &cam, UVec2::splat(100), &[spot], bounds(), bounds());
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
            plan(&off, &cam, UVec2::splat(100), &[spot], bounds(), bounds()).layers,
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
            let p = plan(&s, &cam, UVec2::splat(100), lights, bounds(), bounds());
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
        let p = plan(&tiny, &cam, UVec2::splat(100), &eight, bounds(), bounds());
        assert_eq!(p.gpu.map[0], 64.0);
    }
}
