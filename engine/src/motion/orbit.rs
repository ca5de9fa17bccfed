//! A third-person camera that orbits its target: turned and zoomed by
//! the player, following on a spring, and kept above the ground and on
//! the target's side of anything in between.

use glam::Vec3;

use crate::view::Camera3d;

/// A camera circling a point above its target's feet, at a yaw, pitch
/// and distance the player turns and zooms; the point follows the
/// target on a spring, and the eye comes in front of whatever stands
/// between it and the target (a wall, a house) rather than behind it.
/// Drawn between ticks at the clock's alpha, as [`Follow`](super::Follow) is.
///
/// ```
/// use zoetrope::glam::Vec3;
/// use zoetrope::motion::Orbit;
///
/// let mut orbit = Orbit::new(0.0, 0.5, 6.0);
/// orbit.snap(Vec3::ZERO);
/// let eye = orbit.camera(1.0).eye;
/// assert!(eye.z < -4.0 && eye.y > 2.0, "{eye}"); // behind (−Z) and above
/// // A wall half way: the eye comes in front of it.
/// orbit.track(Vec3::ZERO, 1.0 / 60.0, |_, _| Some(0.5));
/// let near = orbit.camera(1.0).eye - orbit.focus();
/// assert!(near.length() < 3.0, "{near}");
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Orbit {
    /// Round the target, radians about +Y; 0 puts the eye on its −Z side.
    pub yaw: f32,
    /// Above the horizon, radians, held in `pitch_range`.
    pub pitch: f32,
    /// From the focus to the eye, held in `distance_range`.
    pub distance: f32,
    /// The least and most pitch (default 0.1 to 1.4).
    pub pitch_range: (f32, f32),
    /// The least and most distance (default 2 to 20).
    pub distance_range: (f32, f32),
    /// How far above the target's feet the camera looks (default 1).
    pub look_height: f32,
    /// The eye's least height above the ground plane, y = 0 (default 0.3).
    pub clearance: f32,
    /// Seconds for the focus to close half its distance to the target
    /// (default 0.2).
    pub half_life: f32,
    /// Vertical field of view, radians (default 50°).
    pub yfov: f32,
    focus: Vec3,
    eye: Vec3,
    last: (Vec3, Vec3),
}

impl Orbit {
    /// An orbit at `yaw`, `pitch` and `distance`, about the origin until
    /// [`snap`](Self::snap)ped or [`track`](Self::track)ed.
    pub fn new(yaw: f32, pitch: f32, distance: f32) -> Orbit {
        let mut orbit = Orbit {
            yaw,
            pitch,
            distance,
            pitch_range: (0.1, 1.4),
            distance_range: (2.0, 20.0),
            look_height: 1.0,
            clearance: 0.3,
            half_life: 0.2,
            yfov: 50f32.to_radians(),
            focus: Vec3::ZERO,
            eye: Vec3::ZERO,
            last: (Vec3::ZERO, Vec3::ZERO),
        };
        orbit.snap(Vec3::ZERO);
        orbit
    }

    /// Turns the eye round the target by `yaw` and `pitch` radians
    /// (right-drag, Q and E), pitch held in range.
    pub fn turn(&mut self, yaw: f32, pitch: f32) {
        self.yaw = (self.yaw + yaw).rem_euclid(std::f32::consts::TAU);
        self.pitch = (self.pitch + pitch).clamp(self.pitch_range.0, self.pitch_range.1);
    }

    /// Moves the eye in (`factor` below 1) or out, held in range.
    pub fn zoom(&mut self, factor: f32) {
        let (near, far) = self.distance_range;
        self.distance = (self.distance * factor.max(0.0)).clamp(near, far);
    }

    /// The point looked at: above the target's feet, on its way there.
    pub fn focus(&self) -> Vec3 {
        self.focus
    }

    /// From the focus towards the eye, unit length.
    fn back(&self) -> Vec3 {
        let pitch = self.pitch.clamp(self.pitch_range.0, self.pitch_range.1);
        let (sy, cy) = self.yaw.sin_cos();
        let (sp, cp) = pitch.sin_cos();
        Vec3::new(sy * cp, sp, -cy * cp)
    }

