use thiserror::Error;

use super::SegmentId;

/// A misuse of the display file. Nothing changes when an operation fails.
#[derive(Clone, Debug, Error, PartialEq, Eq)]
#[non_exhaustive]
pub enum SegmentError {
    /// No live segment has this name.
    #[error("no segment is named \"{0}\"")]
    Unknown(String),
    /// Another live segment already has this name.
    #[error("the segment name \"{0}\" is already in use")]
    NameInUse(String),
    /// Only one segment may be open at a time.
    #[error("segment \"{open}\" is still open: close it before opening \"{requested}\"")]
    AlreadyOpen {
        /// The segment that is open.
        open: String,
        /// The segment that was to be opened.
        requested: String,
    },
    /// Primitives go into the open segment, and there is none.
    #[error("no segment is open: create one before adding primitives")]
    NoneOpen,
    /// The open segment is still being built.
    #[error("segment \"{0}\" is open and cannot be deleted: close it first")]
    DeleteOpen(String),
    /// A replacement for the segment is being built.
    #[error("segment \"{0}\" is being replaced and cannot be deleted: close its replacement first")]
    BeingReplaced(String),
    /// GKS forbids inserting the open segment into itself.
    #[error("segment \"{0}\" is open and cannot be inserted into itself")]
    InsertIntoItself(String),
    /// A segment cannot be its own ancestor.
    #[error("making \"{parent}\" the parent of \"{child}\" would make a cycle")]
    ParentCycle {
        /// The would-be child.
        child: String,
        /// The would-be parent.
        parent: String,
    },
    /// The handle's segment was deleted.
    #[error("segment {0} was deleted: its handle names no segment now")]
    Stale(SegmentId),
    /// Segment names must have at least one character.
    #[error("a segment name cannot be empty")]
    EmptyName,
}
