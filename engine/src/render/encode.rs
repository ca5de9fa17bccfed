//! Turning the display file into GPU instance and vertex data.
//!
//! This half of the renderer touches no GPU, so it is tested and
//! benchmarked on its own. Primitives are visited in drawing order;
//! consecutive primitives that share a pipeline become one batch (one
//! instanced draw), so a scene of 10,000 sprites from the atlas is a single
//! draw call.

use std::ops::Range;

use bytemuck::{Pod, Zeroable};
use glam::{Affine2, UVec2, Vec2};

use crate::primitive::{Color, LineStyle, Primitive, Rect, Sprite, to_affine2};
use crate::render::Viewport;
use crate::render::font;
use crate::render::images::{Coverage, Images};
use crate::render::interior;
use crate::render::occlusion::{OcclusionMask, PixelRect};
use crate::render::retain::{Encoded, Retained, widen};
use crate::render::tessellate::Tessellator;
use crate::segment::{DisplayFile, SegmentView};

/// Outline colour of highlighted segments.
pub const HIGHLIGHT: Color = Color::rgb(255, 220, 0);
/// Outline width of highlighted segments, in world units.
pub const HIGHLIGHT_WIDTH: f32 = 2.0;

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
    pub mesh: crate::primitive::MeshId,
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
    pub light: crate::model::Light,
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
    /// Index range into [`Frame::sprites`] or [`Frame::shapes`].
    pub range: Range<u32>,
    /// Drawn in the [screen layer](crate::Attributes::screen), through
    /// the layer's matrix instead of the camera's.
    pub screen: bool,
}

/// What one frame drew, for overlays and tests.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct FrameStats {
    /// Visible segments drawn.
    pub segments: u32,
    /// Primitives drawn.
    pub primitives: u32,
    /// Primitives skipped: sprites whose image is not registered, and
    /// meshes drawn without a 3D camera (see `Renderer::camera_3d`).
    pub skipped: u32,
    /// Draw calls issued.
    pub draw_calls: u32,
    /// Instances drawn: sprites, and meshes of the 3D pass.
    pub instances: u32,
    /// Sprites not drawn because nearer opaque sprites hide them entirely
    /// (see [`Frame::cull_hidden`]).
    pub culled: u32,
    /// What looking for them cost the CPU this frame: zero when the
    /// renderer skipped it (no opaque sprite, or culling has found nothing
    /// for a while).
    pub cull_time: std::time::Duration,
    /// Shape vertices drawn.
    pub vertices: u32,
    /// Bytes written to GPU buffers and textures this frame.
    pub bytes_uploaded: u64,
}

/// The GPU-ready contents of one frame. Reused from frame to frame, so a
/// steady scene allocates nothing, and retained: a segment unchanged
/// since the last frame is not encoded again, and what it encoded to is
/// not uploaded again (see `render/retain.rs`; occlusion culling, which
/// rewrites the whole instance list, turns this off for the frame after).
#[derive(Clone, Debug, Default)]
pub struct Frame {
    /// Sprite instances in drawing order.
    pub sprites: Vec<SpriteInstance>,
    /// Shape vertices in drawing order, three per triangle.
    pub shapes: Vec<ShapeVertex>,
    /// Draw calls in order.
    pub batches: Vec<Batch>,
    /// The draws of the segments that [cast 2D
    /// shadows](crate::Attributes::casts_shadow), ranges into the same
    /// instances and vertices: what the shadow pass's occluder mask draws.
    pub shadow_batches: Vec<Batch>,
    /// Meshes to draw, in drawing order (the 3D pass sorts them).
    pub meshes: Vec<MeshDraw>,
    /// Lights, in drawing order.
    pub lights: Vec<LightDraw>,
    /// The last encoding's meshes and lights (see `encode_at`).
    last_meshes: Vec<MeshDraw>,
    last_lights: Vec<LightDraw>,
    /// Counts for this frame.
    pub stats: FrameStats,
    /// The instances written since the renderer last uploaded them (the
    /// rest are as they were): what it uploads next. `None` when none
    /// were. May reach past the end when the frame has since shrunk.
    pub changed_sprites: Option<Range<u32>>,
    /// The vertices written since the last upload, likewise.
    pub changed_shapes: Option<Range<u32>>,
    retained: Retained,
    scratch: Vec<Vec2>,
    holes: Vec<Vec<Vec2>>,
    tessellator: Tessellator,
    occlusion: OcclusionMask,
    keep: Vec<bool>,
    /// Whether a sprite is drawn by a shadow batch, while culling.
    casting: Vec<bool>,
    /// Where culling moved each sprite, while it compacts them.
    moved_to: Vec<u32>,
    spare_batches: Vec<Batch>,
    /// Whether the segment being encoded is in the screen layer.
    screen: bool,
}

