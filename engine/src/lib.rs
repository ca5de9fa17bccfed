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
//!
//! # Where things are
//!
//! One path to each public item. The types nearly every game names are
//! at the root: the core modules that define them (primitives, the
//! segmented display file, the fixed clock, the cameras, input) are
//! private and re-exported here whole. Everything of one subsystem is
//! named through that subsystem's public module only ([`anim`],
//! [`behaviour`], [`model`], [`render`], ...), never also at the root. The
//! [`prelude`] is the one second path: a glob import of what most games
//! use, chosen so it never shadows a name of `std`.
//!
//! # Layers
//!
//! The modules stack, each importing only those below it (a test,
//! `tests/layers.rs`, reads the sources and fails on an import that
//! reaches up or closes a loop), and nothing below `render` names wgpu,
//! winit or the renderer, so the simulation runs and is tested without a
//! GPU or a window. From the bottom (ARCHITECTURE.md draws the picture):
//!
//! 0. `time`, and private helpers for bounded file reads and identities;
//! 1. [`source`] (the lexer and diagnostics every text loader shares) and
//!    `primitive` (colours, primitives, lights);
//! 2. [`mesh`]: mesh geometry, bounds, ray tests;
//! 3. `view`: the 2D and 3D cameras, plain maths;
//! 4. `segment` (the display file) and [`raster`];
//! 5. `input`, [`anim`] and [`motion`];
//! 6. [`model`]: glTF read into the layers below, poses, limits and IK;
//! 7. [`behaviour`] (goals, which move models' arms), [`audio`] and
//!    [`profile`];
//! 8. [`render`], on wgpu;
//! 9. [`editor`]: in-game overlays;
//! 10. [`app`]: the window, the loop, the headless driver;
//! 11. the [`prelude`].
#![warn(missing_docs)]

mod file;
mod identity;
pub mod source;
mod time;

pub mod mesh;
mod primitive;

mod view;

pub mod raster;
mod segment;

pub mod anim;
mod input;
pub mod motion;
pub mod tiles;

pub mod behaviour;
pub mod model;

pub mod audio;
pub mod profile;

pub mod render;

pub mod app;
pub mod editor;
pub mod prelude;

pub use input::{Control, Input, InputEvent, KeyCode, MouseButton};
pub use primitive::{
    Color, ImageId, Light, LightKind, LineCap, LineJoin, LineStyle, MeshId, Primitive, Rect,
    Sprite, SpriteParams, Text,
};
pub use render::encode::FrameStats;
pub use render::gpu::{Gpu, RenderError};
pub use render::offscreen::Offscreen;
pub use render::renderer::{PaletteId, Renderer};
pub use segment::{
    Attributes, DisplayFile, FIRST_LOCATION, PURGE_MIN_DELETED, RowState, SegmentError, SegmentId,
    SegmentKey, SegmentRow, SegmentView, lerp_transform,
};
pub use time::{DEFAULT_MAX_FRAME, DEFAULT_STEP_HZ, FixedClock, Steps, Tick, drive};
pub use view::{Camera2d, Camera3d, Projection, Viewport};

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

/// The path of a game's file `path` under its assets folder, found
/// wherever the game is started from ([`app::asset_root`], given the
/// calling crate's manifest folder).
///
/// ```
/// let crate_model = zoetrope::asset!("models/crate.glb");
/// assert!(crate_model.ends_with("assets/models/crate.glb"));
/// assert!(crate_model.is_file());
/// ```
#[macro_export]
macro_rules! asset {
    ($path:expr) => {
        $crate::app::asset_root(env!("CARGO_MANIFEST_DIR")).join($path)
    };
}
/// The window events [`app::Game::window_event`] receives, re-exported so a
/// game matches them without its own `winit` dependency.
pub use winit;

// The README's example is compiled and run as a doctest, so it never rots.
#[cfg(doctest)]
#[doc = include_str!("../../README.md")]
struct ReadmeDoctests;
