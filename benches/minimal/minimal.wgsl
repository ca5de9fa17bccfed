// The naive sprite renderer's one pipeline: a unit quad per instance,
// placed by its top-left corner, textured, alpha-blended.

struct Screen {
    // 2 / target size, and the sprite size in pixels.
    to_clip: vec2<f32>,
    sprite: vec2<f32>,
};

@group(0) @binding(0) var<uniform> screen: Screen;
@group(0) @binding(1) var image: texture_2d<f32>;
@group(0) @binding(2) var nearest: sampler;

struct Out {
    @builtin(position) position: vec4<f32>,
    @location(0) uv: vec2<f32>,
};

@vertex
fn vs(@builtin(vertex_index) corner: u32, @location(0) at: vec2<f32>) -> Out {
    let unit = vec2<f32>(f32(corner & 1u), f32(corner >> 1u));
    let p = (at + unit * screen.sprite) * screen.to_clip;
    var out: Out;
    out.position = vec4<f32>(p.x - 1.0, 1.0 - p.y, 0.0, 1.0);
    out.uv = unit;
    return out;
}

@fragment
fn fs(in: Out) -> @location(0) vec4<f32> {
    return textureSample(image, nearest, in.uv);
}
