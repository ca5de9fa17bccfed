// Depth only (the `shadows` feature): a mesh's instances drawn into one
// shadow map layer, or into the camera's depth prepass that contact
// shadows march against. The slot holds that view's world-to-clip matrix.

@group(0) @binding(0) var<uniform> clip_from_world: mat4x4<f32>;

struct DepthIn {
    @location(0) position: vec3<f32>,
    // The world transform's first three rows.
    @location(5) r0: vec4<f32>,
    @location(6) r1: vec4<f32>,
    @location(7) r2: vec4<f32>,
};

@vertex
fn depth_vs(v: DepthIn) -> @builtin(position) vec4<f32> {
    let p = vec4<f32>(v.position, 1.0);
    return clip_from_world * vec4<f32>(dot(v.r0, p), dot(v.r1, p), dot(v.r2, p), 1.0);
}
