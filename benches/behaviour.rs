//! Behaviour costs: a tick of 10,000 actors walking on a 50-box floor,
//! a route query, and floors of up to `Floor::MAX_BOXES`: loading one, and
//! a door locking followed by the first route after it.

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use zoetrope::behaviour::{Actor, BoxId, Event, Floor, Goal, Stage, WalkBox};
use zoetrope::glam::Vec2;

/// A `cols` x `rows` grid of 40-unit boxes with every third box of the
/// middle row missing (holes to walk round).
fn grid(cols: u32, rows: u32) -> Floor {
    let mut boxes = Vec::new();
    for r in 0..rows {
        for c in 0..cols {
            if r == rows / 2 && c % 3 == 1 {
                continue;
            }
            let (x, y) = (c as f32 * 40.0, r as f32 * 40.0);
            let mut b = WalkBox::new(
                &format!("b{c}_{r}"),
                vec![
                    Vec2::new(x, y),
                    Vec2::new(x + 40.0, y),
                    Vec2::new(x + 40.0, y + 40.0),
                    Vec2::new(x, y + 40.0),
                ],
            );
            b.scale = 0.6 + 0.4 * r as f32 / rows as f32;
            boxes.push(b);
        }
    }
    Floor::new(boxes).expect("a grid of squares is a valid floor")
}

/// Deterministic targets spread over a `w` x `h` area.
fn target(i: usize, w: f32, h: f32) -> Vec2 {
    let k = (i as u32).wrapping_mul(2_654_435_761);
    Vec2::new(
        (k % 1000) as f32 / 1000.0 * w,
        (k / 1000 % 1000) as f32 / 1000.0 * h,
    )
}

fn walking(c: &mut Criterion) {
    // 11 x 5 minus 4 holes: 51 boxes.
    let floor = grid(11, 5);
    let boxes = floor.boxes().len();
    let mut stage = Stage::new(floor);
    for i in 0..10_000 {
        // Ten thousand on 88,000 square units cannot keep apart: a crowd
        // this dense walks through itself (radius 0), as before walkers
        // kept their distance.
        let mut actor = Actor::new(&format!("a{i}"), target(i, 440.0, 200.0));
        actor.radius = 0.0;
        let id = stage.add_actor(actor);
        stage.command(id, Goal::WalkTo(target(i + 7, 440.0, 200.0)));
    }
    let mut events = Vec::new();
    let mut round = 0;
    c.bench_function(&format!("behaviour/tick_10k_actors_{boxes}_boxes"), |b| {
        b.iter(|| {
            events.clear();
            stage.tick(&mut events);
            // Whoever arrived sets off again, so every tick has walkers.
            for e in &events {
                if let Event::Done { actor, .. } = e {
                    round += 1;
                    stage.command(
                        *actor,
                        Goal::WalkTo(target(actor.index() + round, 440.0, 200.0)),
                    );
                }
            }
        })
    });
    // Two hundred who keep their distance (radius 6), sliding round each
    // other: the neighbour grid keeps this linear in the crowd.
    let mut stage = Stage::new(grid(11, 5));
    for i in 0..200 {
        let id = stage.add_actor(Actor::new(&format!("a{i}"), target(i, 440.0, 200.0)));
        stage.command(id, Goal::WalkTo(target(i + 7, 440.0, 200.0)));
    }
    c.bench_function("behaviour/tick_200_actors_apart", |b| {
        b.iter(|| {
            events.clear();
            stage.tick(&mut events);
            for e in &events {
                if let Event::Done { actor, .. } = e {
                    round += 1;
                    stage.command(
                        *actor,
                        Goal::WalkTo(target(actor.index() + round, 440.0, 200.0)),
                    );
                }
            }
        })
    });
    let floor = grid(11, 5);
    c.bench_function("behaviour/route_51_boxes", |b| {
        let mut i = 0;
        b.iter(|| {
            i += 1;
            floor
                .route(target(i, 440.0, 200.0), target(i + 3, 440.0, 200.0))
                .ok()
        })
    });
}

/// A strip of `n` 40-unit boxes in a row: the longest routes a floor of
/// `n` boxes can have.
fn strip(n: usize) -> Vec<WalkBox> {
    (0..n)
        .map(|i| {
            let x = i as f32 * 40.0;
            WalkBox::new(
                &format!("s{i}"),
                vec![
                    Vec2::new(x, 0.0),
                    Vec2::new(x + 40.0, 0.0),
                    Vec2::new(x + 40.0, 40.0),
                    Vec2::new(x, 40.0),
                ],
            )
        })
        .collect()
}

fn floors(c: &mut Criterion) {
    let mut group = c.benchmark_group("behaviour/floor");
    group.sample_size(10);
    for n in [492usize, Floor::MAX_BOXES] {
        let boxes = strip(n);
        group.bench_function(BenchmarkId::new("load", n), |b| {
            b.iter(|| Floor::new(boxes.clone()).unwrap().boxes().len())
        });
        // A door in the middle locks or unlocks, then a route from one
        // end to the other (the first after the change finds its hops).
        let mut floor = Floor::new(boxes.clone()).unwrap();
        let (from, to) = (
            Vec2::new(20.0, 20.0),
            Vec2::new(n as f32 * 40.0 - 20.0, 20.0),
        );
        let mut locked = false;
        group.bench_function(BenchmarkId::new("lock_then_route", n), |b| {
            b.iter(|| {
                locked = !locked;
                floor.set_locked(BoxId::new(n as u32 / 2), locked);
                floor.route(from, to).is_ok()
            })
        });
    }
    group.finish();
}

criterion_group!(benches, walking, floors);
criterion_main!(benches);
