//! Walk boxes, routes and goal-directed actors: a 35-box floor with an
//! obstacle, a wall with a door, and a hero who walks round, picks up an
//! apple and hands it over.

use std::collections::HashMap;
use std::hash::{Hash, Hasher};
use std::sync::Arc;

use zoetrope::anim::{Clip, ClipFrame, Costume, CostumePlayer, Direction, Limb, PlayMode};
use zoetrope::behaviour::{
    Actor, ActorId, Commands, Event, Floor, FloorError, Goal, GoalFailure, Item, Stage, Status,
};

/// The first and second actors each test adds.
const HERO: ActorId = ActorId::new(0);
const FARMER: ActorId = ActorId::new(1);
use zoetrope::glam::Vec2;
use zoetrope::{Color, DisplayFile, Primitive};

const CELL: f32 = 40.0;
const TOP: f32 = 100.0;

/// A 10x4 grid of 40-unit cells from (0, 100), minus an obstacle at
/// column 2 (rows 1-2) and a wall at column 5 with one door at row 3: 35
/// boxes. Actors shrink towards the top (scale 0.7 + 0.1 a row).
fn floor_text() -> String {
    let mut text = String::from("# the test floor\n");
    for row in 0..4 {
        for col in 0..10 {
            let hole = (col == 2 && (row == 1 || row == 2)) || (col == 5 && row < 3);
            if hole {
                continue;
            }
            let (x, y) = (col as f32 * CELL, TOP + row as f32 * CELL);
            let name = if col == 5 {
                "door".to_string()
            } else {
                format!("c{col}_{row}")
            };
            text += &format!(
                "box {name} {:.1}  {x} {y}  {} {y}  {} {}  {x} {}\n",
                0.7 + 0.1 * row as f32,
                x + CELL,
                x + CELL,
                y + CELL,
                y + CELL
            );
        }
    }
    text
}

fn floor() -> Floor {
    Floor::parse("test.floor", &floor_text()).unwrap()
}

fn centre(col: u32, row: u32) -> Vec2 {
    Vec2::new(
        col as f32 * CELL + CELL / 2.0,
        TOP + row as f32 * CELL + CELL / 2.0,
    )
}

/// Every point of the polyline through `points` lies on the floor.
fn on_floor(floor: &Floor, from: Vec2, points: &[Vec2]) -> bool {
    let mut last = from;
    points.iter().all(|&p| {
        let steps = last.distance(p).ceil() as usize + 1;
        let ok = (0..=steps).all(|k| {
            floor
                .box_at(last.lerp(p, k as f32 / steps as f32), None)
                .is_some()
        });
        last = p;
        ok
    })
}

fn length(from: Vec2, points: &[Vec2]) -> f32 {
    let mut last = from;
    points
        .iter()
        .map(|&p| {
            let d = last.distance(p);
            last = p;
            d
        })
        .sum()
}

#[test]
fn floor_boxes_and_gates() {
    let f = floor();
    assert_eq!(f.boxes().len(), 35);
    let door = f.find("door").unwrap();
    // The door joins the cells either side of the wall, and the one above.
    let mut door_neighbours: Vec<&str> = f
        .gates(door)
        .iter()
        .map(|g| f.boxes()[g.to].name.as_str())
        .collect();
    door_neighbours.sort();
    assert_eq!(door_neighbours, ["c4_3", "c6_3"]);
    let corner = f.find("c0_0").unwrap();
    assert_eq!(f.gates(corner).len(), 2);
    assert_eq!(f.scale_at(centre(0, 0), None), 0.7);
    assert_eq!(f.scale_at(centre(9, 3), None), 1.0);
}

/// Around the obstacle: the route stays on the floor, and smoothing makes
/// it much shorter than cell-to-cell hops.
#[test]
fn routes_round_the_obstacle() {
    let f = floor();
    let (from, to) = (centre(1, 1), centre(3, 2));
    let route = f.route(from, to).unwrap();
    assert_eq!(*route.waypoints.last().unwrap(), to);
    assert!(
        on_floor(&f, from, &route.waypoints),
        "{:?}",
        route.waypoints
    );
    let walked = length(from, &route.waypoints);
    assert!(
        walked > from.distance(to) + 1.0,
        "it must go round: {walked}"
    );
    assert!(
        walked < 160.0,
        "smoothed: {walked} via {:?}",
        route.waypoints
    );
    // A clear line needs no waypoint but the target.
    assert_eq!(
        f.route(centre(0, 0), centre(4, 0)).unwrap().waypoints,
        [centre(4, 0)]
    );
}

