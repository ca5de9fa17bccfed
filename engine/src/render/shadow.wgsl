// Zoetrope's 2D shadow pass (the `shadows` feature), on a field a
// fraction of the viewport's size:
//
// 1. seed:    every texel the occluder mask covers is its own nearest
//             occluder texel; the rest have none yet (done by the first
//             jump as it reads the mask: a pass fewer);
// 2. jump:    jump flooding, steps halving down to 1 from as far as the
//             march needs: each texel takes the nearest of the seeds its
//             8 neighbours at ±step know;
// 3. light:   a ray's clearance anywhere in a texel is the exact distance
//             from its own point to the texel's seed (smooth, not stepped
//             as texel-centre distances would be), 0 in an occluder
//             texel; per texel, per light, a ray marched towards the light
//             through the field (sphere tracing) keeps the least k·h/t —
//             the clearance h at distance t as a fraction of the light's
//             angular radius — as the visible part of the light: soft
//             shadows whose penumbra widens with the light's size and the
//             distance from the occluder, at no extra march cost;
// 4. the composite (shadow_composite.wgsl) multiplies the scene by the
//             light, only in the tiles the light pass marked as shaded.
//
// Each is a full-field render pass (a triangle over the target, one
// fragment a texel), not a compute dispatch: lavapipe (Mesa 22.3) keeps
// about 200 KB for every dispatch and never gives it back.

struct Params {
    // Field size in texels.
    size: vec2<u32>,
    // Lights in `lights`.
    count: u32,
    // Ray march steps at most.
    max_steps: u32,
    // rgb ambient light.
    ambient: vec4<f32>,
    // x the longest ray (the field's diagonal); y the clearance known
    // where jump flooding found no occluder (its reach).
    extent: vec4<f32>,
    // x a composite tile's side in texels (2 at least).
    tile: vec4<u32>,
};

struct Light {
    // xy position (texels); z radius (texels; for directional lights the
    // tangent of the angular radius); w 0 point, 1 spot, 2 directional.
    at: vec4<f32>,
    // xy the way light travels (spots, directional); z cos(outer);
    // w 1 / (cos(inner) - cos(outer)).
    dir: vec4<f32>,
    // rgb colour times intensity; w range in texels (0: no falloff).
    color: vec4<f32>,
};

struct Step {
    step: u32,
};

const NONE: u32 = 0xffffffffu;
const MAX_LIGHTS: u32 = 64u;

// Every pass: the field's size and settings.
@group(0) @binding(0) var<storage, read> params: Params;
// seed: the occluder mask. jump, resolve: the seeds so far, and the step.
// light: the flooded seeds and the lights.
@group(1) @binding(0) var mask: texture_2d<f32>;
@group(2) @binding(0) var seeds_in: texture_2d<u32>;
@group(2) @binding(1) var<uniform> jump_step: Step;
@group(3) @binding(0) var field: texture_2d<u32>;
// A uniform buffer, read at the loop's index: lavapipe specialises a
// shader only on uniforms read at fixed places, and reads these once for
// all lanes where a storage buffer is read lane by lane.
@group(3) @binding(1) var<uniform> lights: array<Light, 64>;
// light: a flag per TILE x TILE texels, set where the light map is below
// 1 for a pixel the tile covers; the rest of the scene is drawn as lit,
// so the composite leaves it (x · 1 = x, to the bit).
@group(3) @binding(2) var<storage, read_write> shaded: array<u32>;

// The target stores display values (a linear format): the light is
// encoded too, since encode(c · l) = encode(c) · encode(l) for the power
// law sRGB approximates. (An sRGB target blends in linear light.) Done
// here, on the field's texels, not on every pixel of the composite.
override encode: bool = true;

@vertex
fn field_vs(@builtin(vertex_index) i: u32) -> @builtin(position) vec4<f32> {
    let uv = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u));
    return vec4<f32>(uv * 2.0 - 1.0, 0.0, 1.0);
}

fn pack(p: vec2<u32>) -> u32 {
    return p.x | (p.y << 16u);
}

fn unpack(s: u32) -> vec2<f32> {
    return vec2<f32>(f32(s & 0xffffu), f32(s >> 16u));
}

// The seed of texel `p` before any jump: itself where the mask covers it.
fn seed_of(p: vec2<i32>) -> u32 {
    let covered = textureLoad(mask, p, 0).a >= 0.5;
    return select(NONE, pack(vec2<u32>(p)), covered);
}

// Only for a field too small to jump (one texel across).
@fragment
fn seed_fs(@builtin(position) at: vec4<f32>) -> @location(0) u32 {
    return seed_of(vec2<i32>(at.xy));
}

// A texel's seed at `q`, before this jump: from the last jump, or, for
// the first (`FIRST`), from the mask.
fn seed_at(q: vec2<i32>) -> u32 {
    if FIRST {
        return seed_of(q);
    }
    return textureLoad(seeds_in, q, 0).r;
}

override FIRST: bool = false;

// Without storage reads or branches (a storage buffer is read lane by
// lane, and a software rasterizer runs both sides of a branch): a tap
// past the edge reads the edge texel, whose seed is as fair a candidate
// as any, and a texel with no seed counts as none nearer. Meadow's eight
// jumps: 14.3 ms before, 8.5 after.
@fragment
fn jump_fs(@builtin(position) at: vec4<f32>) -> @location(0) u32 {
    let p = vec2<i32>(at.xy);
    let here = vec2<f32>(p);
    let last = vec2<i32>(textureDimensions(mask)) - 1;
    let s = i32(jump_step.step);
    var best = NONE;
    var best_d = 1e30;
    for (var dy = -1; dy <= 1; dy++) {
        for (var dx = -1; dx <= 1; dx++) {
            let q = clamp(p + vec2<i32>(dx, dy) * s, vec2<i32>(0), last);
            let c = seed_at(q);
            let d = unpack(c) - here;
            let dd = select(1e30, dot(d, d), c != NONE);
            best = select(best, c, dd < best_d);
            best_d = min(best_d, dd);
        }
    }
    return best;
}

