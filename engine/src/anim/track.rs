//! Key frames and in-betweens: a track holds values at chosen ticks and
//! gives the in-between at any tick, eased per key.

use glam::{Vec2, Vec3};

use super::ease::Ease;
use crate::primitive::Color;
use crate::view::{Camera2d, Camera3d, Projection};

/// A value that can be in-betweened.
pub trait Animatable: Clone {
    /// The value `t` of the way from `self` to `to` (`t` in `[0, 1]`).
    fn lerp_to(&self, to: &Self, t: f32) -> Self;
}

impl Animatable for f32 {
    fn lerp_to(&self, to: &Self, t: f32) -> Self {
        self + (to - self) * t
    }
}

impl Animatable for Vec2 {
    fn lerp_to(&self, to: &Self, t: f32) -> Self {
        self.lerp(*to, t)
    }
}

impl Animatable for Vec3 {
    fn lerp_to(&self, to: &Self, t: f32) -> Self {
        self.lerp(*to, t)
    }
}

impl Animatable for Color {
    fn lerp_to(&self, to: &Self, t: f32) -> Self {
        self.lerp(*to, t)
    }
}

/// Visibility and other switches change at the next key.
impl Animatable for bool {
    fn lerp_to(&self, to: &Self, t: f32) -> Self {
        if t >= 1.0 { *to } else { *self }
    }
}

/// In-betweened by key-frame [`Track`](crate::anim::Track)s: eye, target
/// and up move straight, a perspective lens's field of view and planes
/// blend; between lenses of different kinds the first holds until the
/// second's key.
impl Animatable for Camera3d {
    fn lerp_to(&self, to: &Self, t: f32) -> Self {
        let projection = match (self.projection, to.projection) {
            (
                Projection::Perspective {
                    yfov: a,
                    aspect,
                    near: na,
                    far: fa,
                },
                Projection::Perspective {
                    yfov: b,
                    near: nb,
                    far: fb,
                    ..
                },
            ) => Projection::Perspective {
                yfov: a + (b - a) * t,
                aspect,
                near: na + (nb - na) * t,
                far: fa.zip(fb).map(|(x, y)| x + (y - x) * t),
            },
            (a, b) => {
                if t >= 1.0 {
                    b
                } else {
                    a
                }
            }
        };
        Camera3d {
            eye: self.eye.lerp(to.eye, t),
            target: self.target.lerp(to.target, t),
            up: self.up.lerp(to.up, t).normalize_or(self.up),
            projection,
        }
    }
}

/// A key frame: a value at a tick, and how the in-betweens leading to the
/// next key are spaced.
#[derive(Clone, Debug, PartialEq)]
pub struct Key<T> {
    /// When.
    pub tick: u64,
    /// What.
    pub value: T,
    /// Spacing of the in-betweens from this key to the next.
    pub ease: Ease,
}

/// Key frames of one attribute, in tick order.
#[derive(Clone, Debug, PartialEq)]
pub struct Track<T> {
    keys: Vec<Key<T>>,
    looping: bool,
}

impl<T> Default for Track<T> {
    fn default() -> Self {
        Track {
            keys: Vec::new(),
            looping: false,
        }
    }
}

impl<T: Animatable> Track<T> {
    /// An empty track.
    pub fn new() -> Self {
        Track::default()
    }

    /// Adds (or replaces) the key at `tick`; returns the track for chaining.
    pub fn key(mut self, tick: u64, value: T, ease: Ease) -> Self {
        self.insert(Key { tick, value, ease });
        self
    }

    /// A looping track through `values`, `ticks` apart and back to the
    /// first, in-betweened linearly (for other spacing, build the keys
    /// with [`key`](Self::key) and call [`looping`](Self::looping)):
    /// colour cycling, a bob.
    ///
    /// ```
    /// use zoetrope::anim::Track;
    /// use zoetrope::Color;
    ///
    /// let (gold, red) = (Color::rgb(250, 220, 80), Color::rgb(250, 120, 40));
    /// let sun = Track::cycle(&[gold, red], 60);
    /// assert_eq!(sun.sample(60.0), Some(red));
    /// assert_eq!(sun.sample(240.0), Some(gold));
    /// ```
    pub fn cycle(values: &[T], ticks: u64) -> Self {
        let mut track = Track::new();
        let ticks = ticks.max(1);
        for (i, v) in values.iter().chain(values.first()).enumerate() {
            track.insert(Key {
                tick: i as u64 * ticks,
                value: v.clone(),
                ease: Ease::Linear,
            });
        }
        track.looping()
    }

