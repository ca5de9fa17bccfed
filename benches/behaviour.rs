//! Behaviour costs: a tick of 10,000 actors walking on a 50-box floor,
//! a route query, and the Floyd–Warshall rebuild at 50 and 500 boxes.

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use zoetrope::behaviour::{Actor, Event, Floor, Goal, Stage, WalkBox};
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
        let id = stage.add_actor(Actor::new(&format!("a{i}"), target(i, 440.0, 200.0)));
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
                    stage.command(*actor, Goal::WalkTo(target(*actor + round, 440.0, 200.0)));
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

fn rebuild(c: &mut Criterion) {
    let mut group = c.benchmark_group("behaviour/floyd_warshall");
    group.sample_size(10);
    for (cols, rows) in [(10u32, 5u32), (25, 20)] {
        let mut floor = grid(cols, rows);
        let n = floor.boxes().len();
        let mut locked = false;
        group.bench_function(BenchmarkId::from_parameter(n), |b| {
            b.iter(|| {
                locked = !locked;
                floor.set_locked(0, locked); // each change rebuilds the matrix
            })
        });
    }
    group.finish();
}

criterion_group!(benches, walking, rebuild);
criterion_main!(benches);
