//! What an actor is asked to do, how it went, and what happened on the
//! way.

use glam::{Vec2, Vec3};

use thiserror::Error;

use super::floor::FloorError;
use super::id::ActorId;
use crate::anim::{CelEvent, Direction};

/// What an actor is asked to do. Goals compose: a [`Goal::Sequence`] runs
/// its goals one after another, a [`Goal::Together`] runs them at once
/// (say something while walking).
#[derive(Clone, Debug, PartialEq)]
pub enum Goal {
    /// Walk to a point (clamped onto the floor).
    WalkTo(Vec2),
    /// Run to a point: faster, with the `run` clip if the costume has one.
    RunTo(Vec2),
    /// Turn to face a direction.
    Face(Direction),
    /// Walk to the item, face it, play `pickup`, take it on the `grab` cel.
    PickUp(String),
    /// Use a carried item on another item (walks to the target first).
    Use {
        /// The carried item.
        item: String,
        /// What it is used on.
        target: String,
    },
    /// Walk to another actor and hand over a carried item.
    Give {
        /// The carried item.
        item: String,
        /// Who gets it.
        to: String,
    },
    /// Reach for a point with the actor's [`Arm`](super::Arm), in the 3D
    /// world whose ground is the floor (floor point (x, y) is world
    /// (x, 0, y), +Y up): step to where the hand reaches it under the
    /// arm's limits, face it, and raise the hand to it over
    /// [`REACH_TICKS`](super::REACH_TICKS). The hand stays there
    /// ([`Actor::reaching`](super::Actor::reaching)) until the next
    /// command. Fails with [`GoalFailure::OutOfReach`] at once when no
    /// stance on the floor reaches it.
    ReachFor(Vec3),
    /// Show a line of speech for some ticks.
    Say {
        /// What is said.
        text: String,
        /// For how long.
        ticks: u32,
    },
    /// One after another; fails at the first failure.
    Sequence(Vec<Goal>),
    /// All at once; done when all are, failed when one fails.
    Together(Vec<Goal>),
}

/// How a goal is doing.
#[derive(Clone, Debug, PartialEq)]
pub enum Status {
    /// Still at it.
    Running,
    /// Done.
    Succeeded,
    /// Given up, and why.
    Failed(GoalFailure),
}

/// Why a goal was given up. Its message is a sentence a game may show
/// the player as it is ("the gate cannot be picked up").
#[derive(Clone, Debug, PartialEq, Error)]
#[non_exhaustive]
pub enum GoalFailure {
    /// No actor or item of that name is on the stage.
    #[error("there is no {0} here")]
    NoSuch(String),
    /// The item is not one that can be picked up.
    #[error("the {0} cannot be picked up")]
    CannotPickUp(String),
    /// Someone holds the item already.
    #[error("the {0} is already taken")]
    AlreadyTaken(String),
    /// The actor was asked to use or give an item it does not carry.
    #[error("{actor} has no {item}")]
    NotCarrying {
        /// Who.
        actor: String,
        /// What.
        item: String,
    },
    /// The actor gave the item away (or lost it) before handing it over.
    #[error("{actor} no longer has the {item}")]
    NoLongerCarrying {
        /// Who.
        actor: String,
        /// What.
        item: String,
    },
    /// No route leads from where the actor stands.
    #[error(transparent)]
    NoWay(#[from] FloorError),
    /// A door closed (or opened) on the way and no route leads on.
    #[error("the way is blocked: {0}")]
    WayBlocked(FloorError),
    /// Others stood in the way too long.
    #[error("blocked by {0}")]
    BlockedBy(String),
    /// No place on the floor lets the hand reach the point, its joints
    /// kept in their limits.
    #[error("out of reach")]
    OutOfReach,
    /// The actor has no [`Arm`](super::Arm) to reach with.
    #[error("{0} has nothing to reach with")]
    NoArm(String),
    /// The walk went as near as the floor allows, short of the target.
    #[error("stopped short: {0}")]
    StoppedShort(FloorError),
}

/// What happened on a tick, for sound, interface and game logic.
#[derive(Clone, Debug, PartialEq)]
pub enum Event {
    /// A limb's clip entered a cel with an event (`footstep`, `grab`).
    Cel {
        /// Who.
        actor: ActorId,
        /// The clip event.
        event: CelEvent,
    },
    /// A walk reached its target.
    Arrived {
        /// Who.
        actor: ActorId,
        /// Where.
        at: Vec2,
    },
    /// A hand reached the point it was sent to.
    Reached {
        /// Who.
        actor: ActorId,
        /// The point, in the 3D world.
        at: Vec3,
    },
    /// An item went into an actor's inventory.
    PickedUp {
        /// Who.
        actor: ActorId,
        /// The item.
        item: String,
    },
    /// An item was used on a target.
    Used {
        /// Who.
        actor: ActorId,
        /// The item.
        item: String,
        /// The target.
        target: String,
    },
    /// An item changed hands.
    Gave {
        /// The giver.
        actor: ActorId,
        /// The item.
        item: String,
        /// The receiver.
        to: ActorId,
    },
    /// An actor started saying something.
    Said {
        /// Who.
        actor: ActorId,
        /// What.
        text: String,
    },
    /// The actor's current command finished.
    Done {
        /// Who.
        actor: ActorId,
        /// How it ended.
        status: Status,
    },
}
