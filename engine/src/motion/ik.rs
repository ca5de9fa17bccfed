//! Inverse kinematics and dynamics: from where a motion starts and ends,
//! solve the parameters that produce it; and two-bone limbs.

use glam::Vec2;

/// The constant velocity that goes from `from` at `t0` to `to` at `t1`
/// (seconds; zero acceleration). `None` when `t1 <= t0`.
pub fn constant_velocity(from: Vec2, to: Vec2, t0: f32, t1: f32) -> Option<Vec2> {
    (t1 > t0).then(|| (to - from) / (t1 - t0))
}

/// The constant acceleration that takes a body at `from` moving at `v0`
/// to `to` in `duration` seconds: `a = 2 (to − from − v0 T) / T²`.
pub fn constant_acceleration(from: Vec2, to: Vec2, v0: Vec2, duration: f32) -> Option<Vec2> {
    (duration > 0.0).then(|| 2.0 * (to - from - v0 * duration) / (duration * duration))
}

/// Inverse dynamics: the constant force on a body of `mass` that moves it
/// from `from` (moving at `v0`) to `to` in `duration` seconds, `F = m a`.
pub fn constant_force(mass: f32, from: Vec2, to: Vec2, v0: Vec2, duration: f32) -> Option<Vec2> {
    constant_acceleration(from, to, v0, duration).map(|a| a * mass)
}

/// A two-bone limb's pose: where the middle joint and the end are.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TwoBone {
    /// The middle joint (elbow, knee).
    pub joint: Vec2,
    /// The end (hand, foot).
    pub end: Vec2,
    /// True when the end is on the target; false when the target was out of
    /// reach and the limb points at it as far as it goes.
    pub reached: bool,
}

/// Analytic two-bone IK: a limb rooted at `root` with bones of `upper` and
/// `lower` length reaching for `target`, bending to the left of the
/// root→target line when `bend_left` (in y-down screen space, "left" of
/// travel), else to the right. Targets beyond `upper + lower`, or nearer
/// than `|upper − lower|`, are clamped to the reachable ring.
pub fn two_bone(root: Vec2, target: Vec2, upper: f32, lower: f32, bend_left: bool) -> TwoBone {
    let to = target - root;
    let dir = to.try_normalize().unwrap_or(Vec2::X);
    let (min, max) = ((upper - lower).abs(), upper + lower);
    let d = to.length();
    let reach = d.clamp(min, max);
    let reached = (reach - d).abs() <= 1e-4 * max.max(1.0);
    // Law of cosines: the angle at the root between the reach line and
    // the upper bone.
    let cos = if reach > 0.0 {
        ((upper * upper + reach * reach - lower * lower) / (2.0 * upper * reach)).clamp(-1.0, 1.0)
    } else {
        1.0
    };
    let angle = cos.acos() * if bend_left { -1.0 } else { 1.0 };
    let joint = root + Vec2::from_angle(angle).rotate(dir) * upper;
    let end = root + dir * reach;
    TwoBone {
        joint,
        end,
        reached,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::motion::{Body, Kinematic};

    /// Solved parameters reproduce the motion they were solved from.
    #[test]
    fn solved_parameters_arrive() {
        let v = constant_velocity(Vec2::new(0.0, 0.0), Vec2::new(120.0, 60.0), 1.0, 3.0).unwrap();
        assert_eq!(v, Vec2::new(60.0, 30.0));
        assert_eq!(constant_velocity(Vec2::ZERO, Vec2::ONE, 2.0, 2.0), None);

        let (from, to, v0) = (
            Vec2::new(10.0, 10.0),
            Vec2::new(210.0, -40.0),
            Vec2::new(20.0, 0.0),
        );
        let a = constant_acceleration(from, to, v0, 2.0).unwrap();
        let mut k = Kinematic {
            pos: from,
            vel: v0,
            acc: a,
        };
        for _ in 0..120 {
            k.step(1.0 / 60.0);
        }
        assert!((k.pos - to).length() < 1e-2, "{}", k.pos);

        // Inverse dynamics: the force, applied to a 3 kg body for 2 s.
        let f = constant_force(3.0, from, to, v0, 2.0).unwrap();
        assert_eq!(f, a * 3.0);
        let mut body = Body::new(from, 3.0);
        body.vel = v0;
        for _ in 0..120 {
            body.push(f);
            body.step(1.0 / 60.0);
        }
        // Semi-implicit Euler is ahead by a dt t / 2 under constant force.
        let bound = a.length() * (1.0 / 60.0) * 2.0 / 2.0 + 1e-2;
        assert!((body.pos - to).length() <= bound, "{} vs {to}", body.pos);
    }

    /// Reachable targets are hit with bones of the right lengths; far and
    /// near ones are clamped.
    #[test]
    fn two_bone_limb() {
        let root = Vec2::new(0.0, 0.0);
        let pose = two_bone(root, Vec2::new(50.0, 0.0), 30.0, 40.0, true);
        assert!(pose.reached);
        assert!((pose.joint.distance(root) - 30.0).abs() < 1e-3);
        assert!((pose.joint.distance(pose.end) - 40.0).abs() < 1e-3);
        assert!(pose.end.distance(Vec2::new(50.0, 0.0)) < 1e-3);
        // Bending the other way mirrors the joint across the reach line.
        let other = two_bone(root, Vec2::new(50.0, 0.0), 30.0, 40.0, false);
        assert!((other.joint.y + pose.joint.y).abs() < 1e-3 && pose.joint.y != 0.0);

        let far = two_bone(root, Vec2::new(0.0, 200.0), 30.0, 40.0, true);
        assert!(!far.reached);
        assert!(far.end.distance(Vec2::new(0.0, 70.0)) < 1e-3);
        let near = two_bone(root, Vec2::new(2.0, 0.0), 30.0, 40.0, true);
        assert!(!near.reached);
        assert!((near.end.length() - 10.0).abs() < 1e-3);
    }
}
