//! Tile maps: a grid of cels from one sheet, kept as segments of square
//! chunks so a world of a million tiles costs a frame what the screenful
//! in view costs (the renderer culls the chunks out of view), and an edit
//! rebuilds one chunk.
//!
//! ```
//! use zoetrope::glam::{UVec2, Vec2};
//! use zoetrope::tiles::TileMap;
//! use zoetrope::{DisplayFile, ImageId};
//!
//! let mut file = DisplayFile::new();
//! let sheet = ImageId(0); // a renderer's add_sheet gives the real one
//! let mut map = TileMap::new(&mut file, "ground", sheet, UVec2::new(1000, 1000), Vec2::splat(16.0))?;
//! map.fill(|cell| Some((cell.x + cell.y) % 4));
//! map.set(UVec2::new(3, 2), Some(9))?;
//! map.sync(&mut file)?;
//! assert_eq!(map.get(UVec2::new(3, 2)), Some(9));
//! // The tile under a world point (the map's segment may be moved).
//! assert_eq!(map.cell_at(&file, Vec2::new(3.5 * 16.0, 2.5 * 16.0)), Some(UVec2::new(3, 2)));
//! # Ok::<(), zoetrope::tiles::TileError>(())
//! ```
//!
//! Colour cycling and palette animation work on tiles as on any sprite:
//! make the sheet an indexed one (`Renderer::add_indexed`) and animate its
//! palette. The map's group segment moves, hides or tints the whole map.

use glam::{UVec2, Vec2};
use thiserror::Error;

use crate::primitive::{ImageId, Primitive, Sprite, SpriteParams, to_affine2};
use crate::segment::{DisplayFile, SegmentError, SegmentId};

/// Tiles a chunk side by default: 32x32 = 1,024 tiles a chunk segment.
pub const DEFAULT_CHUNK: u32 = 32;

/// The most tiles a map may hold (a 16,384 x 16,384 map): 1 GiB of cels
/// at four bytes a tile, refused before anything is allocated.
pub const MAX_TILES: u64 = 1 << 28;

/// What a tile map refuses.
#[derive(Debug, Error, PartialEq)]
#[non_exhaustive]
pub enum TileError {
    /// The map has no cells, more than [`MAX_TILES`], or a tile or chunk
    /// size that is not positive and finite.
    #[error("tile map \"{name}\": {why}")]
    Size {
        /// The map's name.
        name: String,
        /// What is wrong.
        why: String,
    },
    /// A cell outside the map.
    #[error("tile map \"{name}\": cell ({}, {}) is outside its {} x {} cells", cell.x, cell.y, size.x, size.y)]
    Outside {
        /// The map's name.
        name: String,
        /// The cell asked for.
        cell: UVec2,
        /// The map's size in cells.
        size: UVec2,
    },
    /// A display-file operation failed (a name in use, a segment open).
    #[error(transparent)]
    Segment(#[from] SegmentError),
}

/// A grid of tiles, each a cel of one sheet or empty, drawn as chunk
/// segments under one group segment (see the [module](self) docs).
#[derive(Clone, Debug)]
pub struct TileMap {
    name: String,
    sheet: ImageId,
    size: UVec2,
    tile: Vec2,
    chunk: u32,
    /// Each cell's cel, [`EMPTY`] for none, row by row.
    cells: Vec<u32>,
    group: SegmentId,
    /// The chunk segments, row by row.
    chunks: Vec<SegmentId>,
    /// Chunks edited since the last sync.
    dirty: Vec<bool>,
    any_dirty: bool,
}

const EMPTY: u32 = u32::MAX;

impl TileMap {
    /// A map of `size` empty cells, each `tile` world units, in chunks of
    /// [`DEFAULT_CHUNK`]: the group segment `name` (at the origin: move it
    /// to place the map) and under it one segment a chunk,
    /// `{name}/{column},{row}`. Nothing is drawn until cells are set and
    /// [`sync`](Self::sync)ed.
    pub fn new(
        file: &mut DisplayFile,
        name: &str,
        sheet: ImageId,
        size: UVec2,
        tile: Vec2,
    ) -> Result<TileMap, TileError> {
        TileMap::with_chunk(file, name, sheet, size, tile, DEFAULT_CHUNK)
    }

    /// [`new`](Self::new) with chunks of `chunk` x `chunk` tiles: larger
    /// chunks are fewer segments, smaller ones cull closer to the view and
    /// rebuild less on an edit.
    pub fn with_chunk(
        file: &mut DisplayFile,
        name: &str,
        sheet: ImageId,
        size: UVec2,
        tile: Vec2,
        chunk: u32,
    ) -> Result<TileMap, TileError> {
        let refuse = |why: String| TileError::Size {
            name: name.to_owned(),
            why,
        };
        let count = u64::from(size.x) * u64::from(size.y);
        if count == 0 || count > MAX_TILES {
            return Err(refuse(format!(
                "{} x {} cells: a map holds 1 to {MAX_TILES}",
                size.x, size.y
            )));
        }
        if !(tile.is_finite() && tile.x > 0.0 && tile.y > 0.0) {
            return Err(refuse(format!(
                "tile size {tile} is not positive and finite"
            )));
        }
        if chunk == 0 {
            return Err(refuse("chunks of 0 tiles".to_owned()));
        }
        let across = size.x.div_ceil(chunk);
        let down = size.y.div_ceil(chunk);
        let group = file.create(name)?;
        let mut chunks = Vec::with_capacity((across * down) as usize);
        let made = file.close().map_err(TileError::from).and_then(|()| {
            for row in 0..down {
                for column in 0..across {
                    let id = file.create(&format!("{name}/{column},{row}"))?;
                    chunks.push(id);
                    file.close()?;
                    file.set_parent(id, Some(group))?;
                }
            }
            Ok(())
        });
        if let Err(e) = made {
            for &id in &chunks {
                let _ = file.delete(id);
            }
            let _ = file.delete(group);
            return Err(e);
        }
        Ok(TileMap {
            name: name.to_owned(),
            sheet,
            size,
            tile,
            chunk,
            cells: vec![EMPTY; count as usize],
            group,
            dirty: vec![false; chunks.len()],
            chunks,
            any_dirty: false,
        })
    }