/// Targets off the floor are clamped to the nearest walkable point.
#[test]
fn targets_are_clamped() {
    let f = floor();
    let (b, p) = f.clamp(Vec2::new(85.0, 160.0)).unwrap(); // inside the obstacle
    assert_eq!(p, Vec2::new(80.0, 160.0));
    assert_eq!(f.boxes()[b].name, "c1_1");
    let (_, p) = f.clamp(Vec2::new(-50.0, 0.0)).unwrap();
    assert_eq!(p, Vec2::new(0.0, TOP));
}

/// Locking the door cuts the floor in two; unlocking mends it.
#[test]
fn locked_door() {
    let mut f = floor();
    let (west, east) = (centre(1, 0), centre(8, 0));
    let route = f.route(west, east).unwrap();
    assert!(route.boxes.contains(&f.find("door").unwrap()));
    assert!(on_floor(&f, west, &route.waypoints));
    let door = f.find("door").unwrap();
    let rev = f.revision();
    f.set_locked(door, true);
    assert!(f.revision() > rev);
    // No way through: the route goes as near as the west side allows,
    // to the door's own edge, and says why it stops short.
    let short = f.route(west, east).unwrap();
    assert_eq!(
        short.short,
        Some(FloorError::Unreachable {
            from: "c1_0".into(),
            to: "c8_0".into()
        })
    );
    assert!(!short.boxes.contains(&door));
    assert!(on_floor(&f, west, &short.waypoints));
    let end = *short.waypoints.last().unwrap();
    assert!(end.x < east.x && f.box_at(end, None).is_some(), "{end}");
    assert_eq!(f.route(west, west + Vec2::X).unwrap().short, None);
    assert_eq!(
        f.next_hop(f.find("c4_3").unwrap(), f.find("c6_3").unwrap()),
        None
    );
    f.set_locked(door, false);
    let mended = f.route(west, east).unwrap();
    assert!(mended.boxes.contains(&door), "{:?}", mended.boxes);
    assert_eq!(mended.short, None);
    let end = *mended.waypoints.last().unwrap();
    assert!((end - east).length() < 1e-4, "{end} is not {east}");
}

/// Floor files report bad boxes by line.
#[test]
fn floor_file_errors() {
    let text = "box a 1  0 0 10 0 10 10 0 10\nbox b 1  0 0 10 10 10 0 0 10\nbox c 1 0 0 5\nwall\nbox a 1 20 0 30 0 30 10\n";
    let err = Floor::parse("bad.floor", text).unwrap_err();
    let at = err.places();
    assert_eq!(at, [(2, 5), (3, 14), (4, 1), (5, 5)], "{err}");
    assert!(
        err.to_string()
            .contains("bad.floor:2:5: box b is not a convex polygon"),
        "{err}"
    );
}

/// A costume with walk, idle and pick-up clips; the pick-up plays once and
/// grabs on its third cel.
fn costume() -> Arc<Costume> {
    let frame = |cel, ticks, event: Option<&str>| ClipFrame {
        cel,
        ticks,
        event: event.map(str::to_owned),
    };
    let clip = |name: &str, frames, mode| {
        Arc::new(Clip {
            name: name.into(),
            frames,
            mode,
        })
    };
    let walk = clip(
        "walk",
        vec![frame(0, 8, Some("footstep")), frame(1, 8, None)],
        PlayMode::Loop,
    );
    let idle = clip("idle", vec![frame(2, 1, None)], PlayMode::Loop);
    let pickup = clip(
        "pickup",
        vec![
            frame(3, 4, None),
            frame(4, 4, None),
            frame(5, 6, Some("grab")),
            frame(4, 4, None),
        ],
        PlayMode::Once,
    );
    let mut animations = HashMap::new();
    for d in [Direction::North, Direction::South, Direction::East] {
        animations.insert(("walk".to_string(), d), vec![Some(walk.clone())]);
        animations.insert(("idle".to_string(), d), vec![Some(idle.clone())]);
        animations.insert(("pickup".to_string(), d), vec![Some(pickup.clone())]);
    }
    Arc::new(Costume {
        name: "hero".into(),
        limbs: vec![Limb {
            name: "body".into(),
            offset: Vec2::new(-8.0, -24.0),
        }],
        animations,
    })
}

