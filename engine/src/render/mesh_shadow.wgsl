// Soft 3D shadows (the `shadows` feature), appended to mesh.wgsl: each
// shadowed light has depth maps (a directional light one per cascade, a
// spot one, a point light one per cube face) read by PCSS — a blocker
// search, a penumbra from the light's size and the blockers' distance,
// a filter that wide — and a short ray march against the camera's
// depth prepass for the contacts the maps are too coarse to see.

struct ShadowLight {
    // x first layer, y kind (0 unshadowed, 1 directional, 2 spot,
    // 3 point), z layers, w a sun's cascades no shadow falls in (a bit
    // each).
    index: vec4<u32>,
    // x tan of a directional light's angular radius, y a positional
    // light's radius (world units).
    size: vec4<f32>,
};

struct ShadowLayer {
    // A symmetric projection of the light's view, so its first two rows
    // point along the map's +u and -v in the world.
    clip_from_world: mat4x4<f32>,
    // World units one uv unit covers at light-view depth d: x + y * d
    // (y 0: orthographic); z near, w far.
    params: vec4<f32>,
};

struct Shadows {
    lights: array<ShadowLight, 8>,
    layers: array<ShadowLayer, 16>,
    // The view depth where each cascade ends.
    splits: vec4<f32>,
    // The camera's view depth of a world point: dot(view_row, p).
    view_row: vec4<f32>,
    // The camera's view depth from a reversed depth z: (x z + y) / (z z + w).
    depth_from_ndc: vec4<f32>,
    // x the contact march's length (world units), y how thick a surface
    // in the depth buffer counts as, z 1 when contact shadows are on, w 0.
    contact: vec4<f32>,
    // x map side in texels, y its inverse; zw the target's size.
    map: vec4<f32>,
    // The hard sun whose map places the vertex shader works out (see
    // `sun_slot`): x its place in the frame's lights, y its first layer,
    // z its cascades, w those no shadow falls in (a bit each).
    sun: vec4<u32>,
};

// What this pipeline reads: shadow maps, contact shadows. A part that is
// off is compiled out (a software rasterizer would run it for every
// pixel under a mask, even behind a branch no pixel takes).
override shadow_maps_on: bool = false;
override contact_on: bool = false;
// Which kinds of maps the frame's lights have: 1 a directional light's
// cascades, 2 a spot's map, 4 a point light's cube faces. What picking
// a cascade or a face, or an orthographic depth, takes is compiled out
// where none has them.
override map_kinds: u32 = 7u;
// The tile's light (its place plus one; 0 none) that is a sun with a
// hard edge (its penumbra under a texel): where each of its cascades
// maps a point is worked out at the vertices (an orthographic map's
// place is linear across a triangle) and read with one filtered
// comparison, instead of a projection, a cascade's matrix fetched lane
// by lane and PCSS at every pixel.
override sun_slot: u32 = 0u;

@group(2) @binding(0) var<uniform> shadows: Shadows;
@group(2) @binding(1) var shadow_maps: texture_depth_2d_array;
@group(2) @binding(2) var shadow_cmp: sampler_comparison;
@group(2) @binding(3) var shadow_point: sampler;
@group(2) @binding(4) var scene_depth: texture_depth_2d;
// x 1, y blocker-search taps, z filter taps, w contact steps: loop
// counts the compiler cannot see. A software rasterizer runs both sides
// of every branch under a mask, but leaves a loop as soon as no pixel
// of a block is still in it; with counts it could see, it would unroll
// the loops into branches. So work a pixel may skip is a loop of
// `select(0, knob.x, needed)` turns (read from a storage buffer, which
// the driver does not fold into the shader as it does uniforms).
@group(2) @binding(5) var<storage, read> knobs: vec4<u32>;
// The knobs, copied out of their buffer once a pixel by `shadow_setup`:
// lavapipe (Mesa 22.3) reads a storage buffer lane by lane at every use,
// and the loops below test their counts at every turn, for every light.
var<private> knob: vec4<u32>;

fn shadow_setup() {
    if shadow_maps_on || contact_on {
        knob = knobs;
    }
}

