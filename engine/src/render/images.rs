//! The images a renderer knows: where each lies in the atlas, its cel grid,
//! and whether it needs blending.
//!
//! All RGBA images share one atlas texture and all palette-indexed images
//! one R8 atlas, so sprites of any image batch together. Images are packed
//! in shelves with a one-texel gap, so no image bleeds into its neighbour.

use glam::UVec2;

use crate::primitive::ImageId;
use crate::render::interior::Interior;

/// Side of each atlas texture, in texels: the size every GPU supports.
pub const ATLAS_SIZE: u32 = 2048;
const GAP: u32 = 1;

/// How an image's texels cover what lies under them, which picks the
/// cheapest pipeline that draws it right: on software rasterizers a
/// `discard` or a blend costs as much as the texture fetch.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Coverage {
    /// Every texel has alpha 255: no discard, no blending.
    Opaque,
    /// Alpha is 0 or 255: transparent texels are discarded.
    Cutout,
    /// Some alpha is in between: blended.
    Translucent,
}

impl Coverage {
    /// The coverage of RGBA pixels.
    pub(crate) fn of_rgba(rgba: &[u8]) -> Coverage {
        let mut coverage = Coverage::Opaque;
        for p in rgba.chunks_exact(4) {
            match p[3] {
                255 => {}
                0 => coverage = Coverage::Cutout,
                _ => return Coverage::Translucent,
            }
        }
        coverage
    }
}

/// Where an image's texels are and how to draw them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Entry {
    uv_origin: [f32; 2],
    cel_uv: [f32; 2],
    columns: u32,
    cels: u32,
    pub(crate) coverage: Coverage,
    /// The opaque rectangle every cel shares (see `render/interior.rs`).
    pub(crate) interior: Interior,
    pub(crate) mode: u32,
    pub(crate) size: UVec2,
    pub(crate) cel_size: UVec2,
    /// Its top-left texel in its atlas.
    at: UVec2,
}

impl Entry {
    /// Texture origin and extent of cel `cel` (wrapping past the last).
    pub(crate) fn cel_uv(&self, cel: u32) -> ([f32; 2], [f32; 2]) {
        if cel == 0 || self.cels <= 1 {
            return (self.uv_origin, self.cel_uv);
        }
        let c = cel % self.cels;
        let (col, row) = (c % self.columns, c / self.columns);
        (
            [
                self.uv_origin[0] + col as f32 * self.cel_uv[0],
                self.uv_origin[1] + row as f32 * self.cel_uv[1],
            ],
            self.cel_uv,
        )
    }
}

/// Shelf packing into a square texture.
#[derive(Clone, Debug, Default)]
struct Shelves {
    x: u32,
    y: u32,
    height: u32,
}

impl Shelves {
    fn place(&mut self, size: UVec2) -> Option<UVec2> {
        if size.x > ATLAS_SIZE || size.y > ATLAS_SIZE {
            return None;
        }
        if self.x + size.x > ATLAS_SIZE {
            self.y += self.height + GAP;
            self.x = 0;
            self.height = 0;
        }
        if self.y + size.y > ATLAS_SIZE {
            return None;
        }
        let at = UVec2::new(self.x, self.y);
        self.x += size.x + GAP;
        self.height = self.height.max(size.y);
        Some(at)
    }
}

/// Which atlas an image lives in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum AtlasKind {
    Rgba,
    Indexed,
}

/// The registry of a renderer's images. Read by the frame encoder (`encode.rs`).
#[derive(Clone, Debug, Default)]
pub struct Images {
    entries: Vec<Entry>,
    rgba: Shelves,
    indexed: Shelves,
    font: ImageId,
    identity: crate::identity::Identity,
}

impl Images {
    pub(crate) fn entry(&self, id: ImageId) -> Option<&Entry> {
        self.entries.get(id.0 as usize)
    }

    /// Unique among live registries, so a frame built with one is not
    /// taken for one built with another.
    pub(crate) fn identity(&self) -> u64 {
        self.identity.get()
    }

    /// Number of registered images (the font included).
    pub fn len(&self) -> usize {
        self.entries.len()
    }

    /// True when no image is registered.
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    /// Size in texels of a registered image.
    pub fn size(&self, id: ImageId) -> Option<UVec2> {
        self.entry(id).map(|e| e.size)
    }

    /// Size in texels of one cel of a registered image.
    pub fn cel_size(&self, id: ImageId) -> Option<UVec2> {
        self.entry(id).map(|e| e.cel_size)
    }