fn stage() -> Stage {
    let mut s = Stage::new(floor());
    let mut hero = Actor::new("hero", centre(1, 1));
    hero.costume = Some(CostumePlayer::new(costume()));
    s.add_actor(hero);
    s.add_actor(Actor::new("farmer", centre(8, 3)));
    let mut apple = Item::new("apple", centre(3, 2) + Vec2::new(10.0, 0.0), centre(3, 2));
    apple.segment = Some("apple".into());
    s.items.push(apple);
    s
}

fn run(s: &mut Stage, ticks: usize, events: &mut Vec<Event>) -> Option<Status> {
    for _ in 0..ticks {
        let from = events.len();
        s.tick(events);
        for e in &events[from..] {
            if let Event::Done {
                actor: HERO,
                status,
            } = e
            {
                return Some(status.clone());
            }
        }
    }
    None
}

/// The scenario: round the obstacle, pick up the apple on the grab cel,
/// end with it in the inventory and its segment hidden.
#[test]
fn hero_walks_round_and_picks_up_the_apple() {
    let mut s = stage();
    let mut file = DisplayFile::new();
    file.create("apple").unwrap();
    file.append(Primitive::rect(
        Vec2::ZERO,
        Vec2::splat(6.0),
        Color::rgb(200, 0, 0),
    ))
    .unwrap();
    file.close().unwrap();
    let walk = s.floor.route(s.actors[0].pos, centre(3, 2)).unwrap();
    let distance = length(s.actors[0].pos, &walk.waypoints);
    s.command(HERO, Goal::PickUp("apple".into()));
    let mut events = Vec::new();
    let mut ticks = 0;
    let mut status = None;
    while status.is_none() && ticks < 2000 {
        let from = events.len();
        s.tick(&mut events);
        ticks += 1;
        // Never off the floor: not through the obstacle.
        assert!(
            s.floor.box_at(s.actors[0].pos, None).is_some(),
            "tick {ticks}: {}",
            s.actors[0].pos
        );
        status = events[from..].iter().find_map(|e| match e {
            Event::Done {
                actor: HERO,
                status,
            } => Some(status.clone()),
            _ => None,
        });
    }
    assert_eq!(status, Some(Status::Succeeded));
    let hero = &s.actors[0];
    assert_eq!(hero.pos, centre(3, 2));
    assert_eq!(hero.inventory, ["apple"]);
    assert_eq!(hero.facing, Direction::East);
    assert_eq!(s.item("apple").unwrap().holder, Some(HERO));
    s.sync(&mut file);
    assert!(!file.row("apple").unwrap().attributes.visible);
    // Events in order: footsteps while walking, arrival, the grab cel, the
    // pick-up, done; the hero idles afterwards.
    let kinds: Vec<String> = events
        .iter()
        .map(|e| match e {
            Event::Cel { event, .. } => event.event.clone(),
            Event::Arrived { .. } => "arrived".into(),
            Event::PickedUp { item, .. } => format!("picked up {item}"),
            Event::Done { .. } => "done".into(),
            other => format!("{other:?}"),
        })
        .collect();
    let arrived = kinds.iter().position(|k| k == "arrived").unwrap();
    assert!(
        kinds[..arrived].iter().filter(|k| *k == "footstep").count() >= 3,
        "{kinds:?}"
    );
    assert_eq!(
        &kinds[arrived..],
        ["arrived", "grab", "picked up apple", "done"]
    );
    assert_eq!(hero.costume.as_ref().unwrap().animation(), "idle");
    // Walked the route at 1.5 a tick scaled 0.7-0.9 by depth (it passes
    // over the obstacle, through row 0), then the 18 ticks of the pick-up.
    let (fast, slow) = (distance / (1.5 * 0.9), distance / (1.5 * 0.7));
    assert!(
        (fast + 18.0..=slow + 20.0).contains(&(ticks as f32)),
        "{ticks} ticks for {distance}"
    );
}

