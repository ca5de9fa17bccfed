//! Goal-directed behaviour on walkable floors.
//!
//! A [`Floor`] of SCUMM-style walk boxes routes actors around holes and
//! locked doors. A [`Stage`] holds the floor, the [`Actor`]s and the
//! [`Item`]s; a [`Goal`] given to an actor ("walk to", "pick up", "give")
//! is interpreted into component motions — walking a route, facing,
//! playing a clip, moving an item — ticked on the fixed step. Each goal
//! reports a [`Status`]; what happens is reported as [`Event`]s for sound
//! and interface code. The stage is plain data: a replay of the same
//! commands gives the same state tick for tick. Walkers keep
//! [`Actor::radius`] apart, sliding round whoever stands in the way.
//!
//! Actors of a 3D game stand on the ground the floor lies on (floor
//! point (x, y) is world (x, h, y), h the height of its box's plane
//! there: [`Floor::height_at`], 0 unless boxes carry heights); one with
//! an [`Arm`] reaches for
//! points there ([`Goal::ReachFor`]), stepping closer first, its joints
//! kept in their [`Limits`](crate::model::Limits).

mod arm;
mod commands;
mod crowd;
mod floor;
mod goal;
mod id;
mod stage;

pub use arm::{Arm, ground_root};
pub(crate) use commands::input_lines;
pub use commands::{Command, Commands, Expectation};
pub use floor::{Floor, FloorError, Gate, Route, WalkBox};
pub use goal::{Event, Goal, GoalFailure, Status};
pub use id::{ActorId, BoxId, ItemId};
pub use stage::{Actor, Item, REACH_TICKS, Reaching, Stage};
