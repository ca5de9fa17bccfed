//! Telling objects apart across frames.

use std::sync::atomic::{AtomicU64, Ordering};

/// A number no other live object of the program has: each new value, and
/// each clone, takes the next one. A renderer that keeps what it built
/// from a display file (or an image registry) from frame to frame checks
/// it is looking at the same one, not a clone that has since diverged.
#[derive(Debug, PartialEq, Eq)]
pub(crate) struct Identity(u64);

impl Identity {
    pub(crate) fn get(&self) -> u64 {
        self.0
    }
}

impl Default for Identity {
    fn default() -> Self {
        static NEXT: AtomicU64 = AtomicU64::new(1);
        Identity(NEXT.fetch_add(1, Ordering::Relaxed))
    }
}

impl Clone for Identity {
    fn clone(&self) -> Self {
        Identity::default()
    }
}
