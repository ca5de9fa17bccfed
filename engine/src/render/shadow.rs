//! Soft 2D shadows (the `shadows` feature): the segments that [cast
//! shadows](crate::Attributes::casts_shadow) are drawn into an occluder
//! mask, jump flooding makes it a distance field, and each light's rays
//! are marched through the field into a light map that multiplies the
//! world layer (the screen layer, the HUD, is drawn after, unlit), in the
//! tiles where it is below 1 (elsewhere it would leave the scene as it
//! is), or all at once where most tiles are. See shadow.wgsl for the
//! passes.
//!
//! The field's cost does not depend on how many occluders there are:
//! one mask draw, then at most `floor(log2(side))` jumps over the field,
//! the first seeding from the mask (as few as know clearances as far as
//! the march needs: [`jumps`]), against per-texel-per-occluder fields
//! (bevy_light_2d's and others').

mod frame;
mod plan;
mod resources;

use std::sync::Arc;
use std::sync::atomic::{AtomicU8, Ordering};

use glam::{Affine2, UVec2, Vec2, Vec3};

use super::batch::LightDraw;
use super::{Camera2d, Renderer, texture_2d};
use crate::primitive::LightKind;
use crate::view::Viewport;
pub(crate) use plan::*;
pub(crate) use resources::*;

/// How the 2D shadow pass lights a frame: [`Renderer::shadows`].
///
/// It runs on frames with at least one light and no 3D camera. Lights
/// are [`Primitive::Light`](crate::Primitive::Light)s anywhere in the
/// display file, so they move, hide and follow parents as segments do: a
/// light sits at its segment's origin; spot and directional lights shine
/// along the segment's +Y (down the screen), turned with it; its
/// [`radius`](crate::primitive::Light::radius) softens its shadows.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Shadows2d {
    /// Draw lights and shadows at all (on by default).
    pub enabled: bool,
    /// Light where no light reaches, linear RGB (0 black shadows, 1 no
    /// shadows). Light adds up to 1 at most: lights reveal the scene as
    /// drawn, they do not brighten it.
    pub ambient: Vec3,
    /// The distance field's and light map's size as a fraction of the
    /// viewport's (0.25 by default: a texel per 4x4 pixels, the light map
    /// smoothed back up; hard shadows get edges that soft; 1.0 for exact
    /// ones). The pass's cost goes with the texels.
    pub resolution: f32,
    /// Ray-march steps per texel and light at most.
    pub max_steps: u32,
}

impl Default for Shadows2d {
    fn default() -> Self {
        Shadows2d {
            enabled: true,
            ambient: Vec3::splat(0.4),
            resolution: 0.25,
            max_steps: 64,
        }
    }
}

/// Lights a frame's shadow pass takes at most (the rest are ignored).
pub const MAX_LIGHTS_2D: usize = 64;
/// The distance field's longest side at most, in texels.
pub const MAX_FIELD_SIDE: u32 = 4096;
/// Jump-flood steps at most (the step's uniform slots).
const MAX_JUMPS: usize = 13;
/// Uniform offsets are aligned to this.
const SLOT: u64 = 256;
/// A composite tile's side in target pixels, about: small enough to
/// leave most lit ground out, large enough that the tiles' quads cost
/// nothing beside their pixels.
const TILE_PIXELS: f32 = 32.0;
/// The share of shaded tiles from which the composite multiplies the
/// whole viewport at once: a tile's quad costs more than its pixels (its
/// diagonal is shaded twice, and each is set up), so when most are
/// shaded, one triangle over them all is cheaper. At 1280x720 on
/// lavapipe the quads cost about 1 ms with next to none shaded and 6
/// with all, the whole viewport 4.3: even at about two thirds. The
/// pixels it adds are multiplied by exactly 1.
const WHOLE_SHARE: f32 = 2.0 / 3.0;

/// Where the copy of the shaded flags stands: nothing asked; copied by a
/// frame's commands, to be mapped once they are submitted; being mapped;
/// mapped, to be read.
const READ_IDLE: u8 = 0;
const READ_COPIED: u8 = 1;
const READ_MAPPING: u8 = 2;
const READ_MAPPED: u8 = 3;

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Params {
    size: [u32; 2],
    count: u32,
    max_steps: u32,
    ambient: [f32; 4],
    // x the longest ray (the field's diagonal); y the clearance known
    // where jump flooding found no occluder (its reach).
    extent: [f32; 4],
    // x a composite tile's side in texels.
    tile: [u32; 4],
}

#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
struct GpuLight {
    at: [f32; 4],
    dir: [f32; 4],
    color: [f32; 4],
}
