// Zoetrope's 3D pass: instanced meshes lit by the metallic-roughness
// model (Cook-Torrance: GGX distribution, height-correlated Smith
// visibility, Schlick Fresnel; Lambert diffuse), in linear light, then
// exposed, tonemapped and encoded for the target.

// Laid out so every kind is lit by the same straight-line code (no
// branch per light: on a software rasterizer a branch costs both sides).
struct Light {
    // Positional lights: xyz position, w 1. Directional: xyz towards the
    // light, w 0 (so "position - w * world" is the way to it either way).
    position: vec4<f32>,
    // xyz the direction light travels; w 1 / range² (0: no range).
    direction: vec4<f32>,
    // Half floats (see Material's `colors`): rgb colour times intensity
    // (x r and g, y b), then the way to the light (y's second half its
    // x, z its y and z), which is all a sun needs of its place.
    color: vec4<u32>,
    // Spot factor clamp((cos - x) * y + z): spots x cos(outer), y
    // 1 / (cos(inner) - cos(outer)), z 0; other lights 0, 0, 1.
    cone: vec4<f32>,
};

struct Scene {
    clip_from_world: mat4x4<f32>,
    eye: vec4<f32>,
    // rgb ambient light; w exposure. Both it and the lights' colours
    // come exposed: only emission is exposed here.
    ambient: vec4<f32>,
    // The lights that can reach the tile of the target being drawn (see
    // mesh_pass/tiles.rs), first to last: how many is the pipeline's
    // `tile_lights`. Each tile's copy of the scene holds its own, so a
    // light is found at a constant place, not through an index read
    // from memory (which a software rasterizer fetches pixel by pixel).
    lights: array<Light, 8>,
    // How many (x), and where each is in the frame's list (four to a
    // vec4, the first light first), which its shadows are kept under.
    tile_count: vec4<u32>,
    tile_lights: array<vec4<u32>, 2>,
};

struct Material {
    base: vec4<f32>,
    // rgb emissive; w normal scale.
    emissive: vec4<f32>,
    // x metallic, y roughness, z occlusion strength, w alpha cutoff
    // (read by the cut-out pipelines). What textures a material has is
    // its pipeline's `features`, not data.
    params: vec4<f32>,
    // What the shader would work out from the factors alone, worked out
    // once (read by `fixed_surface` pipelines): rgb the specular colour
    // at normal incidence, w roughness to the fourth (GGX's alpha²) ...
    reflect: vec4<f32>,
    // ... and rgb how much ambient light it returns.
    ambient: vec4<f32>,
    // The diffuse colour over pi, then the glow: the ambient light it
    // returns plus its emission, both exposed, under the frame's
    // lighting (written again when that changes), read where no texture
    // varies them. As half floats, two to a word (x r and g of the
    // first; y its b and the glow's r; z the glow's g and b): llvmpipe
    // fetches each word of a uniform that a fragment shader reads lane
    // by lane, bounds-checked, about 25 instructions a word, where
    // unpacking two halves is one.
    colors: vec4<u32>,
    // Two rows of each texture's uv transform, in the bit order.
    uv: array<vec4<f32>, 10>,
};

