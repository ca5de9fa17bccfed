//! Zoetrope: a real-time raster game framework built on a segmented display
//! file.
//!
//! A game is a simulation advanced in fixed steps by a [`FixedClock`], and
//! a picture kept in a [`DisplayFile`]: named segments of drawing
//! primitives that the game creates, hides, moves, raises, deletes and
//! replaces (double-buffered, so no frame shows a half-built segment), and
//! that picking queries. The simulation never sees wall-clock time, so a
//! run is reproducible tick for tick.
//!
//! Goals, in order: deterministic simulation; a small API a newcomer reads
//! in an afternoon; speed where games spend it (per-tick segment changes,
//! per-frame drawing).
//!
//! ```
//! use std::time::Duration;
//! use zoetrope::glam::{Affine3A, Vec2, Vec3};
//! use zoetrope::{Color, DisplayFile, FixedClock, Primitive};
//!
//! let mut file = DisplayFile::new();
//! file.create("bird")?;
//! file.append(Primitive::polygon(
//!     vec![Vec2::ZERO, Vec2::new(8.0, 2.0), Vec2::new(0.0, 4.0)],
//!     Color::BLACK,
//! ))?;
//! file.close()?;
//!
//! // The bird flies 30 units per second; frames arrive at uneven times.
//! let mut clock = FixedClock::new(60);
//! let mut x = 0.0;
//! for frame_ms in [16, 17, 40, 3] {
//!     for tick in clock.advance(Duration::from_millis(frame_ms)) {
//!         x += 30.0 * tick.dt_secs();
//!     }
//!     file.set_transform("bird", Affine3A::from_translation(Vec3::new(x, 0.0, 0.0)))?;
//! }
//! assert_eq!(clock.tick(), 4); // 76 ms is four whole 1/60 s steps
//! assert_eq!(file.pick(Vec2::new(x + 1.0, 2.0)), Some("bird"));
//! # Ok::<(), zoetrope::SegmentError>(())
//! ```
#![warn(missing_docs)]

pub mod anim;
pub mod app;
pub mod audio;
pub mod behaviour;
mod file;
mod identity;
pub mod input;
pub mod model;
pub mod motion;
pub mod prelude;
mod primitive;
pub mod profile;
pub mod raster;
pub mod render;
pub mod segment;
pub mod time;

pub use input::Input;
pub use primitive::{
    Color, ImageId, LineCap, LineJoin, LineStyle, MeshId, Primitive, Rect, Sprite, SpriteParams,
    Text,
};
pub use profile::FrameTimes;
pub use render::{Camera2d, FrameStats, Gpu, Offscreen, PaletteId, RenderError, Renderer};
pub use segment::{Attributes, DisplayFile, RowState, SegmentError, SegmentRow, SegmentView};
pub use time::{FixedClock, Steps, Tick};

/// The command-line parser [`app::RunOptions`] is built on, re-exported
/// for its `Parser` trait.
pub use clap;
/// The math types the API uses, re-exported so a game needs no direct
/// dependency on `glam`.
pub use glam;
/// The image types screenshots come as ([`app::Game::captured`]),
/// re-exported so a game needs no direct dependency on `image`.
pub use image;
/// The GPU API the renderer draws with, re-exported for its texture formats
/// and for games that add passes of their own.
pub use wgpu;
/// The window events [`app::Game::window_event`] receives, re-exported so a
/// game matches them without its own `winit` dependency.
pub use winit;

// The README's example is compiled and run as a doctest, so it never rots.
#[cfg(doctest)]
#[doc = include_str!("../../README.md")]
struct ReadmeDoctests;
