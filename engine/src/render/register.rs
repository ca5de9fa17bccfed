//! Registering images and palettes: where they go in the atlases, and
//! the pipeline their coverage picks.

use std::path::Path;

use glam::UVec2;

use super::images::{AtlasKind, Coverage};
use super::{ATLAS_SIZE, MAX_PALETTES, PaletteId, RenderError, Renderer, interior};
use crate::primitive::{Color, ImageId};

impl Renderer {
    /// Adds an RGBA image (8 bits a channel, rows top to bottom) as one cel.
    pub fn add_image(&mut self, rgba: &[u8], size: UVec2) -> Result<ImageId, RenderError> {
        self.add_sheet(rgba, size, size)
    }

    /// Adds an RGBA sprite sheet cut into cels of `cel_size`, numbered
    /// left to right, top to bottom.
    pub fn add_sheet(
        &mut self,
        rgba: &[u8],
        size: UVec2,
        cel_size: UVec2,
    ) -> Result<ImageId, RenderError> {
        check_len(rgba.len(), size, 4)?;
        let coverage = Coverage::of_rgba(rgba);
        let interior = match coverage {
            Coverage::Opaque => interior::WHOLE,
            _ => interior::of_rgba(rgba, size, cel_size),
        };
        let (id, at) = self
            .images
            .reserve(AtlasKind::Rgba, size, cel_size, coverage, interior, 0)
            .ok_or(atlas_full(size))?;
        self.upload(&self.atlas, at, size, rgba, 4);
        self.kept.texels(id, AtlasKind::Rgba, at, size, rgba);
        Ok(id)
    }

    /// Rewrites an RGBA image's texels in place (the same size it was
    /// added with): every sprite showing it changes on the next frame,
    /// and only these texels are uploaded — for sprites redrawn by the
    /// game each tick, as [`raster`](crate::raster) operations do. Its
    /// coverage (opaque, cut-out, translucent) is worked out again.
    pub fn set_image(&mut self, id: ImageId, rgba: &[u8]) -> Result<(), RenderError> {
        let Some((at, size, cel_size)) = self.images.rgba_place(id) else {
            return Err(RenderError::UnknownImage { id: id.0 });
        };
        check_len(rgba.len(), size, 4)?;
        let coverage = Coverage::of_rgba(rgba);
        let interior = match coverage {
            Coverage::Opaque => interior::WHOLE,
            _ => interior::of_rgba(rgba, size, cel_size),
        };
        self.images.set_coverage(id, coverage, interior);
        self.upload(&self.atlas, at, size, rgba, 4);
        self.kept.texels(id, AtlasKind::Rgba, at, size, rgba);
        self.frame.stats.bytes_uploaded += rgba.len() as u64;
        Ok(())
    }

    /// Loads a PNG (or any format the `image` crate reads) as a sheet of
    /// `cel_size` cels (`None`: one cel).
    pub fn load_image(
        &mut self,
        path: impl AsRef<Path>,
        cel_size: Option<UVec2>,
    ) -> Result<ImageId, RenderError> {
        let path = path.as_ref();
        let img = image::open(path)
            .map_err(|source| RenderError::ImageFile {
                path: path.display().to_string(),
                source,
            })?
            .to_rgba8();
        let size = UVec2::new(img.width(), img.height());
        self.add_sheet(img.as_raw(), size, cel_size.unwrap_or(size))
            .map_err(|reason| RenderError::Image {
                path: path.display().to_string(),
                reason: Box::new(reason),
            })
    }

    /// Adds a palette-indexed image: one byte a texel, each an index into
    /// `palette`. Palette alpha should be 0 or 255: indexed sprites are
    /// drawn as cut-outs (entries below half alpha are holes).
    pub fn add_indexed(
        &mut self,
        indices: &[u8],
        size: UVec2,
        cel_size: UVec2,
        palette: PaletteId,
    ) -> Result<ImageId, RenderError> {
        check_len(indices.len(), size, 1)?;
        let mode = 1 | (palette.0 << 8);
        let (id, at) = self
            .images
            // No interior: colour-table animation may make any entry a hole.
            .reserve(
                AtlasKind::Indexed,
                size,
                cel_size,
                Coverage::Cutout,
                [0; 4],
                mode,
            )
            .ok_or(atlas_full(size))?;
        self.upload(&self.index_atlas, at, size, indices, 1);
        self.kept.texels(id, AtlasKind::Indexed, at, size, indices);
        Ok(id)
    }

    /// Adds a palette of 256 colours.
    pub fn add_palette(&mut self, colors: &[Color; 256]) -> Result<PaletteId, RenderError> {
        if self.palette_count == MAX_PALETTES {
            return Err(RenderError::PalettesFull(MAX_PALETTES));
        }
        let id = PaletteId(self.palette_count);
        self.palette_count += 1;
        self.set_palette(id, colors);
        Ok(id)
    }

    /// Rewrites a palette: every indexed image using it changes colour on
    /// the next frame, and only these 1 KiB are uploaded. Unknown ids are
    /// ignored.
    pub fn set_palette(&mut self, id: PaletteId, colors: &[Color; 256]) {
        if id.0 >= self.palette_count {
            return;
        }
        let bytes: Vec<u8> = colors.iter().flat_map(|c| c.to_array()).collect();
        self.upload(
            &self.palettes,
            UVec2::new(0, id.0),
            UVec2::new(256, 1),
            &bytes,
            4,
        );
        self.frame.stats.bytes_uploaded += bytes.len() as u64;
        self.kept.palette(id.0, bytes);
    }

    pub(super) fn upload(
        &self,
        texture: &wgpu::Texture,
        at: UVec2,
        size: UVec2,
        data: &[u8],
        bpp: u32,
    ) {
        if size.x == 0 || size.y == 0 {
            return;
        }
        self.queue.write_texture(
            wgpu::TexelCopyTextureInfo {
                texture,
                mip_level: 0,
                origin: wgpu::Origin3d {
                    x: at.x,
                    y: at.y,
                    z: 0,
                },
                aspect: wgpu::TextureAspect::All,
            },
            data,
            wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(size.x * bpp),
                rows_per_image: Some(size.y),
            },
            wgpu::Extent3d {
                width: size.x,
                height: size.y,
                depth_or_array_layers: 1,
            },
        );
    }
}

fn check_len(len: usize, size: UVec2, bpp: usize) -> Result<(), RenderError> {
    let expected = size.x as usize * size.y as usize * bpp;
    if len == expected {
        Ok(())
    } else {
        Err(RenderError::BadImageData {
            width: size.x,
            height: size.y,
            expected,
            got: len,
        })
    }
}

fn atlas_full(size: UVec2) -> RenderError {
    RenderError::AtlasFull {
        width: size.x,
        height: size.y,
        atlas_size: ATLAS_SIZE,
    }
}
