//! Moving things in 3D on the ground plane (x and z, +Y up): constant
//! speed to a point, turning the short way round at a constant rate,
//! and a camera that follows from behind, catching up smoothly.

use std::f32::consts::{PI, TAU};

use glam::{Affine3A, Quat, Vec3};

use crate::view::Camera3d;

/// `from` turned towards `to` by at most `max_step` (radians, not
/// negative), the short way round: angles wrap, so from 170° to −170° is
/// 20° anticlockwise, not 340° back. The result is in −π..=π.
///
/// ```
/// use zoetrope::motion::turn_towards;
/// let (a, b) = (170f32.to_radians(), -170f32.to_radians());
/// let turned = turn_towards(a, b, 5f32.to_radians());
/// assert!((turned.to_degrees() - 175.0).abs() < 1e-4);
/// assert!((turn_towards(a, b, 1.0) - b).abs() < 1e-6); // arrives
/// ```
pub fn turn_towards(from: f32, to: f32, max_step: f32) -> f32 {
    let diff = wrap(to - from);
    let step = max_step.max(0.0);
    wrap(if diff.abs() <= step {
        to
    } else {
        from + step * diff.signum()
    })
}

/// An angle in −π..=π (one already there is kept as it is).
fn wrap(a: f32) -> f32 {
    if (-PI..=PI).contains(&a) {
        return a;
    }
    let w = (a + PI).rem_euclid(TAU) - PI;
    if w == -PI { PI } else { w }
}

/// `from` moved towards `to` by at most `max_step` (world units), never
/// past it.
pub fn move_towards(from: Vec3, to: Vec3, max_step: f32) -> Vec3 {
    let d = to - from;
    let len = d.length();
    if len <= max_step.max(0.0) || len == 0.0 {
        to
    } else {
        from + d * (max_step / len)
    }
}

/// The yaw (about +Y) that faces along `direction` on the ground: 0
/// faces +Z (glTF's forward), π/2 faces +X.
pub fn yaw_of(direction: Vec3) -> f32 {
    direction.x.atan2(direction.z)
}

/// Something that walks on the ground plane: to a point at a constant
/// speed, turning to face where it goes at a constant rate (it walks
/// while it turns, as people do). Step it on the fixed tick; draw it
/// with [`transform`](Self::transform).
///
/// ```
/// use zoetrope::glam::Vec3;
/// use zoetrope::motion::GroundMover;
///
/// let mut walker = GroundMover::new(Vec3::ZERO, 2.0); // 2 units a second
/// walker.go_to(Vec3::new(3.0, 0.0, 4.0)); // 5 units away
/// for _ in 0..60 {
///     walker.step(1.0 / 60.0);
/// }
/// assert!((walker.position.length() - 2.0).abs() < 1e-4); // a second's walk
/// for _ in 0..120 {
///     walker.step(1.0 / 60.0);
/// }
/// assert_eq!(walker.position, Vec3::new(3.0, 0.0, 4.0));
/// assert!(walker.arrived());
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GroundMover {
    /// Where it stands.
    pub position: Vec3,
    /// Which way it faces: radians about +Y, 0 facing +Z.
    pub yaw: f32,
    /// World units a second.
    pub speed: f32,
    /// Radians a second it turns at (default a full turn in 0.75 s).
    pub turn_rate: f32,
    target: Option<Vec3>,
}

impl GroundMover {
    /// Standing at `position`, facing +Z, walking at `speed`.
    pub fn new(position: Vec3, speed: f32) -> GroundMover {
        GroundMover {
            position,
            yaw: 0.0,
            speed,
            turn_rate: TAU / 0.75,
            target: None,
        }
    }

    /// Sets off for `target` (its height is kept: it walks on the level).
    pub fn go_to(&mut self, target: Vec3) {
        self.target = Some(Vec3::new(target.x, self.position.y, target.z));
    }

    /// Stops where it is.
    pub fn stop(&mut self) {
        self.target = None;
    }

    /// Where it is going, if anywhere.
    pub fn target(&self) -> Option<Vec3> {
        self.target
    }

    /// True when it is going nowhere.
    pub fn arrived(&self) -> bool {
        self.target.is_none()
    }

    /// One step of `dt` seconds: turned towards the target, moved
    /// towards it; arriving ends the walk. Returns where it now stands
    /// ([`transform`](Self::transform)), for its segment and a camera
    /// following it.
    pub fn step(&mut self, dt: f32) -> Affine3A {
        if let Some(target) = self.target {
            self.walk(target, dt);
        }
        self.transform()
    }

    fn walk(&mut self, target: Vec3, dt: f32) {
        let to = target - self.position;
        if to.length_squared() > 0.0 {
            self.yaw = turn_towards(self.yaw, yaw_of(to), self.turn_rate * dt);
        }
        self.position = move_towards(self.position, target, self.speed * dt);
        if self.position == target {
            self.target = None;
        }
    }

    /// Where and which way it stands, for its segment.
    pub fn transform(&self) -> Affine3A {
        Affine3A::from_rotation_translation(Quat::from_rotation_y(self.yaw), self.position)
    }
}

