//! Walk boxes with heights: a hill of four planes between two flat
//! lawns, the height under any point, an actor that climbs it and stands
//! on it, the mesh that draws it, reaching from higher ground, and the
//! errors a bad hill gives by line.

use std::sync::Arc;

use zoetrope::behaviour::{Actor, Arm, Floor, FloorError, Goal, Stage, WalkBox};
use zoetrope::glam::{Vec2, Vec3};
use zoetrope::model::{Limits, Model};

/// A hip-roofed hill across the way from the west lawn to the east one:
/// its ridge 0.4 high along x = 2 from y = -2 to 2, the base from x = 0
/// to 4 and y = -4 to 4 at 0. Every corner of the hill's edge is at 0,
/// so it meets the lawns with no step.
const HILL: &str = "
box west   1   -6 -4   0 -4   0 4   -6 4
box up     1   0 -4   2 -2   2 2   0 4      heights 0 0.4 0.4 0
box down   1   4 -4   4 4   2 2   2 -2      heights 0 0 0.4 0.4
box north  1   0 -4   4 -4   2 -2           heights 0 0 0.4
box south  1   0 4   2 2   4 4              heights 0 0.4 0
box east   1   4 -4   10 -4   10 4   4 4
";

fn hill() -> Floor {
    Floor::parse("hill.floor", HILL).unwrap()
}

/// The hill's height at `p`, worked out by hand: the planes of the two
/// long sides and the two hips, the highest one under the roof.
fn by_hand(p: Vec2) -> f32 {
    if !(0.0..=4.0).contains(&p.x) || p.y.abs() > 4.0 {
        return 0.0;
    }
    let sides = 0.4 * (1.0 - (p.x - 2.0).abs() / 2.0);
    let hips = 0.4 * (4.0 - p.y.abs()) / 2.0;
    sides.min(hips)
}

#[test]
fn the_height_under_a_point_is_its_box_s_plane() {
    let floor = hill();
    for (p, want) in [
        (Vec2::new(-3.0, 0.0), 0.0),
        (Vec2::new(1.0, 0.0), 0.2),
        (Vec2::new(2.0, 0.0), 0.4),
        (Vec2::new(2.0, 1.9), 0.4),
        (Vec2::new(3.5, -1.0), 0.1),
        (Vec2::new(2.0, -3.0), 0.2),
        (Vec2::new(2.0, 3.5), 0.1),
        (Vec2::new(7.0, 2.0), 0.0),
    ] {
        let got = floor.height_at(p, None);
        assert!((got - want).abs() < 1e-6, "at {p}: {got}, not {want}");
        assert!((got - by_hand(p)).abs() < 1e-6, "at {p}: {got}");
    }
    // Off the floor: the nearest box's height at the nearest point.
    assert!((floor.height_at(Vec2::new(2.0, 9.0), None) - 0.0).abs() < 1e-6);
    // Neighbours agree along every gate.
    for (i, _) in floor.boxes().iter().enumerate() {
        for g in floor.gates(zoetrope::behaviour::BoxId::new(i as u32)) {
            for t in [0.0, 0.3, 0.7, 1.0] {
                let p = g.a.lerp(g.b, t);
                assert!((floor.height_at(p, None) - by_hand(p)).abs() < 1e-5, "{p}");
            }
        }
    }
}

