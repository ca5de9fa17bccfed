//! What most games use, in one import: `use zoetrope::prelude::*;`.
//!
//! It holds no name that clashes under a glob import: nothing called like
//! a `std` item (`Path`, `Error`) and nothing as general as `Event` or
//! `Item`, which a game is likely to define itself.

pub use crate::anim::{Ease, Track};
pub use crate::app::{AppConfig, Game, RunOptions};
pub use crate::behaviour::{Actor, ActorId, Floor, Goal, Stage};
pub use crate::{
    Attributes, Camera2d, Camera3d, Color, DisplayFile, FixedClock, Input, KeyCode, MouseButton,
    Primitive, RenderError, Renderer, SegmentError, Sprite, Text, Tick,
};
/// The command-line parser's trait, for `RunOptions::parse()`.
pub use clap::Parser as _;
pub use glam::{Affine3A, UVec2, Vec2, Vec3};
