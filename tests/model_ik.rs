//! Joint limits and IK: a hinge keeps only its axis's turn, in range; a
//! ball its swing inside the cone; a leg reaches a point, its knee
//! towards the pole; out of reach it points straight at it; and a knee
//! limited to a small bend stops short, inside its limit, saying so.

#[path = "support/gltf.rs"]
mod gltf_writer;

use zoetrope::glam::{Affine3A, Quat, Vec3};
use zoetrope::model::{Limit, Limits, Model, Pose, Reach, look_at, two_bone};

/// A hip a metre up, a knee half a metre below it, a foot half a metre
/// below that, and a head on the hip (nodes 0, 1, 2, 3).
fn leg() -> Model {
    Model::skeleton(&[
        ("hip", None, Vec3::Y),
        ("knee", Some(0), Vec3::new(0.0, -0.5, 0.0)),
        ("foot", Some(1), Vec3::new(0.0, -0.5, 0.0)),
        ("head", Some(0), Vec3::new(0.0, 0.6, 0.0)),
    ])
}

/// The leg of `model` from rest reaching `target`, its knee towards
/// `pole`, under `limits`.
fn leg_reach(model: &Model, limits: &Limits, target: Vec3, pole: Vec3) -> (Pose, Reach) {
    let mut pose = Pose::rest(model);
    let r = two_bone(
        model,
        &mut pose,
        limits,
        [0, 1, 2],
        target,
        pole,
        Affine3A::IDENTITY,
    );
    (pose, r)
}

fn foot(model: &Model, pose: &Pose) -> Vec3 {
    pose.world(model)[2].translation.into()
}

#[test]
fn a_hinge_keeps_its_axis_in_range() {
    let hinge = Limit::Hinge {
        axis: Vec3::X,
        min: 0.0,
        max: 1.0,
    };
    let rest = Quat::IDENTITY;
    // Inside: as it is.
    let r = Quat::from_rotation_x(0.5);
    assert!(hinge.clamp(rest, r).abs_diff_eq(r, 1e-6));
    // Past the end: at the end; the other way: at the start.
    assert!(
        hinge
            .clamp(rest, Quat::from_rotation_x(1.4))
            .abs_diff_eq(Quat::from_rotation_x(1.0), 1e-6)
    );
    assert!(
        hinge
            .clamp(rest, Quat::from_rotation_x(-0.3))
            .abs_diff_eq(rest, 1e-6)
    );
    // A turn about another axis as well: only the hinge's part is kept.
    let mixed = Quat::from_rotation_y(0.4) * Quat::from_rotation_x(0.6);
    let held = hinge.clamp(rest, mixed);
    let (axis, angle) = held.to_axis_angle();
    assert!(
        axis.abs_diff_eq(Vec3::X, 1e-5) && (angle - 0.6).abs() < 0.05,
        "{axis} {angle}"
    );
    // Relative to the rest rotation, not to none.
    let rest = Quat::from_rotation_z(0.3);
    let held = hinge.clamp(rest, rest * Quat::from_rotation_x(2.0));
    assert!(held.abs_diff_eq(rest * Quat::from_rotation_x(1.0), 1e-6));
    assert_eq!(Limit::Fixed.clamp(rest, Quat::from_rotation_y(1.0)), rest);
}

#[test]
fn a_ball_keeps_its_swing_in_the_cone() {
    let ball = Limit::Ball {
        axis: Vec3::NEG_Y,
        cone: 0.5,
        twist_min: -0.2,
        twist_max: 0.2,
    };
    let rest = Quat::IDENTITY;
    // A swing of 1.2 about X, twisted 0.6 about the bone: the swing held
    // to the cone's 0.5, the twist to 0.2.
    let r = Quat::from_rotation_x(1.2) * Quat::from_axis_angle(Vec3::NEG_Y, 0.6);
    let held = ball.clamp(rest, r);
    let want = Quat::from_rotation_x(0.5) * Quat::from_axis_angle(Vec3::NEG_Y, 0.2);
    assert!(held.abs_diff_eq(want, 1e-5), "{held} for {want}");
    let bone = held * Vec3::NEG_Y;
    assert!((bone.angle_between(Vec3::NEG_Y) - 0.5).abs() < 1e-5);
    let small = Quat::from_rotation_z(0.3);
    assert!(ball.clamp(rest, small).abs_diff_eq(small, 1e-6));
    assert!(ball.allows(rest, small, 1e-4) && !ball.allows(rest, r, 1e-4));
}

