// Zoetrope's 2D shadow composite: the scene, drawn, times the light map
// of the shadow pass (shadow.wgsl), by multiplying blending, in the tiles
// the light pass marked as shaded (or, where most are, everywhere). Elsewhere the light is 1 and the
// scene stays as drawn, so those tiles are not drawn at all: most of a
// sunlit scene, where a full-screen multiply was a fifth of the frame.

struct Composite {
    // xy the viewport's origin, zw its size (target pixels).
    viewport: vec4<f32>,
    // x tiles across; yz a tile's size as a fraction of the field.
    tiles: vec4<f32>,
};

@group(0) @binding(0) var<uniform> composite: Composite;
@group(0) @binding(1) var lit: texture_2d<f32>;
@group(0) @binding(2) var smooth_s: sampler;
@group(0) @binding(3) var<storage, read> shaded: array<u32>;

// One quad a tile (6 vertices), collapsed to a point where not shaded.
@vertex
fn composite_vs(
    @builtin(vertex_index) i: u32,
    @builtin(instance_index) tile: u32,
) -> @builtin(position) vec4<f32> {
    let across = u32(composite.tiles.x);
    // The quad's corners: x of vertices 0-5 is 0,1,0,0,1,1; y 0,0,1,1,0,1.
    let corner = vec2<f32>(f32((0x32u >> i) & 1u), f32((0x2cu >> i) & 1u));
    let cell = vec2<f32>(f32(tile % across), f32(tile / across));
    let uv = min((cell + corner) * composite.tiles.yz, vec2<f32>(1.0));
    let at = vec4<f32>(uv.x * 2.0 - 1.0, 1.0 - uv.y * 2.0, 0.0, 1.0);
    return select(vec4<f32>(0.0, 0.0, 0.0, 1.0), at, shaded[tile] != 0u);
}

// The whole viewport at once (one triangle over it), for a frame whose
// tiles are mostly shaded: the quads would cost more (shadow.rs says how
// much). Unshaded pixels are multiplied by exactly 1.
@vertex
fn composite_whole_vs(@builtin(vertex_index) i: u32) -> @builtin(position) vec4<f32> {
    let uv = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u));
    return vec4<f32>(uv * 2.0 - 1.0, 0.0, 1.0);
}

@fragment
fn composite_fs(@builtin(position) at: vec4<f32>) -> @location(0) vec4<f32> {
    let uv = (at.xy - composite.viewport.xy) / composite.viewport.zw;
    return vec4<f32>(textureSampleLevel(lit, smooth_s, uv, 0.0).rgb, 1.0);
}
