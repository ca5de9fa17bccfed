// Zoetrope's 2D pipelines: instanced sprites (RGBA or palette-indexed) and
// coloured triangles for polygons and polylines.

struct View {
    // Virtual pixels -> clip space, composed with the camera.
    clip_from_world: mat4x4<f32>,
};

@group(0) @binding(0) var<uniform> view: View;

// 1 when the target is sRGB and blending is in linear light: colours given
// as authored (vertex colours, tints) are decoded to linear. Texels are
// decoded by their textures' sRGB formats.
override linear_light: f32 = 0.0;

fn srgb_to_linear(c: vec4<f32>) -> vec4<f32> {
    if linear_light == 0.0 {
        return c;
    }
    let low = c.rgb / 12.92;
    let high = pow((c.rgb + 0.055) / 1.055, vec3<f32>(2.4));
    return vec4<f32>(select(high, low, c.rgb <= vec3<f32>(0.04045)), c.a);
}
@group(0) @binding(1) var atlas: texture_2d<f32>;
@group(0) @binding(2) var index_atlas: texture_2d<f32>;
@group(0) @binding(3) var palettes: texture_2d<f32>;
@group(0) @binding(4) var nearest: sampler;

struct SpriteIn {
    @builtin(vertex_index) corner: u32,
    @location(0) axis_x: vec2<f32>,
    @location(1) axis_y: vec2<f32>,
    @location(2) origin: vec2<f32>,
    @location(3) uv_min: vec2<f32>,
    @location(4) uv_size: vec2<f32>,
    @location(5) tint: vec4<f32>,
    @location(6) mode: u32,
};

struct SpriteOut {
    @builtin(position) position: vec4<f32>,
    @location(0) uv: vec2<f32>,
    // Constant across a sprite: flat saves the rasterizer interpolating it.
    @location(1) @interpolate(flat) tint: vec4<f32>,
    @location(2) @interpolate(flat) mode: u32,
};

@vertex
fn sprite_vs(in: SpriteIn) -> SpriteOut {
    // Triangle strip: (0,0) (1,0) (0,1) (1,1).
    let unit = vec2<f32>(f32(in.corner & 1u), f32(in.corner >> 1u));
    let world = in.origin + in.axis_x * unit.x + in.axis_y * unit.y;
    var out: SpriteOut;
    out.position = view.clip_from_world * vec4<f32>(world, 0.0, 1.0);
    out.uv = in.uv_min + in.uv_size * unit;
    out.tint = srgb_to_linear(in.tint);
    out.mode = in.mode;
    return out;
}

// Palette-indexed: the R8 texel picks a column of the palette row.
fn palette_texel(in: SpriteOut) -> vec4<f32> {
    let index = textureSampleLevel(index_atlas, nearest, in.uv, 0.0).r;
    let column = i32(round(index * 255.0));
    let row = i32(in.mode >> 8u);
    return textureLoad(palettes, vec2<i32>(column, row), 0);
}

// One entry point per coverage, each doing only what it needs: on a
// software rasterizer a palette branch or a discard costs a fifth of a
// frame's fill.

// Opaque RGBA sprites: no discard, no blending.
@fragment
fn sprite_opaque_fs(in: SpriteOut) -> @location(0) vec4<f32> {
    let c = textureSampleLevel(atlas, nearest, in.uv, 0.0) * in.tint;
    return vec4<f32>(c.rgb, 1.0);
}

// Cut-out RGBA sprites: transparent texels discarded, no blending.
@fragment
fn sprite_cutout_fs(in: SpriteOut) -> @location(0) vec4<f32> {
    let c = textureSampleLevel(atlas, nearest, in.uv, 0.0) * in.tint;
    if c.a < 0.5 {
        discard;
    }
    return vec4<f32>(c.rgb, 1.0);
}

// Palette-indexed sprites, as cut-outs.
@fragment
fn sprite_indexed_fs(in: SpriteOut) -> @location(0) vec4<f32> {
    let c = palette_texel(in) * in.tint;
    if c.a < 0.5 {
        discard;
    }
    return vec4<f32>(c.rgb, 1.0);
}

// Translucent sprites, blended (premultiplied output).
@fragment
fn sprite_blend_fs(in: SpriteOut) -> @location(0) vec4<f32> {
    let c = textureSampleLevel(atlas, nearest, in.uv, 0.0) * in.tint;
    return vec4<f32>(c.rgb * c.a, c.a);
}

// Palette-indexed sprites faded by their tint, blended.
@fragment
fn sprite_indexed_blend_fs(in: SpriteOut) -> @location(0) vec4<f32> {
    let c = palette_texel(in) * in.tint;
    return vec4<f32>(c.rgb * c.a, c.a);
}

struct ShapeOut {
    @builtin(position) position: vec4<f32>,
    @location(0) color: vec4<f32>,
};

@vertex
fn shape_vs(@location(0) pos: vec2<f32>, @location(1) color: vec4<f32>) -> ShapeOut {
    var out: ShapeOut;
    out.position = view.clip_from_world * vec4<f32>(pos, 0.0, 1.0);
    out.color = srgb_to_linear(color);
    return out;
}

@fragment
fn shape_fs(in: ShapeOut) -> @location(0) vec4<f32> {
    return vec4<f32>(in.color.rgb * in.color.a, in.color.a);
}