// True only in the blended pipelines: elsewhere the colour's alpha is
// not written (so not read).
override blended: bool = true;
// True only in the cut-out pipelines: elsewhere the discard is compiled
// out, keeping the early depth test.
override cutout: bool = false;
// What the material uses, fixed per pipeline so the driver drops the
// rest (a software rasterizer runs both sides of a branch): textures 1
// base, 2 metallic-roughness, 4 normal, 8 occlusion, 16 emissive; 32
// unlit; 64 the mesh has vertex colours (else the varying is dropped).
override features: u32 = 0u;
// Every light is directional: no falloff or cone to work out.
override suns_only: bool = false;
// How many lights the tile being drawn lists (scene.tile_lights).
override tile_lights: u32 = 0u;
// A light's shading runs only where it reaches (see the light loops in
// `shade`): set where a tile has several lights, some spots or point
// lights or shadowed.
override reach_first: bool = false;
// The material is drawn from both sides (back faces are not culled):
// a back face is lit as the other side of the surface.
override double_sided: bool = true;
// Some instance may be highlighted (the pipelines with tint and
// highlight varyings): elsewhere the highlight's mix is compiled out.
override looked: bool = true;
// The surface's colours and roughness are the material's factors alone
// (no base or metallic-roughness texture, vertex colours or tint), so
// the shader takes them as worked out beforehand: a software rasterizer
// works out a sum of uniforms again for every pixel.
override fixed_surface: bool = false;
// The material's metallic factor is 0: its specular colour at normal
// incidence is the dielectric's grey 0.04, so the Fresnel term is one
// number for all three channels (folded, not worked out per channel).
override dielectric: bool = false;
// The target stores display values (a linear format): the shader
// encodes sRGB. Fixed by the target, so a constant, not a branch.
override encode: bool = true;

@group(0) @binding(0) var<uniform> scene: Scene;
@group(1) @binding(0) var<uniform> material: Material;
@group(1) @binding(1) var base_tex: texture_2d<f32>;
@group(1) @binding(2) var mr_tex: texture_2d<f32>;
@group(1) @binding(3) var normal_tex: texture_2d<f32>;
@group(1) @binding(4) var occlusion_tex: texture_2d<f32>;
@group(1) @binding(5) var emissive_tex: texture_2d<f32>;
@group(1) @binding(6) var base_s: sampler;
@group(1) @binding(7) var mr_s: sampler;
@group(1) @binding(8) var normal_s: sampler;
@group(1) @binding(9) var occlusion_s: sampler;
@group(1) @binding(10) var emissive_s: sampler;

// What every pipeline fetches: the vertex's place and normal, and the
// instance's world transform (its first three rows; the normal matrix
// is worked out from them). Each entry point below fetches only what else
// its material and instances use, and hands on only that: on a software
// rasterizer every varying costs at each vertex and fragment, read or
// not (10,000 small cubes drew 12% faster without colour and tangent,
// and as much again without uv, tint and highlight).
struct BareIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(5) r0: vec4<f32>,
    @location(6) r1: vec4<f32>,
    @location(7) r2: vec4<f32>,
};

// Everything: vertex colours and a normal map's tangent frame.
struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) to_eye: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) uv: vec2<f32>,
    @location(3) color: vec4<f32>,
    @location(4) tangent: vec4<f32>,
    @location(5) @interpolate(flat) highlight: f32,
    @location(6) @interpolate(flat) tint: vec4<f32>,
    // Texture coordinates set 1, for textures that read it.
    @location(7) uv1: vec2<f32>,
};

// Tinted or highlighted instances of a material without vertex colours
// or a normal map.
struct PlainOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) to_eye: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) uv: vec2<f32>,
    @location(5) @interpolate(flat) highlight: f32,
    @location(6) @interpolate(flat) tint: vec4<f32>,
};

// Untinted, unhighlighted instances of a textured material ...
struct UvOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) to_eye: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) uv: vec2<f32>,
};

// ... and of one without textures: the least.
struct BareOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) to_eye: vec3<f32>,
    @location(1) normal: vec3<f32>,
};