/// The hero walks from the west lawn over the ridge to the east lawn: at
/// every tick it stands on the ground under its feet, its model's root
/// at that height; on top it is 0.4 up, and it comes down to 0.
#[test]
fn an_actor_climbs_the_hill_and_stands_on_it() {
    let mut stage = Stage::new(hill());
    let mut hero = Actor::new("hero", Vec2::new(-2.0, 0.5));
    hero.walk_speed = 0.05;
    let hero = stage.add_actor(hero);
    stage.command(hero, Goal::WalkTo(Vec2::new(7.0, 0.5)));
    let mut events = Vec::new();
    let mut top: f32 = 0.0;
    let mut ticks = 0;
    while stage.actors[hero].busy() && ticks < 1000 {
        stage.tick(&mut events);
        ticks += 1;
        let a = &stage.actors[hero];
        let want = by_hand(a.pos);
        assert!(
            (a.height - want).abs() < 1e-5,
            "tick {ticks} at {}: {} not {want}",
            a.pos,
            a.height
        );
        assert!((a.root().translation.y - a.height).abs() < 1e-6);
        assert!((a.root().translation.x - a.pos.x).abs() < 1e-6);
        top = top.max(a.height);
    }
    // 9 units at 0.05 a tick: 180 ticks, over the ridge at (2, 0.5).
    assert_eq!(ticks, 180);
    assert!((stage.actors[hero].pos - Vec2::new(7.0, 0.5)).length() < 1e-4);
    assert!((top - 0.4).abs() < 1e-3, "{top}");
    assert_eq!(stage.actors[hero].height, 0.0);
}

/// A game that moves an actor by hand finds it on the ground at the next
/// tick; an actor added on the hill starts on it.
#[test]
fn an_actor_placed_by_hand_lands_on_the_ground() {
    let mut stage = Stage::new(hill());
    let hero = stage.add_actor(Actor::new("hero", Vec2::new(1.0, 0.0)));
    assert!((stage.actors[hero].height - 0.2).abs() < 1e-6);
    stage.actors[hero].pos = Vec2::new(2.0, -1.0);
    stage.tick(&mut Vec::new());
    assert!((stage.actors[hero].height - 0.4).abs() < 1e-6);
}

/// The mesh of the hill's boxes: a fan a box, every triangle facing up,
/// every vertex at the floor's height there, normals the planes'.
#[test]
fn the_hill_s_mesh_is_the_ground_walked_on() {
    let floor = hill();
    let part = floor.mesh(|b| !b.heights.is_empty());
    // Two quads and two triangles: 2 + 2 + 1 + 1 triangles.
    assert_eq!(part.indices.len(), 6 * 3);
    assert_eq!(part.positions.len(), 14);
    for p in &part.positions {
        let want = floor.height_at(Vec2::new(p.x, p.z), None);
        assert!((p.y - want).abs() < 1e-6, "{p}");
    }
    for tri in part.indices.chunks(3) {
        let [a, b, c] = [0, 1, 2].map(|i| part.positions[tri[i] as usize]);
        let n = (b - a).cross(c - a).normalize();
        assert!(n.y > 0.9, "{n} faces down");
        // Flat-shaded: the vertex normal is the face's.
        assert!((part.normals[tri[0] as usize] - n).length() < 1e-5);
    }
    // The up slope rises 0.4 in 2 along +x: its normal leans to -x.
    let up = Vec3::new(-0.2, 1.0, 0.0).normalize();
    assert!(
        (part.normals[0] - up).length() < 1e-6,
        "{}",
        part.normals[0]
    );
    assert_eq!(part.bounds.max.y, 0.4);
    assert_eq!(part.bounds.min, Vec3::new(0.0, 0.0, -4.0));
}

/// An arm that cannot reach a point from the lawn reaches it standing on
/// a raised landing: the stance is judged at the ground's height.
#[test]
fn higher_ground_reaches_higher() {
    let body = Arc::new(Model::skeleton(&[
        ("body", None, Vec3::ZERO),
        ("shoulder", Some(0), Vec3::new(0.25, 1.4, 0.0)),
        ("elbow", Some(1), Vec3::new(0.0, -0.3, 0.0)),
        ("hand", Some(2), Vec3::new(0.0, -0.3, 0.0)),
    ]));
    let arm = Arm::new(body.clone(), vec![1, 2, 3], Limits::new(&body));
    let high = Vec3::new(1.5, 2.6, 0.0);
    let floors = [
        ("lawn", "box lawn 1  -4 -4  4 -4  4 4  -4 4"),
        ("landing", "box lawn 1  -4 -4  4 -4  4 4  -4 4  heights 0.8"),
    ];
    let mut reached = Vec::new();
    for (what, text) in floors {
        let mut stage = Stage::new(text.parse().unwrap());
        let hero = stage.add_actor(Actor::new("hero", Vec2::ZERO).with_arm(arm.clone()));
        stage.command(hero, Goal::ReachFor(high));
        let mut events = Vec::new();
        for _ in 0..200 {
            stage.tick(&mut events);
        }
        let a = &stage.actors[hero];
        reached.push((what, a.status.clone(), a.root().translation.y));
    }
    assert!(
        matches!(reached[0].1, zoetrope::behaviour::Status::Failed(_)),
        "{reached:?}"
    );
    assert_eq!(
        reached[1].1,
        zoetrope::behaviour::Status::Succeeded,
        "{reached:?}"
    );
    assert_eq!(reached[1].2, 0.8);
}

