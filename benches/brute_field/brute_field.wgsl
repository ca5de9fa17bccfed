// The baseline the jump-flooded field beats: a distance field made per
// texel from every occluder (bevy_light_2d's way, here for discs), so its
// cost grows with the occluder count.

struct Params {
    count: u32,
};

@group(0) @binding(0) var<storage, read> params: Params;
// xy centre, z radius (field texels).
@group(0) @binding(1) var<storage, read> discs: array<vec4<f32>>;

@vertex
fn vs(@builtin(vertex_index) i: u32) -> @builtin(position) vec4<f32> {
    let uv = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u));
    return vec4<f32>(uv * 2.0 - 1.0, 0.0, 1.0);
}

@fragment
fn fs(@builtin(position) at: vec4<f32>) -> @location(0) vec4<f32> {
    var d = 1e9;
    for (var i = 0u; i < params.count; i++) {
        let c = discs[i];
        d = min(d, length(at.xy - c.xy) - c.z);
    }
    return vec4<f32>(max(d, 0.0), 0.0, 0.0, 0.0);
}
