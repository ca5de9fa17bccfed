//! Dynamics: forces move bodies with mass, `F = d(m v)/dt`.

use glam::Vec2;

/// A force law acting on a body every step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Force {
    /// Weight: `m g`.
    Gravity(Vec2),
    /// Linear drag: `−k v`.
    Drag(f32),
    /// Sliding friction on the ground: `μ m |g|` against the motion (it stops
    /// a body rather than reversing it).
    Friction {
        /// Coefficient μ.
        mu: f32,
        /// Gravity's magnitude.
        g: f32,
    },
    /// A damped spring to a fixed anchor: `−k (|d| − rest) d̂ − c v`.
    Spring {
        /// Anchor point.
        anchor: Vec2,
        /// Stiffness k.
        stiffness: f32,
        /// Rest length.
        rest: f32,
        /// Damping c.
        damping: f32,
    },
}

/// A body: a point with mass, moved by forces with semi-implicit Euler
/// (`v += a dt; p += v dt`), which keeps springs and orbits stable. Its
/// error is first order: under a constant force the position leads the
/// closed form by `a dt t / 2` (the bound the tests assert).
#[derive(Clone, Debug, PartialEq)]
pub struct Body {
    /// Position.
    pub pos: Vec2,
    /// Velocity.
    pub vel: Vec2,
    /// Mass (kept above zero).
    pub mass: f32,
    /// Mass gained per second (negative: losing mass, as a leaking sack).
    /// The thrust of mass lost at the body's own speed is zero, so
    /// `m dv/dt = F − v dm/dt` only for mass gained from rest.
    pub mass_rate: f32,
    /// Force laws acting every step.
    pub forces: Vec<Force>,
    pushed: Vec2,
}

impl Body {
    /// A body at rest.
    pub fn new(pos: Vec2, mass: f32) -> Self {
        Body {
            pos,
            vel: Vec2::ZERO,
            mass: mass.max(f32::MIN_POSITIVE),
            mass_rate: 0.0,
            forces: Vec::new(),
            pushed: Vec2::ZERO,
        }
    }

    /// Adds a force for the next step only.
    pub fn push(&mut self, force: Vec2) {
        self.pushed += force;
    }

    /// An impulse: changes the velocity at once by `J / m`.
    pub fn impulse(&mut self, j: Vec2) {
        self.vel += j / self.mass;
    }

    /// The net force now.
    pub fn net_force(&self) -> Vec2 {
        let mut f = self.pushed;
        for law in &self.forces {
            f += match *law {
                Force::Gravity(g) => g * self.mass,
                Force::Drag(k) => -self.vel * k,
                Force::Friction { mu, g } => -self.vel.normalize_or_zero() * (mu * self.mass * g),
                Force::Spring {
                    anchor,
                    stiffness,
                    rest,
                    damping,
                } => {
                    let d = self.pos - anchor;
                    -d.normalize_or_zero() * (stiffness * (d.length() - rest)) - self.vel * damping
                }
            };
        }
        f
    }

    /// Advances by `dt` seconds.
    pub fn step(&mut self, dt: f32) {
        let f = self.net_force();
        let gaining = self.mass_rate.max(0.0);
        let mut acc = (f - self.vel * gaining) / self.mass;
        // Friction stops a body; it never turns it round.
        if self
            .forces
            .iter()
            .any(|l| matches!(l, Force::Friction { .. }))
        {
            let next = self.vel + acc * dt;
            if next.dot(self.vel) < 0.0 && self.pushed == Vec2::ZERO {
                acc = -self.vel / dt;
            }
        }
        self.vel += acc * dt;
        self.pos += self.vel * dt;
        self.mass = (self.mass + self.mass_rate * dt).max(f32::MIN_POSITIVE);
        self.pushed = Vec2::ZERO;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const DT: f32 = 1.0 / 60.0;

    /// Free fall: semi-implicit Euler leads the closed form by g dt t / 2.
    #[test]
    fn gravity_within_the_stated_bound() {
        let g = Vec2::new(0.0, 9.81);
        let mut b = Body::new(Vec2::ZERO, 2.0);
        b.forces.push(Force::Gravity(g));
        for _ in 0..120 {
            b.step(DT);
        }
        let t = 2.0;
        let exact = g * (0.5 * t * t);
        let lead = g * (DT * t / 2.0);
        assert!((b.pos - (exact + lead)).length() < 1e-3, "{}", b.pos);
        assert!((b.vel - g * t).length() < 1e-3);
    }

    /// Drag decays speed as e^(−k t / m), within one step's error.
    #[test]
    fn drag_decays_exponentially() {
        let mut b = Body::new(Vec2::ZERO, 2.0);
        b.vel = Vec2::new(10.0, 0.0);
        b.forces.push(Force::Drag(1.0));
        for _ in 0..60 {
            b.step(DT);
        }
        let exact = 10.0 * (-0.5f32).exp();
        assert!((b.vel.x - exact).abs() < 0.03, "{} vs {exact}", b.vel.x);
    }

    /// A spring oscillates with period 2π √(m / k).
    #[test]
    fn spring_period() {
        let mut b = Body::new(Vec2::new(10.0, 0.0), 1.0);
        b.forces.push(Force::Spring {
            anchor: Vec2::ZERO,
            stiffness: 4.0 * std::f32::consts::PI * std::f32::consts::PI, // period 1 s
            rest: 0.0,
            damping: 0.0,
        });
        let mut crossings = Vec::new();
        let mut last = b.pos.x;
        for n in 1..=180 {
            b.step(DT);
            if last > 0.0 && b.pos.x <= 0.0 {
                crossings.push(n);
            }
            last = b.pos.x;
        }
        // Down-crossings a period (60 ticks) apart, the first at a quarter.
        assert_eq!(crossings.len(), 3, "{crossings:?}");
        assert!((crossings[1] - crossings[0] - 60i32).abs() <= 1);
        assert!((crossings[0] - 15i32).abs() <= 1);
    }

    /// Friction stops a sliding body where the closed form says; impulses
    /// and growing mass change the velocity by the stated amounts.
    #[test]
    fn friction_impulse_and_mass() {
        let mut b = Body::new(Vec2::ZERO, 1.0);
        b.vel = Vec2::new(6.0, 0.0);
        b.forces.push(Force::Friction { mu: 0.5, g: 10.0 });
        for _ in 0..120 {
            b.step(DT);
        }
        // Decelerating at 5 units/s² from 6: stops after 1.2 s, 3.6 units.
        assert_eq!(b.vel, Vec2::ZERO);
        assert!((b.pos.x - 3.6).abs() < 0.06, "{}", b.pos.x);

        let mut b = Body::new(Vec2::ZERO, 4.0);
        b.impulse(Vec2::new(8.0, 0.0));
        assert_eq!(b.vel, Vec2::new(2.0, 0.0));
        // Gaining mass from rest at 1 kg/s with no force: momentum is kept,
        // so after 4 s the mass has doubled and the speed halved.
        b.mass_rate = 1.0;
        for _ in 0..240 {
            b.step(DT);
        }
        assert!((b.mass - 8.0).abs() < 1e-3);
        assert!((b.vel.x - 1.0).abs() < 0.01, "{}", b.vel.x);
    }
}