// Where a vertex lands and its normal, for every pipeline.
fn place(v: BareIn) -> BareOut {
    let p = vec4<f32>(v.position, 1.0);
    let world = vec4<f32>(dot(v.r0, p), dot(v.r1, p), dot(v.r2, p), 1.0);
    var out: BareOut;
    out.clip = scene.clip_from_world * world;
    // The way to the eye rather than the place: a fragment lit by suns
    // alone then reads no eye from the uniforms (see Material's colors:
    // each word read there costs a fetch per lane), and the place is
    // the eye less it where a light or shadow needs it.
    out.to_eye = scene.eye.xyz - world.xyz;
    // The inverse transpose of the rows' 3x3, times its determinant: the
    // rows' pairwise cross products (the fragment normalizes, so only
    // the determinant's sign matters: a mirroring transform's).
    let a = v.r0.xyz;
    let b = v.r1.xyz;
    let c = v.r2.xyz;
    let bc = cross(b, c);
    let turned = vec3<f32>(dot(bc, v.normal), dot(cross(c, a), v.normal), dot(cross(a, b), v.normal));
    let n = select(turned, -turned, dot(a, bc) < 0.0);
    // A transform flat along the normal leaves nothing to normalize.
    out.normal = select(v.normal, n, dot(n, n) > 0.0);
    return out;
}

// A fragment of a pipeline that hands on less, with what it lacks.
fn unlooked(clip: vec4<f32>, to_eye: vec3<f32>, normal: vec3<f32>, uv: vec2<f32>) -> VertexOut {
    return VertexOut(clip, to_eye, normal, uv, vec4<f32>(1.0), vec4<f32>(0.0), 0.0, vec4<f32>(1.0), uv);
}

@vertex
fn mesh_bare_vs(v: BareIn) -> BareOut {
    return place(v);
}

@fragment
fn mesh_bare_fs(in: BareOut, @builtin(front_facing) front: bool) -> @location(0) vec4<f32> {
    return shade(unlooked(in.clip, in.to_eye, in.normal, vec2<f32>(0.0)), front);
}

@vertex
fn mesh_uv_vs(v: BareIn, @location(2) uv: vec2<f32>) -> UvOut {
    let p = place(v);
    return UvOut(p.clip, p.to_eye, p.normal, uv);
}

@fragment
fn mesh_uv_fs(in: UvOut, @builtin(front_facing) front: bool) -> @location(0) vec4<f32> {
    return shade(unlooked(in.clip, in.to_eye, in.normal, in.uv), front);
}

@vertex
fn mesh_plain_vs(
    v: BareIn,
    @location(2) uv: vec2<f32>,
    @location(8) tint: vec4<f32>,
    @location(9) highlight: f32,
) -> PlainOut {
    let p = place(v);
    return PlainOut(p.clip, p.to_eye, p.normal, uv, highlight, tint);
}

@fragment
fn mesh_plain_fs(in: PlainOut, @builtin(front_facing) front: bool) -> @location(0) vec4<f32> {
    var full = unlooked(in.clip, in.to_eye, in.normal, in.uv);
    full.highlight = in.highlight;
    full.tint = in.tint;
    return shade(full, front);
}

@vertex
fn mesh_vs(
    v: BareIn,
    @location(2) uv: vec2<f32>,
    @location(3) color: vec4<f32>,
    @location(4) tangent: vec4<f32>,
    @location(8) tint: vec4<f32>,
    @location(9) highlight: f32,
    @location(10) uv1: vec2<f32>,
) -> VertexOut {
    return mesh_vertex(v, uv, color, tangent, tint, highlight, uv1);
}

// What `mesh_vs` hands on (the `shadows` feature's sun entry point hands
// on more).
fn mesh_vertex(
    v: BareIn,
    uv: vec2<f32>,
    color: vec4<f32>,
    tangent: vec4<f32>,
    tint: vec4<f32>,
    highlight: f32,
    uv1: vec2<f32>,
) -> VertexOut {
    let p = place(v);
    let d = tangent.xyz;
    let t = vec4<f32>(dot(v.r0.xyz, d), dot(v.r1.xyz, d), dot(v.r2.xyz, d), tangent.w);
    return VertexOut(p.clip, p.to_eye, p.normal, uv, color, t, highlight, tint, uv1);
}

