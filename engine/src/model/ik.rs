//! Inverse kinematics on a pose: a two-joint limb (hip, knee, foot;
//! shoulder, elbow, hand) reaching for a point, bending towards a pole,
//! and a joint turned to look at a point; each joint then held inside its
//! [`Limits`], so no solution leaves one outside them.

use glam::{Affine3A, Quat, Vec3};

use super::{Limit, Limits, Model, Pose};

/// How near a solve came to its target.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reach {
    /// The end's place afterwards, in the space `root` puts the model in.
    pub end: Vec3,
    /// How far the end is from the target.
    pub miss: f32,
    /// Whether it is on the target (within a thousandth of the limb's
    /// length): false when the target is out of reach, or the limits
    /// hold the limb short of it.
    pub reached: bool,
}

/// A node's rotation in the world `world` holds (scale taken out).
fn rotation_of(world: &Affine3A) -> Quat {
    world.to_scale_rotation_translation().1
}

/// Node `node`'s parent's world rotation in `world`, `root`'s for a top
/// node.
fn parent_rotation(model: &Model, world: &[Affine3A], node: usize, root: Affine3A) -> Quat {
    match model.nodes.get(node).and_then(|n| n.parent) {
        Some(p) => world.get(p).map_or(Quat::IDENTITY, rotation_of),
        None => rotation_of(&root),
    }
}

/// Turns node `node` in `pose` by the world turn `by` (applied after its
/// world rotation in `world`).
fn turn_world(
    model: &Model,
    pose: &mut Pose,
    world: &[Affine3A],
    node: usize,
    by: Quat,
    root: Affine3A,
) {
    let Some(w) = world.get(node) else {
        return;
    };
    let parent = parent_rotation(model, world, node, root);
    let local = parent.inverse() * by * rotation_of(w);
    pose.set_rotation(node, local.normalize());
}

/// Moves the limb `joints` (the upper joint, the lower, and the end: a
/// hip, a knee and a foot) of `pose` so the end reaches `target`, the
/// limb bending in the plane towards `pole` (where the knee or elbow
/// points), all in the space `root` puts the model in. The upper and
/// lower joints turn; then both are held inside `limits`. A target past
/// the limb's length is pointed at, the limb straight.
#[allow(clippy::too_many_arguments)]
pub fn two_bone(
    model: &Model,
    pose: &mut Pose,
    limits: &Limits,
    joints: [usize; 3],
    target: Vec3,
    pole: Vec3,
    root: Affine3A,
) -> Reach {
    let [upper, lower, end] = joints;
    let mut world = Vec::new();
    pose.world_into(model, root, &mut world);
    let at = |w: &[Affine3A], n: usize| w.get(n).map_or(Vec3::ZERO, |t| t.translation.into());
    let (a, b, c) = (at(&world, upper), at(&world, lower), at(&world, end));
    let (la, lb) = (a.distance(b), b.distance(c));
    let reach = |w: &[Affine3A]| {
        let e = at(w, end);
        let miss = e.distance(target);
        Reach {
            end: e,
            miss,
            reached: miss <= (la + lb) * 1e-3,
        }
    };
    if la <= f32::EPSILON || lb <= f32::EPSILON || !target.is_finite() {
        return reach(&world);
    }
    let to = target - a;
    let dir = to.try_normalize().unwrap_or((c - a).normalize_or(Vec3::Y));
    // Short of straight and of folded double, so the knee has a place.
    let d = to.length().clamp((la - lb).abs() + 1e-5, la + lb - 1e-5);
    // The bend: towards the pole, across the reach.
    let side = |v: Vec3| v - dir * v.dot(dir);
    let bend = side(pole - a)
        .try_normalize()
        .or_else(|| side(b - a).try_normalize())
        .unwrap_or_else(|| dir.any_orthonormal_vector());
    let cos_a = ((la * la + d * d - lb * lb) / (2.0 * la * d)).clamp(-1.0, 1.0);
    let knee = a + (dir * cos_a + bend * (1.0 - cos_a * cos_a).sqrt()) * la;
    let foot = a + dir * d;
    // The upper joint turns the lower one to its new place...
    let first = Quat::from_rotation_arc((b - a).normalize(), (knee - a).normalize());
    let hinge = match limits.get(lower) {
        Some(Limit::Hinge { min, max, .. }) => Some((min, max)),
        _ => None,
    };
    let twists = hinge_twists(
        pose,
        limits,
        &world,
        [upper, lower, end],
        first,
        [knee, foot],
    );
    if let (Some((min, max)), Some([plus, minus])) = (hinge, twists)
        && (plus.1.is_finite() || minus.1.is_finite())
    {
        // ...twisted about its bone so a hinged lower joint's axis
        // crosses the bend, which it then makes about that axis alone:
        // a hinge turned any other way would be cut back to its axis's
        // part of the turn and stop short. Of the two ways round, the
        // one whose angle the hinge allows (or comes nearer).
        let off = |angle: f32| {
            if angle.is_nan() {
                f32::INFINITY
            } else {
                (angle.clamp(min, max) - angle).abs()
            }
        };
        let (by, angle) = if off(plus.1) <= off(minus.1) {
            plus
        } else {
            minus
        };
        let h = match limits.get(lower) {
            Some(Limit::Hinge { axis, .. }) => axis.normalize_or(Vec3::X),
            _ => Vec3::X,
        };
        turn_world(model, pose, &world, upper, by * first, root);
        pose.set_rotation(
            lower,
            (limits.rest(lower) * Quat::from_axis_angle(h, angle)).normalize(),
        );
    } else {
        turn_world(model, pose, &world, upper, first, root);
        pose.world_into(model, root, &mut world);
        // ...and the lower joint the end to its.
        let (b1, c1) = (at(&world, lower), at(&world, end));
        if let (Some(from), Some(to)) = ((c1 - b1).try_normalize(), (foot - b1).try_normalize()) {
            turn_world(
                model,
                pose,
                &world,
                lower,
                Quat::from_rotation_arc(from, to),
                root,
            );
        }
    }
    limits.hold(pose, upper);
    limits.hold(pose, lower);
    pose.world_into(model, root, &mut world);
    reach(&world)
}

