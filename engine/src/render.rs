//! The display-list renderer, on wgpu.
//!
//! The renderer reads the visible segments of a [`DisplayFile`](crate::DisplayFile) in drawing
//! order with their composed transforms, and nothing else of the game. It
//! draws into any texture view — a window's surface or an [`Offscreen`](crate::Offscreen)
//! texture — through the same code, so golden-image tests exercise exactly
//! what players see.
//!
//! Fill rate decides speed on software rasterizers (and on small GPUs):
//! opaque and cut-out sprites are drawn without blending.
//!
//! **Where colours blend.** A renderer made for a linear-format target
//! (`Rgba8Unorm`, `Bgra8Unorm`: the default) keeps colours as authored,
//! sRGB-encoded, and blends them as they are — in display space, as most
//! 2D engines and paint programs do, so a sprite's soft edge looks as it
//! did in the paint program; on lavapipe it costs half what the other
//! does. Made for an sRGB-format target (`Rgba8UnormSrgb`,
//! `Bgra8UnormSrgb`; `AppConfig::linear_blending`), it decodes texels,
//! vertex colours and tints to linear light and the target encodes the
//! result: physically right blending (a 50% white over black is 188, not
//! 128) at about twice the fill cost there. Opaque pixels are the same
//! either way.

mod batch;
mod buffer;
mod cull;
pub(crate) mod encode;
mod font;
pub(crate) mod gpu;
mod images;
mod interior;
mod kept;
mod mesh_pass;
mod occlusion;
pub(crate) mod offscreen;
mod register;
pub(crate) mod renderer;
mod retain;
mod scene3d;
#[cfg(feature = "shadows")]
mod shadow;
mod tessellate;
mod timer;
mod view_volume;

use images::ATLAS_SIZE;
#[cfg(feature = "shadows")]
pub use mesh_pass::shadow_plan::{FULL_SIZE_MAPS, MAX_SHADOW_MAPS, Shadows3d};
pub use mesh_pass::{Lighting, MAX_LIGHTS};
pub use offscreen::OFFSCREEN_FORMAT;
pub(crate) use offscreen::read_texture;
pub use renderer::MAX_PALETTES;
#[cfg(feature = "shadows")]
pub use shadow::{MAX_FIELD_SIDE, MAX_LIGHTS_2D, Shadows2d};

use glam::{UVec2, Vec2};

use crate::primitive::Color;
use crate::view::{Camera2d, Camera3d};
use batch::ShapeVertex;
use gpu::{Gpu, RenderError};
use images::Images;
use renderer::{PaletteId, Renderer};

/// What the benches and tests reach inside the renderer: internals, not
/// API, which change without notice (hidden from the docs; a game never
/// needs them). The renderer's own `encode`, `encode_for`, `images`,
/// `shadow_shaded_share` and `shadow_field_passes` are hidden likewise.
#[doc(hidden)]
pub mod bench {
    pub use super::batch::{Batch, BatchKind, LightDraw, MeshDraw, ShapeVertex, SpriteInstance};
    pub use super::encode::Frame;
    pub use super::encode::{HIGHLIGHT, HIGHLIGHT_WIDTH};
    pub use super::images::{ATLAS_SIZE, Images};
}

const SPRITE_ATTRIBUTES: [wgpu::VertexAttribute; 7] = wgpu::vertex_attr_array![
    0 => Float32x2, 1 => Float32x2, 2 => Float32x2, 3 => Float32x2,
    4 => Float32x2, 5 => Unorm8x4, 6 => Uint32
];
const SPRITE_LAYOUT: wgpu::VertexBufferLayout<'static> = wgpu::VertexBufferLayout {
    array_stride: std::mem::size_of::<batch::SpriteInstance>() as u64,
    step_mode: wgpu::VertexStepMode::Instance,
    attributes: &SPRITE_ATTRIBUTES,
};
const SHAPE_ATTRIBUTES: [wgpu::VertexAttribute; 2] =
    wgpu::vertex_attr_array![0 => Float32x2, 1 => Unorm8x4];
const SHAPE_LAYOUT: wgpu::VertexBufferLayout<'static> = wgpu::VertexBufferLayout {
    array_stride: std::mem::size_of::<ShapeVertex>() as u64,
    step_mode: wgpu::VertexStepMode::Vertex,
    attributes: &SHAPE_ATTRIBUTES,
};

/// A single-level 2D texture.
fn texture_2d(
    device: &wgpu::Device,
    label: &str,
    size: UVec2,
    format: wgpu::TextureFormat,
    usage: wgpu::TextureUsages,
) -> wgpu::Texture {
    device.create_texture(&wgpu::TextureDescriptor {
        label: Some(label),
        size: wgpu::Extent3d {
            width: size.x,
            height: size.y,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage,
        view_formats: &[],
    })
}

fn layout_entry(binding: u32, ty: wgpu::BindingType) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
        ty,
        count: None,
    }
}

fn texture_binding() -> wgpu::BindingType {
    wgpu::BindingType::Texture {
        sample_type: wgpu::TextureSampleType::Float { filterable: true },
        view_dimension: wgpu::TextureViewDimension::D2,
        multisampled: false,
    }
}

/// Two triangles covering the camera's virtual screen, in world space.
fn background_quad(camera: &Camera2d, color: Color) -> [ShapeVertex; 6] {
    let to_world = camera.view().inverse();
    let s = camera.virtual_size;
    let corner = |x: f32, y: f32| ShapeVertex {
        pos: to_world.transform_point2(Vec2::new(x, y)).to_array(),
        color: color.to_array(),
    };
    let (a, b, c, d) = (
        corner(0.0, 0.0),
        corner(s.x, 0.0),
        corner(s.x, s.y),
        corner(0.0, s.y),
    );
    [a, b, c, a, c, d]
}

/// A clear colour as the target takes it: linear light for an sRGB
/// target (which encodes it), as authored otherwise.
fn to_wgpu(c: Color, srgb_target: bool) -> wgpu::Color {
    let [r, g, b, a] = if srgb_target {
        c.to_linear().to_array()
    } else {
        c.to_array().map(|v| f32::from(v) / 255.0)
    };
    let f = f64::from;
    wgpu::Color {
        r: f(r),
        g: f(g),
        b: f(b),
        a: f(a),
    }
}