impl Frame {
    /// Rebuilds the frame from the visible segments of `file`.
    pub fn encode(&mut self, file: &DisplayFile, images: &Images) {
        self.encode_at(file, images, 1.0);
    }

    /// Rebuilds the frame from the visible segments of `file`, with
    /// interpolated segments `alpha` of the way through the tick (see
    /// [`DisplayFile::visible_at`]).
    pub fn encode_at(&mut self, file: &DisplayFile, images: &Images, alpha: f32) {
        let source = Some((file.identity(), images.identity(), images.len()));
        let mut segments = std::mem::take(&mut self.retained.segments);
        // While nothing before has changed size, segments keep their
        // places; after the first that does, the rest are encoded anew.
        let mut aligned = self.retained.source == source;
        if !aligned {
            self.sprites.clear();
            self.shapes.clear();
            segments.clear();
        }
        self.retained.source = source;
        self.stats = FrameStats::default();
        let (mut s_at, mut v_at) = (0u32, 0u32);
        let mut i = 0;
        // Last frame's meshes and lights: a segment kept copies its own
        // from there rather than reading its primitives again (scattered
        // in memory: most of a still 3D frame's encoding was that).
        std::mem::swap(&mut self.meshes, &mut self.last_meshes);
        std::mem::swap(&mut self.lights, &mut self.last_lights);
        self.meshes.clear();
        self.lights.clear();
        // The frame's draws, gathered as each segment is settled (a pass
        // over the entries afterwards would walk them all again);
        // `self.batches` is each segment's scratch meanwhile.
        let mut batches = std::mem::take(&mut self.spare_batches);
        self.shadow_batches.clear();
        for seg in file.visible_at(alpha) {
            let before = segments.get(i).filter(|_| aligned);
            let kept = before.filter(|e| e.matches(&seg));
            let (m_at, l_at) = (self.meshes.len() as u32, self.lights.len() as u32);
            let range = |r: &Range<u32>| r.start as usize..r.end as usize;
            let copied = kept.is_some_and(|e| {
                let last = (
                    self.last_meshes.get(range(&e.meshes)),
                    self.last_lights.get(range(&e.lights)),
                );
                // (Always there, unless the lists were edited from outside.)
                let (Some(m), Some(l)) = last else {
                    return false;
                };
                self.meshes.extend_from_slice(m);
                self.lights.extend_from_slice(l);
                true
            });
            if !copied {
                self.collect_3d(&seg);
            }
            if kept.is_none() {
                let sizes = before.map(|e| (e.sprites.len(), e.shapes.len()));
                let entry = self.encode_segment(&seg, images, s_at, v_at, sizes);
                if sizes != Some((entry.sprites.len(), entry.shapes.len())) {
                    // Everything after moved: it is encoded anew.
                    aligned = false;
                    segments.truncate(i);
                }
                match segments.get_mut(i) {
                    Some(e) => *e = entry,
                    None => segments.push(entry),
                }
            }
            let e = &mut segments[i];
            e.meshes = m_at..self.meshes.len() as u32;
            e.lights = l_at..self.lights.len() as u32;
            for b in &e.batches {
                extend(&mut batches, b.kind, b.screen, b.range.clone());
                if e.casts_shadow {
                    extend(&mut self.shadow_batches, b.kind, b.screen, b.range.clone());
                }
            }
            s_at = e.sprites.end;
            v_at = e.shapes.end;
            self.stats.primitives += e.primitives;
            self.stats.skipped += e.skipped;
            i += 1;
        }
        self.stats.segments = i as u32;
        // Segments gone from the end leave nothing to draw.
        segments.truncate(i);
        self.sprites.truncate(s_at as usize);
        self.shapes.truncate(v_at as usize);
        self.spare_batches = std::mem::replace(&mut self.batches, batches);
        self.spare_batches.clear();
        self.retained.segments = segments;
        self.count();
    }