/// An unreachable target is walked to as near as the floor allows, and
/// the walk then fails saying why (SCUMM walks to the closest spot); a
/// door locked mid-walk does the same from where the walker is; a second
/// command re-targets cleanly.
#[test]
fn failures_and_interruptions() {
    let mut s = stage();
    let door = s.floor.find("door").unwrap();
    s.floor.set_locked(door, true);
    let mut events = Vec::new();
    s.command(HERO, Goal::WalkTo(centre(8, 0)));
    let status = run(&mut s, 600, &mut events).unwrap();
    assert_eq!(
        status,
        Status::Failed(GoalFailure::StoppedShort(FloorError::Unreachable {
            from: "c1_1".into(),
            to: "c8_0".into()
        }))
    );
    assert_eq!(
        failure(&status),
        "stopped short: no way from walk box c1_1 to walk box c8_0"
    );
    // The reachable point nearest the target: the east edge of column 4,
    // level with it (column 5 is wall above the door).
    assert_eq!(s.actors[0].pos, Vec2::new(5.0 * CELL, centre(8, 0).y));

    s.floor.set_locked(door, false);
    s.command(HERO, Goal::WalkTo(centre(8, 0)));
    assert_eq!(run(&mut s, 20, &mut events), None);
    assert_eq!(s.actors[0].costume.as_ref().unwrap().animation(), "walk");
    s.floor.set_locked(door, true);
    let status = run(&mut s, 600, &mut events).unwrap();
    assert!(
        matches!(
            &status,
            Status::Failed(GoalFailure::StoppedShort(FloorError::Unreachable { .. }))
        ),
        "{status:?}"
    );
    assert_eq!(s.actors[0].costume.as_ref().unwrap().animation(), "idle");

    s.floor.set_locked(door, false);
    s.command(HERO, Goal::WalkTo(centre(8, 0)));
    run(&mut s, 10, &mut events);
    s.command(HERO, Goal::WalkTo(centre(0, 3)));
    assert_eq!(run(&mut s, 1000, &mut events), Some(Status::Succeeded));
    assert_eq!(s.actors[0].pos, centre(0, 3));
}

/// Give, use, say and face, composed in a sequence and together.
#[test]
fn composed_goals() {
    let mut s = stage();
    let mut gate = Item::new("gate", centre(9, 1), centre(8, 1));
    gate.portable = false;
    s.items.push(gate);
    let mut events = Vec::new();
    s.command(
        HERO,
        Goal::Sequence(vec![
            Goal::PickUp("apple".into()),
            Goal::Together(vec![
                Goal::Say {
                    text: "Off to the farmer".into(),
                    ticks: 30,
                },
                Goal::Give {
                    item: "apple".into(),
                    to: "farmer".into(),
                },
            ]),
            Goal::Face(Direction::North),
            Goal::PickUp("gate".into()),
        ]),
    );
    let status = run(&mut s, 3000, &mut events).unwrap();
    assert_eq!(
        status,
        Status::Failed(GoalFailure::CannotPickUp("gate".into()))
    );
    assert!(
        events
            .iter()
            .any(|e| matches!(e, Event::Said { actor: HERO, text } if text == "Off to the farmer"))
    );
    assert!(
        events
            .iter()
            .any(|e| matches!(e, Event::Gave { actor: HERO, to: FARMER, item } if item == "apple"))
    );
    assert_eq!(s.actors[1].inventory, ["apple"]);
    assert!(s.actors[0].inventory.is_empty());
    assert_eq!(s.actors[0].facing, Direction::North);
    assert!(s.actors[0].pos.distance(s.actors[1].pos) <= 21.0);

    s.command(
        HERO,
        Goal::Use {
            item: "apple".into(),
            target: "gate".into(),
        },
    );
    let status = run(&mut s, 1, &mut events).unwrap();
    assert_eq!(
        status,
        Status::Failed(GoalFailure::NotCarrying {
            actor: "hero".into(),
            item: "apple".into()
        })
    );
    assert_eq!(failure(&status), "hero has no apple");
}

/// A hash of everything that moves.
fn state_hash(s: &Stage) -> u64 {
    let mut h = std::collections::hash_map::DefaultHasher::new();
    for a in &s.actors {
        a.pos.x.to_bits().hash(&mut h);
        a.pos.y.to_bits().hash(&mut h);
        format!("{:?}{:?}{:?}", a.facing, a.status, a.inventory).hash(&mut h);
    }
    h.finish()
}

