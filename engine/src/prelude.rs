//! What most games use, in one import: `use zoetrope::prelude::*;`.
//!
//! It holds no name that clashes under a glob import: nothing called like
//! a `std` item (`Path`, `Error`) and nothing as general as `Event` or
//! `Item`, which a game is likely to define itself.

pub use crate::anim::{Ease, Track};
pub use crate::app::{AppConfig, Game, RunOptions};
pub use crate::asset;
pub use crate::behaviour::{Actor, ActorId, Floor, Goal, Stage};
pub use crate::model::{Material, MeshPart, Model};
pub use crate::motion::{Follow, GroundMover, Orbit};
pub use crate::{
    Attributes, Camera2d, Camera3d, Color, DisplayFile, FixedClock, Input, KeyCode, Light,
    LightKind, MouseButton, Primitive, RenderError, Renderer, SegmentError, Sprite, Text, Tick,
};
/// The command-line parser's trait, for `RunOptions::parse()`.
pub use clap::Parser as _;
pub use glam::{Affine3A, Quat, UVec2, Vec2, Vec3, Vec4};