/// A target in reach: the foot lands on it, the knee bent towards the
/// pole in front (+Z), the limb's lengths kept.
#[test]
fn a_leg_reaches_a_point_with_its_knee_to_the_pole() {
    let model = leg();
    let mut pose = Pose::rest(&model);
    let limits = Limits::new(&model);
    let target = Vec3::new(0.3, 0.35, 0.1);
    let pole = Vec3::new(0.0, 0.5, 2.0);
    let r = two_bone(
        &model,
        &mut pose,
        &limits,
        [0, 1, 2],
        target,
        pole,
        Affine3A::IDENTITY,
    );
    assert!(r.reached && r.miss < 1e-4, "{r:?}");
    assert!(foot(&model, &pose).abs_diff_eq(target, 1e-4));
    let world = pose.world(&model);
    let (hip, knee) = (
        Vec3::from(world[0].translation),
        Vec3::from(world[1].translation),
    );
    assert!((hip.distance(knee) - 0.5).abs() < 1e-5);
    assert!(knee.z > 0.2, "the knee forward: {knee}");
    // Under an instance placed elsewhere: the same in its space.
    let mut pose = Pose::rest(&model);
    let root =
        Affine3A::from_rotation_translation(Quat::from_rotation_y(1.0), Vec3::new(5.0, 0.0, 2.0));
    let r = two_bone(
        &model,
        &mut pose,
        &limits,
        [0, 1, 2],
        root.transform_point3(target),
        root.transform_point3(pole),
        root,
    );
    assert!(r.reached, "{r:?}");
}

/// A knee that bends about one axis only reaches a point off to the
/// side: the hip twists so the knee's axis crosses the bend, rather than
/// the knee bending in the pole's plane and its limit cutting that back.
#[test]
fn a_hinged_knee_reaches_aside_with_the_hip_twisted() {
    let model = leg();
    for (target, pole) in [
        (Vec3::new(0.3, 0.35, 0.1), Vec3::new(0.0, 0.5, 2.0)),
        (Vec3::new(-0.4, 0.5, 0.3), Vec3::new(-1.0, 0.8, 1.0)),
    ] {
        let mut limits = Limits::new(&model);
        limits.set(
            0,
            Limit::Ball {
                axis: Vec3::NEG_Y,
                cone: 2.0,
                twist_min: -1.2,
                twist_max: 1.2,
            },
        );
        limits.set(
            1,
            Limit::Hinge {
                axis: Vec3::X,
                min: 0.0,
                max: 2.5,
            },
        );
        let (pose, r) = leg_reach(&model, &limits, target, pole);
        assert!(r.reached, "{target}: {r:?}");
        assert!(foot(&model, &pose).abs_diff_eq(target, 1e-3));
        assert_eq!(limits.broken(&pose, 1e-4), Vec::<usize>::new());
        // The knee's turn is about its own X alone.
        let (axis, angle) = pose.rotations[1].to_axis_angle();
        assert!(
            angle < 1e-4 || axis.abs().abs_diff_eq(Vec3::X, 1e-4),
            "{axis}"
        );
    }
}

/// Out of reach: the leg points straight at the target and says it
/// missed, by the distance past its length.
#[test]
fn out_of_reach_points_straight_and_fails() {
    let model = leg();
    let mut pose = Pose::rest(&model);
    let limits = Limits::new(&model);
    let target = Vec3::new(0.0, 1.0, 4.0);
    let r = two_bone(
        &model,
        &mut pose,
        &limits,
        [0, 1, 2],
        target,
        Vec3::Y * 3.0,
        Affine3A::IDENTITY,
    );
    assert!(!r.reached);
    assert!((r.miss - 3.0).abs() < 1e-3, "{r:?}");
    assert!(r.end.abs_diff_eq(Vec3::new(0.0, 1.0, 1.0), 1e-3), "{r:?}");
}

/// A knee that bends back by half a radian at most cannot fold the leg
/// up to a target near the hip: the solve stops with the knee at its
/// limit, every joint inside its limits, and says it missed.
#[test]
fn limits_hold_the_solution_and_the_miss_is_reported() {
    let model = leg();
    let mut limits = Limits::new(&model);
    limits.set(
        1,
        Limit::Hinge {
            axis: Vec3::X,
            min: -0.5,
            max: 0.0,
        },
    );
    limits.set(
        0,
        Limit::Ball {
            axis: Vec3::NEG_Y,
            cone: 1.6,
            twist_min: -0.1,
            twist_max: 0.1,
        },
    );
    let mut free = Pose::rest(&model);
    let target = Vec3::new(0.0, 0.7, 0.3);
    let pole = Vec3::new(0.0, 0.8, 2.0);
    let solved = two_bone(
        &model,
        &mut free,
        &Limits::new(&model),
        [0, 1, 2],
        target,
        pole,
        Affine3A::IDENTITY,
    );
    assert!(solved.reached, "reachable without limits: {solved:?}");
    assert!(
        !limits.broken(&free, 1e-4).is_empty(),
        "the free knee bends past the limit"
    );
    let (pose, r) = leg_reach(&model, &limits, target, pole);
    assert!(!r.reached && r.miss > 0.05, "{r:?}");
    assert_eq!(limits.broken(&pose, 1e-4), Vec::<usize>::new());
    let knee = pose.rotations[1];
    let bend = 2.0 * knee.x.atan2(knee.w);
    assert!((-0.5 - 1e-4..=1e-4).contains(&bend), "{bend}");
}