// Blocker-search and filter taps: Vogel disks in the unit circle.
const SEARCH = array<vec2<f32>, 4>(
    vec2<f32>(0.2704, 0.2278),
    vec2<f32>(-0.6118, 0.0255),
    vec2<f32>(0.5602, -0.5578),
    vec2<f32>(-0.0429, 0.9344)
);
const FILTER = array<vec2<f32>, 16>(
    vec2<f32>(0.1768, 0.0000),
    vec2<f32>(-0.2258, 0.2068),
    vec2<f32>(0.0346, -0.3938),
    vec2<f32>(0.2846, 0.3712),
    vec2<f32>(-0.5222, -0.0924),
    vec2<f32>(0.4947, -0.3147),
    vec2<f32>(-0.1655, 0.6155),
    vec2<f32>(-0.3156, -0.6076),
    vec2<f32>(0.6846, 0.2500),
    vec2<f32>(-0.7123, 0.2940),
    vec2<f32>(0.3434, -0.7337),
    vec2<f32>(0.2537, 0.8089),
    vec2<f32>(-0.7647, -0.4432),
    vec2<f32>(0.8971, -0.1972),
    vec2<f32>(-0.5475, 0.7788),
    vec2<f32>(-0.1265, -0.9761)
);
// Search and filter radii in texels: at least a texel and a half (the
// edge of a hard shadow still antialiased), at most this.
const MAX_RADIUS: f32 = 64.0;

// The layer is orthographic (a cascade): known when the frame's maps are
// all of one sort.
fn orthographic(layer: ShadowLayer) -> bool {
    if map_kinds == 1u {
        return true;
    }
    if (map_kinds & 1u) == 0u {
        return false;
    }
    return layer.params.y == 0.0;
}

// A map's depth as a distance from the light along its view.
fn linear_depth(z: f32, layer: ShadowLayer) -> f32 {
    let near = layer.params.z;
    let far = layer.params.w;
    let ortho = near + z * (far - near);
    let persp = near * far / max(far - z * (far - near), 1e-6);
    return select(persp, ortho, orthographic(layer));
}

// How much of the tile's light `k` reaches `world` (1 lit, 0
// shadowed); `weight` is the light's contribution there, so the search
// is skipped where it gives none (a loop that no pixel of a block
// enters costs nothing).
fn shadow_of(k: u32, world: vec3<f32>, n: vec3<f32>, l: vec3<f32>, weight: f32) -> f32 {
    if !shadow_maps_on && !contact_on {
        return 1.0;
    }
    // Shadows are kept under the light's place in the frame's list.
    let sl = shadows.lights[scene.tile_lights[k / 4u][k % 4u]];
    let lit = weight > 0.0;
    var vis = 1.0;
    // The point is moved by j times a zero the compiler cannot see, so
    // none of the work can be hoisted out of the loops (it would then
    // run for every pixel).
    if shadow_maps_on {
        for (var j = 0u; j < select(0u, knob.x, sl.index.y != 0u && lit); j++) {
            vis = map_shadow(sl, k, world + l * (f32(j) * shadows.contact.w), n, l);
        }
    }
    if contact_on {
        for (var j = 0u; j < select(0u, knob.x, lit); j++) {
            vis = min(vis, contact_shadow(world + l * (f32(j) * shadows.contact.w), l));
        }
    }
    return vis;
}

