//! Direct motion: the position is a function of the tick.

use glam::Vec2;

/// Explicit translation and rotation per tick.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Direct {
    /// Position at tick 0.
    pub start: Vec2,
    /// Angle at tick 0, radians.
    pub start_angle: f32,
    /// Moved each tick.
    pub step: Vec2,
    /// Turned each tick, radians.
    pub turn: f32,
}

impl Direct {
    /// Position and angle at `tick`.
    pub fn at(&self, tick: u64) -> (Vec2, f32) {
        let n = tick as f32;
        (self.start + self.step * n, self.start_angle + self.turn * n)
    }
}

/// The seed's damped bouncing ball: height `Y(x) = P |sin(ωx + θ0)| e^(−m x)`
/// above the ground as it travels `x` at a constant horizontal speed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BouncingBall {
    /// Where it starts, on the ground (y down: height is subtracted).
    pub ground: Vec2,
    /// Initial amplitude P, in world units.
    pub amplitude: f32,
    /// Angular frequency ω, radians per world unit travelled.
    pub omega: f32,
    /// Phase θ0, radians.
    pub phase: f32,
    /// Damping m, per world unit travelled.
    pub damping: f32,
    /// Horizontal speed, world units per tick.
    pub speed: f32,
}

impl BouncingBall {
    /// Height above the ground after travelling `x`.
    pub fn height(&self, x: f32) -> f32 {
        self.amplitude * (self.omega * x + self.phase).sin().abs() * (-self.damping * x).exp()
    }

    /// Position at `tick` (screen y grows downwards).
    pub fn at(&self, tick: u64) -> Vec2 {
        let x = self.speed * tick as f32;
        self.ground + Vec2::new(x, -self.height(x))
    }
}

/// Travel along a line while swaying sideways: `offset = A sin(2π d / λ)`
/// at distance `d` along.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SinePath {
    /// Where it starts.
    pub start: Vec2,
    /// Unit direction of travel.
    pub direction: Vec2,
    /// Distance per tick.
    pub speed: f32,
    /// Sideways amplitude A.
    pub amplitude: f32,
    /// Wavelength λ along the line.
    pub wavelength: f32,
}

impl SinePath {
    /// Position at `tick`.
    pub fn at(&self, tick: u64) -> Vec2 {
        let d = self.speed * tick as f32;
        let side = self.amplitude * (std::f32::consts::TAU * d / self.wavelength).sin();
        self.start + self.direction * d + self.direction.perp() * side
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each against its closed form at given ticks.
    #[test]
    fn closed_forms() {
        let d = Direct {
            start: Vec2::new(10.0, 0.0),
            step: Vec2::new(2.0, -1.0),
            turn: 0.1,
            ..Default::default()
        };
        assert_eq!(d.at(30), (Vec2::new(70.0, -30.0), 0.1 * 30.0));

        let ball = BouncingBall {
            ground: Vec2::new(0.0, 300.0),
            amplitude: 100.0,
            omega: std::f32::consts::PI / 50.0, // a bounce every 50 units
            phase: 0.0,
            damping: 0.01,
            speed: 1.0,
        };
        assert_eq!(ball.at(0), Vec2::new(0.0, 300.0));
        // Top of the first arc: sin = 1, damped by e^-0.25.
        let top = ball.at(25);
        assert!(
            (top.y - (300.0 - 100.0 * (-0.25f32).exp())).abs() < 1e-3,
            "{top}"
        );
        assert!((ball.at(50).y - 300.0).abs() < 1e-3); // back on the ground
        assert!(ball.height(75.0) < ball.height(25.0)); // lower each bounce

        let s = SinePath {
            start: Vec2::ZERO,
            direction: Vec2::X,
            speed: 2.0,
            amplitude: 10.0,
            wavelength: 40.0,
        };
        assert!((s.at(5) - Vec2::new(10.0, 10.0)).length() < 1e-4); // quarter wave
        assert!((s.at(10) - Vec2::new(20.0, 0.0)).length() < 1e-4);
    }
}
