//! Kinematics: position, velocity and acceleration on the fixed step.

use glam::Vec2;

/// A point moving under an acceleration.
///
/// Stepped as `p += v dt + a dt²/2; v += a dt`, which is exact for a
/// constant acceleration: after n steps the position is the closed form
/// `p0 + v0 t + a t²/2` (t = n dt) up to float rounding (tested to 5e-3
/// after 600 steps). When the acceleration changes every step, the error is
/// that of the acceleration's own sampling.
///
/// ```
/// use zoetrope::glam::Vec2;
/// use zoetrope::motion::Kinematic;
///
/// // Thrown up at 20 units/s under gravity (y down): back where it
/// // started after 4 s of sixtieths.
/// let mut ball = Kinematic { vel: Vec2::new(0.0, -20.0), acc: Vec2::new(0.0, 10.0), ..Default::default() };
/// for _ in 0..240 {
///     ball.step(1.0 / 60.0);
/// }
/// assert!(ball.pos.length() < 1e-3 && (ball.vel.y - 20.0).abs() < 1e-3);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Kinematic {
    /// Position.
    pub pos: Vec2,
    /// Velocity, units per second.
    pub vel: Vec2,
    /// Acceleration, units per second².
    pub acc: Vec2,
}

impl Kinematic {
    /// Advances by `dt` seconds.
    pub fn step(&mut self, dt: f32) {
        self.pos += self.vel * dt + self.acc * (0.5 * dt * dt);
        self.vel += self.acc * dt;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A thrown stone matches its closed form after 60 and 600 ticks.
    #[test]
    fn matches_constant_acceleration() {
        let dt = 1.0 / 60.0;
        let (p0, v0, a) = (
            Vec2::new(0.0, 100.0),
            Vec2::new(30.0, -50.0),
            Vec2::new(0.0, 9.81),
        );
        let mut k = Kinematic {
            pos: p0,
            vel: v0,
            acc: a,
        };
        for n in 1..=600u32 {
            k.step(dt);
            if n == 60 || n == 600 {
                let t = n as f32 * dt;
                let exact = p0 + v0 * t + a * (0.5 * t * t);
                assert!(
                    (k.pos - exact).length() < 5e-3,
                    "tick {n}: {} vs {exact}",
                    k.pos
                );
                assert!((k.vel - (v0 + a * t)).length() < 1e-3);
            }
        }
    }
}
