//! The segment table as the textbook draws it (seed 000, Tables 10.3.1
//! and 10.3.2): a row per segment with its name, start, size and state,
//! starts numbered from [`FIRST_LOCATION`] and kept as prefix sums.

use super::{Attributes, DisplayFile, FIRST_LOCATION, Row, SegmentKey};

/// Whether a table row's segment is being built, finished, or gone.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum RowState {
    /// The open segment: primitives are being appended.
    Open,
    /// A finished segment.
    Closed,
    /// A deleted segment: size 0, its name free for reuse.
    Deleted,
}

/// One row of the segment table, as [`DisplayFile::rows`] reports it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SegmentRow<'a> {
    /// Segment name.
    pub name: &'a str,
    /// First location of its commands (see [`FIRST_LOCATION`]).
    pub start: usize,
    /// Number of commands.
    pub size: usize,
    /// Open, closed or deleted.
    pub state: RowState,
    /// The segment's attributes (defaults, hidden, for a deleted row).
    pub attributes: Attributes,
    /// Name of the parent segment, if it has a live one.
    pub parent: Option<&'a str>,
}

impl DisplayFile {
    /// The table row of a live segment, with its start, in O(log n).
    pub fn row(&self, segment: impl SegmentKey) -> Option<SegmentRow<'_>> {
        let slot = segment.slot_in(self).ok()?;
        let row = self.seg(slot).row;
        Some(self.row_at(row, FIRST_LOCATION + self.sizes.prefix(row)))
    }

    /// Every row of the segment table in table order, including the rows of
    /// deleted segments (size 0) that have not been purged.
    pub fn rows(&self) -> impl Iterator<Item = SegmentRow<'_>> + '_ {
        let mut start = FIRST_LOCATION;
        (0..self.rows.len()).map(move |i| {
            let row = self.row_at(i, start);
            start += row.size;
            row
        })
    }

    /// Total number of commands in the file.
    pub fn command_count(&self) -> usize {
        self.total
    }

    /// The first free location: [`FIRST_LOCATION`] plus every segment's size.
    pub fn free_index(&self) -> usize {
        FIRST_LOCATION + self.total
    }

    fn row_at(&self, index: usize, start: usize) -> SegmentRow<'_> {
        match &self.rows[index] {
            Row::Live(slot) => {
                let seg = self.seg(*slot);
                SegmentRow {
                    name: &seg.name,
                    start,
                    size: seg.primitives.len(),
                    state: if self.open == Some(*slot) {
                        RowState::Open
                    } else {
                        RowState::Closed
                    },
                    attributes: seg.attributes,
                    parent: self.parent_of(*slot).map(|p| &*self.seg(p).name),
                }
            }
            Row::Deleted(name) => SegmentRow {
                name,
                start,
                size: 0,
                state: RowState::Deleted,
                attributes: Attributes {
                    visible: false,
                    ..Attributes::default()
                },
                parent: None,
            },
        }
    }
}
