//! Animation, all advanced on fixed ticks and shown through segments:
//!
//! - **cels**: [`Clip`]s of sprite-sheet cels with per-cel durations, play
//!   modes and events, and [`Costume`]s of several limbs with a clip set per
//!   [`Direction`] (west mirrored from east unless it has its own);
//! - **colour tables**: [`PaletteAnimator`] cycles palette ranges
//!   ([`Cycle`], Canvas Cycle's modes), fades and flashes, changing only the
//!   palette the renderer looks indexed pixels up in;
//! - **key frames**: [`Track`]s of any [`Animatable`] value with [`Ease`]d
//!   in-betweens, and constant-speed spline [`Path`]s;
//! - **morphing**: [`Morph`] equalises polygon key frames by the seed's edge
//!   and vertex rules, then in-betweens them;
//! - **linear-list scripts**: [`Script`] parses the textbook's notation
//!   (`30, 50 A ROTATE "TREE", 2 BY 45`), [`ScriptPlayer`] applies it to a
//!   display file and camera, [`ScriptWatcher`] reloads it when it changes;
//!   [`Timeline`](timeline::Timeline) draws it as rows of bars, and [`TimelineEditor`](crate::editor::TimelineEditor) makes
//!   that an in-game overlay to scrub, step, play and retime it with.
//!
//! Clips, costumes and cycles load from [`AnimSet`] files; scripts and
//! animation files report every error with `file:line:column` and a caret
//! ([`SourceError`](crate::source::SourceError)).

mod clip;
mod costume;
mod ease;
mod morph;
mod palette;
mod path;
mod player;
mod retime;
mod script;
mod set;
pub mod timeline;
mod track;
mod transition;

pub use clip::{CelEvent, Clip, ClipFrame, ClipPlayer, PlayMode};
pub use costume::{Costume, CostumePlayer, Direction, Limb};
pub use ease::{Ease, ticks_for};
pub use morph::{Morph, Rule, edge_rule, vertex_rule};
pub use palette::{
    Cycle, CycleMode, IndexedImage, MAX_INDEXED_SIDE, Palette, PaletteAnimator, PaletteError,
};
pub use path::Path;
pub use player::{CameraPose, Pose, ScriptEvent, ScriptPlayer, ScriptWatcher};
pub use retime::{RetimeError, retime};
pub use script::{Action, Axis, MAX_FRAME, Script, Spacing, Statement};
pub use set::{AnimSet, Sheet};
pub use track::{Animatable, CameraTracks, Key, SegmentTracks, Track};
pub use transition::{MAX_SECONDS as TRANSITION_MAX_SECONDS, Transition};
