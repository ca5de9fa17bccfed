// Zoetrope's 2D shadow pass (the `shadows` feature), on a field a
// fraction of the viewport's size:
//
// 1. seed:    every texel the occluder mask covers is its own nearest
//             occluder texel; the rest have none yet;
// 2. jump:    jump flooding, steps halving down to 1: each texel takes the
//             nearest of the seeds its 8 neighbours at ±step know;
// 3. resolve: that seed's centre as a point (far off where there is none),
//             so a ray's clearance anywhere in a texel is the exact distance
//             from its own point to the texel's seed: smooth, not stepped;
// 4. light:   per texel, per light, a ray marched towards the light
//             through the field (sphere tracing) keeps the least k·h/t —
//             the clearance h at distance t as a fraction of the light's
//             angular radius — as the visible part of the light: soft
//             shadows whose penumbra widens with the light's size and the
//             distance from the occluder, at no extra march cost;
// 5. the composite (shadow_composite.wgsl) multiplies the scene by the light.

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

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(1) var mask: texture_2d<f32>;
@group(0) @binding(2) var<storage, read> seeds_in: array<u32>;
@group(0) @binding(3) var<storage, read_write> seeds_out: array<u32>;
@group(0) @binding(4) var<storage, read_write> field: array<vec2<f32>>;
@group(0) @binding(5) var<storage, read> lights: array<Light>;
@group(0) @binding(6) var light_map: texture_storage_2d<rgba16float, write>;
@group(0) @binding(7) var<uniform> jump_step: Step;

fn inside(id: vec3<u32>) -> bool {
    return id.x < params.size.x && id.y < params.size.y;
}

fn index(p: vec2<u32>) -> u32 {
    return p.y * params.size.x + p.x;
}

fn pack(p: vec2<u32>) -> u32 {
    return p.x | (p.y << 16u);
}

fn unpack(s: u32) -> vec2<f32> {
    return vec2<f32>(f32(s & 0xffffu), f32(s >> 16u));
}

@compute @workgroup_size(8, 8)
fn seed(@builtin(global_invocation_id) id: vec3<u32>) {
    if !inside(id) {
        return;
    }
    let covered = textureLoad(mask, vec2<i32>(id.xy), 0).a >= 0.5;
    seeds_out[index(id.xy)] = select(NONE, pack(id.xy), covered);
}

@compute @workgroup_size(8, 8)
fn jump(@builtin(global_invocation_id) id: vec3<u32>) {
    if !inside(id) {
        return;
    }
    let p = vec2<i32>(id.xy);
    let here = vec2<f32>(id.xy);
    let size = vec2<i32>(params.size);
    let s = i32(jump_step.step);
    var best = seeds_in[index(id.xy)];
    var best_d = 1e30;
    if best != NONE {
        let d = unpack(best) - here;
        best_d = dot(d, d);
    }
    for (var dy = -1; dy <= 1; dy++) {
        for (var dx = -1; dx <= 1; dx++) {
            let q = p + vec2<i32>(dx, dy) * s;
            if any(q < vec2<i32>(0)) || any(q >= size) {
                continue;
            }
            let c = seeds_in[index(vec2<u32>(q))];
            if c == NONE {
                continue;
            }
            let d = unpack(c) - here;
            let dd = dot(d, d);
            if dd < best_d {
                best_d = dd;
                best = c;
            }
        }
    }
    seeds_out[index(id.xy)] = best;
}

@compute @workgroup_size(8, 8)
fn resolve(@builtin(global_invocation_id) id: vec3<u32>) {
    if !inside(id) {
        return;
    }
    let s = seeds_in[index(id.xy)];
    var at = vec2<f32>(1e9);
    if s != NONE {
        at = unpack(s) + 0.5;
    }
    field[index(id.xy)] = at;
}

// The clearance at a point in texels: the distance to its texel's
// nearest occluder texel, less the half texel to that texel's edge (0 on
// occluders); at most the flood's reach where it found none; off the
// field, nothing is known to be in the way.
fn clearance(p: vec2<f32>) -> f32 {
    let q = vec2<i32>(floor(p));
    if any(q < vec2<i32>(0)) || any(q >= vec2<i32>(params.size)) {
        return params.extent.x;
    }
    let seed = field[index(vec2<u32>(q))];
    return clamp(length(p - seed) - 0.5, 0.0, params.extent.y);
}

// How much of a light of angular radius `spread` (tangent) is seen from
// `p` looking along `dir` for `reach` texels: the least h / (t · spread)
// along the ray, 0 where it meets an occluder, 1 clear.
fn visible(p: vec2<f32>, dir: vec2<f32>, reach: f32, spread: f32) -> f32 {
    var t = 1.0;
    var seen = 1.0;
    let k = 1.0 / max(spread, 1e-6);
    for (var i = 0u; i < params.max_steps; i++) {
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

@compute @workgroup_size(8, 8)
fn light(@builtin(global_invocation_id) id: vec3<u32>) {
    if !inside(id) {
        return;
    }
    let p = vec2<f32>(id.xy) + 0.5;
    // Occluders are lit, not shadowed by themselves.
    let on_occluder = clearance(p) <= 0.0;
    var sum = params.ambient.rgb;
    for (var i = 0u; i < params.count; i++) {
        let l = lights[i];
        let kind = u32(l.at.w);
        var dir: vec2<f32>;
        var reach: f32;
        var spread: f32;
        var fall = 1.0;
        if kind == 2u {
            dir = -l.dir.xy;
            reach = params.extent.x;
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
    textureStore(light_map, vec2<i32>(id.xy), vec4<f32>(sum, 1.0));
}