fn map_shadow(sl: ShadowLight, k: u32, world: vec3<f32>, n: vec3<f32>, l: vec3<f32>) -> f32 {
    let kind = sl.index.y;
    // Which of the light's layers: the cascade by view depth, the cube
    // face by the major axis of the way from the light (a spot has one).
    var index = 0u;
    var beyond = false;
    if (map_kinds & 1u) != 0u {
        let vd = dot(shadows.view_row, vec4<f32>(world, 1.0));
        let cascade = min(u32(vd > shadows.splits.x) + u32(vd > shadows.splits.y) + u32(vd > shadows.splits.z), sl.index.z - 1u);
        index = select(index, cascade, kind == 1u);
        // Past the last cascade, or in one no shadow falls in (its map
        // not drawn: see `shadow_reach`).
        let empty = ((sl.index.w >> cascade) & 1u) != 0u;
        beyond = kind == 1u && (vd > shadows.splits[sl.index.z - 1u] || empty);
    }
    if (map_kinds & 4u) != 0u {
        let d = world - scene.lights[k].position.xyz;
        let a = abs(d);
        let x_major = a.x >= a.y && a.x >= a.z;
        let y_major = !x_major && a.y >= a.z;
        let face = select(select(4u + u32(d.z < 0.0), 2u + u32(d.y < 0.0), y_major), u32(d.x < 0.0), x_major);
        index = select(index, face, kind == 3u);
    }
    let layer = shadows.layers[sl.index.x + index];

    // Offset along the normal by about a texel (more as the light
    // grazes) so a surface does not shadow itself.
    let p0 = layer.clip_from_world * vec4<f32>(world, 1.0);
    let texel = (layer.params.x + layer.params.y * p0.w) * shadows.map.y;
    let n_l = clamp(dot(n, l), 0.0, 1.0);
    let sin_l = sqrt(1.0 - n_l * n_l);
    let lifted = world + n * (texel * (0.5 + 1.5 * sin_l)) + l * (texel * 0.5);
    let p = layer.clip_from_world * vec4<f32>(lifted, 1.0);
    let ndc = p.xyz / p.w;
    let uv = vec2<f32>(ndc.x * 0.5 + 0.5, 0.5 - ndc.y * 0.5);
    let outside = any(uv < vec2<f32>(0.0)) || any(uv > vec2<f32>(1.0)) || ndc.z > 1.0 || beyond;
    let receiver = linear_depth(ndc.z, layer);
    let world_per_uv = layer.params.x + layer.params.y * receiver;

    // The receiver's plane seen from the light: how its depth changes
    // across the map, so a wide filter on a sloping surface compares
    // each tap with the surface there, not at the centre.
    let slope = 1.0 / max(n_l, 0.1);
    let m = layer.clip_from_world;
    let right = normalize(vec3<f32>(m[0].x, m[1].x, m[2].x));
    let down = -normalize(vec3<f32>(m[0].y, m[1].y, m[2].y));
    let du = dot(n, right) * slope * world_per_uv;
    let dv = dot(n, down) * slope * world_per_uv;
    // d(depth)/d(distance): constant for an orthographic map.
    let z_per_world = select(layer.params.z * layer.params.w / ((layer.params.w - layer.params.z) * receiver * receiver), 1.0 / (layer.params.w - layer.params.z), orthographic(layer));

    // Blocker search over the region a light of this size could be
    // hidden from (assuming blockers half way), texel-clamped.
    let grow = sl.size.x + sl.size.y / max(receiver * 0.5, layer.params.z);
    let min_r = 1.5 * shadows.map.y;
    let max_r = MAX_RADIUS * shadows.map.y;
    let search = clamp(receiver * 0.5 * grow / world_per_uv, min_r, max_r);
    let searches = select(knob.y, 0u, outside);
    var blockers = 0.0;
    var sum = 0.0;
    for (var k = 0u; k < searches; k++) {
        let o = SEARCH[k & 3u] * search;
        let g = textureGather(shadow_maps, shadow_point, uv + o, sl.index.x + index);
        let reference = ndc.z + (o.x * du + o.y * dv) * z_per_world;
        let hit = vec4<f32>(g < vec4<f32>(reference));
        blockers += dot(hit, vec4<f32>(1.0));
        sum += dot(hit, g);
    }
    // No blocker: lit; every tap a blocker: in the umbra. The filter
    // runs only in between.
    let all = f32(searches) * 4.0;
    let penumbra = blockers > 0.0 && blockers < all;
    // The blockers' mean map depth, then as a distance (one conversion,
    // not one a texel).
    let blocker = linear_depth(sum / max(blockers, 1.0), layer);
    let width = max(receiver - blocker, 0.0) * (sl.size.x + sl.size.y / max(blocker, 1e-3));
    let radius = clamp(width / world_per_uv, min_r, max_r);
    let filters = select(0u, knob.z, penumbra);
    var lit = 0.0;
    for (var k = 0u; k < filters; k++) {
        let o = FILTER[k & 15u] * radius;
        let reference = ndc.z + (o.x * du + o.y * dv) * z_per_world;
        lit += textureSampleCompareLevel(shadow_maps, shadow_cmp, uv + o, sl.index.x + index, reference);
    }
    let filtered = lit / f32(max(filters, 1u));
    let hard = select(1.0, 0.0, blockers >= all && all > 0.0);
    return select(hard, filtered, penumbra);
}

