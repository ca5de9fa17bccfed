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
//!   a given time ([`ik::constant_force`]).

mod direct;
mod dynamics;
pub mod ik;
mod kinematic;

pub use direct::{BouncingBall, Direct, SinePath};
pub use dynamics::{Body, Force};
pub use kinematic::Kinematic;