const REPLAY: &str = "\
0 hero walk 380 230
0 farmer walk 20 110
500 hero pickup apple
900 farmer run 300 120
1500 hero give apple farmer
2500 hero run 20 250
2600 hero walk 200 110
4000 farmer say \"Thanks\" 120
6000 hero walk 390 250
8000 farmer walk 30 230
";

fn replay(commands: &Commands, ticks: u64) -> Vec<u64> {
    let mut s = stage();
    let mut events = Vec::new();
    (0..ticks)
        .map(|t| {
            commands.issue(t, &mut s);
            events.clear();
            s.tick(&mut events);
            state_hash(&s)
        })
        .collect()
}

/// 10,000 ticks of scripted commands twice give the same state every tick,
/// and the same commands read back from a file replay identically.
#[test]
fn deterministic_replays() {
    let commands = Commands::parse("replay", REPLAY).unwrap();
    let a = replay(&commands, 10_000);
    let b = replay(&commands, 10_000);
    assert_eq!(a, b);
    assert!(
        a.windows(2).filter(|w| w[0] != w[1]).count() > 500,
        "the actors moved"
    );

    let path = std::env::temp_dir().join(format!("zoetrope-{}.replay", std::process::id()));
    std::fs::write(&path, REPLAY).unwrap();
    let from_file = Commands::load(&path).unwrap();
    std::fs::remove_file(&path).ok();
    assert_eq!(replay(&from_file, 10_000), a);
}

/// Walkers do not pass through each other: one crossing the lawn slides
/// round another standing in its way and still arrives, never nearer than
/// their radii; a walk to where someone stands ends beside them; in a
/// corridor too narrow to pass, the walker waits, then gives up saying who
/// is in the way.
#[test]
fn actors_keep_their_distance() {
    let lawn: Floor = "box lawn 1  0 0  300 0  300 100  0 100".parse().unwrap();
    let mut s = Stage::new(lawn);
    let walker = s.add_actor(Actor::new("walker", Vec2::new(20.0, 50.0)));
    let post = s.add_actor(Actor::new("post", Vec2::new(150.0, 50.0)));
    s.command(walker, Goal::WalkTo(Vec2::new(280.0, 50.0)));
    let mut events = Vec::new();
    let mut nearest = f32::MAX;
    for _ in 0..400 {
        s.tick(&mut events);
        nearest = nearest.min(s.actors[walker].pos.distance(s.actors[post].pos));
    }
    assert_eq!(s.actors[walker].status, Status::Succeeded);
    assert_eq!(s.actors[walker].pos, Vec2::new(280.0, 50.0));
    let room = s.actors[walker].radius + s.actors[post].radius;
    assert!(nearest >= room - 0.01 && nearest < room + 2.0, "{nearest}");

    // To where the post stands: stops beside it.
    s.command(walker, Goal::WalkTo(s.actors[post].pos));
    for _ in 0..400 {
        s.tick(&mut events);
    }
    let gap = s.actors[walker].pos.distance(s.actors[post].pos);
    assert_eq!(s.actors[walker].status, Status::Succeeded);
    assert!((room - 0.01..room + 2.0).contains(&gap), "{gap}");

    // A corridor 8 wide: no way round.
    let corridor: Floor = "box c 1  0 0  300 0  300 8  0 8".parse().unwrap();
    let mut s = Stage::new(corridor);
    let walker = s.add_actor(Actor::new("walker", Vec2::new(20.0, 4.0)));
    s.add_actor(Actor::new("post", Vec2::new(150.0, 4.0)));
    s.command(walker, Goal::WalkTo(Vec2::new(280.0, 4.0)));
    let status = run(&mut s, 400, &mut events).unwrap();
    assert_eq!(
        status,
        Status::Failed(GoalFailure::BlockedBy("post".into()))
    );
    assert_eq!(failure(&status), "blocked by post");
    assert!(s.actors[walker].pos.x < 150.0 - room + 0.01);
}

/// What a failed goal says to the player ("" for one that did not fail).
fn failure(status: &Status) -> String {
    match status {
        Status::Failed(why) => why.to_string(),
        _ => String::new(),
    }
}
