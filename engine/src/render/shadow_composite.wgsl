// Zoetrope's 2D shadow composite: the scene, drawn, times the light map
// of the shadow pass (shadow.wgsl), by multiplying blending.

struct Composite {
    // xy the viewport's origin, zw its size (target pixels).
    viewport: vec4<f32>,
};

@group(0) @binding(0) var<uniform> composite: Composite;
@group(0) @binding(1) var lit: texture_2d<f32>;
@group(0) @binding(2) var smooth_s: sampler;

@vertex
fn composite_vs(@builtin(vertex_index) i: u32) -> @builtin(position) vec4<f32> {
    let uv = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u));
    return vec4<f32>(uv * 2.0 - 1.0, 0.0, 1.0);
}

@fragment
fn composite_fs(@builtin(position) at: vec4<f32>) -> @location(0) vec4<f32> {
    let uv = (at.xy - composite.viewport.xy) / composite.viewport.zw;
    return vec4<f32>(textureSampleLevel(lit, smooth_s, uv, 0.0).rgb, 1.0);
}