    /// Encodes `seg` to start at instance `s_at` and vertex `v_at`: in
    /// place of the segment that was there, of `before` instances and
    /// vertices, when it encodes to as many; else in place of everything
    /// from there on.
    fn encode_segment(
        &mut self,
        seg: &SegmentView<'_>,
        images: &Images,
        s_at: u32,
        v_at: u32,
        before: Option<(usize, usize)>,
    ) -> Encoded {
        // Encoded past the end first, then moved into place.
        let (s_end, v_end) = (self.sprites.len() as u32, self.shapes.len() as u32);
        let counts = (self.stats.primitives, self.stats.skipped);
        self.batches.clear();
        self.screen = seg.screen;
        let t = to_affine2(&seg.transform);
        for prim in seg.primitives {
            self.primitive(prim, &t, seg.tint, images);
        }
        if seg.highlighted {
            self.highlight(seg.primitives, &t);
        }
        let (primitives, skipped) = (
            self.stats.primitives - counts.0,
            self.stats.skipped - counts.1,
        );
        self.stats.primitives = counts.0;
        self.stats.skipped = counts.1;
        let (sn, vn) = (
            self.sprites.len() as u32 - s_end,
            self.shapes.len() as u32 - v_end,
        );
        if before == Some((sn as usize, vn as usize)) {
            self.sprites.copy_within(s_end as usize.., s_at as usize);
            self.shapes.copy_within(v_end as usize.., v_at as usize);
            self.sprites.truncate(s_end as usize);
            self.shapes.truncate(v_end as usize);
        } else {
            // Whatever was from here on is replaced (nothing, when it was
            // replaced already: then the end is where this starts).
            self.sprites.drain(s_at as usize..s_end as usize);
            self.shapes.drain(v_at as usize..v_end as usize);
        }
        widen(&mut self.changed_sprites, s_at..s_at + sn);
        widen(&mut self.changed_shapes, v_at..v_at + vn);
        let batches = self
            .batches
            .iter()
            .map(|b| {
                let (from, to) = if b.kind.is_sprites() {
                    (s_end, s_at)
                } else {
                    (v_end, v_at)
                };
                Batch {
                    kind: b.kind,
                    range: b.range.start - from + to..b.range.end - from + to,
                    screen: b.screen,
                }
            })
            .collect();
        Encoded {
            id: seg.id,
            revision: seg.revision,
            transform: seg.transform,
            tint: seg.tint,
            casts_shadow: seg.casts_shadow && !seg.screen,
            sprites: s_at..s_at + sn,
            shapes: v_at..v_at + vn,
            // Set by the caller, which gathers them.
            meshes: 0..0,
            lights: 0..0,
            batches,
            primitives,
            skipped,
        }
    }

    /// Gathers the meshes and lights of `seg`: every frame, retained or
    /// not, since the 3D pass sorts them afresh.
    fn collect_3d(&mut self, seg: &SegmentView<'_>) {
        for prim in seg.primitives {
            match prim {
                Primitive::Mesh {
                    mesh,
                    transform,
                    tint,
                } => self.meshes.push(MeshDraw {
                    mesh: *mesh,
                    world: seg.transform * *transform,
                    tint: tint.modulate(seg.tint),
                    highlighted: seg.highlighted,
                }),
                Primitive::Light(light) => self.lights.push(LightDraw {
                    light: *light,
                    world: seg.transform,
                }),
                _ => {}
            }
        }
    }

    /// A fingerprint of what the shadow pass's occluder mask draws: the
    /// casting segments' instances, vertices and draws as encoded (not
    /// their revisions: a segment rebuilt each tick the same, an idle
    /// actor, draws the same mask). Equal from one frame to the next, the
    /// mask (and the distance field made from it) would come out the same.
    #[cfg(feature = "shadows")]
    pub(crate) fn shadow_key(&self) -> u64 {
        use std::hash::{Hash, Hasher};
        let mut h = std::collections::hash_map::DefaultHasher::new();
        // What the batches draw, not where: culling moves the instances
        // after the segments were encoded, and where they lie in the
        // lists does not change the mask.
        for b in &self.shadow_batches {
            let range = b.range.start as usize..b.range.end as usize;
            let bytes: &[u8] = if b.kind.is_sprites() {
                self.sprites.get(range).map_or(&[], bytemuck::cast_slice)
            } else {
                self.shapes.get(range).map_or(&[], bytemuck::cast_slice)
            };
            (b.kind as u8, bytes).hash(&mut h);
        }
        h.finish()
    }

    /// Whether any world sprite has an opaque interior: only those hide
    /// others.
    pub fn has_occluders(&self) -> bool {
        self.batches
            .iter()
            .filter(|b| b.kind.is_sprites() && !b.screen)
            .any(|b| {
                b.kind == BatchKind::SpritesOpaque
                    || self.sprites[b.range.start as usize..b.range.end as usize]
                        .iter()
                        .any(|s| !interior::is_empty(s.interior))
            })
    }

    /// The draw-call, instance and vertex counts of what is now in the
    /// frame.
    fn count(&mut self) {
        self.stats.draw_calls = self.batches.len() as u32;
        self.stats.instances = self.sprites.len() as u32;
        self.stats.vertices = self.shapes.len() as u32;
    }