// Texture slot k's coordinates: set 0 or 1 as its material has it (the
// features bit 8 + k; a pipeline constant, so the choice folds away),
// through its transform.
fn uv_of(k: u32, uv0: vec2<f32>, uv1: vec2<f32>) -> vec2<f32> {
    let p = vec3<f32>(select(uv0, uv1, ((features >> (8u + k)) & 1u) != 0u), 1.0);
    return vec2<f32>(dot(material.uv[2u * k].xyz, p), dot(material.uv[2u * k + 1u].xyz, p));
}

const PI: f32 = 3.14159265;

fn ggx(n_h: f32, a2: f32) -> f32 {
    let d = n_h * n_h * (a2 - 1.0) + 1.0;
    return a2 / (PI * d * d);
}

fn smith(n_v: f32, n_l: f32, a2: f32) -> f32 {
    let gv = n_l * sqrt(n_v * n_v * (1.0 - a2) + a2);
    let gl = n_v * sqrt(n_l * n_l * (1.0 - a2) + a2);
    return 0.5 / max(gv + gl, 1e-5);
}

// The way to `light` from `world` (xyz) and how much of it arrives
// there before shadows (w): inverse square for positional lights (1 for
// the sun), cut smoothly to nothing at the range, and the spot's cone.
fn toward(light: Light, world: vec3<f32>) -> vec4<f32> {
    if suns_only {
        let to = vec3<f32>(unpack2x16float(light.color.y).y, unpack2x16float(light.color.z));
        return vec4<f32>(to, 1.0);
    }
    let positional = light.position.w;
    let to = light.position.xyz - world * positional;
    let d2 = max(dot(to, to), 1e-8);
    let l = to * inverseSqrt(d2);
    let r = d2 * light.direction.w;
    var fall = mix(1.0, 1.0 / d2, positional) * clamp(1.0 - r * r, 0.0, 1.0);
    let s = clamp((dot(light.direction.xyz, -l) - light.cone.x) * light.cone.y + light.cone.z, 0.0, 1.0);
    return vec4<f32>(l, fall * s * s);
}

// A fit of the ACES filmic curve (Narkowicz): keeps mid-tones, rolls
// highlights off instead of clipping them.
fn tonemap(c: vec3<f32>) -> vec3<f32> {
    return clamp((c * (2.51 * c + 0.03)) / (c * (2.43 * c + 0.59) + 0.14), vec3<f32>(0.0), vec3<f32>(1.0));
}

// The sRGB curve above its linear toe, 1.055 c^(1/2.4) - 0.055, as a
// sum of c's square, fourth and eighth roots (Taylor's fit: within 0.4
// of a step of 255). A power is a logarithm and an exponential, each a
// polynomial on a software rasterizer, for each channel; a square root
// is one instruction.
fn encode_srgb(c: vec3<f32>) -> vec3<f32> {
    let low = c * 12.92;
    let r2 = sqrt(c);
    let r4 = sqrt(r2);
    let high = 0.585122381 * r2 + 0.783140355 * r4 - 0.368262736 * sqrt(r4);
    return select(high, low, c <= vec3<f32>(0.0031308));
}

// What a fragment's lighting needs of its surface.
struct Surface {
    world: vec3<f32>,
    // The shading normal (normal-mapped) and the geometric one (which
    // places shadow lookups off the surface).
    n: vec3<f32>,
    geometric: vec3<f32>,
    // Towards the eye.
    v: vec3<f32>,
    n_v: f32,
    // Roughness to the fourth (GGX's alpha squared).
    a2: f32,
    f0: vec3<f32>,
    diffuse: vec3<f32>,
};

// What the tile's light `k` reflects from surface `s` towards the eye.
fn light_on(s: Surface, k: u32) -> vec3<f32> {
    let t = toward(scene.lights[k], s.world);
    let shadow = shadow_of(k, s.world, s.geometric, t.xyz, t.w * max(dot(s.geometric, t.xyz), 0.0));
    return reflected(s, k, t, shadow);
}