    /// Jumps to where it should be for a target whose feet are at
    /// `target` (the first frame, a cut), with nothing in between.
    pub fn snap(&mut self, target: Vec3) {
        self.focus = target + Vec3::Y * self.look_height;
        self.eye = self.place(|_, _| None);
        self.last = (self.eye, self.focus);
    }

    /// One tick of `dt` seconds after the target's feet moved to
    /// `target`. `blocked(from, to)` says how far along the segment from
    /// the focus to where the eye would be something stands in the way,
    /// as a fraction (a ray against the walls: `DisplayFile::pick_ray`),
    /// or `None`.
    pub fn track(&mut self, target: Vec3, dt: f32, blocked: impl FnMut(Vec3, Vec3) -> Option<f32>) {
        self.last = (self.eye, self.focus);
        let share = if self.half_life > 0.0 {
            1.0 - 0.5f32.powf(dt / self.half_life)
        } else {
            1.0
        };
        self.focus = self.focus.lerp(target + Vec3::Y * self.look_height, share);
        self.eye = self.place(blocked);
    }

    /// Where the eye goes for the focus as it is: out along the yaw and
    /// pitch, in front of what is in the way, above the ground.
    fn place(&self, mut blocked: impl FnMut(Vec3, Vec3) -> Option<f32>) -> Vec3 {
        let (near, far) = self.distance_range;
        let distance = self.distance.clamp(near, far);
        let wanted = self.focus + self.back() * distance;
        // A little in front of the hit, so the near plane does not cut
        // the wall; never nearer than 0.3 to the focus.
        let eye = match blocked(self.focus, wanted) {
            Some(t) if (0.0..1.0).contains(&t) => {
                let d = (distance * t - 0.2).max(0.3);
                self.focus + self.back() * d
            }
            _ => wanted,
        };
        Vec3::new(eye.x, eye.y.max(self.clearance), eye.z)
    }

    /// The camera `alpha` of the way from the last tick's place to this
    /// tick's ([`Renderer::alpha`](crate::Renderer::alpha); 1 is now).
    pub fn camera(&self, alpha: f32) -> Camera3d {
        let a = alpha.clamp(0.0, 1.0);
        Camera3d::perspective(
            self.last.0.lerp(self.eye, a),
            self.last.1.lerp(self.focus, a),
            self.yfov,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The eye never goes under the ground, however low the pitch and
    /// however far below the focus the orbit would put it.
    #[test]
    fn the_eye_stays_above_the_ground() {
        let mut orbit = Orbit::new(0.0, 0.1, 20.0);
        orbit.look_height = 0.0;
        orbit.pitch_range = (-1.0, 1.0);
        orbit.pitch = -0.8;
        orbit.snap(Vec3::ZERO);
        let eye = orbit.camera(1.0).eye;
        assert_eq!(eye.y, orbit.clearance);
        assert!(eye.z < -10.0, "{eye}");
    }

    /// The focus follows on its spring: half way after one half-life,
    /// and the frame between ticks draws between the two.
    #[test]
    fn the_focus_springs_after_the_target() {
        let mut orbit = Orbit::new(0.0, 0.5, 6.0);
        orbit.snap(Vec3::ZERO);
        orbit.track(Vec3::new(4.0, 0.0, 0.0), orbit.half_life, |_, _| None);
        assert!((orbit.focus().x - 2.0).abs() < 1e-5);
        let between = orbit.camera(0.5).target;
        assert!((between.x - 1.0).abs() < 1e-5, "{between}");
    }

    /// Turning wraps the yaw and holds the pitch; zooming holds the
    /// distance.
    #[test]
    fn turning_and_zooming_stay_in_range() {
        let mut orbit = Orbit::new(6.0, 0.5, 6.0);
        orbit.turn(1.0, 5.0);
        assert!((orbit.yaw - (7.0 - std::f32::consts::TAU)).abs() < 1e-5);
        assert_eq!(orbit.pitch, orbit.pitch_range.1);
        orbit.zoom(100.0);
        assert_eq!(orbit.distance, orbit.distance_range.1);
        orbit.zoom(0.0);
        assert_eq!(orbit.distance, orbit.distance_range.0);
    }
}