/// Bad heights are reported at their line: too few, not on one plane, a
/// step between neighbours, `heights` with none, a height that is no
/// number.
#[test]
fn bad_heights_are_errors_at_their_line() {
    let text = "\
box a 1  0 0  2 0  2 2  0 2  heights 0 1 1
box b 1  0 0  2 0  2 2  0 2  heights 0 1 0 1
box c 1  10 0  12 0  12 2  10 2  heights
box d 1  20 0  22 0  22 2  20 2  heights 1 x
";
    let err = Floor::parse("bad.floor", text).unwrap_err();
    let at = err.places();
    assert_eq!(at, [(1, 30), (2, 30), (3, 34), (4, 44)], "{err}");
    let text = err.to_string();
    assert!(
        text.contains("bad.floor:1:30: box a: 3 heights for 4 corners"),
        "{text}"
    );
    assert!(
        text.contains("not on one plane (corner 1 is 0.5 off"),
        "{text}"
    );

    // Neighbours that meet at different heights: the second box's line.
    let stepped = "box low 1  0 0  2 0  2 2  0 2\n\nbox high 1  2 0  4 0  4 2  2 2  heights 0.5\n";
    let err = Floor::parse("step.floor", stepped).unwrap_err();
    assert_eq!(err.diagnostics()[0].line, 3, "{err}");
    assert!(
        err.to_string()
            .contains("walk boxes low and high meet at different heights (0 against 0.5"),
        "{err}"
    );

    // Heights past f32 (the lexer's), or so large their plane overflows.
    let (inf, big) = (
        format!("1{}", "0".repeat(39)),
        format!("3{}", "0".repeat(38)),
    );
    let huge = format!(
        "box a 1  0 0  2 0  2 2  heights {inf}\nbox b 1  4 0  6 0  6 2  heights {big} -{big} {big}\n"
    );
    let err = Floor::parse("huge.floor", &huge).unwrap_err();
    let text = err.to_string();
    assert!(text.contains("huge.floor:1:"), "{text}");
    assert!(
        text.contains("is too large: numbers here are at most"),
        "{text}"
    );
    assert!(
        text.contains("huge.floor:2:") && text.contains("too large"),
        "{text}"
    );

    // And through the API, without a file.
    let boxes =
        vec![WalkBox::new("a", vec![Vec2::ZERO, Vec2::X, Vec2::ONE]).with_heights(vec![f32::NAN])];
    match Floor::new(boxes) {
        Err(FloorError::Heights { name, why }) => {
            assert_eq!(name, "a");
            assert!(why.contains("not a finite number"), "{why}");
        }
        other => panic!("{other:?}"),
    }
}