// As `light_on`, for the tile's light `k` when it is a sun, and the
// shadows feature's hard sun (`sun_slot`, k a constant, so the choice
// folds away): its shadow from the places its vertices worked out.
fn light_or_sun_on(s: Surface, k: u32) -> vec3<f32> {
    if sun_slot == k + 1u {
        return reflected(s, k, toward(scene.lights[k], s.world), sun_shadow());
    }
    return light_on(s, k);
}

// What light `k`, arriving along `t` (xyz the way to it, w how much of
// it before shadows) reflects from `s`, `shadow` of it let through.
fn reflected(s: Surface, k: u32, t: vec4<f32>, shadow: f32) -> vec3<f32> {
    let light = scene.lights[k];
    let l = t.xyz;
    let n_l = max(dot(s.n, l), 0.0);
    let fall = t.w * shadow;
    let h = normalize(l + s.v);
    let v_h = max(dot(s.v, h), 0.0);
    var f: vec3<f32>;
    if dielectric {
        f = vec3<f32>(0.04 + (1.0 - 0.04) * pow(1.0 - v_h, 5.0));
    } else {
        f = s.f0 + (1.0 - s.f0) * pow(1.0 - v_h, 5.0);
    }
    let spec = f * ggx(max(dot(s.n, h), 0.0), s.a2) * smith(s.n_v, n_l, s.a2);
    let color = vec3<f32>(unpack2x16float(light.color.x), unpack2x16float(light.color.y).x);
    return ((1.0 - f) * s.diffuse + spec) * color * (fall * n_l);
}

@fragment
fn mesh_fs(in: VertexOut, @builtin(front_facing) front: bool) -> @location(0) vec4<f32> {
    return shade(in, front);
}