/// For a limb whose lower joint is a hinge, whose upper joint swings
/// by the world turn `first` to put the lower at `knee`: the two twists
/// about the upper bone that lay the hinge's axis across the bend to
/// `foot` (one each way round), each with the hinge angle that then
/// brings the end there. `None` without a hinge or the limb's nodes.
fn hinge_twists(
    pose: &Pose,
    limits: &Limits,
    world: &[Affine3A],
    [upper, lower, end]: [usize; 3],
    first: Quat,
    [knee, foot]: [Vec3; 2],
) -> Option<[(Quat, f32); 2]> {
    let Some(Limit::Hinge { axis, .. }) = limits.get(lower) else {
        return None;
    };
    let h = axis.try_normalize()?;
    let rest = limits.rest(lower);
    let upper_rot = first * rotation_of(world.get(upper)?);
    // The end's offset from the lower joint, in the lower joint's space.
    let bone = *pose.translations.get(end)? * *pose.scales.get(lower)?;
    let a: Vec3 = world.get(upper)?.translation.into();
    let u = (knee - a).normalize_or(Vec3::Y);
    let want = (foot - knee).normalize_or(u);
    let hinge_world = upper_rot * rest * h;
    let across = u.cross(want);
    let pick = |n: Vec3| -> (Quat, f32) {
        let (Some(from), Some(to)) = (side_of(hinge_world, u), n.try_normalize()) else {
            return (Quat::IDENTITY, f32::NAN);
        };
        let by = Quat::from_rotation_arc(from, to);
        // The end at the hinge's zero, then the turn about the axis that
        // brings it to the foot.
        let frame = by * upper_rot * rest;
        let axis = (frame * h).normalize();
        let (Some(zero), Some(goal)) = (side_of(frame * bone, axis), side_of(want, axis)) else {
            return (by, f32::NAN);
        };
        (by, axis.dot(zero.cross(goal)).atan2(zero.dot(goal)))
    };
    Some([pick(across), pick(-across)])
}

/// `v`'s part across unit `axis`, made unit (`None` when along it).
fn side_of(v: Vec3, axis: Vec3) -> Option<Vec3> {
    (v - axis * v.dot(axis)).try_normalize()
}

/// Turns node `joint` of `pose` so its axis `forward` (in its own space:
/// a head's face) points at `target`, in the space `root` puts the model
/// in, then holds it inside `limits`. Returns where the axis points
/// afterwards, as a unit vector.
pub fn look_at(
    model: &Model,
    pose: &mut Pose,
    limits: &Limits,
    joint: usize,
    forward: Vec3,
    target: Vec3,
    root: Affine3A,
) -> Vec3 {
    let mut world = Vec::new();
    pose.world_into(model, root, &mut world);
    let Some(w) = world.get(joint).copied() else {
        return forward;
    };
    let facing = (rotation_of(&w) * forward).normalize_or(Vec3::Z);
    if let Some(want) = (target - Vec3::from(w.translation)).try_normalize() {
        turn_world(
            model,
            pose,
            &world,
            joint,
            Quat::from_rotation_arc(facing, want),
            root,
        );
        limits.hold(pose, joint);
    }
    pose.world_into(model, root, &mut world);
    world
        .get(joint)
        .map_or(facing, |w| (rotation_of(w) * forward).normalize_or(facing))
}