/// Hips 0.9 up and two straight legs of two 0.45 bones, 0.1 either
/// side (nodes: root, hips, then thigh, shin, ankle left and right), each
/// leg's knee bending forward.
fn legged() -> (Arc<Model>, Vec<Arm>) {
    let model = Arc::new(Model::skeleton(&[
        ("root", None, Vec3::ZERO),
        ("hips", Some(0), Vec3::new(0.0, 0.9, 0.0)),
        ("thigh_l", Some(1), Vec3::new(0.1, 0.0, 0.0)),
        ("shin_l", Some(2), Vec3::new(0.0, -0.45, 0.0)),
        ("ankle_l", Some(3), Vec3::new(0.0, -0.45, 0.0)),
        ("thigh_r", Some(1), Vec3::new(-0.1, 0.0, 0.0)),
        ("shin_r", Some(5), Vec3::new(0.0, -0.45, 0.0)),
        ("ankle_r", Some(6), Vec3::new(0.0, -0.45, 0.0)),
    ]));
    let legs = [(2, 0.1), (5, -0.1)]
        .map(|(thigh, x)| {
            Arm::new(
                model.clone(),
                vec![thigh, thigh + 1, thigh + 2],
                Limits::new(&model),
            )
            .with_pole(Vec3::new(x, 0.45, 1.0))
        })
        .to_vec();
    (model, legs)
}

/// Planted feet: on level ground the pose is untouched; on the slope
/// (rising 0.2 a unit along x) the hips sink by the lower foot's drop
/// and each ankle stands on the ground under it, the uphill knee bent
/// forward.
#[test]
fn feet_stand_on_the_slope_under_them() {
    let (model, legs) = legged();
    let mut stage = Stage::new(hill());
    // Facing +y (world +z): the left leg (model +x) is uphill at x = 1.1.
    let mut a = Actor::new("walker", Vec2::new(-3.0, 0.0)).with_legs(legs);
    a.heading = std::f32::consts::FRAC_PI_2;
    let id = stage.add_actor(a);
    let rest = zoetrope::model::Pose::rest(&model);

    let mut pose = rest.clone();
    stage.plant_feet(id, &mut pose);
    for node in 0..model.nodes.len() {
        assert_eq!(
            pose.local(&model, node),
            rest.local(&model, node),
            "node {node} moved"
        );
    }

    stage.actors[id].pos = Vec2::new(1.0, 0.0);
    stage.tick(&mut Vec::new());
    assert!((stage.actors[id].height - 0.2).abs() < 1e-6);
    let mut pose = rest.clone();
    stage.plant_feet(id, &mut pose);
    let world = {
        let mut w = Vec::new();
        pose.world_into(&model, stage.actors[id].root(), &mut w);
        w
    };
    let at = |n: usize| Vec3::from(world[n].translation);
    // Ground under the feet: 0.22 uphill, 0.18 downhill.
    assert!(
        (at(4) - Vec3::new(1.1, 0.22, 0.0)).length() < 1e-3,
        "{}",
        at(4)
    );
    assert!(
        (at(7) - Vec3::new(0.9, 0.18, 0.0)).length() < 1e-3,
        "{}",
        at(7)
    );
    // The hips down 0.02 from 0.9 over the actor's 0.2.
    assert!((at(1).y - 1.08).abs() < 1e-5, "{}", at(1));
    // The uphill knee bends forward (+z), the downhill leg stays straight.
    assert!(at(3).z > 0.05, "{}", at(3));
    assert!(at(6).z.abs() < 1e-2, "{}", at(6));

    // Knees bent 0.5 rad in the clip: the downhill foot reaches 0.02
    // lower without the hips sinking at all.
    let mut bent = rest.clone();
    for shin in [3, 6] {
        bent.set_rotation(shin, zoetrope::glam::Quat::from_rotation_x(-0.5));
    }
    let ankle_before = {
        let mut w = Vec::new();
        bent.world_into(&model, stage.actors[id].root(), &mut w);
        Vec3::from(w[7].translation)
    };
    stage.plant_feet(id, &mut bent);
    let mut w = Vec::new();
    bent.world_into(&model, stage.actors[id].root(), &mut w);
    assert!(
        (w[1].translation.y - 1.1).abs() < 1e-5,
        "{}",
        w[1].translation
    );
    let ankle = Vec3::from(w[7].translation);
    assert!(
        (ankle - (ankle_before - Vec3::Y * 0.02)).length() < 1e-3,
        "{ankle}"
    );
}