    /// Makes the track repeat: past its last key it starts again from its
    /// first, so the last key should hold the first key's value for a
    /// seamless loop (a day–night cycle, a bobbing buoy).
    ///
    /// ```
    /// use zoetrope::anim::{Ease, Track};
    ///
    /// let bob = Track::new()
    ///     .key(0, 0.0, Ease::Linear)
    ///     .key(10, 4.0, Ease::Linear)
    ///     .key(20, 0.0, Ease::Linear)
    ///     .looping();
    /// assert_eq!(bob.sample(5.0), Some(2.0));
    /// assert_eq!(bob.sample(25.0), Some(2.0)); // once round, and again
    /// assert_eq!(bob.sample(2005.0), Some(2.0));
    /// ```
    pub fn looping(mut self) -> Self {
        self.looping = true;
        self
    }

    /// Adds (or replaces) a key, keeping tick order.
    pub fn insert(&mut self, key: Key<T>) {
        match self.keys.binary_search_by_key(&key.tick, |k| k.tick) {
            Ok(i) => self.keys[i] = key,
            Err(i) => self.keys.insert(i, key),
        }
    }

    /// The keys, in tick order.
    pub fn keys(&self) -> &[Key<T>] {
        &self.keys
    }

    /// Tick of the last key (0 when empty).
    pub fn end(&self) -> u64 {
        self.keys.last().map_or(0, |k| k.tick)
    }

    /// The value at `tick`: the first key's before it, the last key's
    /// after (or, [looping](Self::looping), the value as many whole loops
    /// back), in-betweened between. `None` for an empty track.
    pub fn sample(&self, tick: f64) -> Option<T> {
        let first = self.keys.first()?;
        let start = first.tick as f64;
        let period = self.end() as f64 - start;
        let tick = if self.looping && period > 0.0 && tick > start {
            start + (tick - start).rem_euclid(period)
        } else {
            tick
        };
        if tick <= first.tick as f64 {
            return Some(first.value.clone());
        }
        // The last key at or before `tick`.
        let i = self.keys.partition_point(|k| k.tick as f64 <= tick) - 1;
        let a = &self.keys[i];
        let Some(b) = self.keys.get(i + 1) else {
            return Some(a.value.clone());
        };
        let t = (tick - a.tick as f64) / (b.tick - a.tick) as f64;
        Some(a.value.lerp_to(&b.value, a.ease.apply(t as f32)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    /// A track of cameras in-betweens the eye and the field of view.
    #[test]
    fn a_track_moves_the_camera() {
        let a = Camera3d::perspective(Vec3::new(0.0, 0.0, 5.0), Vec3::ZERO, 1.0);
        let b = Camera3d::perspective(Vec3::new(5.0, 0.0, 0.0), Vec3::ZERO, 0.5);
        let track = Track::new()
            .key(0, a, Ease::Linear)
            .key(10, b, Ease::Linear);
        let mid = track.sample(5.0).unwrap();
        assert_eq!(mid.eye, Vec3::new(2.5, 0.0, 2.5));
        assert!(
            matches!(mid.projection, Projection::Perspective { yfov, .. } if (yfov - 0.75).abs() < 1e-6)
        );
    }

    /// Linear and eased in-betweens at given ticks; clamped outside.
    #[test]
    fn values_at_ticks() {
        let t = Track::new()
            .key(10, Vec2::new(0.0, 0.0), Ease::Linear)
            .key(30, Vec2::new(100.0, 50.0), Ease::SineInOut)
            .key(40, Vec2::new(100.0, 0.0), Ease::Linear);
        assert_eq!(t.sample(0.0), Some(Vec2::ZERO));
        assert_eq!(t.sample(15.0), Some(Vec2::new(25.0, 12.5)));
        assert_eq!(t.sample(30.0), Some(Vec2::new(100.0, 50.0)));
        // Halfway through a sine in-out is halfway.
        let mid = t.sample(35.0).unwrap();
        assert!((mid.y - 25.0).abs() < 1e-4, "{mid}");
        // A quarter of the way: (1 - cos(pi/4)) / 2 = 0.1464 done.
        let q = t.sample(32.5).unwrap();
        assert!((q.y - 50.0 * (1.0 - 0.146447)).abs() < 1e-3, "{q}");
        assert_eq!(t.sample(1000.0), Some(Vec2::new(100.0, 0.0)));
        assert_eq!(Track::<f32>::new().sample(3.0), None);
    }

    /// Keys may come in any order; a key at the same tick replaces.
    #[test]
    fn keys_stay_ordered() {
        let t = Track::new()
            .key(20, 2.0f32, Ease::Linear)
            .key(0, 0.0, Ease::Linear)
            .key(20, 4.0, Ease::Linear);
        assert_eq!(t.keys().len(), 2);
        assert_eq!(t.sample(10.0), Some(2.0));
        let vis = Track::new()
            .key(0, true, Ease::Linear)
            .key(5, false, Ease::Linear);
        assert_eq!(vis.sample(4.9), Some(true));
        assert_eq!(vis.sample(5.0), Some(false));
    }
}

/// Key-framed attributes of one segment. Empty tracks leave their
/// attribute alone.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SegmentTracks {
    /// Translation.
    pub position: Track<Vec2>,
    /// Rotation in radians about the segment's origin.
    pub rotation: Track<f32>,
    /// Scale.
    pub scale: Track<Vec2>,
    /// Tint, alpha included.
    pub tint: Track<Color>,
    /// Visibility.
    pub visible: Track<bool>,
}

impl SegmentTracks {
    /// Sets segment `name` to the tracks' values at `tick`.
    pub fn apply(
        &self,
        file: &mut crate::segment::DisplayFile,
        name: &str,
        tick: f64,
    ) -> Result<(), crate::segment::SegmentError> {
        let (p, r, s) = (
            self.position.sample(tick),
            self.rotation.sample(tick),
            self.scale.sample(tick),
        );
        if p.is_some() || r.is_some() || s.is_some() {
            let t = glam::Affine2::from_scale_angle_translation(
                s.unwrap_or(Vec2::ONE),
                r.unwrap_or(0.0),
                p.unwrap_or(Vec2::ZERO),
            );
            file.set_transform(name, crate::primitive::to_affine3(&t))?;
        }
        if let Some(c) = self.tint.sample(tick) {
            file.set_tint(name, c)?;
        }
        if let Some(v) = self.visible.sample(tick) {
            file.set_visibility(name, v)?;
        }
        Ok(())
    }
}

/// Key-framed camera moves.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct CameraTracks {
    /// The point the camera looks at.
    pub center: Track<Vec2>,
    /// Zoom.
    pub zoom: Track<f32>,
    /// Tilt (roll) in radians.
    pub tilt: Track<f32>,
}

impl CameraTracks {
    /// Sets `camera` to the tracks' values at `tick`.
    pub fn apply(&self, camera: &mut Camera2d, tick: f64) {
        if let Some(c) = self.center.sample(tick) {
            camera.center = c;
        }
        if let Some(z) = self.zoom.sample(tick) {
            camera.zoom = z;
        }
        if let Some(t) = self.tilt.sample(tick) {
            camera.tilt = t;
        }
    }
}

#[cfg(test)]
mod apply_tests {
    use super::*;
    use crate::primitive::Primitive;
    use crate::segment::DisplayFile;