// What the march reads at every step, copied out of `params` once a
// texel by `light_fs`: lavapipe (Mesa 22.3) reads a storage buffer lane
// by lane at every use, and those reads inside the march cost more than
// the rest of it (Meadow's light map: 13.6 ms, 8.8 with the copies).
var<private> field_size: vec2<i32>;
var<private> longest: f32;
var<private> flood_reach: f32;
var<private> max_steps: u32;
var<private> tile: i32;

// The clearance at a point on the field in texels: the distance to its
// texel's nearest occluder texel, less the half texel to that texel's
// edge (0 in occluder texels); at most the flood's reach, and that where it
// found none. Branch-free: a software rasterizer runs both sides of a
// branch anyway.
fn clearance(p: vec2<f32>) -> f32 {
    let q = clamp(vec2<i32>(floor(p)), vec2<i32>(0), field_size - 1);
    let seed = textureLoad(field, q, 0).r;
    let h = clamp(length(p - (unpack(seed) + 0.5)) - 0.5, 0.0, flood_reach);
    // An occluder texel is solid to its corners: a ray that crosses one
    // between texel centres is stopped too.
    let inside = seed == pack(vec2<u32>(q));
    return select(select(h, flood_reach, seed == NONE), 0.0, inside);
}

// How far a ray from `p` (on the field) along `dir` stays on it: past
// the edge nothing is known to be in the way, so the march ends there
// (worked out once, not tested at every step).
fn on_field(p: vec2<f32>, dir: vec2<f32>) -> f32 {
    let ahead = select(p, vec2<f32>(field_size) - p, dir > vec2<f32>(0.0));
    let t = ahead / max(abs(dir), vec2<f32>(1e-9));
    return min(t.x, t.y);
}

// How much of a light of angular radius `spread` (tangent) is seen from
// `p` looking along `dir` for `distance` texels: the least h / (t · spread)
// along the ray, 0 where it meets an occluder, 1 clear.
fn visible(p: vec2<f32>, dir: vec2<f32>, distance: f32, spread: f32) -> f32 {
    let reach = min(distance, on_field(p, dir));
    var t = 1.0;
    var seen = 1.0;
    let k = 1.0 / max(spread, 1e-6);
    for (var i = 0u; i < max_steps; i++) {
        if t >= reach {
            break;
        }
        let h = clearance(p + dir * t);
        seen = min(seen, k * h / t);
        if seen <= 0.0 {
            return 0.0;
        }
        // A texel at least, so grazing rays still get on.
        t += max(h, 1.0);
    }
    return clamp(seen, 0.0, 1.0);
}

// Marks the tiles whose pixels this texel's light reaches: the composite
// filters the light map, so a pixel takes texels up to one away. A tile
// is 2 texels wide at least, so the three texels from one before to one
// after span two tiles at most, and the four corners one texel off name
// them all.
fn mark_shaded(p: vec2<i32>) {
    let across = (field_size.x + tile - 1) / tile;
    for (var c = 0; c < 4; c++) {
        let off = vec2<i32>(c & 1, c >> 1u) * 2 - 1;
        let t = clamp(p + off, vec2<i32>(0), field_size - 1) / tile;
        shaded[t.y * across + t.x] = 1u;
    }
}

@fragment
fn light_fs(@builtin(position) at: vec4<f32>) -> @location(0) vec4<f32> {
    let p = floor(at.xy) + 0.5;
    field_size = vec2<i32>(params.size);
    longest = params.extent.x;
    flood_reach = params.extent.y;
    max_steps = params.max_steps;
    tile = i32(params.tile.x);
    let count = min(params.count, MAX_LIGHTS);
    // Occluders are lit, not shadowed by themselves.
    let on_occluder = clearance(p) <= 0.0;
    var sum = params.ambient.rgb;
    for (var i = 0u; i < count; i++) {
        let l = lights[i];
        let kind = u32(l.at.w);
        var dir: vec2<f32>;
        var reach: f32;
        var spread: f32;
        var fall = 1.0;
        if kind == 2u {
            dir = -l.dir.xy;
            reach = longest;
            spread = l.at.z;
        } else {
            let to = l.at.xy - p;
            let d = max(length(to), 1e-4);
            dir = to / d;
            reach = d;
            spread = l.at.z / d;
            if l.color.w > 0.0 {
                let r = d / l.color.w;
                fall = clamp(1.0 - r * r, 0.0, 1.0);
                fall *= fall;
            }
            if kind == 1u {
                let c = clamp((dot(l.dir.xy, -dir) - l.dir.z) * l.dir.w, 0.0, 1.0);
                fall *= c * c;
            }
        }
        var seen = 1.0;
        if !on_occluder && fall > 0.0 {
            seen = visible(p, dir, reach, spread);
        }
        sum += l.color.rgb * (fall * seen);
    }
    // Light reveals the scene as drawn; it does not brighten it.
    var l = min(sum, vec3<f32>(1.0));
    if any(l < vec3<f32>(1.0)) {
        mark_shaded(vec2<i32>(p));
    }
    if encode {
        l = pow(l, vec3<f32>(1.0 / 2.2));
    }
    return vec4<f32>(l, 1.0);
}
