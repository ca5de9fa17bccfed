//! What the encoder hands the GPU: sprite instances and shape vertices
//! as the shaders read them, the runs of them one draw call takes, and
//! the meshes and lights the 3D pass draws.

use std::ops::Range;

use bytemuck::{Pod, Zeroable};

use crate::primitive::{Color, Light, MeshId};

/// One sprite as the vertex shader reads it: where the unit square goes,
/// which texels it shows, and how.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct SpriteInstance {
    /// World-space image of the unit square's x axis.
    pub axis_x: [f32; 2],
    /// World-space image of the unit square's y axis.
    pub axis_y: [f32; 2],
    /// World-space image of the unit square's origin.
    pub origin: [f32; 2],
    /// Top-left texture coordinate.
    pub uv_min: [f32; 2],
    /// Texture-coordinate extent.
    pub uv_size: [f32; 2],
    /// Tint, RGBA.
    pub tint: [u8; 4],
    /// 0: RGBA atlas; 1 | palette row << 8: palette-indexed atlas.
    pub mode: u32,
    /// The part of the unit square whose texels are all opaque, in
    /// 1/255ths `[x0, y0, x1, y1]` (empty when none is, or the tint fades
    /// it): what this sprite hides of those behind it. Read by culling,
    /// not by the shaders.
    pub interior: [u8; 4],
}

/// A vertex of a filled triangle (polygons, polylines, outlines).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct ShapeVertex {
    /// World position.
    pub pos: [f32; 2],
    /// RGBA colour.
    pub color: [u8; 4],
}

/// Which pipeline draws a batch. Sprites are split four ways because on a
/// software rasterizer (and on small GPUs) what a fragment costs is what a
/// frame costs: an opaque image needs neither `discard` nor blending, and
/// only palette-indexed images pay for the palette lookup.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum BatchKind {
    /// Sprites whose texels are all opaque: no discard, no blending.
    SpritesOpaque,
    /// Cut-out sprites (alpha 0 or 255): transparent texels discarded.
    SpritesCutout,
    /// Palette-indexed sprites, drawn as cut-outs.
    SpritesIndexed,
    /// Translucent RGBA sprites, blended.
    SpritesBlended,
    /// Palette-indexed sprites faded by their tint, blended.
    SpritesIndexedBlended,
    /// Opaque triangles.
    ShapesOpaque,
    /// Translucent triangles, blended.
    ShapesBlended,
}

impl BatchKind {
    /// Every kind, in the order of their `as usize` values.
    pub const ALL: [BatchKind; 7] = [
        BatchKind::SpritesOpaque,
        BatchKind::SpritesCutout,
        BatchKind::SpritesIndexed,
        BatchKind::SpritesBlended,
        BatchKind::SpritesIndexedBlended,
        BatchKind::ShapesOpaque,
        BatchKind::ShapesBlended,
    ];

    /// True for instanced sprites, false for triangles.
    pub fn is_sprites(self) -> bool {
        !matches!(self, BatchKind::ShapesOpaque | BatchKind::ShapesBlended)
    }

    /// True when the pipeline blends with what is under it.
    pub fn blends(self) -> bool {
        matches!(
            self,
            BatchKind::SpritesBlended | BatchKind::SpritesIndexedBlended | BatchKind::ShapesBlended
        )
    }
}

/// A mesh to draw this frame: the 3D pass groups these by mesh into
/// instanced draws.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MeshDraw {
    /// The mesh.
    pub mesh: MeshId,
    /// Mesh space to world space.
    pub world: glam::Affine3A,
    /// Its primitive's tint times its segment's.
    pub tint: Color,
    /// Its segment is highlighted.
    pub highlighted: bool,
}

/// A light shining this frame, where its segment puts it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LightDraw {
    /// The light.
    pub light: Light,
    /// Its segment's world transform (the light at its origin, shining
    /// down its −Z).
    pub world: glam::Affine3A,
}

impl LightDraw {
    /// Where the light is in the world.
    pub(crate) fn position(&self) -> glam::Vec3 {
        self.world.translation.into()
    }

    /// The unit direction its light travels in 3D (its segment's −Z).
    pub(crate) fn direction(&self) -> glam::Vec3 {
        self.world
            .transform_vector3(glam::Vec3::NEG_Z)
            .normalize_or(glam::Vec3::NEG_Z)
    }
}

/// A run of instances (sprites) or vertices (shapes) drawn by one call.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Batch {
    /// The pipeline.
    pub kind: BatchKind,
    /// Index range into the frame's sprite instances or shape vertices.
    pub range: Range<u32>,
    /// Drawn in the [screen layer](crate::Attributes::screen), through
    /// the layer's matrix instead of the camera's.
    pub screen: bool,
}
