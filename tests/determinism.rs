//! A headless run driven by a script of frame times is reproducible: the
//! state at every tick is the same on every run and for every frame-time
//! script, because the simulation sees only the fixed step.

use std::collections::hash_map::DefaultHasher;
use std::hash::{Hash, Hasher};
use std::time::Duration;

use zoetrope::drive;
use zoetrope::glam::Vec2;
use zoetrope::{Color, DisplayFile, FixedClock, Primitive, Tick};

/// Balls falling under gravity and bouncing, each drawn as a segment that
/// is replaced (double-buffered) every tick.
struct Bounce {
    balls: Vec<(Vec2, Vec2)>,
    file: DisplayFile,
}

impl Bounce {
    fn new() -> Self {
        let mut file = DisplayFile::new();
        let balls: Vec<_> = (0..40)
            .map(|i| {
                let i = i as f32;
                (Vec2::new(i * 7.0, 100.0 + i), Vec2::new(3.0 - i * 0.1, 0.0))
            })
            .collect();
        for i in 0..balls.len() {
            file.create(&format!("ball{i}")).unwrap();
            file.close().unwrap();
        }
        Bounce { balls, file }
    }

    fn update(&mut self, tick: Tick) {
        let dt = tick.dt_secs();
        for (i, (pos, vel)) in self.balls.iter_mut().enumerate() {
            vel.y -= 98.0 * dt;
            *pos += *vel * dt;
            if pos.y < 0.0 {
                pos.y = -pos.y;
                vel.y = -vel.y * 0.8;
            }
            let name = format!("ball{i}");
            self.file.begin_replace(&name).unwrap();
            let p = *pos;
            self.file
                .append(Primitive::polygon(
                    vec![p, p + Vec2::new(2.0, 0.0), p + Vec2::new(1.0, 2.0)],
                    Color::rgb(200, (i * 5) as u8, 0),
                ))
                .unwrap();
            self.file.close().unwrap();
        }
    }

    fn hash(&self) -> u64 {
        let mut h = DefaultHasher::new();
        for (p, v) in &self.balls {
            for f in [p.x, p.y, v.x, v.y] {
                f.to_bits().hash(&mut h);
            }
        }
        for row in self.file.rows() {
            (row.name, row.start, row.size).hash(&mut h);
        }
        for seg in self.file.visible() {
            format!("{:?}", seg.primitives).hash(&mut h);
        }
        h.finish()
    }
}

/// Runs until `ticks` steps have run, repeating `script`; returns the state
/// hash after every tick.
fn run(script: &[Duration], ticks: usize) -> Vec<u64> {
    let mut sim = Bounce::new();
    let mut clock = FixedClock::new(60);
    let mut hashes = Vec::new();
    while hashes.len() < ticks {
        drive(&mut clock, script.iter().copied(), |tick| {
            assert_eq!(tick.index as usize, hashes.len(), "ticks arrive in order");
            sim.update(tick);
            hashes.push(sim.hash());
        });
    }
    hashes.truncate(ticks);
    hashes
}

/// Frame times in 1..=40 ms from a fixed linear congruential sequence.
fn jittery_script() -> Vec<Duration> {
    let mut x: u32 = 12345;
    (0..100)
        .map(|_| {
            x = x.wrapping_mul(1_103_515_245).wrapping_add(12_345);
            Duration::from_micros(1000 + u64::from(x >> 16) % 39_000)
        })
        .collect()
}

#[test]
fn same_script_same_state_every_run() {
    let script = jittery_script();
    let a = run(&script, 600);
    let b = run(&script, 600);
    assert_eq!(a.len(), 600);
    assert_eq!(a, b);
    // The state does change from tick to tick.
    assert_ne!(a[0], a[599]);
}

#[test]
fn any_script_same_state_at_each_tick() {
    let jittery = run(&jittery_script(), 600);
    let steady = run(&[Duration::from_micros(16_667)], 600);
    // Half-second stalls are clamped to 250 ms: fewer steps per second of
    // wall time, but the same state at every tick.
    let stalls = run(&[Duration::from_millis(500), Duration::from_millis(3)], 600);
    assert_eq!(jittery, steady);
    assert_eq!(jittery, stalls);
}
