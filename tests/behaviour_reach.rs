//! The "reach for" goal: a 3D actor on the stage reaches a point with its
//! arm, stepping closer first when it stands too far; its joints stay in
//! their limits; a point no stance reaches fails at once, unmoved.

use std::sync::Arc;

use zoetrope::behaviour::{
    Actor, Arm, Commands, Event, Goal, GoalFailure, REACH_TICKS, Reaching, Stage, Status,
};
use zoetrope::glam::{Vec2, Vec3};
use zoetrope::model::{Limit, Limits, Model, Pose};

/// A body at the feet, a shoulder 1.4 up and 0.25 to the side, an elbow
/// and a hand each 0.3 below (nodes 0 to 3): an arm 0.6 long.
fn body() -> Arc<Model> {
    Arc::new(Model::skeleton(&[
        ("body", None, Vec3::ZERO),
        ("shoulder", Some(0), Vec3::new(0.25, 1.4, 0.0)),
        ("elbow", Some(1), Vec3::new(0.0, -0.3, 0.0)),
        ("hand", Some(2), Vec3::new(0.0, -0.3, 0.0)),
    ]))
}

/// A shoulder that swings almost anywhere, an elbow that bends forward.
fn human(model: &Model) -> Limits {
    let mut limits = Limits::new(model);
    limits.set(
        1,
        Limit::Ball {
            axis: -Vec3::Y,
            cone: 2.8,
            twist_min: -0.5,
            twist_max: 0.5,
        },
    );
    limits.set(
        2,
        Limit::Hinge {
            axis: Vec3::X,
            min: -2.5,
            max: 0.0,
        },
    );
    limits
}

/// A stage of a 20 by 20 lawn about the origin, the hero at its middle
/// facing +x (east), walking 0.05 a tick.
fn stage(limits: impl Fn(&Model) -> Limits) -> Stage {
    let mut stage = Stage::new(
        "box lawn 1  -10 -10  10 -10  10 10  -10 10"
            .parse()
            .unwrap(),
    );
    let model = body();
    let arm = Arm::new(model.clone(), vec![1, 2, 3], limits(&model));
    let mut hero = Actor::new("hero", Vec2::ZERO).with_arm(arm);
    hero.walk_speed = 0.05;
    hero.heading = 0.0;
    stage.add_actor(hero);
    stage
}

/// Ticks until the hero is idle (at most `most` ticks); the events.
fn run(stage: &mut Stage, most: usize) -> Vec<Event> {
    let mut events = Vec::new();
    for _ in 0..most {
        stage.tick(&mut events);
        if !stage.actors[0].busy() {
            break;
        }
    }
    events
}

/// The hand's place when the hero's rest pose is bent by its reach.
fn hand(stage: &Stage) -> (Vec3, Pose) {
    let hero = &stage.actors[0];
    let arm = hero.arm.as_ref().unwrap();
    let mut pose = Pose::rest(&arm.model);
    hero.pose_reach(&mut pose);
    let mut world = Vec::new();
    pose.world_into(&arm.model, hero.root(), &mut world);
    (world[3].translation.into(), pose)
}

