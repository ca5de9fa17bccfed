//! Articulated bodies (the seed's parameterized systems): each joint's
//! degrees of freedom and their limits, relative to how it stands at
//! rest, and a pose's joints held inside them.

use glam::{Quat, Vec3};

use super::{Model, Pose};

/// How a joint may turn from its rest rotation, in its parent's space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Limit {
    /// Not at all.
    Fixed,
    /// About one axis only (an elbow, a knee), by `min` to `max` radians.
    Hinge {
        /// The axis, in the joint's own space at rest (made unit).
        axis: Vec3,
        /// The least turn, radians.
        min: f32,
        /// The most turn, radians.
        max: f32,
    },
    /// Any way within a cone about the bone (a shoulder, a hip), and
    /// twisted about it within a range.
    Ball {
        /// The bone's way (towards its child), in the joint's own space at
        /// rest (made unit).
        axis: Vec3,
        /// How far the bone may swing from `axis`, radians.
        cone: f32,
        /// The least twist about the bone, radians.
        twist_min: f32,
        /// The most twist about the bone, radians.
        twist_max: f32,
    },
}

/// The turn of `q` about unit `axis` (its twist), in -π..π.
fn twist_angle(q: Quat, axis: Vec3) -> f32 {
    let along = Vec3::new(q.x, q.y, q.z).dot(axis);
    let a = 2.0 * along.atan2(q.w);
    // atan2 of the half angle gives -2π..2π: back to -π..π.
    let pi = std::f32::consts::PI;
    if a > pi {
        a - 2.0 * pi
    } else if a < -pi {
        a + 2.0 * pi
    } else {
        a
    }
}

/// `x` held to `min..=max`, where the range is in order (a reversed or
/// NaN range holds it at `min`... or leaves it, for NaN).
fn hold(x: f32, min: f32, max: f32) -> f32 {
    if min <= max { x.clamp(min, max) } else { min }
}

impl Limit {
    /// `rotation` (a joint's, in its parent's space) moved to the nearest
    /// turn from `rest` this limit allows: a hinge keeps only its axis's
    /// part of the turn, in range; a ball its swing within the cone and
    /// its twist in range.
    pub fn clamp(&self, rest: Quat, rotation: Quat) -> Quat {
        let turn = rest.inverse() * rotation;
        let allowed = match *self {
            Limit::Fixed => Quat::IDENTITY,
            Limit::Hinge { axis, min, max } => {
                let Some(axis) = axis.try_normalize() else {
                    return rest;
                };
                Quat::from_axis_angle(axis, hold(twist_angle(turn, axis), min, max))
            }
            Limit::Ball {
                axis,
                cone,
                twist_min,
                twist_max,
            } => {
                let Some(axis) = axis.try_normalize() else {
                    return rest;
                };
                // turn = swing * twist, the twist about the bone.
                let angle = twist_angle(turn, axis);
                let twist = Quat::from_axis_angle(axis, angle);
                let swing = turn * twist.inverse();
                let (swing_axis, swing_angle) = swing.to_axis_angle();
                let swing_angle = if swing_angle > std::f32::consts::PI {
                    swing_angle - std::f32::consts::TAU
                } else {
                    swing_angle
                };
                let cone = cone.max(0.0);
                let swing = if swing_angle.abs() > cone && swing_axis.is_finite() {
                    Quat::from_axis_angle(swing_axis, cone * swing_angle.signum())
                } else {
                    swing
                };
                swing * Quat::from_axis_angle(axis, hold(angle, twist_min, twist_max))
            }
        };
        (rest * allowed).normalize()
    }

    /// Whether `rotation` is inside this limit (within `slack` radians).
    pub fn allows(&self, rest: Quat, rotation: Quat, slack: f32) -> bool {
        let held = self.clamp(rest, rotation);
        held.angle_between(rotation) <= slack
    }
}

/// The limits of a model's joints, by node; a node with none turns
/// freely.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Limits {
    by_node: Vec<Option<Limit>>,
    /// Each node's rest rotation, what its limit is relative to.
    rest: Vec<Quat>,
}

impl Limits {
    /// No limits yet, for `model`'s nodes.
    pub fn new(model: &Model) -> Limits {
        let rest = Pose::rest(model);
        Limits {
            by_node: vec![None; model.nodes.len()],
            rest: rest.rotations,
        }
    }

    /// Limits node `node` (nothing for a node the model lacks).
    pub fn set(&mut self, node: usize, limit: Limit) {
        if let Some(l) = self.by_node.get_mut(node) {
            *l = Some(limit);
        }
    }

    /// Node `node`'s limit.
    pub fn get(&self, node: usize) -> Option<Limit> {
        self.by_node.get(node).copied().flatten()
    }

    /// Node `node`'s rotation in `pose` held inside its limit.
    pub fn hold(&self, pose: &mut Pose, node: usize) {
        if let (Some(limit), Some(&rest), Some(&r)) = (
            self.get(node),
            self.rest.get(node),
            pose.rotations.get(node),
        ) {
            let held = limit.clamp(rest, r);
            if held != r {
                pose.set_rotation(node, held);
            }
        }
    }

    /// Every limited joint of `pose` held inside its limit.
    pub fn hold_all(&self, pose: &mut Pose) {
        for node in 0..self.by_node.len() {
            self.hold(pose, node);
        }
    }

    /// The joints `pose` holds outside their limits (beyond `slack`
    /// radians), by node: what a clip that breaks them shows.
    pub fn broken(&self, pose: &Pose, slack: f32) -> Vec<usize> {
        (0..self.by_node.len())
            .filter(
                |&n| match (self.get(n), self.rest.get(n), pose.rotations.get(n)) {
                    (Some(l), Some(&rest), Some(&r)) => !l.allows(rest, r, slack),
                    _ => false,
                },
            )
            .collect()
    }
}