/// The most rounds [`chain`] takes: each is a FABRIK solve of the
/// chain's points, turned into joint rotations and held to the limits.
const ROUNDS: usize = 8;
/// FABRIK passes a round.
const PASSES: usize = 12;

/// Moves the chain `joints` of `pose` (parent to child, the last its
/// end: a spine and head, a tail, an arm of several bones) so the end
/// reaches `target`, by FABRIK: the chain's points are pulled to the
/// target and back to the root in turn, keeping each bone's length, then
/// each joint is turned to point its bone at its new place and held
/// inside `limits`, and so again while that brings the end nearer. A
/// `pole` turns the chain's first bend towards it. All in the space
/// `root` puts the model in. A chain of fewer than two joints, or whose
/// joints are not each the child of the one before, moves nothing.
pub fn chain(
    model: &Model,
    pose: &mut Pose,
    limits: &Limits,
    joints: &[usize],
    target: Vec3,
    pole: Option<Vec3>,
    root: Affine3A,
) -> Reach {
    let mut world = Vec::new();
    pose.world_into(model, root, &mut world);
    let at = |w: &[Affine3A], n: usize| w.get(n).map_or(Vec3::ZERO, |t| t.translation.into());
    let linked = joints
        .windows(2)
        .all(|p| model.nodes.get(p[1]).and_then(|n| n.parent) == Some(p[0]));
    let points: Vec<Vec3> = joints.iter().map(|&j| at(&world, j)).collect();
    let lengths: Vec<f32> = points.windows(2).map(|p| p[0].distance(p[1])).collect();
    let total: f32 = lengths.iter().sum();
    let end = *joints.last().unwrap_or(&0);
    let reach = |w: &[Affine3A]| {
        let e = at(w, end);
        let miss = e.distance(target);
        Reach {
            end: e,
            miss,
            reached: miss <= total * 1e-3,
        }
    };
    if joints.len() < 2 || !linked || total <= f32::EPSILON || !target.is_finite() {
        return reach(&world);
    }
    let mut best = f32::INFINITY;
    for round in 0..ROUNDS {
        pose.world_into(model, root, &mut world);
        let mut p: Vec<Vec3> = joints.iter().map(|&j| at(&world, j)).collect();
        let base = p[0];
        // The first round bends towards the pole: the points turned
        // about the root-to-target line until the first bend faces it.
        if let (0, Some(pole), Some(axis)) = (round, pole, (target - base).try_normalize()) {
            let side = |v: Vec3| v - axis * v.dot(axis);
            if let (Some(from), Some(to)) = (
                side(p[1] - base).try_normalize(),
                side(pole - base).try_normalize(),
            ) {
                let turn = Quat::from_rotation_arc(from, to);
                for q in p.iter_mut().skip(1) {
                    *q = base + turn * (*q - base);
                }
            }
        }
        for _ in 0..PASSES {
            // To the target from the end...
            let last = p.len() - 1;
            p[last] = target;
            for i in (0..last).rev() {
                let dir = (p[i] - p[i + 1]).try_normalize().unwrap_or(Vec3::Y);
                p[i] = p[i + 1] + dir * lengths[i];
            }
            // ...and back to the root.
            p[0] = base;
            for i in 0..last {
                let dir = (p[i + 1] - p[i]).try_normalize().unwrap_or(Vec3::Y);
                p[i + 1] = p[i] + dir * lengths[i];
            }
            if p[last].distance(target) <= total * 1e-5 {
                break;
            }
        }
        // Each joint turned, root first, to point its bone at its place.
        for (i, &j) in joints.iter().enumerate().take(joints.len() - 1) {
            pose.world_into(model, root, &mut world);
            let (here, next) = (at(&world, j), at(&world, joints[i + 1]));
            if let (Some(from), Some(to)) = (
                (next - here).try_normalize(),
                (p[i + 1] - here).try_normalize(),
            ) {
                turn_world(
                    model,
                    pose,
                    &world,
                    j,
                    Quat::from_rotation_arc(from, to),
                    root,
                );
            }
            limits.hold(pose, j);
        }
        pose.world_into(model, root, &mut world);
        let miss = at(&world, end).distance(target);
        if miss <= total * 1e-4 || miss >= best - total * 1e-5 {
            break;
        }
        best = miss;
    }
    reach(&world)
}
