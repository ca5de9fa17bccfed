//! Handles: a segment named by where it lives, not by its name, for the
//! operations a game repeats every frame over thousands of segments.

use std::fmt;

use super::{DisplayFile, Result, SegmentError};

/// A handle to one segment of a [`DisplayFile`]: what
/// [`create`](DisplayFile::create) returns and [`DisplayFile::id`] finds.
///
/// It stays the same segment's through [`rename`](DisplayFile::rename)
/// and [`begin_replace`](DisplayFile::begin_replace) (a replacement takes
/// its original's handle), and once the segment is deleted every
/// operation given it fails with [`SegmentError::Stale`]: a handle never
/// comes to mean another segment. It names its segment in O(1), with no
/// hashing, so a game that moves thousands of segments a frame keeps
/// handles (every operation that takes a name takes one; see
/// [`SegmentKey`]) and names for everything else.
///
/// A handle means something only to the file that made it (and to its
/// clones, made after it).
///
/// ```
/// use zoetrope::glam::{Affine3A, Vec3};
/// use zoetrope::{DisplayFile, SegmentError};
///
/// let mut file = DisplayFile::new();
/// let ship = file.create("ship")?;
/// file.close()?;
/// file.set_transform(ship, Affine3A::from_translation(Vec3::X))?;
/// file.rename("ship", "flagship")?;
/// assert_eq!(file.name(ship), Some("flagship"));
/// file.delete(ship)?;
/// assert_eq!(file.set_visibility(ship, false), Err(SegmentError::Stale(ship)));
/// # Ok::<(), SegmentError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct SegmentId {
    pub(super) slot: u32,
    pub(super) generation: u32,
}

impl fmt::Display for SegmentId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "#{}.{}", self.slot, self.generation)
    }
}

/// What names a segment in a display file's operations: its name (`&str`,
/// `String` and the like) or its [`SegmentId`]. Implemented here only.
pub trait SegmentKey: sealed::Sealed {
    /// The live segment's slot, or the error saying why there is none.
    #[doc(hidden)]
    fn slot_in(&self, file: &DisplayFile) -> Result<u32>;
    /// The name to create a segment under, when it names none yet
    /// (a handle never creates one).
    #[doc(hidden)]
    fn new_name(&self) -> Option<&str>;
}

mod sealed {
    pub trait Sealed {}
    impl<T: AsRef<str> + ?Sized> Sealed for T {}
    impl Sealed for super::SegmentId {}
}

impl<T: AsRef<str> + ?Sized> SegmentKey for T {
    fn slot_in(&self, file: &DisplayFile) -> Result<u32> {
        let name = self.as_ref();
        file.names
            .get(name)
            .copied()
            .ok_or_else(|| SegmentError::Unknown(name.to_owned()))
    }

    fn new_name(&self) -> Option<&str> {
        Some(self.as_ref())
    }
}

impl SegmentKey for SegmentId {
    fn slot_in(&self, file: &DisplayFile) -> Result<u32> {
        match file.slots.get(self.slot as usize) {
            Some(s) if s.generation == self.generation && s.segment.is_some() => Ok(self.slot),
            _ => Err(SegmentError::Stale(*self)),
        }
    }

    fn new_name(&self) -> Option<&str> {
        None
    }
}

impl DisplayFile {
    /// The handle of the live segment `name`.
    pub fn id(&self, name: &str) -> Option<SegmentId> {
        let slot = *self.names.get(name)?;
        Some(self.handle(slot))
    }

    /// The name of the live segment `segment` names (`None` once it is
    /// deleted).
    pub fn name(&self, segment: impl SegmentKey) -> Option<&str> {
        let slot = segment.slot_in(self).ok()?;
        Some(&self.seg(slot).name)
    }

    /// True while `segment` names a live segment.
    pub fn contains(&self, segment: impl SegmentKey) -> bool {
        segment.slot_in(self).is_ok()
    }

    pub(super) fn handle(&self, slot: u32) -> SegmentId {
        SegmentId {
            slot,
            generation: self.slots[slot as usize].generation,
        }
    }
}