#[test]
fn a_point_in_reach_is_reached_where_it_stands() {
    let mut stage = stage(human);
    // Facing +x the shoulder is at (0, 1.4, -0.25): this is 0.45 from it.
    let point = Vec3::new(0.4, 1.2, -0.25);
    stage.command(stage.actor("hero").unwrap(), Goal::ReachFor(point));
    let mut events = Vec::new();
    for k in 1..=REACH_TICKS {
        stage.tick(&mut events);
        let hero = &stage.actors[0];
        // The hand rises a twentieth of the way a tick.
        assert_eq!(
            hero.reaching,
            Some(Reaching {
                point,
                weight: k as f32 / REACH_TICKS as f32
            }),
            "tick {k}"
        );
        let reached = events.iter().any(|e| matches!(e, Event::Reached { .. }));
        assert_eq!(reached, k == REACH_TICKS, "tick {k}");
    }
    let hero = &stage.actors[0];
    assert_eq!(hero.pos, Vec2::ZERO, "no step needed");
    // Printed, the arm names its model and joints, not all it holds.
    let printed = format!("{:?}", hero.arm.as_ref().unwrap());
    assert!(
        printed.starts_with("Arm { model: \"skeleton\", joints: [1, 2, 3]"),
        "{printed}"
    );
    assert_eq!(hero.status, Status::Succeeded);
    let (at, pose) = hand(&stage);
    assert!(at.distance(point) < 1e-3, "hand at {at}");
    let limits = &hero.arm.as_ref().unwrap().limits;
    assert!(limits.broken(&pose, 1e-4).is_empty());
    // Halfway up the hand is between where it hung and the point.
    let mut half = stage.actors[0].clone();
    half.reaching = Some(Reaching { point, weight: 0.5 });
    let arm = half.arm.as_ref().unwrap();
    let mut pose = Pose::rest(&arm.model);
    half.pose_reach(&mut pose);
    let mut world = Vec::new();
    pose.world_into(&arm.model, half.root(), &mut world);
    let mid = Vec3::from(world[3].translation);
    let hung = Vec3::new(0.0, 0.8, -0.25);
    assert!(mid.distance(point) > 0.05 && mid.distance(hung) > 0.05);
    assert!(limits.broken(&pose, 1e-4).is_empty());
}

#[test]
fn it_steps_closer_first_then_reaches() {
    let mut stage = stage(human);
    let point = Vec3::new(5.0, 1.3, 2.0);
    stage.command(stage.actor("hero").unwrap(), Goal::ReachFor(point));
    let events = run(&mut stage, 400);
    let hero = &stage.actors[0];
    assert_eq!(hero.status, Status::Succeeded);
    let arrived = events
        .iter()
        .position(|e| matches!(e, Event::Arrived { .. }))
        .expect("walked");
    let reached = events
        .iter()
        .position(|e| matches!(e, Event::Reached { at, .. } if *at == point))
        .expect("reached");
    assert!(arrived < reached);
    // It walked most of the 5.4 towards the point, and stands within an
    // arm and a shoulder of it, facing it.
    let feet = Vec2::new(point.x, point.z);
    let left = hero.pos.distance(feet);
    assert!(left < 0.6 + 0.25 && left > 0.1, "stands {left} away");
    let facing = Vec2::from_angle(hero.heading);
    assert!(facing.dot((feet - hero.pos).normalize()) > 0.99);
    let (at, pose) = hand(&stage);
    assert!(at.distance(point) < 1e-3, "hand at {at}");
    assert!(
        hero.arm
            .as_ref()
            .unwrap()
            .limits
            .broken(&pose, 1e-4)
            .is_empty()
    );
}

#[test]
fn a_point_no_stance_reaches_fails_at_once() {
    // Over the head (the hand reaches 2.0 at most), and past the lawn's
    // edge at shoulder height (the nearest stance leaves 2 to go).
    for point in [Vec3::new(0.3, 3.0, 0.0), Vec3::new(12.0, 1.4, 0.0)] {
        let mut stage = stage(human);
        stage.command(stage.actor("hero").unwrap(), Goal::ReachFor(point));
        let mut events = Vec::new();
        stage.tick(&mut events);
        let hero = &stage.actors[0];
        assert_eq!(hero.status, Status::Failed(GoalFailure::OutOfReach));
        assert_eq!(GoalFailure::OutOfReach.to_string(), "out of reach");
        assert_eq!(hero.pos, Vec2::ZERO, "no step for {point}");
        assert_eq!(hero.reaching, None);
    }
}

#[test]
fn limits_hold_a_hand_short_of_what_a_free_arm_reaches() {
    // In front at shoulder height: the arm must rise to it.
    let point = Vec3::new(0.5, 1.4, -0.25);
    let mut free = stage(Limits::new);
    free.command(free.actor("hero").unwrap(), Goal::ReachFor(point));
    run(&mut free, 100);
    assert_eq!(free.actors[0].status, Status::Succeeded);
    assert!(hand(&free).0.distance(point) < 1e-3);
    // A shoulder that swings no more than 0.5 rad from hanging cannot
    // raise the hand there from any stance.
    let mut stiff = stage(|model| {
        let mut limits = human(model);
        limits.set(
            1,
            Limit::Ball {
                axis: -Vec3::Y,
                cone: 0.5,
                twist_min: 0.0,
                twist_max: 0.0,
            },
        );
        limits
    });
    stiff.command(stiff.actor("hero").unwrap(), Goal::ReachFor(point));
    run(&mut stiff, 100);
    assert_eq!(
        stiff.actors[0].status,
        Status::Failed(GoalFailure::OutOfReach)
    );
    assert_eq!(stiff.actors[0].pos, Vec2::ZERO);
}