    /// Drops the sprites that nearer opaque sprites hide entirely, for a
    /// `target`-sized surface where `to_pixels` maps world to pixels and
    /// only `viewport` is drawn; the picture does not change. Sprites are
    /// visited nearest first; an axis-aligned one marks the pixels its
    /// opaque interior covers (all of them for an opaque image), and a
    /// sprite all of whose pixels are marked is dropped.
    /// Batches left empty go, and neighbours that meet merge. Returns the
    /// number dropped.
    pub fn cull_hidden(&mut self, to_pixels: &Affine2, target: UVec2, viewport: Viewport) -> u32 {
        let mut mask = std::mem::take(&mut self.occlusion);
        let mut keep = std::mem::take(&mut self.keep);
        mask.reset(target);
        let clip = PixelRect::touched(
            viewport.origin,
            viewport.origin + viewport.size,
            mask.bounds(),
        );
        keep.clear();
        keep.resize(self.sprites.len(), true);
        // Occluders stay, hidden or not: the shadow mask draws them (a
        // shadow falls from behind a wall too), from ranges remapped
        // below.
        let mut casting = std::mem::take(&mut self.casting);
        casting.clear();
        casting.resize(self.sprites.len(), false);
        for b in self.shadow_batches.iter().filter(|b| b.kind.is_sprites()) {
            if let Some(c) = casting.get_mut(b.range.start as usize..b.range.end as usize) {
                c.fill(true);
            }
        }
        let m = to_pixels.matrix2;
        let mut culled = 0;
        // The screen layer is drawn through another matrix and over
        // everything: its sprites are neither hidden nor hiding here.
        for b in self
            .batches
            .iter()
            .rev()
            .filter(|b| b.kind.is_sprites() && !b.screen)
        {
            for i in b.range.clone().rev() {
                let s = &self.sprites[i as usize];
                let o = to_pixels.transform_point2(Vec2::from(s.origin));
                let (ex, ey) = (m * Vec2::from(s.axis_x), m * Vec2::from(s.axis_y));
                let (lo, hi) = span(o, ex, ey, [0.0, 0.0, 1.0, 1.0]);
                if !casting[i as usize] && mask.covered(PixelRect::touched(lo, hi, clip)) {
                    keep[i as usize] = false;
                    culled += 1;
                } else if !interior::is_empty(s.interior) && axis_aligned(ex, ey) {
                    let (lo, hi) = span(o, ex, ey, s.interior.map(|f| f as f32 / 255.0));
                    mask.cover(PixelRect::inside(lo, hi, clip));
                }
            }
        }
        if culled > 0 {
            let old = std::mem::replace(&mut self.batches, std::mem::take(&mut self.spare_batches));
            let mut moved_to = std::mem::take(&mut self.moved_to);
            moved_to.clear();
            moved_to.resize(self.sprites.len(), u32::MAX);
            let mut write = 0;
            for b in &old {
                if !b.kind.is_sprites() {
                    self.extend_batch(b.kind, b.screen, b.range.clone());
                    continue;
                }
                let start = write;
                for i in b.range.clone() {
                    if keep[i as usize] {
                        moved_to[i as usize] = write;
                        self.sprites[write as usize] = self.sprites[i as usize];
                        write += 1;
                    }
                }
                self.extend_batch(b.kind, b.screen, start..write);
            }
            self.sprites.truncate(write as usize);
            // Nothing of a shadow batch was dropped and the order kept,
            // so each moves whole.
            for b in self
                .shadow_batches
                .iter_mut()
                .filter(|b| b.kind.is_sprites())
            {
                let start = moved_to
                    .get(b.range.start as usize)
                    .copied()
                    .unwrap_or(u32::MAX);
                b.range = if start == u32::MAX {
                    0..0
                } else {
                    start..start + b.range.len() as u32
                };
            }
            self.shadow_batches.retain(|b| !b.range.is_empty());
            self.moved_to = moved_to;
            self.spare_batches = old;
            self.spare_batches.clear();
            // The instances moved: all of them go up, and the next frame
            // starts from scratch.
            self.retained.source = None;
            self.changed_sprites = (write > 0).then_some(0..write);
        }
        self.occlusion = mask;
        self.keep = keep;
        self.casting = casting;
        self.stats.culled = culled;
        self.count();
        culled
    }

