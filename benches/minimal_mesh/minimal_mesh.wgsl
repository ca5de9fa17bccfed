// The least a lit instanced-mesh renderer does: one pipeline, one
// directional light and an ambient term through the same metallic-
// roughness BRDF as the engine (GGX, Smith, Schlick), the same tonemap
// and sRGB encoding; a constant material.

struct View {
    clip_from_world: mat4x4<f32>,
    eye: vec4<f32>,
    // xyz the direction light travels; w intensity.
    light: vec4<f32>,
};
@group(0) @binding(0) var<uniform> view: View;

struct Out {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
};

@vertex
fn vs(
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) m0: vec4<f32>,
    @location(3) m1: vec4<f32>,
    @location(4) m2: vec4<f32>,
    @location(5) m3: vec4<f32>,
) -> Out {
    let model = mat4x4<f32>(m0, m1, m2, m3);
    let world = model * vec4<f32>(position, 1.0);
    var out: Out;
    out.clip = view.clip_from_world * world;
    out.world = world.xyz;
    // Rotations and uniform scales only: the model matrix serves.
    out.normal = (model * vec4<f32>(normal, 0.0)).xyz;
    return out;
}

const PI: f32 = 3.14159265;

@fragment
fn fs(in: Out) -> @location(0) vec4<f32> {
    let base = vec3<f32>(0.8, 0.35, 0.2);
    let roughness = 0.5;
    let a = roughness * roughness;
    let n = normalize(in.normal);
    let v = normalize(view.eye.xyz - in.world);
    let l = -view.light.xyz;
    let n_l = max(dot(n, l), 0.0);
    let n_v = max(dot(n, v), 1e-4);
    let h = normalize(l + v);
    let n_h = max(dot(n, h), 0.0);
    let a2 = a * a;
    let dd = n_h * n_h * (a2 - 1.0) + 1.0;
    let d = a2 / (PI * dd * dd);
    let vis = 0.5 / max(n_l * sqrt(n_v * n_v * (1.0 - a2) + a2) + n_v * sqrt(n_l * n_l * (1.0 - a2) + a2), 1e-5);
    let f = vec3<f32>(0.04) + (1.0 - 0.04) * pow(1.0 - max(dot(v, h), 0.0), 5.0);
    let lit = ((1.0 - f) * base / PI + f * d * vis) * view.light.w * n_l;
    var c = lit + vec3<f32>(0.08) * (base + 0.01);
    c = clamp((c * (2.51 * c + 0.03)) / (c * (2.43 * c + 0.59) + 0.14), vec3<f32>(0.0), vec3<f32>(1.0));
    c = select(1.055 * pow(c, vec3<f32>(1.0 / 2.4)) - 0.055, c * 12.92, c <= vec3<f32>(0.0031308));
    return vec4<f32>(c, 1.0);
}
