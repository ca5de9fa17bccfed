//! A 3D actor's arm: the joints of its model from shoulder to hand, held
//! in their limits, that the [`Goal::ReachFor`](super::Goal::ReachFor)
//! goal reaches with.

use std::sync::Arc;

use glam::{Affine3A, Vec2, Vec3};

use crate::model::{self, Limits, Model, Pose, Reach};

/// The joints of an actor's model that reach, the limits they keep, and
/// where the elbow points.
///
/// The stage judges from the arm's [`rest`](Arm::rest) pose whether a
/// stance reaches a point; the game bends its animated pose the same way
/// each tick with [`Actor::pose_reach`](super::Actor::pose_reach).
#[derive(Clone)]
pub struct Arm {
    /// The actor's model, in its own frame: the feet at the origin,
    /// facing +Z, +Y up (glTF's way).
    pub model: Arc<Model>,
    /// Node indices from the shoulder to the hand, each the child of the
    /// one before; the last is the hand, which reaches.
    pub joints: Vec<usize>,
    /// What each joint may do.
    pub limits: Limits,
    /// The point the elbow bends towards, in the model's frame (by
    /// default down and behind).
    pub pole: Vec3,
    /// The pose reaches are judged from: the model at rest unless set.
    pub rest: Pose,
}

// By hand: an actor (and a stage) printed for a message should not
// print the whole model and its rest pose.
impl std::fmt::Debug for Arm {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Arm")
            .field("model", &self.model.path)
            .field("joints", &self.joints)
            .field("pole", &self.pole)
            .finish_non_exhaustive()
    }
}

impl Arm {
    /// The arm `joints` (shoulder to hand) of `model`, under `limits`.
    pub fn new(model: Arc<Model>, joints: Vec<usize>, limits: Limits) -> Arm {
        let rest = Pose::rest(&model);
        let mut arm = Arm {
            model,
            joints,
            limits,
            pole: Vec3::ZERO,
            rest,
        };
        arm.pole = arm.shoulder() + Vec3::new(0.0, -2.0, -1.0) * arm.length().max(f32::EPSILON);
        arm
    }

    /// The arm, its elbow bending towards `pole` (in the model's frame).
    pub fn with_pole(mut self, pole: Vec3) -> Arm {
        self.pole = pole;
        self
    }

    /// The shoulder's place in the model's frame, at rest.
    pub fn shoulder(&self) -> Vec3 {
        let world = self.rest.world(&self.model);
        self.joints
            .first()
            .and_then(|&j| world.get(j))
            .map_or(Vec3::ZERO, |w| w.translation.into())
    }

    /// The arm's length at rest: its bones end to end.
    pub fn length(&self) -> f32 {
        let world = self.rest.world(&self.model);
        let at = |j: usize| {
            world
                .get(j)
                .map_or(Vec3::ZERO, |w| Vec3::from(w.translation))
        };
        self.joints
            .windows(2)
            .map(|p| at(p[0]).distance(at(p[1])))
            .sum()
    }

    /// Bends `pose` so the hand reaches `target` (in the world `root`
    /// puts the model in), each joint kept in its limits: the two-bone
    /// solve for a shoulder, elbow and hand, FABRIK for longer arms.
    pub fn reach(&self, pose: &mut Pose, root: Affine3A, target: Vec3) -> Reach {
        let pole = root.transform_point3(self.pole);
        match self.joints[..] {
            [shoulder, elbow, hand] => model::two_bone(
                &self.model,
                pose,
                &self.limits,
                [shoulder, elbow, hand],
                target,
                pole,
                root,
            ),
            _ => model::chain(
                &self.model,
                pose,
                &self.limits,
                &self.joints,
                target,
                Some(pole),
                root,
            ),
        }
    }

    /// Whether the arm, from its rest pose, reaches `target` with the
    /// model placed at `root`.
    pub fn reaches(&self, root: Affine3A, target: Vec3) -> bool {
        let mut pose = self.rest.clone();
        self.reach(&mut pose, root, target).reached
    }

    /// Bends `pose` a `weight` of the way (0 to 1) from where it stands
    /// towards reaching `target`: each joint of the arm turned by that
    /// part of the way, so a reach eases in over ticks. At weight 1 it is
    /// [`reach`](Arm::reach).
    pub fn reach_part(&self, pose: &mut Pose, root: Affine3A, target: Vec3, weight: f32) {
        let weight = weight.clamp(0.0, 1.0);
        if weight <= 0.0 {
            return;
        }
        let mut full = pose.clone();
        self.reach(&mut full, root, target);
        for &j in &self.joints {
            let (Some(&from), Some(&to)) = (pose.rotations.get(j), full.rotations.get(j)) else {
                continue;
            };
            pose.set_rotation(j, from.slerp(to, weight).normalize());
            // Both ends keep the limits; a turn part of the way between
            // them may leave a cone's edge, so it is held again.
            self.limits.hold(pose, j);
        }
    }
}

/// Where a model stands in a 3D world whose ground is the floor: floor
/// point (x, y) is world (x, 0, y), +Y up; `heading` is the angle from
/// the floor's +x towards its +y that the model's +Z faces. On a floor
/// whose boxes carry heights, raise it by
/// [`Floor::height_at`](super::Floor::height_at), as
/// [`Actor::root`](super::Actor::root) does.
pub fn ground_root(pos: Vec2, heading: f32) -> Affine3A {
    Affine3A::from_rotation_translation(
        glam::Quat::from_rotation_y(std::f32::consts::FRAC_PI_2 - heading),
        Vec3::new(pos.x, 0.0, pos.y),
    )
}

/// The floor point under world point `p` (its x and z).
pub(super) fn on_floor(p: Vec3) -> Vec2 {
    Vec2::new(p.x, p.z)
}