// The fragment's colour: the material, lit, tonemapped, encoded.
fn shade(in: VertexOut, front: bool) -> vec4<f32> {
    shadow_setup();
    let bits = features;
    var base = material.base * in.tint;
    if (features & 64u) != 0u {
        base *= in.color;
    }
    if (bits & 1u) != 0u {
        base *= textureSample(base_tex, base_s, uv_of(0u, in.uv, in.uv1));
    }
    if cutout && base.a < material.params.w {
        discard;
    }
    var rgb: vec3<f32>;
    if (features & 32u) != 0u {
        rgb = base.rgb;
    } else {
        var metallic = material.params.x;
        var roughness = material.params.y;
        if (bits & 2u) != 0u {
            let mr = textureSample(mr_tex, mr_s, uv_of(1u, in.uv, in.uv1));
            metallic *= mr.b;
            roughness *= mr.g;
        }
        var n = normalize(in.normal);
        // Culled pipelines draw front faces only.
        if double_sided && !front {
            n = -n;
        }
        // The surface's own normal (not the normal map's) places shadow
        // lookups off it.
        let geometric = n;
        if (bits & 4u) != 0u {
            // Sampled in uniform control flow; used where there is a
            // tangent frame.
            var m = textureSample(normal_tex, normal_s, uv_of(2u, in.uv, in.uv1)).xyz * 2.0 - 1.0;
            if dot(in.tangent.xyz, in.tangent.xyz) > 1e-8 {
                let t = normalize(in.tangent.xyz - n * dot(n, in.tangent.xyz));
                let b = cross(n, t) * in.tangent.w;
                m = vec3<f32>(m.xy * material.emissive.w, m.z);
                n = normalize(t * m.x + b * m.y + n * m.z);
            }
        }
        var ao = 1.0;
        if (bits & 8u) != 0u {
            let o = textureSample(occlusion_tex, occlusion_s, uv_of(3u, in.uv, in.uv1)).r;
            ao = 1.0 + material.params.z * (o - 1.0);
        }
        var a2 = material.reflect.w;
        var f0 = material.reflect.rgb;
        let first = unpack2x16float(material.colors.x);
        let mid = unpack2x16float(material.colors.y);
        var diffuse = vec3<f32>(first, mid.x);
        var reflectance = material.ambient.rgb;
        if !fixed_surface {
            let a = max(roughness * roughness, 0.002);
            a2 = a * a;
            f0 = mix(vec3<f32>(0.04), base.rgb, metallic);
            diffuse = base.rgb * (1.0 - metallic) / PI;
            // Ambient: diffuse, and the specular colour as it faces the eye.
            reflectance = base.rgb * (1.0 - metallic) + f0 * 0.25;
        }
        let world = scene.eye.xyz - in.to_eye;
        let v = normalize(in.to_eye);
        let n_v = max(dot(n, v), 1e-4);
        let surface = Surface(world, n, geometric, v, n_v, a2, f0, diffuse);
        var lit = vec3<f32>(0.0);
        if reach_first {
            // Which lights reach the fragment at all: a cheap test each.
            var reach = 0u;
            for (var k = 0u; k < tile_lights; k++) {
                let t = toward(scene.lights[k], world);
                reach |= select(0u, 1u << k, t.w * dot(n, t.xyz) > 0.0);
            }
            // The hard sun by itself, its place a constant (in the loop
            // its shadow code would run for every light).
            if sun_slot > 0u {
                let sun = max(sun_slot, 1u) - 1u;
                reach &= ~(1u << sun);
                lit += light_or_sun_on(surface, sun);
            }
            // Only those are shaded. A software rasterizer runs every
            // branch under a mask but leaves a loop once no pixel of a
            // block is still in it: a block under one spot light of
            // eight pays for one's shadow lookups. (Looping instead over
            // the lights reaching any pixel of a subgroup, whose data is
            // then fetched once for all of them, measured the same.)
            while reach != 0u {
                let i = firstTrailingBit(reach);
                reach &= reach - 1u;
                lit += light_on(surface, i);
            }
        } else {
            // One light, or unshadowed suns: the test would save nothing
            // (every loop runs at least once, under a mask if need be),
            // and here the light is the same for every pixel (the loop
            // above fetches each pixel's own: 10,000 cubes under a sun
            // drew in 33 ms instead of 41, a shadowed lamp in 18 for 29).
            // Unrolled by hand: lavapipe keeps a loop over a pipeline
            // constant a loop (a branch on a constant is gone): 1,000
            // cubes under one sun drew in 15 ms this way, 18 looped.
            if tile_lights > 0u { lit += light_or_sun_on(surface, 0u); }
            if tile_lights > 1u { lit += light_or_sun_on(surface, 1u); }
            if tile_lights > 2u { lit += light_or_sun_on(surface, 2u); }
            if tile_lights > 3u { lit += light_or_sun_on(surface, 3u); }
            if tile_lights > 4u { lit += light_or_sun_on(surface, 4u); }
            if tile_lights > 5u { lit += light_or_sun_on(surface, 5u); }
            if tile_lights > 6u { lit += light_or_sun_on(surface, 6u); }
            if tile_lights > 7u { lit += light_or_sun_on(surface, 7u); }
        }
        var glow = vec3<f32>(mid.y, unpack2x16float(material.colors.z));
        if !fixed_surface || (bits & 24u) != 0u {
            var emissive = material.emissive.rgb;
            if (bits & 16u) != 0u {
                emissive *= textureSample(emissive_tex, emissive_s, uv_of(4u, in.uv, in.uv1)).rgb;
            }
            glow = scene.ambient.rgb * reflectance * ao + emissive * scene.ambient.w;
        }
        rgb = tonemap(lit + glow);
    }
    if looked {
        rgb = mix(rgb, vec3<f32>(1.0, 0.86, 0.0), in.highlight * 0.45);
    }
    if encode {
        rgb = encode_srgb(rgb);
    }
    // Opaque and cut-out surfaces are drawn fully opaque, whatever their
    // colour's alpha (as glTF has it), which then need not be read.
    var alpha = 1.0;
    if blended {
        alpha = base.a;
    }
    return vec4<f32>(rgb, alpha);
}
