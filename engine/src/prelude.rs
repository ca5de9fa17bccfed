//! What most games use, in one import: `use zoetrope::prelude::*;`.

pub use crate::anim::{Ease, Track};
pub use crate::app::{AppConfig, Game, RunOptions};
pub use crate::behaviour::{Actor, Event, Floor, Goal, Item, Stage};
pub use crate::input::{Input, KeyCode, MouseButton};
pub use crate::{
    Attributes, Camera2d, Color, DisplayFile, Primitive, RenderError, Renderer, Sprite, Text, Tick,
};
/// The command-line parser's trait, for `RunOptions::parse()`.
pub use clap::Parser as _;
pub use glam::{Affine3A, UVec2, Vec2, Vec3};