    /// Segment and camera attributes follow their tracks tick by tick.
    #[test]
    fn tracks_drive_segments_and_camera() {
        let mut file = DisplayFile::new();
        file.create("sun").unwrap();
        file.append(Primitive::polygon(
            vec![Vec2::ZERO, Vec2::X, Vec2::Y],
            Color::WHITE,
        ))
        .unwrap();
        file.close().unwrap();
        let tracks = SegmentTracks {
            position: Track::new()
                .key(0, Vec2::new(0.0, 100.0), Ease::Linear)
                .key(60, Vec2::new(0.0, 40.0), Ease::Linear),
            tint: Track::new()
                .key(0, Color::rgba(255, 255, 255, 0), Ease::Linear)
                .key(30, Color::WHITE, Ease::Linear),
            visible: Track::new()
                .key(0, false, Ease::Linear)
                .key(10, true, Ease::Linear),
            ..Default::default()
        };
        tracks.apply(&mut file, "sun", 15.0).unwrap();
        let a = file.row("sun").unwrap().attributes;
        assert_eq!(a.transform.translation, glam::Vec3A::new(0.0, 85.0, 0.0));
        assert_eq!(a.tint.a, 128);
        assert!(a.visible);
        assert!(tracks.apply(&mut file, "moon", 0.0).is_err());

        let mut camera = Camera2d::new(320.0, 180.0);
        let cam = CameraTracks {
            zoom: Track::new()
                .key(0, 1.0, Ease::Linear)
                .key(20, 3.0, Ease::Linear),
            ..Default::default()
        };
        let center = camera.center;
        cam.apply(&mut camera, 10.0);
        assert_eq!((camera.zoom, camera.center), (2.0, center));
    }
}