    /// Appends one primitive, its colours multiplied by the segment's
    /// `tint`.
    fn primitive(&mut self, prim: &Primitive, t: &Affine2, tint: Color, images: &Images) {
        match prim {
            Primitive::Sprite(s) => {
                let tinted = Sprite {
                    tint: s.tint.modulate(tint),
                    ..*s
                };
                if self.sprite(&tinted, t, images) {
                    self.stats.primitives += 1;
                } else {
                    self.stats.skipped += 1;
                }
            }
            Primitive::Polygon {
                points,
                holes,
                color,
            } => {
                self.stats.primitives += 1;
                self.polygon(points, holes, t, color.modulate(tint));
            }
            Primitive::Polyline {
                points,
                width,
                color,
                style,
            } => {
                self.stats.primitives += 1;
                let scale = t.matrix2.determinant().abs().sqrt();
                self.scratch.clear();
                self.scratch
                    .extend(points.iter().map(|p| t.transform_point2(*p)));
                let pts = std::mem::take(&mut self.scratch);
                self.polyline(&pts, width * scale, color.modulate(tint), *style, false);
                self.scratch = pts;
            }
            Primitive::Text(text) => {
                self.stats.primitives += 1;
                let w = *t * text.transform;
                for (cel, cell) in font::layout(&text.string) {
                    let glyph = Sprite {
                        image: images.font(),
                        cel,
                        transform: Affine2::from_translation(cell),
                        tint: text.color.modulate(tint),
                    };
                    self.sprite(&glyph, &w, images);
                }
            }
            // Drawn by the 3D pass from `meshes`; lights draw nothing.
            Primitive::Mesh { .. } => self.stats.primitives += 1,
            Primitive::Light(_) => {}
        }
    }

    /// Appends one sprite instance; false when its image is unknown.
    fn sprite(&mut self, s: &Sprite, t: &Affine2, images: &Images) -> bool {
        let Some(img) = images.entry(s.image) else {
            return false;
        };
        let w = *t * s.transform;
        let (uv_min, uv_size) = img.cel_uv(s.cel);
        let kind = if img.coverage == Coverage::Translucent || s.tint.a < 255 {
            // Apart, so the RGBA blend pays no palette branch per fragment.
            if img.mode != 0 {
                BatchKind::SpritesIndexedBlended
            } else {
                BatchKind::SpritesBlended
            }
        } else if img.mode != 0 {
            BatchKind::SpritesIndexed
        } else if img.coverage == Coverage::Opaque {
            BatchKind::SpritesOpaque
        } else {
            BatchKind::SpritesCutout
        };
        let start = self.sprites.len() as u32;
        self.sprites.push(SpriteInstance {
            axis_x: w.matrix2.x_axis.to_array(),
            axis_y: w.matrix2.y_axis.to_array(),
            origin: w.translation.to_array(),
            uv_min,
            uv_size,
            tint: s.tint.to_array(),
            mode: img.mode,
            interior: if s.tint.a == 255 {
                img.interior
            } else {
                [0; 4]
            },
        });
        self.extend_batch(kind, self.screen, start..start + 1);
        true
    }

    /// A polygon and its holes, in world space, filled by the even-odd
    /// rule.
    fn polygon(&mut self, points: &[Vec2], holes: &[Vec<Vec2>], t: &Affine2, color: Color) {
        let world = |ring: &[Vec2], out: &mut Vec<Vec2>| {
            out.clear();
            out.extend(ring.iter().map(|p| t.transform_point2(*p)));
        };
        world(points, &mut self.scratch);
        self.holes.resize_with(holes.len(), Vec::new);
        for (ring, out) in holes.iter().zip(&mut self.holes) {
            world(ring, out);
        }
        let rings =
            std::iter::once(self.scratch.as_slice()).chain(self.holes.iter().map(Vec::as_slice));
        let count = self.tessellator.fill(rings).len();
        self.push_shape(count, color);
    }

    /// A world-space polyline `width` wide; `closed` joins its ends.
    fn polyline(
        &mut self,
        points: &[Vec2],
        width: f32,
        color: Color,
        style: LineStyle,
        closed: bool,
    ) {
        let count = self.tessellator.stroke(points, width, style, closed).len();
        self.push_shape(count, color);
    }

    /// Appends the tessellator's last `count` triangle corners as one
    /// shape of `color`.
    fn push_shape(&mut self, count: usize, color: Color) {
        let start = self.shapes.len() as u32;
        let c = color.to_array();
        let corners = self.tessellator.last(count);
        self.shapes.extend(corners.iter().map(|p| ShapeVertex {
            pos: p.to_array(),
            color: c,
        }));
        self.extend_batch(
            shape_kind(color),
            self.screen,
            start..self.shapes.len() as u32,
        );
    }

    /// An outline around a highlighted segment's world bounds.
    fn highlight(&mut self, prims: &[Primitive], t: &Affine2) {
        let Some(r) = prims
            .iter()
            .filter_map(|p| p.bounds())
            .map(|b| b.transformed(t))
            .reduce(Rect::union)
        else {
            return;
        };
        let r = r.grow(HIGHLIGHT_WIDTH);
        let outline = [
            r.min,
            Vec2::new(r.max.x, r.min.y),
            r.max,
            Vec2::new(r.min.x, r.max.y),
        ];
        self.polyline(
            &outline,
            HIGHLIGHT_WIDTH,
            HIGHLIGHT,
            LineStyle::default(),
            true,
        );
    }