// Marches a few steps from `world` towards the light through the
// camera's depth prepass: a surface in front of the ray (but not by
// more than a thin shell) hides the light.
fn contact_shadow(world: vec3<f32>, l: vec3<f32>) -> f32 {
    let steps = knob.w;
    let length = shadows.contact.x;
    let thick = shadows.contact.y;
    // Clip space and view depth are linear along the ray: both ends once,
    // then each step is a mix.
    let c0 = scene.clip_from_world * vec4<f32>(world, 1.0);
    let c1 = scene.clip_from_world * vec4<f32>(world + l * length, 1.0);
    let d0 = dot(shadows.view_row, vec4<f32>(world, 1.0));
    let d1 = dot(shadows.view_row, vec4<f32>(world + l * length, 1.0));
    var vis = 1.0;
    for (var k = 0u; k < steps; k++) {
        let f = (f32(k) + 1.0) / f32(steps);
        let c = mix(c0, c1, f);
        let ndc = c.xyz / c.w;
        let px = vec2<f32>(ndc.x * 0.5 + 0.5, 0.5 - ndc.y * 0.5) * shadows.map.zw;
        let inside = all(px >= vec2<f32>(0.0)) && all(px < shadows.map.zw) && c.w > 0.0;
        let texel = vec2<i32>(clamp(px, vec2<f32>(0.0), shadows.map.zw - 1.0));
        let z = textureLoad(scene_depth, texel, 0);
        let seen = (shadows.depth_from_ndc.x * z + shadows.depth_from_ndc.y) / (shadows.depth_from_ndc.z * z + shadows.depth_from_ndc.w);
        let ray = mix(d0, d1, f);
        let bias = 0.002 * ray + 0.1 * length * f;
        let hidden = inside && seen < ray - bias && seen > ray - thick - bias;
        vis = select(vis, 0.0, hidden);
    }
    return vis;
}

// Where the hard sun's cascades map a fragment (interpolated from the
// vertices): xy the map's uv, z the depth, for cascades 0 to 3; c0.w the
// view depth, which picks the cascade.
struct SunPlaces {
    @location(11) c0: vec4<f32>,
    @location(12) c1: vec3<f32>,
    @location(13) c2: vec3<f32>,
    @location(14) c3: vec3<f32>,
};

// The fragment's, set by the `_sun` entry points before shading.
var<private> sun_at: SunPlaces;

// Cascade `c` of the hard sun at `world` (normal `n`, towards the light
// `l`), lifted off the surface as `map_shadow` does.
fn sun_place(c: u32, world: vec3<f32>, n: vec3<f32>, l: vec3<f32>) -> vec3<f32> {
    let layer = shadows.layers[shadows.sun.y + min(c, shadows.sun.z - 1u)];
    let texel = layer.params.x * shadows.map.y;
    let n_l = clamp(dot(n, l), 0.0, 1.0);
    let sin_l = sqrt(1.0 - n_l * n_l);
    let lifted = world + n * (texel * (0.5 + 1.5 * sin_l)) + l * (texel * 0.5);
    let p = layer.clip_from_world * vec4<f32>(lifted, 1.0);
    return vec3<f32>(p.x * 0.5 + 0.5, 0.5 - p.y * 0.5, p.z);
}

// The hard sun's places for a vertex at `world` with normal `normal`
// (turned towards the light: a face turned away is unlit anyway, and a
// double-sided face is lit on the side that faces it).
fn sun_places(world: vec3<f32>, normal: vec3<f32>) -> SunPlaces {
    let l = scene.lights[max(sun_slot, 1u) - 1u].position.xyz;
    let m = normalize(normal);
    let n = select(m, -m, dot(m, l) < 0.0);
    let depth = dot(shadows.view_row, vec4<f32>(world, 1.0));
    return SunPlaces(
        vec4<f32>(sun_place(0u, world, n, l), depth),
        sun_place(1u, world, n, l),
        sun_place(2u, world, n, l),
        sun_place(3u, world, n, l),
    );
}

// How much of the hard sun reaches the fragment: one bilinear comparison
// in the cascade its view depth falls in.
fn sun_shadow() -> f32 {
    let d = sun_at.c0.w;
    let splits = shadows.splits;
    let last = shadows.sun.z - 1u;
    let cascade = min(u32(d > splits.x) + u32(d > splits.y) + u32(d > splits.z), last);
    var at = sun_at.c0.xyz;
    at = select(at, sun_at.c1, cascade == 1u);
    at = select(at, sun_at.c2, cascade == 2u);
    at = select(at, sun_at.c3, cascade == 3u);
    let end = select(select(select(splits.x, splits.y, last == 1u), splits.z, last == 2u), splits.w, last == 3u);
    let empty = ((shadows.sun.w >> cascade) & 1u) != 0u;
    let outside = any(at.xy < vec2<f32>(0.0)) || any(at.xy > vec2<f32>(1.0)) || at.z > 1.0 || d > end || empty;
    let lit = textureSampleCompareLevel(shadow_maps, shadow_cmp, at.xy, shadows.sun.y + cascade, at.z);
    return select(lit, 1.0, outside);
}