/// A camera that follows a target from behind and above: each tick it
/// moves a share of the way to where it should be, so it catches up
/// smoothly and never overshoots (halving the distance every
/// [`half_life`](Self::half_life)), and between ticks it is drawn part
/// of the way from the last tick's place (by the clock's alpha).
///
/// ```
/// use zoetrope::glam::{Affine3A, Vec3};
/// use zoetrope::motion::Follow;
///
/// let mut follow = Follow::new(Vec3::new(0.0, 3.0, -6.0)); // behind, above
/// follow.snap(&Affine3A::IDENTITY);
/// assert_eq!(follow.camera(1.0).eye, Vec3::new(0.0, 3.0, -6.0));
/// // The target jumps 4 along +x; after one half-life the camera is half way.
/// let moved = Affine3A::from_translation(Vec3::new(4.0, 0.0, 0.0));
/// follow.track(&moved, follow.half_life);
/// assert!((follow.camera(1.0).eye.x - 2.0).abs() < 1e-5);
/// assert_eq!(follow.camera(0.0).eye.x, 0.0); // the tick before
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Follow {
    /// Where the eye sits in the target's own space (it faces +Z, so
    /// behind is −Z): turning the target swings the camera round.
    pub offset: Vec3,
    /// What the eye looks at, in the target's space: a little above
    /// its feet by default.
    pub look_at: Vec3,
    /// Seconds to close half the distance to where it should be
    /// (default 0.15).
    pub half_life: f32,
    /// Vertical field of view, radians (default 50°).
    pub yfov: f32,
    eye: Vec3,
    look: Vec3,
    last: (Vec3, Vec3),
}

impl Default for Follow {
    /// Where third-person cameras usually sit: 7 behind, 4 above.
    fn default() -> Follow {
        Follow::new(Vec3::new(0.0, 4.0, -7.0))
    }
}

impl Follow {
    /// Following from `offset` (in the target's space), where it should
    /// be for a target at the origin facing +Z ([`snap`](Self::snap)
    /// puts it behind another).
    pub fn new(offset: Vec3) -> Follow {
        let look_at = Vec3::new(0.0, 0.5, 0.0);
        Follow {
            offset,
            look_at,
            half_life: 0.15,
            yfov: 50f32.to_radians(),
            eye: offset,
            look: look_at,
            last: (offset, look_at),
        }
    }

    /// Jumps to where it should be behind `target` (the first frame, a
    /// cut).
    pub fn snap(&mut self, target: &Affine3A) {
        self.eye = target.transform_point3(self.offset);
        self.look = target.transform_point3(self.look_at);
        self.last = (self.eye, self.look);
    }

    /// One tick of `dt` seconds after `target` moved.
    pub fn track(&mut self, target: &Affine3A, dt: f32) {
        self.last = (self.eye, self.look);
        let share = if self.half_life > 0.0 {
            1.0 - 0.5f32.powf(dt / self.half_life)
        } else {
            1.0
        };
        self.eye = self.eye.lerp(target.transform_point3(self.offset), share);
        self.look = self.look.lerp(target.transform_point3(self.look_at), share);
    }

    /// The camera `alpha` of the way from the last tick's place to this
    /// tick's ([`Renderer::alpha`](crate::Renderer::alpha); 1 is now).
    pub fn camera(&self, alpha: f32) -> Camera3d {
        let a = alpha.clamp(0.0, 1.0);
        Camera3d::perspective(
            self.last.0.lerp(self.eye, a),
            self.last.1.lerp(self.look, a),
            self.yfov,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn turning_takes_the_short_way_and_wraps() {
        let d = f32::to_radians;
        assert!((turn_towards(d(10.0), d(350.0), d(5.0)) - d(5.0)).abs() < 1e-5);
        // Across ±180°: one degree the short way lands on it (as +π or −π).
        assert!(wrap(turn_towards(d(-179.0), d(179.0), d(1.0)) - d(180.0)).abs() < 1e-5);
        assert_eq!(turn_towards(1.0, 2.0, 0.0), 1.0);
        assert!((wrap(3.0 * PI) - PI).abs() < 1e-5);
    }

    /// Walking due +x turns it to face +x (yaw π/2) within the turn
    /// rate's time, and it walks at its speed all the while.
    #[test]
    fn a_mover_turns_to_face_its_way() {
        let mut m = GroundMover::new(Vec3::ZERO, 1.0);
        m.go_to(Vec3::new(10.0, 5.0, 0.0));
        assert_eq!(m.target(), Some(Vec3::new(10.0, 0.0, 0.0)));
        for _ in 0..30 {
            m.step(1.0 / 60.0);
        }
        assert!((m.yaw - PI / 2.0).abs() < 1e-5, "{}", m.yaw);
        assert!((m.position.length() - 0.5).abs() < 1e-4);
        let forward = m.transform().transform_vector3(Vec3::Z);
        assert!((forward - Vec3::X).length() < 1e-5);
    }
}
