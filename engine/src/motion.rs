//! Motion specification, after the seed's methods, each a plain struct an
//! entity can carry and step on the fixed tick:
//!
//! - **direct**: explicit translation and rotation per tick
//!   ([`Direct`]), and approximating equations: the damped bouncing ball
//!   `Y(x) = P |sin(ωx + θ0)| e^(−m x)` ([`BouncingBall`]) and sine paths
//!   ([`SinePath`]);
//! - **kinematics**: position, velocity and acceleration ([`Kinematic`]);
//! - **inverse kinematics**: the constant velocity or acceleration that gets
//!   from a start to an end in a given time ([`ik`]), and analytic
//!   two-bone limbs ([`ik::two_bone`]);
//! - **dynamics**: forces on a [`Body`] with mass (gravity, drag, friction,
//!   springs, impulses; mass may change over time), and **inverse
//!   dynamics**: the constant force that moves a body from start to end in
//!   a given time ([`ik::constant_force`]);
//! - **on the ground in 3D**: constant-speed walking to a point, turning
//!   the short way round ([`GroundMover`], [`turn_towards`],
//!   [`move_towards`]), and a camera following from behind ([`Follow`]).

mod direct;
mod dynamics;
mod ground;
pub mod ik;
mod kinematic;
mod orbit;

pub use direct::{BouncingBall, Direct, SinePath};
pub use dynamics::{Body, Force};
pub use ground::{Follow, GroundMover, move_towards, turn_towards, yaw_of};
pub use kinematic::Kinematic;
pub use orbit::Orbit;