// The entry points of pipelines whose tile has the hard sun: as
// mesh.wgsl's, with its places handed on (a stage's output is one flat
// struct in WGSL, so each is spelt out again).
struct BareSunOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) to_eye: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(11) c0: vec4<f32>,
    @location(12) c1: vec3<f32>,
    @location(13) c2: vec3<f32>,
    @location(14) c3: vec3<f32>,
};

struct UvSunOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) to_eye: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) uv: vec2<f32>,
    @location(11) c0: vec4<f32>,
    @location(12) c1: vec3<f32>,
    @location(13) c2: vec3<f32>,
    @location(14) c3: vec3<f32>,
};

struct PlainSunOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) to_eye: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) uv: vec2<f32>,
    @location(5) @interpolate(flat) highlight: f32,
    @location(6) @interpolate(flat) tint: vec4<f32>,
    @location(11) c0: vec4<f32>,
    @location(12) c1: vec3<f32>,
    @location(13) c2: vec3<f32>,
    @location(14) c3: vec3<f32>,
};

struct VertexSunOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) to_eye: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) uv: vec2<f32>,
    @location(3) color: vec4<f32>,
    @location(4) tangent: vec4<f32>,
    @location(5) @interpolate(flat) highlight: f32,
    @location(6) @interpolate(flat) tint: vec4<f32>,
    @location(7) uv1: vec2<f32>,
    @location(11) c0: vec4<f32>,
    @location(12) c1: vec3<f32>,
    @location(13) c2: vec3<f32>,
    @location(14) c3: vec3<f32>,
};

@vertex
fn mesh_bare_sun_vs(v: BareIn) -> BareSunOut {
    let p = place(v);
    let s = sun_places(scene.eye.xyz - p.to_eye, p.normal);
    return BareSunOut(p.clip, p.to_eye, p.normal, s.c0, s.c1, s.c2, s.c3);
}

@fragment
fn mesh_bare_sun_fs(in: BareOut, sun: SunPlaces, @builtin(front_facing) front: bool) -> @location(0) vec4<f32> {
    sun_at = sun;
    return shade(unlooked(in.clip, in.to_eye, in.normal, vec2<f32>(0.0)), front);
}

@vertex
fn mesh_uv_sun_vs(v: BareIn, @location(2) uv: vec2<f32>) -> UvSunOut {
    let p = place(v);
    let s = sun_places(scene.eye.xyz - p.to_eye, p.normal);
    return UvSunOut(p.clip, p.to_eye, p.normal, uv, s.c0, s.c1, s.c2, s.c3);
}

@fragment
fn mesh_uv_sun_fs(in: UvOut, sun: SunPlaces, @builtin(front_facing) front: bool) -> @location(0) vec4<f32> {
    sun_at = sun;
    return shade(unlooked(in.clip, in.to_eye, in.normal, in.uv), front);
}

@vertex
fn mesh_plain_sun_vs(
    v: BareIn,
    @location(2) uv: vec2<f32>,
    @location(8) tint: vec4<f32>,
    @location(9) highlight: f32,
) -> PlainSunOut {
    let p = place(v);
    let s = sun_places(scene.eye.xyz - p.to_eye, p.normal);
    return PlainSunOut(p.clip, p.to_eye, p.normal, uv, highlight, tint, s.c0, s.c1, s.c2, s.c3);
}

@fragment
fn mesh_plain_sun_fs(in: PlainOut, sun: SunPlaces, @builtin(front_facing) front: bool) -> @location(0) vec4<f32> {
    sun_at = sun;
    var full = unlooked(in.clip, in.to_eye, in.normal, in.uv);
    full.highlight = in.highlight;
    full.tint = in.tint;
    return shade(full, front);
}

@vertex
fn mesh_sun_vs(
    v: BareIn,
    @location(2) uv: vec2<f32>,
    @location(3) color: vec4<f32>,
    @location(4) tangent: vec4<f32>,
    @location(8) tint: vec4<f32>,
    @location(9) highlight: f32,
    @location(10) uv1: vec2<f32>,
) -> VertexSunOut {
    let o = mesh_vertex(v, uv, color, tangent, tint, highlight, uv1);
    let s = sun_places(scene.eye.xyz - o.to_eye, o.normal);
    return VertexSunOut(o.clip, o.to_eye, o.normal, o.uv, o.color, o.tangent, o.highlight, o.tint, o.uv1, s.c0, s.c1, s.c2, s.c3);
}

@fragment
fn mesh_sun_fs(in: VertexOut, sun: SunPlaces, @builtin(front_facing) front: bool) -> @location(0) vec4<f32> {
    sun_at = sun;
    return shade(in, front);
}