/// The head turns to look at a point, within its limit.
#[test]
fn a_head_looks_at_a_point_within_its_limit() {
    let model = leg();
    let mut pose = Pose::rest(&model);
    let mut limits = Limits::new(&model);
    let target = Vec3::new(3.0, 1.6, 3.0);
    let facing = look_at(
        &model,
        &mut pose,
        &limits,
        3,
        Vec3::Z,
        target,
        Affine3A::IDENTITY,
    );
    assert!(
        facing.abs_diff_eq(Vec3::new(1.0, 0.0, 1.0).normalize(), 1e-4),
        "{facing}"
    );
    // Held to a turn of 0.4 about +Y.
    limits.set(
        3,
        Limit::Hinge {
            axis: Vec3::Y,
            min: -0.4,
            max: 0.4,
        },
    );
    let mut pose = Pose::rest(&model);
    let facing = look_at(
        &model,
        &mut pose,
        &limits,
        3,
        Vec3::Z,
        target,
        Affine3A::IDENTITY,
    );
    assert!(
        facing.abs_diff_eq(Quat::from_rotation_y(0.4) * Vec3::Z, 1e-4),
        "{facing}"
    );
}

/// A limits file: one joint a line, read into limits; mistakes are
/// errors at their line and column.
#[test]
fn limits_files_are_read_and_their_mistakes_placed() {
    let model = leg();
    let text = "# the leg\nhinge knee axis 1 0 0 range -2.4 0\nball hip axis 0 -1 0 cone 1.2 twist -0.3 0.3\nfixed \"head\"\n";
    let limits = Limits::parse(&model, "leg.limits", text).unwrap();
    assert_eq!(
        limits.get(1),
        Some(Limit::Hinge {
            axis: Vec3::X,
            min: -2.4,
            max: 0.0
        })
    );
    assert!(matches!(limits.get(0), Some(Limit::Ball { cone, .. }) if cone == 1.2));
    assert_eq!(limits.get(3), Some(Limit::Fixed));
    assert_eq!(limits.get(2), None);
    let err = |text: &str| {
        Limits::parse(&model, "bad.limits", text)
            .unwrap_err()
            .to_string()
    };
    let e = err("hinge shin axis 1 0 0 range 0 1\n");
    assert!(
        e.contains("bad.limits:1:7") && e.contains("has no node named \"shin\""),
        "{e}"
    );
    let e = err("\nhinge knee axis 1 0 0 range 1 0\n");
    assert!(
        e.contains("bad.limits:2:1") && e.contains("least turn is past its most"),
        "{e}"
    );
    let e = err("fixed knee\nfixed knee\n");
    assert!(
        e.contains("bad.limits:2:7") && e.contains("limited twice"),
        "{e}"
    );
    let e = err("twist knee\n");
    assert!(
        e.contains("bad.limits:1:1") && e.contains("expected `hinge`, `ball` or `fixed`"),
        "{e}"
    );
    let e = err("ball hip axis 0 -1 0 cone\n");
    assert!(
        e.contains("bad.limits:1:") && e.contains("the cone's angle"),
        "{e}"
    );
    let e = err("hinge knee axis 0 0 0 range 0 1 extra\n");
    assert!(e.contains("bad.limits:1:"), "{e}");
}

/// A tail of five joints half a unit apart up +Y (nodes 0 to 4).
fn tail() -> Model {
    let names = ["t0", "t1", "t2", "t3", "t4"];
    let joints: Vec<_> = (0..5usize)
        .map(|i| {
            let at = if i == 0 { Vec3::ZERO } else { Vec3::Y * 0.5 };
            (names[i], i.checked_sub(1), at)
        })
        .collect();
    Model::skeleton(&joints)
}