    /// Where an RGBA image lies in the atlas, its size and cel size;
    /// `None` for unknown ids and palette-indexed images.
    pub(crate) fn rgba_place(&self, id: ImageId) -> Option<(UVec2, UVec2, UVec2)> {
        let e = self.entry(id).filter(|e| e.mode == 0)?;
        Some((e.at, e.size, e.cel_size))
    }

    /// Gives an image new texels' coverage. Frames encoded from the
    /// registry before are not reused (the pipeline a sprite needs may
    /// have changed).
    pub(crate) fn set_coverage(&mut self, id: ImageId, coverage: Coverage, interior: Interior) {
        if let Some(e) = self.entries.get_mut(id.0 as usize)
            && (e.coverage != coverage || e.interior != interior)
        {
            e.coverage = coverage;
            e.interior = interior;
            self.identity = crate::identity::Identity::default();
        }
    }

    pub(crate) fn font(&self) -> ImageId {
        self.font
    }

    pub(crate) fn set_font(&mut self, id: ImageId) {
        self.font = id;
    }

    /// Reserves atlas space for an image of `size` cut into cels of
    /// `cel_size`; returns its id and texel position, or `None` when the
    /// atlas is full.
    pub(crate) fn reserve(
        &mut self,
        atlas: AtlasKind,
        size: UVec2,
        cel_size: UVec2,
        coverage: Coverage,
        interior: Interior,
        mode: u32,
    ) -> Option<(ImageId, UVec2)> {
        let at = match atlas {
            AtlasKind::Rgba => self.rgba.place(size),
            AtlasKind::Indexed => self.indexed.place(size),
        }?;
        let cel_size = cel_size.clamp(UVec2::ONE, size.max(UVec2::ONE));
        let columns = (size.x / cel_size.x).max(1);
        let rows = (size.y / cel_size.y).max(1);
        let scale = 1.0 / ATLAS_SIZE as f32;
        self.entries.push(Entry {
            uv_origin: [at.x as f32 * scale, at.y as f32 * scale],
            cel_uv: [cel_size.x as f32 * scale, cel_size.y as f32 * scale],
            columns,
            cels: columns * rows,
            coverage,
            interior,
            mode,
            size,
            cel_size,
            at,
        });
        Some((ImageId(self.entries.len() as u32 - 1), at))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Images pack left to right, then on a new shelf, with a gap.
    #[test]
    fn shelf_packing() {
        let mut s = Shelves::default();
        assert_eq!(s.place(UVec2::new(1000, 10)), Some(UVec2::new(0, 0)));
        assert_eq!(s.place(UVec2::new(1000, 20)), Some(UVec2::new(1001, 0)));
        assert_eq!(s.place(UVec2::new(100, 5)), Some(UVec2::new(0, 21)));
        assert_eq!(s.place(UVec2::new(3000, 5)), None);
        assert_eq!(s.place(UVec2::new(10, 2040)), None);
    }

    /// Cels step across then down the sheet and wrap past the last.
    #[test]
    fn cel_coordinates() {
        let mut images = Images::default();
        let (id, at) = images
            .reserve(
                AtlasKind::Rgba,
                UVec2::new(64, 32),
                UVec2::new(16, 16),
                Coverage::Opaque,
                crate::render::interior::WHOLE,
                0,
            )
            .unwrap();
        assert_eq!(at, UVec2::ZERO);
        let e = images.entry(id).unwrap();
        let texel = |uv: [f32; 2]| [uv[0] * ATLAS_SIZE as f32, uv[1] * ATLAS_SIZE as f32];
        assert_eq!(texel(e.cel_uv(0).0), [0.0, 0.0]);
        assert_eq!(texel(e.cel_uv(5).0), [16.0, 16.0]);
        assert_eq!(texel(e.cel_uv(8).0), [0.0, 0.0]);
        assert_eq!(texel(e.cel_uv(3).1), [16.0, 16.0]);
    }

    /// Any in-between alpha makes an image translucent; only 0 and 255
    /// make it a cut-out.
    #[test]
    fn coverage_of_pixels() {
        assert_eq!(
            Coverage::of_rgba(&[1, 2, 3, 255, 4, 5, 6, 255]),
            Coverage::Opaque
        );
        assert_eq!(
            Coverage::of_rgba(&[1, 2, 3, 0, 4, 5, 6, 255]),
            Coverage::Cutout
        );
        assert_eq!(
            Coverage::of_rgba(&[1, 2, 3, 0, 4, 5, 6, 128]),
            Coverage::Translucent
        );
    }
}