    /// Appends `range` to the last batch when it continues it with the same
    /// pipeline, else starts a new batch.
    fn extend_batch(&mut self, kind: BatchKind, screen: bool, range: Range<u32>) {
        extend(&mut self.batches, kind, screen, range);
    }
}

/// Appends a draw of `range` to `batches`, into the last one when it
/// continues it.
fn extend(batches: &mut Vec<Batch>, kind: BatchKind, screen: bool, range: Range<u32>) {
    if range.is_empty() {
        return;
    }
    match batches.last_mut() {
        Some(b) if b.kind == kind && b.screen == screen && b.range.end == range.start => {
            b.range.end = range.end
        }
        _ => batches.push(Batch {
            kind,
            range,
            screen,
        }),
    }
}

/// The pixel-space bounds of the part `[u0, v0, u1, v1]` of the unit
/// square of a quad at `o` with edges `ex` and `ey` (either may point
/// either way: flips, quarter turns).
fn span(o: Vec2, ex: Vec2, ey: Vec2, part: [f32; 4]) -> (Vec2, Vec2) {
    let [u0, v0, u1, v1] = part;
    let (a, b) = (ex * u0, ex * u1);
    let (c, d) = (ey * v0, ey * v1);
    (o + a.min(b) + c.min(d), o + a.max(b) + c.max(d))
}

/// True when a quad with these pixel-space edges has its sides on the
/// pixel grid's axes (any zoom and pan, flips, quarter turns; no tilt).
fn axis_aligned(ex: Vec2, ey: Vec2) -> bool {
    (ex.y == 0.0 && ey.x == 0.0) || (ex.x == 0.0 && ey.y == 0.0)
}

