//! Turning the display file into GPU instance and vertex data.
//!
//! This half of the renderer touches no GPU, so it is tested and
//! benchmarked on its own. Primitives are visited in drawing order;
//! consecutive primitives that share a pipeline become one batch (one
//! instanced draw), so a scene of 10,000 sprites from the atlas is a single
//! draw call.

use std::ops::Range;

use glam::{Affine2, Vec2};

use crate::primitive::{Color, LineStyle, Primitive, Rect, Sprite, to_affine2};
use crate::render::batch::{Batch, BatchKind, LightDraw, MeshDraw, ShapeVertex, SpriteInstance};
use crate::render::font;
use crate::render::images::{Coverage, Images};
use crate::render::interior;
use crate::render::occlusion::OcclusionMask;
use crate::render::retain::{Encoded, Retained, widen};
use crate::render::tessellate::Tessellator;
use crate::segment::{DisplayFile, SegmentView};

/// Outline colour of highlighted segments.
pub const HIGHLIGHT: Color = Color::rgb(255, 220, 0);
/// Outline width of highlighted segments, in world units.
pub const HIGHLIGHT_WIDTH: f32 = 2.0;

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
    /// Whether occlusion culling looked for hidden sprites this frame
    /// (it rests on frames where it cannot pay: see
    /// [`Renderer::occlusion_culling`](crate::Renderer::occlusion_culling)).
    pub culling_ran: bool,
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
    pub(crate) sprites: Vec<SpriteInstance>,
    /// Shape vertices in drawing order, three per triangle.
    pub(crate) shapes: Vec<ShapeVertex>,
    /// Draw calls in order.
    pub(crate) batches: Vec<Batch>,
    /// The draws of the segments that [cast 2D
    /// shadows](crate::Attributes::casts_shadow), ranges into the same
    /// instances and vertices: what the shadow pass's occluder mask draws.
    pub(crate) shadow_batches: Vec<Batch>,
    /// Meshes to draw, in drawing order (the 3D pass sorts them).
    pub(crate) meshes: Vec<MeshDraw>,
    /// Lights, in drawing order.
    pub(crate) lights: Vec<LightDraw>,
    /// The last encoding's meshes and lights (see `encode_at`).
    pub(super) last_meshes: Vec<MeshDraw>,
    pub(super) last_lights: Vec<LightDraw>,
    /// Counts for this frame.
    pub(crate) stats: FrameStats,
    /// Visible meshes were left out as out of view, none drawn: the 3D
    /// pass still runs (it clears the whole target, as it would with
    /// them in).
    pub(crate) meshes_out_of_view: bool,
    /// The instances written since the renderer last uploaded them (the
    /// rest are as they were): what it uploads next. `None` when none
    /// were. May reach past the end when the frame has since shrunk.
    pub(crate) changed_sprites: Option<Range<u32>>,
    /// The vertices written since the last upload, likewise.
    pub(crate) changed_shapes: Option<Range<u32>>,
    pub(super) retained: Retained,
    pub(super) scratch: Vec<Vec2>,
    pub(super) holes: Vec<Vec<Vec2>>,
    pub(super) tessellator: Tessellator,
    pub(super) occlusion: OcclusionMask,
    pub(super) keep: Vec<bool>,
    /// Whether a sprite is drawn by a shadow batch, while culling.
    pub(super) casting: Vec<bool>,
    /// Where culling moved each sprite, while it compacts them.
    pub(super) moved_to: Vec<u32>,
    pub(super) spare_batches: Vec<Batch>,
    /// Whether the segment being encoded is in the screen layer.
    pub(super) screen: bool,
}

/// Read-only views, for the benches and tests that compare frames (the
/// renderer alone writes them).
impl Frame {
    /// Sprite instances in drawing order.
    pub fn sprites(&self) -> &[SpriteInstance] {
        &self.sprites
    }
    /// Shape vertices in drawing order, three per triangle.
    pub fn shapes(&self) -> &[ShapeVertex] {
        &self.shapes
    }
    /// Draw calls in order.
    pub fn batches(&self) -> &[Batch] {
        &self.batches
    }
    /// Meshes to draw, in drawing order.
    pub fn meshes(&self) -> &[MeshDraw] {
        &self.meshes
    }
    /// Lights, in drawing order.
    pub fn lights(&self) -> &[LightDraw] {
        &self.lights
    }
    /// Counts for this frame.
    pub fn stats(&self) -> FrameStats {
        self.stats
    }
}

impl Frame {
    /// Rebuilds the frame from the visible segments of `file`.
    pub fn encode(&mut self, file: &DisplayFile, images: &Images) {
        self.encode_at(file, images, 1.0, None);
    }

    /// Rebuilds the frame from the visible segments of `file`, with
    /// interpolated segments `alpha` of the way through the tick (see
    /// [`DisplayFile::visible_at`]); with a `view`, only the segments it
    /// takes in (see `segment/spatial.rs` and `render/view_volume.rs`).
    pub(crate) fn encode_at(
        &mut self,
        file: &DisplayFile,
        images: &Images,
        alpha: f32,
        view: Option<&super::view_volume::ViewVolume>,
    ) {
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
        let segments_drawn: Box<dyn Iterator<Item = SegmentView<'_>>> = match view {
            Some(view) => Box::new(file.visible_in(alpha, view.rect, |b| view.solids.accepts(b))),
            None => Box::new(file.visible_at(alpha)),
        };
        for seg in segments_drawn {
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
        self.meshes_out_of_view =
            view.is_some() && self.meshes.is_empty() && file.any_visible_mesh();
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
                    world: seg.transform * light.aim(),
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
    pub(super) fn count(&mut self) {
        self.stats.draw_calls = self.batches.len() as u32;
        self.stats.instances = self.sprites.len() as u32;
        self.stats.vertices = self.shapes.len() as u32;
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
    pub(super) fn extend_batch(&mut self, kind: BatchKind, screen: bool, range: Range<u32>) {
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
pub(super) fn span(o: Vec2, ex: Vec2, ey: Vec2, part: [f32; 4]) -> (Vec2, Vec2) {
    let [u0, v0, u1, v1] = part;
    let (a, b) = (ex * u0, ex * u1);
    let (c, d) = (ey * v0, ey * v1);
    (o + a.min(b) + c.min(d), o + a.max(b) + c.max(d))
}

/// True when a quad with these pixel-space edges has its sides on the
/// pixel grid's axes (any zoom and pan, flips, quarter turns; no tilt).
pub(super) fn axis_aligned(ex: Vec2, ey: Vec2) -> bool {
    (ex.y == 0.0 && ey.x == 0.0) || (ex.x == 0.0 && ey.y == 0.0)
}

fn shape_kind(color: Color) -> BatchKind {
    if color.a < 255 {
        BatchKind::ShapesBlended
    } else {
        BatchKind::ShapesOpaque
    }
}
