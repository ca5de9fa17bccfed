//! What a renderer keeps in CPU memory of what the game registered, so
//! that a lost device can be replaced without the game's help: each
//! image's texels as last written, each palette, each model's meshes,
//! materials and images, each reshaped mesh's last shape.
//!
//! A GPU is something that can go away (a driver reset, a laptop
//! switching GPUs, an unplugged external one); WebGPU and wgpu report it
//! and leave rebuilding to the program. Zoetrope rebuilds for the game
//! ([`Renderer::move_to`]): its handles (`ImageId`, `PaletteId`,
//! `MeshId`) stay valid because everything is registered again in the
//! order it first was. The price is a second copy of what was uploaded:
//! at most the two atlases (20 MiB) and the models' own data.

use std::collections::BTreeMap;

use glam::UVec2;

use super::images::AtlasKind;
use super::{Gpu, RenderError, Renderer};
use crate::model::{MeshPart, Model};
use crate::primitive::{ImageId, MeshId};

/// One image's texels and where they lie.
#[derive(Clone, Debug)]
struct Texels {
    atlas: AtlasKind,
    at: UVec2,
    size: UVec2,
    bytes: Vec<u8>,
}

/// The registered data, as the renderer last wrote it to the device.
#[derive(Default)]
pub(super) struct Kept {
    /// By image id (every image has texels: the list is dense).
    texels: Vec<Texels>,
    /// By palette id: 256 RGBA colours each.
    palettes: Vec<Vec<u8>>,
    /// In the order added: only what uploading reads (no nodes,
    /// animations or skins).
    models: Vec<Model>,
    /// The last shape given to each reshaped mesh.
    reshaped: BTreeMap<MeshId, MeshPart>,
}

impl Kept {
    /// Image `id`'s texels, new or rewritten. A rewrite (a game redrawing
    /// a sprite every tick) copies into the kept bytes, allocating nothing.
    pub(super) fn texels(
        &mut self,
        id: ImageId,
        atlas: AtlasKind,
        at: UVec2,
        size: UVec2,
        bytes: &[u8],
    ) {
        let i = id.0 as usize;
        match self.texels.get_mut(i) {
            Some(t) => {
                (t.atlas, t.at, t.size) = (atlas, at, size);
                t.bytes.clear();
                t.bytes.extend_from_slice(bytes);
            }
            None => {
                debug_assert_eq!(i, self.texels.len(), "images are kept in id order");
                let bytes = bytes.to_vec();
                self.texels.push(Texels {
                    atlas,
                    at,
                    size,
                    bytes,
                });
            }
        }
    }

    /// Palette row `row`'s colours as bytes (the caller's, kept: colour
    /// tables change every tick in games that animate them).
    pub(super) fn palette(&mut self, row: u32, bytes: Vec<u8>) {
        let i = row as usize;
        if self.palettes.len() <= i {
            self.palettes.resize(i + 1, Vec::new());
        }
        self.palettes[i] = bytes;
    }

    /// A model just uploaded.
    pub(super) fn model(&mut self, model: &Model) {
        self.models.push(Model {
            path: model.path.clone(),
            meshes: model.meshes.clone(),
            materials: model.materials.clone(),
            images: model.images.clone(),
            ..Model::default()
        });
    }

    /// Mesh `id`'s new shape.
    pub(super) fn reshaped(&mut self, id: MeshId, part: &MeshPart) {
        self.reshaped.insert(id, part.clone());
    }
}

impl Renderer {
    /// Destroys this renderer's device, as a driver reset or an unplugged
    /// GPU would: for testing that a game survives it (WebGL's
    /// `WEBGL_lose_context` is there for the same reason). The
    /// [`app`](crate::app) notices at the next frame and goes on with a
    /// new device ([`Renderer::move_to`]); a program driving the renderer
    /// itself checks [`Gpu::is_lost`].
    pub fn lose_device(&self) {
        self.device.destroy();
    }

    /// Moves this renderer onto `gpu`, a new device (after the old one
    /// was [lost](Gpu::is_lost)): everything GPU-side is made again and
    /// what the game registered — images with their last texels,
    /// palettes, models, reshaped meshes — is uploaded again, so every
    /// handle the game holds stays valid and the next frame is the one
    /// the old device would have drawn. Settings (cameras, lighting,
    /// shadows, colours) are kept. On an error (the new device takes less
    /// than the old one did) the renderer is left on its old device.
    pub fn move_to(&mut self, gpu: &Gpu) -> Result<(), RenderError> {
        let mut fresh = Renderer::new(gpu, self.format);
        // The same registry (the font included), so every image lies
        // where it did; its identity is new, so no frame built for the
        // old device is reused.
        fresh.images = self.images.clone();
        for t in &self.kept.texels {
            let (texture, bpp) = match t.atlas {
                AtlasKind::Rgba => (&fresh.atlas, 4),
                AtlasKind::Indexed => (&fresh.index_atlas, 1),
            };
            fresh.upload(texture, t.at, t.size, &t.bytes, bpp);
        }
        fresh.palette_count = self.palette_count;
        for (row, bytes) in self.kept.palettes.iter().enumerate() {
            fresh.upload(
                &fresh.palettes,
                UVec2::new(0, row as u32),
                UVec2::new(256, 1),
                bytes,
                4,
            );
        }
        for model in &self.kept.models {
            fresh.add_model(model)?;
        }
        for (&id, part) in &self.kept.reshaped {
            fresh.reshape_mesh(id, part)?;
        }
        fresh.camera_3d = self.camera_3d;
        fresh.lighting = self.lighting;
        fresh.clear_color = self.clear_color;
        fresh.letterbox_color = self.letterbox_color;
        fresh.occlusion_culling = self.occlusion_culling;
        fresh.alpha = self.alpha;
        fresh.time_gpu = self.time_gpu;
        #[cfg(feature = "shadows")]
        {
            fresh.shadows = self.shadows;
            fresh.shadows_3d = self.shadows_3d;
        }
        fresh.kept = std::mem::take(&mut self.kept);
        log::info!(
            "zoetrope: moved {} images, {} palettes and {} models to {}",
            fresh.images.len(),
            fresh.palette_count,
            fresh.kept.models.len(),
            fresh.adapter
        );
        *self = fresh;
        Ok(())
    }
}
