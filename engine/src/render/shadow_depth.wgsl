// Depth only (the `shadows` feature): a mesh's instances drawn into one
// shadow map layer, or into the camera's depth prepass that contact
// shadows march against. The slot holds that view's world-to-clip matrix.

@group(0) @binding(0) var<uniform> clip_from_world: mat4x4<f32>;

struct DepthIn {
    @location(0) position: vec3<f32>,
    @location(5) m0: vec4<f32>,
    @location(6) m1: vec4<f32>,
    @location(7) m2: vec4<f32>,
    @location(8) m3: vec4<f32>,
};

@vertex
fn depth_vs(v: DepthIn) -> @builtin(position) vec4<f32> {
    let model = mat4x4<f32>(v.m0, v.m1, v.m2, v.m3);
    return clip_from_world * (model * vec4<f32>(v.position, 1.0));
}