    /// The map's size in cells.
    pub fn size(&self) -> UVec2 {
        self.size
    }

    /// A tile's size in world units.
    pub fn tile_size(&self) -> Vec2 {
        self.tile
    }

    /// The group segment: move, hide or tint the map through it.
    pub fn group(&self) -> SegmentId {
        self.group
    }

    /// The chunk segments, row by row.
    pub fn chunks(&self) -> &[SegmentId] {
        &self.chunks
    }

    /// The cel at `cell` (`None`: empty, or outside the map).
    pub fn get(&self, cell: UVec2) -> Option<u32> {
        let i = self.index(cell)?;
        let cel = self.cells[i];
        (cel != EMPTY).then_some(cel)
    }

    /// Sets the cel at `cell` (`None` empties it); drawn from the next
    /// [`sync`](Self::sync).
    pub fn set(&mut self, cell: UVec2, cel: Option<u32>) -> Result<(), TileError> {
        let i = self.index(cell).ok_or_else(|| TileError::Outside {
            name: self.name.clone(),
            cell,
            size: self.size,
        })?;
        let cel = cel.unwrap_or(EMPTY);
        if self.cells[i] != cel {
            self.cells[i] = cel;
            let chunk = self.chunk_of(cell);
            self.dirty[chunk] = true;
            self.any_dirty = true;
        }
        Ok(())
    }

    /// Sets every cell to what `cel` says for it (a level generator, a
    /// loaded map); drawn from the next [`sync`](Self::sync).
    pub fn fill(&mut self, mut cel: impl FnMut(UVec2) -> Option<u32>) {
        for y in 0..self.size.y {
            for x in 0..self.size.x {
                let i = (y * self.size.x + x) as usize;
                self.cells[i] = cel(UVec2::new(x, y)).unwrap_or(EMPTY);
            }
        }
        self.dirty.fill(true);
        self.any_dirty = true;
    }

    /// Rebuilds the chunk segments edited since the last sync (each by
    /// double buffering, keeping its handle): call it once a tick after
    /// the edits. Does nothing when none was.
    pub fn sync(&mut self, file: &mut DisplayFile) -> Result<(), TileError> {
        if !self.any_dirty {
            return Ok(());
        }
        for chunk in 0..self.chunks.len() {
            if !self.dirty[chunk] {
                continue;
            }
            let sprites: Vec<Primitive> = self.chunk_tiles(chunk).collect();
            file.replace_with(self.chunks[chunk], sprites)?;
            self.dirty[chunk] = false;
        }
        self.any_dirty = false;
        Ok(())
    }

    /// The cell under the world point `p`, through the group segment's
    /// world transform (`None`: off the map, or the map's segment gone).
    pub fn cell_at(&self, file: &DisplayFile, p: Vec2) -> Option<UVec2> {
        let to_map = to_affine2(&file.world_transform(self.group)?).inverse();
        let at = to_map.transform_point2(p) / self.tile;
        if !at.is_finite() || at.x < 0.0 || at.y < 0.0 {
            return None;
        }
        let cell = at.floor().as_uvec2();
        self.index(cell).map(|_| cell)
    }

    fn index(&self, cell: UVec2) -> Option<usize> {
        (cell.x < self.size.x && cell.y < self.size.y)
            .then(|| (cell.y as usize) * (self.size.x as usize) + cell.x as usize)
    }

    fn chunk_of(&self, cell: UVec2) -> usize {
        let across = self.size.x.div_ceil(self.chunk);
        ((cell.y / self.chunk) * across + cell.x / self.chunk) as usize
    }

    /// The sprites of one chunk's set cells, row by row.
    fn chunk_tiles(&self, chunk: usize) -> impl Iterator<Item = Primitive> + '_ {
        let across = self.size.x.div_ceil(self.chunk);
        let (cx, cy) = (chunk as u32 % across, chunk as u32 / across);
        let (x0, y0) = (cx * self.chunk, cy * self.chunk);
        let (x1, y1) = (
            (x0 + self.chunk).min(self.size.x),
            (y0 + self.chunk).min(self.size.y),
        );
        (y0..y1).flat_map(move |y| {
            (x0..x1).filter_map(move |x| {
                let cel = self.cells[(y * self.size.x + x) as usize];
                (cel != EMPTY).then(|| {
                    Primitive::Sprite(Sprite::ex(
                        self.sheet,
                        SpriteParams {
                            pos: Vec2::new(x as f32, y as f32) * self.tile,
                            size: self.tile,
                            cel,
                            ..SpriteParams::default()
                        },
                    ))
                })
            })
        })
    }
}