/// An N-joint chain (FABRIK): the end reaches a point in reach, every
/// bone keeping its length, bending towards the pole; points straight at
/// one out of reach; and under limits stops short, inside them.
#[test]
fn a_chain_of_joints_reaches_under_its_limits() {
    use zoetrope::model::chain;
    let model = tail();
    let joints = [0, 1, 2, 3, 4];
    let free = Limits::new(&model);
    let mut pose = Pose::rest(&model);
    let target = Vec3::new(0.9, 1.1, 0.4);
    let r = chain(
        &model,
        &mut pose,
        &free,
        &joints,
        target,
        Some(Vec3::new(3.0, 1.0, 0.0)),
        Affine3A::IDENTITY,
    );
    assert!(r.reached && r.miss < 2e-3, "{r:?}");
    let world = pose.world(&model);
    for i in 0..4 {
        let d = Vec3::from(world[i].translation).distance(world[i + 1].translation.into());
        assert!((d - 0.5).abs() < 1e-4, "bone {i}: {d}");
    }
    let mid: Vec3 = world[2].translation.into();
    assert!(mid.x > 0.0, "bent towards the pole: {mid}");
    // Out of reach: straight at it, two units long.
    let mut pose = Pose::rest(&model);
    let r = chain(
        &model,
        &mut pose,
        &free,
        &joints,
        Vec3::new(0.0, 0.0, 10.0),
        None,
        Affine3A::IDENTITY,
    );
    assert!(!r.reached && (r.miss - 8.0).abs() < 1e-2, "{r:?}");
    assert!(r.end.abs_diff_eq(Vec3::new(0.0, 0.0, 2.0), 1e-2), "{r:?}");
    // Each joint bends 0.3 rad at most about +Z: the end cannot curl
    // down beside the root.
    let mut limits = Limits::new(&model);
    for j in 1..4 {
        limits.set(
            j,
            Limit::Hinge {
                axis: Vec3::Z,
                min: -0.3,
                max: 0.3,
            },
        );
    }
    let mut pose = Pose::rest(&model);
    let low = Vec3::new(0.8, 0.2, 0.0);
    let r = chain(
        &model,
        &mut pose,
        &limits,
        &joints,
        low,
        None,
        Affine3A::IDENTITY,
    );
    assert!(!r.reached && r.miss > 0.1, "{r:?}");
    assert_eq!(limits.broken(&pose, 1e-4), Vec::<usize>::new());
    let mut unlimited = Pose::rest(&model);
    let r = chain(
        &model,
        &mut unlimited,
        &free,
        &joints,
        low,
        None,
        Affine3A::IDENTITY,
    );
    assert!(r.reached, "reachable without the limits: {r:?}");
}

/// A leg written as a file, its knee's limit in the node's extras (and
/// the hip's extras saying something else): read into `Model::limits`,
/// where `Limits::new` starts; a limits file's line for the knee replaces
/// it; a mistake in the extras is an error naming the node, at its
/// column.
#[test]
fn limits_are_read_from_node_extras() {
    use serde_json::json;
    let leg = |knee_extras: serde_json::Value| {
        let mut w = gltf_writer::Writer::new();
        let foot = w.node(json!({"name": "foot", "translation": [0.0, -0.5, 0.0]}));
        let knee = w.node(json!({"name": "knee", "translation": [0.0, -0.5, 0.0],
            "children": [foot], "extras": knee_extras}));
        let hip = w.node(json!({"name": "hip", "translation": [0.0, 1.0, 0.0],
            "children": [knee], "extras": {"note": "not a limit"}}));
        w.root(hip);
        Model::from_bytes(&w.glb(), "leg.glb", None)
    };
    let model = leg(json!({"limit": "hinge axis 1 0 0 range -2.4 0"})).unwrap();
    let hinge = Limit::Hinge {
        axis: Vec3::X,
        min: -2.4,
        max: 0.0,
    };
    assert_eq!(model.limits, [(1, hinge)]);
    assert_eq!(Limits::new(&model).get(1), Some(hinge));
    assert_eq!(
        Limits::new(&model).get(2),
        None,
        "the hip's extras hold none"
    );
    // A limits file's line replaces it, and is not "limited twice".
    let file = Limits::parse(&model, "leg.limits", "hinge knee axis 1 0 0 range -1 0\n").unwrap();
    assert_eq!(
        file.get(1),
        Some(Limit::Hinge {
            axis: Vec3::X,
            min: -1.0,
            max: 0.0
        })
    );
    let err = |extras| leg(extras).unwrap_err().to_string();
    let e = err(json!({"limit": "hinge axis 0 0 0 range 0 1"}));
    assert!(
        e.contains("leg.glb: node 1's extras.limit:1:1") && e.contains("the axis is no direction"),
        "{e}"
    );
    let e = err(json!({"limit": "hinge axis 1 0 0 range 0"}));
    assert!(e.contains("node 1's extras.limit:1:"), "{e}");
    let e = err(json!({"limit": 3}));
    assert!(e.contains("node 1's extras.limit is not a string"), "{e}");
}
