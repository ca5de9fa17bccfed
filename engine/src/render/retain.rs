//! What a frame keeps of the last one: the retained display list.
//!
//! Most of a scene does not change from one frame to the next. The frame
//! remembers, for each visible segment in drawing order, the revision,
//! transform and tint it encoded and where its instances and vertices
//! went. A segment found again at the same place in the order, unchanged,
//! costs a comparison: its data is still in the frame's vectors and in
//! the GPU buffers. A changed segment whose instance and vertex counts
//! stay the same (an actor that moved or changed cel) is encoded again in
//! place; only its bytes are uploaded. One whose counts change moves
//! everything after it, which is encoded again and uploaded from there on.

use std::ops::Range;

use glam::Affine3A;

use crate::primitive::Color;
use crate::segment::SegmentView;

use super::batch::Batch;

/// One segment as it was encoded.
#[derive(Clone, Debug)]
pub(crate) struct Encoded {
    /// The segment's [`SegmentView::id`].
    pub id: crate::segment::SegmentId,
    pub revision: u64,
    pub transform: Affine3A,
    pub tint: Color,
    /// It casts 2D shadows: its batches draw into the shadow pass's mask.
    pub casts_shadow: bool,
    /// Its instances in [`Frame::sprites`](super::Frame::sprites).
    pub sprites: Range<u32>,
    /// Its vertices in [`Frame::shapes`](super::Frame::shapes).
    pub shapes: Range<u32>,
    /// Its meshes in [`Frame::meshes`](super::Frame::meshes).
    pub meshes: Range<u32>,
    /// Its lights in [`Frame::lights`](super::Frame::lights).
    pub lights: Range<u32>,
    /// Its batches, ranges absolute.
    pub batches: Vec<Batch>,
    /// Primitives drawn and skipped.
    pub primitives: u32,
    pub skipped: u32,
}

impl Encoded {
    /// True when `seg` would encode to exactly this.
    pub fn matches(&self, seg: &SegmentView<'_>) -> bool {
        // The id, not only the revision: siblings under a parent changed
        // last share its revision as their views' revision.
        self.id == seg.id
            && self.revision == seg.revision
            && self.transform == seg.transform
            && self.tint == seg.tint
            && self.casts_shadow == seg.casts_shadow
    }
}

/// The last frame's segments, and what they were encoded from.
#[derive(Clone, Debug, Default)]
pub(crate) struct Retained {
    /// The display file and image registry encoded, by identity; `None`
    /// when the frame's vectors hold nothing to keep (never encoded, or
    /// culled since).
    pub source: Option<(u64, u64, usize)>,
    /// Each visible segment, in drawing order.
    pub segments: Vec<Encoded>,
}

/// Widens `span` to take in `range` (nothing for an empty one).
pub(crate) fn widen(span: &mut Option<Range<u32>>, range: Range<u32>) {
    if range.is_empty() {
        return;
    }
    *span = Some(match span.take() {
        Some(r) => r.start.min(range.start)..r.end.max(range.end),
        None => range,
    });
}