fn shape_kind(color: Color) -> BatchKind {
    if color.a < 255 {
        BatchKind::ShapesBlended
    } else {
        BatchKind::ShapesOpaque
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::primitive::ImageId;
    use crate::render::Camera2d;
    use crate::render::images::AtlasKind;

    const SIZE: UVec2 = UVec2::new(200, 100);

    /// An opaque and a translucent 8x8 image.
    fn images() -> (Images, ImageId, ImageId) {
        let (images, opaque, glass, _) = images_and_disc();
        (images, opaque, glass)
    }

    /// Those and a translucent "disc" opaque in its middle: texels 2..6
    /// across, 1..7 down.
    fn images_and_disc() -> (Images, ImageId, ImageId, ImageId) {
        let mut images = Images::default();
        let mut add = |coverage, interior| {
            images
                .reserve(
                    AtlasKind::Rgba,
                    UVec2::splat(8),
                    UVec2::splat(8),
                    coverage,
                    interior,
                    0,
                )
                .unwrap()
                .0
        };
        let opaque = add(Coverage::Opaque, interior::WHOLE);
        let glass = add(Coverage::Translucent, [0; 4]);
        let disc = add(Coverage::Translucent, [64, 32, 191, 223]);
        (images, opaque, glass, disc)
    }

    /// Sprites (image, x, y, w, h) back to front, one segment; encoded and
    /// culled under `camera` on a `SIZE` target.
    fn cull(
        images: &Images,
        camera: &Camera2d,
        sprites: &[(ImageId, f32, f32, f32, f32)],
    ) -> Frame {
        let mut file = DisplayFile::new();
        file.create("s").unwrap();
        file.extend(sprites.iter().map(|&(image, x, y, w, h)| {
            Primitive::Sprite(Sprite::new(image, Vec2::new(x, y), Vec2::new(w, h)))
        }))
        .unwrap();
        file.close().unwrap();
        let mut frame = Frame::default();
        frame.encode(&file, images);
        frame.cull_hidden(&camera.pixels_from_world(SIZE), SIZE, camera.viewport(SIZE));
        frame
    }

    fn camera() -> Camera2d {
        Camera2d::new(SIZE.x as f32, SIZE.y as f32)
    }

    /// A hidden translucent sprite goes, and the opaque batches either
    /// side of it meet and merge into one draw.
    #[test]
    fn hidden_sprites_go_and_batches_merge() {
        let (images, opaque, glass) = images();
        let f = cull(
            &images,
            &camera(),
            &[
                (opaque, 0.0, 0.0, 10.0, 10.0),
                (glass, 50.0, 50.0, 10.0, 10.0),
                (opaque, 100.0, 0.0, 10.0, 10.0),
                (opaque, 45.0, 45.0, 20.0, 20.0),
            ],
        );
        assert_eq!(f.stats.culled, 1);
        assert_eq!(f.sprites.len(), 3);
        assert_eq!(
            f.batches,
            [Batch {
                kind: BatchKind::SpritesOpaque,
                range: 0..3,
                screen: false,
            }]
        );
        assert_eq!((f.stats.draw_calls, f.stats.instances), (1, 3));
        assert_eq!(f.sprites[1].origin, [100.0, 0.0], "order kept");
    }

    /// Two opaque halves hide what is behind both; neither alone does.
    #[test]
    fn a_union_of_occluders_hides() {
        let (images, opaque, _) = images();
        let back = (opaque, 2.0, 2.0, 16.0, 16.0);
        let left = (opaque, 0.0, 0.0, 10.0, 20.0);
        let right = (opaque, 10.0, 0.0, 10.0, 20.0);
        assert_eq!(
            cull(&images, &camera(), &[back, left, right]).stats.culled,
            1
        );
        assert_eq!(cull(&images, &camera(), &[back, left]).stats.culled, 0);
    }

    /// A sprite showing one column of pixels, or behind glass, stays.
    #[test]
    fn partly_visible_and_behind_glass_stay() {
        let (images, opaque, glass) = images();
        let back = (opaque, 0.0, 0.0, 20.0, 20.0);
        let c = camera();
        assert_eq!(
            cull(&images, &c, &[back, (opaque, 1.0, 0.0, 20.0, 20.0)])
                .stats
                .culled,
            0
        );
        assert_eq!(
            cull(&images, &c, &[back, (glass, 0.0, 0.0, 20.0, 20.0)])
                .stats
                .culled,
            0
        );
        assert_eq!(
            cull(&images, &c, &[back, (opaque, -1.0, -1.0, 22.0, 22.0)])
                .stats
                .culled,
            1
        );
    }

    /// Off the pixel grid the test is exact: an occluder ending at 10.3
    /// covers pixel 9 (centre 9.5) but not pixel 10 (centre 10.5), so a
    /// sprite ending at 10.6 still shows there; one ending at 10.4 does not
    /// reach pixel 10's centre and is hidden.
    #[test]
    fn fractional_edges_are_exact() {
        let (images, opaque, _) = images();
        let c = camera();
        let front = (opaque, 0.0, 0.0, 10.3, 10.0);
        assert_eq!(
            cull(&images, &c, &[(opaque, 0.0, 0.0, 10.6, 10.0), front])
                .stats
                .culled,
            0
        );
        let mut zoomed = c;
        zoomed.zoom = 2.0;
        zoomed.center = Vec2::new(50.0, 25.0);
        // Zoomed ×2 from the origin: 5.15 world units are 10.3 pixels.
        let front = (opaque, 0.0, 0.0, 5.15, 5.0);
        let back = (opaque, 0.0, 0.0, 5.3, 5.0);
        assert_eq!(cull(&images, &zoomed, &[back, front]).stats.culled, 0);
        let back = (opaque, 0.0, 0.0, 5.0, 5.0);
        assert_eq!(cull(&images, &zoomed, &[back, front]).stats.culled, 1);
    }

    /// Under a tilted camera nothing occludes, but what lies wholly off
    /// the target is still dropped.
    #[test]
    fn tilt_occludes_nothing_and_offscreen_goes() {
        let (images, opaque, _) = images();
        let mut c = camera();
        c.tilt = 0.3;
        let s = (opaque, 40.0, 40.0, 20.0, 20.0);
        assert_eq!(cull(&images, &c, &[s, s]).stats.culled, 0);
        let far = (opaque, 1000.0, 1000.0, 5.0, 5.0);
        assert_eq!(cull(&images, &c, &[far, s]).stats.culled, 1);
    }

    /// A translucent sprite's opaque interior hides what lies wholly
    /// inside it, to the pixel; faded by its tint it hides nothing.
    #[test]
    fn soft_sprites_hide_behind_their_interiors() {
        let (images, _, glass, disc) = images_and_disc();
        // An 80x80 disc: its interior spans x 20.08..59.92, y 10.04..69.96,
        // so pixels 20..=59 and 10..=69 have their centres inside it.
        let front = (disc, 0.0, 0.0, 80.0, 80.0);
        let inside = (glass, 20.0, 10.0, 40.0, 60.0);
        assert_eq!(cull(&images, &camera(), &[inside, front]).stats.culled, 1);
        for poking_out in [
            (glass, 19.0, 10.0, 41.0, 60.0),
            (glass, 20.0, 9.0, 40.0, 61.0),
            (glass, 20.0, 10.0, 41.0, 60.0),
            (glass, 20.0, 10.0, 40.0, 61.0),
        ] {
            let f = cull(&images, &camera(), &[poking_out, front]);
            assert_eq!(f.stats.culled, 0, "{poking_out:?}");
        }
        let mut file = DisplayFile::new();
        file.create("s").unwrap();
        let (x, y, w, h) = (inside.1, inside.2, inside.3, inside.4);
        file.append(Primitive::Sprite(Sprite::new(
            glass,
            Vec2::new(x, y),
            Vec2::new(w, h),
        )))
        .unwrap();
        let mut faded = Sprite::new(disc, Vec2::ZERO, Vec2::splat(80.0));
        faded.tint = Color::rgba(255, 255, 255, 254);
        file.append(Primitive::Sprite(faded)).unwrap();
        file.close().unwrap();
        let mut frame = Frame::default();
        frame.encode(&file, &images);
        assert!(!frame.has_occluders());
        let c = camera();
        assert_eq!(
            frame.cull_hidden(&c.pixels_from_world(SIZE), SIZE, c.viewport(SIZE)),
            0
        );
    }

    /// What a pixel shows, by brute force: from the top, every sprite
    /// whose quad holds the pixel's centre, down to the first whose opaque
    /// interior holds it (nothing under that shows).
    fn stack(f: &Frame, to_pixels: &Affine2, c: Vec2) -> Vec<SpriteInstance> {
        let mut out = Vec::new();
        for b in f.batches.iter().rev() {
            for i in b.range.clone().rev() {
                let s = f.sprites[i as usize];
                let o = to_pixels.transform_point2(Vec2::from(s.origin));
                let m = glam::Mat2::from_cols(
                    to_pixels.matrix2 * Vec2::from(s.axis_x),
                    to_pixels.matrix2 * Vec2::from(s.axis_y),
                );
                if m.determinant().abs() < 1e-6 {
                    continue;
                }
                let uv = m.inverse() * (c - o);
                if (0.0..1.0).contains(&uv.x) && (0.0..1.0).contains(&uv.y) {
                    out.push(s);
                    let [x0, y0, x1, y1] = s.interior.map(|f| f as f32 / 255.0);
                    if (x0..x1).contains(&uv.x) && (y0..y1).contains(&uv.y) {
                        return out;
                    }
                }
            }
        }
        out
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(64))]
        /// Culling drops only what no pixel shows: for random crowds of
        /// opaque, translucent and soft-edged sprites — flipped, some turned, under
        /// zoomed, panned, sometimes tilted cameras, into a target that
        /// letterboxes — every pixel of the viewport shows the same stack
        /// of sprites with culling as without.
        #[test]
        fn culling_keeps_every_visible_sprite(
            sprites in proptest::collection::vec(
                (0..3usize, -20.0f32..90.0, -20.0f32..70.0, -30.0f32..30.0, -30.0f32..30.0, 0..8u8),
                1..40,
            ),
            zoom in 0.5f32..3.0,
            pan in (-20.0f32..20.0, -20.0f32..20.0),
            tilt in proptest::prop_oneof![proptest::strategy::Just(0.0f32), -0.5f32..0.5],
        ) {
            let (images, opaque, glass, disc) = images_and_disc();
            let mut file = DisplayFile::new();
            file.create("crowd").unwrap();
            for &(kind, x, y, w, h, turn) in &sprites {
                let image = [opaque, glass, disc][kind];
                // Grid-snapped places (tenths of a unit) put edges on pixel
                // centres often; a few sprites turn.
                let snap = |v: f32| (v * 10.0).round() / 10.0;
                file.append(Primitive::Sprite(Sprite::ex(image, crate::primitive::SpriteParams {
                    pos: Vec2::new(snap(x), snap(y)),
                    size: Vec2::new(snap(w), snap(h)),
                    flip_x: turn & 1 != 0,
                    flip_y: turn & 2 != 0,
                    rotation: if turn == 7 { 0.3 } else { 0.0 },
                    ..Default::default()
                }))).unwrap();
            }
            file.close().unwrap();
            let mut camera = Camera2d::new(64.0, 48.0);
            camera.zoom = zoom;
            camera.center += Vec2::new(pan.0, pan.1);
            camera.tilt = tilt;
            let target = UVec2::new(80, 48);
            let to_pixels = camera.pixels_from_world(target);
            let vp = camera.viewport(target);
            let mut all = Frame::default();
            all.encode(&file, &images);
            let mut culled = all.clone();
            culled.cull_hidden(&to_pixels, target, vp);
            proptest::prop_assert_eq!(culled.sprites.len() + culled.stats.culled as usize, all.sprites.len());
            let (lo, hi) = (vp.origin.as_uvec2(), (vp.origin + vp.size).as_uvec2());
            for py in lo.y..hi.y {
                for px in lo.x..hi.x {
                    let c = Vec2::new(px as f32 + 0.5, py as f32 + 0.5);
                    proptest::prop_assert_eq!(
                        stack(&culled, &to_pixels, c),
                        stack(&all, &to_pixels, c),
                        "pixel ({}, {})", px, py
                    );
                }
            }
        }
    }
}