#[test]
fn an_actor_without_an_arm_says_so() {
    let mut stage = Stage::new("box lawn 1  0 0  10 0  10 10  0 10".parse().unwrap());
    let id = stage.add_actor(Actor::new("farmer", Vec2::new(5.0, 5.0)));
    stage.command(id, Goal::ReachFor(Vec3::new(5.0, 1.0, 5.0)));
    run(&mut stage, 2);
    let status = &stage.actors[id].status;
    assert_eq!(*status, Status::Failed(GoalFailure::NoArm("farmer".into())));
    if let Status::Failed(why) = status {
        assert_eq!(why.to_string(), "farmer has nothing to reach with");
    }
}

#[test]
fn commands_read_a_reach() {
    let c: Commands = "10 hero reach 12 1.6 4\n".parse().unwrap();
    assert_eq!(c.list[0].goal, Goal::ReachFor(Vec3::new(12.0, 1.6, 4.0)));
    let err = "10 hero reach 12 1.6\n".parse::<Commands>().unwrap_err();
    assert!(err.to_string().contains("1:"), "{err}");
}

/// On a stage in metres, a gift is handed over a step apart — both radii
/// and two-thirds of them again — not the 20 units Meadow's pixel-sized
/// people keep; and `sync_ground` stands each actor's segment on the
/// ground, turned to its heading, and hides a carried item's.
#[test]
fn a_metre_stage_gives_at_arm_s_length_and_stands_on_the_ground() {
    use zoetrope::DisplayFile;
    use zoetrope::behaviour::Item;
    let mut stage = stage(human);
    stage.actors[0].radius = 0.35;
    stage.actors[0].inventory.push("apple".into());
    let mut farmer = Actor::new("farmer", Vec2::new(5.0, 0.0)).drawn_by("farmer");
    farmer.radius = 0.35;
    stage.add_actor(farmer);
    stage.add_item(Item::new("apple", Vec2::new(9.0, 9.0), Vec2::new(9.0, 9.0)).drawn_by("apple"));
    stage.actors[0].segment = Some("hero".into());
    let hero = stage.actor("hero").unwrap();
    stage.command(
        hero,
        Goal::Give {
            item: "apple".into(),
            to: "farmer".into(),
        },
    );
    let mut events = Vec::new();
    for _ in 0..400 {
        stage.tick(&mut events);
    }
    assert_eq!(stage.actors[1].inventory, ["apple"], "{events:?}");
    let apart = stage.actors[0].pos.distance(stage.actors[1].pos);
    assert!((apart - 0.7 * 5.0 / 3.0).abs() < 0.05, "{apart}");

    let mut file = DisplayFile::new();
    for name in ["hero", "farmer", "apple"] {
        file.put(name, []);
    }
    stage.actors[0].pos = Vec2::new(2.0, 3.0);
    stage.actors[0].heading = 0.0;
    stage.items[0].holder = None;
    stage.sync_ground(&mut file);
    let placed = file.row("hero").unwrap().attributes.transform;
    assert!((Vec3::from(placed.translation) - Vec3::new(2.0, 0.0, 3.0)).length() < 1e-6);
    // Heading 0 is the floor's +x: the model's +Z turns to the world's +X.
    assert!((placed.transform_vector3(Vec3::Z) - Vec3::X).length() < 1e-6);
    let apple = file.row("apple").unwrap();
    assert!(apple.attributes.visible);
    assert!(
        (Vec3::from(apple.attributes.transform.translation) - Vec3::new(9.0, 0.0, 9.0)).length()
            < 1e-6
    );
    stage.items[0].holder = Some(hero);
    stage.sync_ground(&mut file);
    assert!(!file.row("apple").unwrap().attributes.visible);
}
