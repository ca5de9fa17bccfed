//! Transition presets for interface elements. The seed's guideline: a
//! transition completes within half a second, so every preset here does.

use glam::Vec2;

use super::ease::{Ease, ticks_for};
use super::track::Track;

/// Seconds a transition may take at most.
pub const MAX_SECONDS: f32 = 0.5;

/// A ready-made transition: tracks for alpha, offset and scale.
#[derive(Clone, Debug, PartialEq)]
pub struct Transition {
    /// Opacity, 0 to 1.
    pub alpha: Track<f32>,
    /// Offset from the element's resting place.
    pub offset: Track<Vec2>,
    /// Scale about the element's centre.
    pub scale: Track<f32>,
}

impl Transition {
    fn new(
        ticks: u32,
        alpha: (f32, f32),
        offset: (Vec2, Vec2),
        scale: (f32, f32),
        ease: Ease,
    ) -> Self {
        let t = u64::from(ticks);
        Transition {
            alpha: Track::new().key(0, alpha.0, ease).key(t, alpha.1, ease),
            offset: Track::new().key(0, offset.0, ease).key(t, offset.1, ease),
            scale: Track::new().key(0, scale.0, ease).key(t, scale.1, ease),
        }
    }

    /// Fades in over 0.2 s.
    pub fn fade_in(step_hz: u32) -> Self {
        Self::new(
            ticks_for(0.2, step_hz),
            (0.0, 1.0),
            (Vec2::ZERO, Vec2::ZERO),
            (1.0, 1.0),
            Ease::SineOut,
        )
    }

    /// Fades out over 0.2 s.
    pub fn fade_out(step_hz: u32) -> Self {
        Self::new(
            ticks_for(0.2, step_hz),
            (1.0, 0.0),
            (Vec2::ZERO, Vec2::ZERO),
            (1.0, 1.0),
            Ease::SineIn,
        )
    }

    /// Slides in from `from` (an offset) over 0.3 s, decelerating.
    pub fn slide_in(from: Vec2, step_hz: u32) -> Self {
        Self::new(
            ticks_for(0.3, step_hz),
            (0.0, 1.0),
            (from, Vec2::ZERO),
            (1.0, 1.0),
            Ease::CubicOut,
        )
    }

    /// Grows from 80% and fades in over 0.15 s: a pop-up.
    pub fn pop(step_hz: u32) -> Self {
        Self::new(
            ticks_for(0.15, step_hz),
            (0.0, 1.0),
            (Vec2::ZERO, Vec2::ZERO),
            (0.8, 1.0),
            Ease::QuadOut,
        )
    }

    /// Ticks until it completes.
    pub fn ticks(&self) -> u64 {
        self.alpha
            .end()
            .max(self.offset.end())
            .max(self.scale.end())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every preset completes within half a second, at 24, 60 and 144 Hz,
    /// and ends at rest: opaque, in place, full size.
    #[test]
    fn presets_finish_within_half_a_second() {
        for hz in [24, 60, 144] {
            for t in [
                Transition::fade_in(hz),
                Transition::slide_in(Vec2::new(0.0, 40.0), hz),
                Transition::pop(hz),
            ] {
                assert!(t.ticks() as f32 <= MAX_SECONDS * hz as f32, "{t:?}");
                let end = t.ticks() as f64;
                assert_eq!(t.alpha.sample(end), Some(1.0));
                assert_eq!(t.offset.sample(end), Some(Vec2::ZERO));
                assert_eq!(t.scale.sample(end), Some(1.0));
            }
            assert!(Transition::fade_out(hz).ticks() as f32 <= MAX_SECONDS * hz as f32);
        }
        assert_eq!(Transition::slide_in(Vec2::X, 60).ticks(), 18);
    }
}
