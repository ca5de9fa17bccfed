//! Easing curves: how far along an in-between is at a fraction of its
//! time. The textbook's "simulated accelerations" space in-betweens by a
//! sine (ease in: 1 − cos(πt/2); ease out: sin(πt/2); both: (1 − cos πt)/2);
//! the polynomial curves are the ones UI toolkits use.

use std::f32::consts::{FRAC_PI_2, PI};

/// An easing curve `[0, 1] → [0, 1]` with `f(0) = 0` and `f(1) = 1`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Hash)]
pub enum Ease {
    /// Constant speed.
    #[default]
    Linear,
    /// Holds the start value until the end, then jumps.
    Hold,
    /// Sine-spaced acceleration from rest.
    SineIn,
    /// Sine-spaced deceleration to rest.
    SineOut,
    /// Accelerates then decelerates (sine-spaced).
    SineInOut,
    /// t².
    QuadIn,
    /// 1 − (1 − t)².
    QuadOut,
    /// Quadratic in, then out.
    QuadInOut,
    /// t³.
    CubicIn,
    /// 1 − (1 − t)³.
    CubicOut,
    /// Cubic in, then out.
    CubicInOut,
}

impl Ease {
    /// Every curve, for tests and tables.
    pub const ALL: [Ease; 11] = [
        Ease::Linear,
        Ease::Hold,
        Ease::SineIn,
        Ease::SineOut,
        Ease::SineInOut,
        Ease::QuadIn,
        Ease::QuadOut,
        Ease::QuadInOut,
        Ease::CubicIn,
        Ease::CubicOut,
        Ease::CubicInOut,
    ];

    /// The fraction done at fraction of time `t` (clamped to `[0, 1]`).
    pub fn apply(self, t: f32) -> f32 {
        let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
        match self {
            Ease::Linear => t,
            Ease::Hold => {
                if t >= 1.0 {
                    1.0
                } else {
                    0.0
                }
            }
            Ease::SineIn => 1.0 - (t * FRAC_PI_2).cos(),
            Ease::SineOut => (t * FRAC_PI_2).sin(),
            Ease::SineInOut => (1.0 - (t * PI).cos()) * 0.5,
            Ease::QuadIn => t * t,
            Ease::QuadOut => 1.0 - (1.0 - t) * (1.0 - t),
            Ease::QuadInOut => {
                if t < 0.5 {
                    2.0 * t * t
                } else {
                    1.0 - 2.0 * (1.0 - t) * (1.0 - t)
                }
            }
            Ease::CubicIn => t * t * t,
            Ease::CubicOut => 1.0 - (1.0 - t).powi(3),
            Ease::CubicInOut => {
                if t < 0.5 {
                    4.0 * t * t * t
                } else {
                    1.0 - 4.0 * (1.0 - t).powi(3)
                }
            }
        }
    }

    /// The curve's name in animation files and scripts.
    pub fn name(self) -> &'static str {
        match self {
            Ease::Linear => "LINEAR",
            Ease::Hold => "HOLD",
            Ease::SineIn => "EASEIN",
            Ease::SineOut => "EASEOUT",
            Ease::SineInOut => "EASE",
            Ease::QuadIn => "QUADIN",
            Ease::QuadOut => "QUADOUT",
            Ease::QuadInOut => "QUAD",
            Ease::CubicIn => "CUBICIN",
            Ease::CubicOut => "CUBICOUT",
            Ease::CubicInOut => "CUBIC",
        }
    }

    /// The curve named `name` (any case), see [`name`](Self::name).
    pub fn parse(name: &str) -> Option<Ease> {
        let upper = name.to_ascii_uppercase();
        Ease::ALL.into_iter().find(|e| e.name() == upper)
    }
}

/// Ticks an animation of `seconds` lasts at `step_hz` (at least 1): the
/// number of in-betweens follows from the tick rate, one per tick.
pub fn ticks_for(seconds: f32, step_hz: u32) -> u32 {
    ((seconds * step_hz as f32).round() as u32).max(1)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every curve starts at 0, ends at 1 and never runs backwards.
    #[test]
    fn curves_are_monotone_from_0_to_1() {
        for e in Ease::ALL {
            assert_eq!(e.apply(0.0), 0.0, "{e:?}");
            assert!((e.apply(1.0) - 1.0).abs() < 1e-6, "{e:?}");
            let mut last = 0.0;
            for i in 0..=100 {
                let v = e.apply(i as f32 / 100.0);
                assert!(v >= last - 1e-6, "{e:?} at {i}");
                last = v;
            }
            assert_eq!(Ease::parse(e.name()), Some(e));
        }
    }

    /// The textbook's sine spacing: 4 in-betweens of an ease-in.
    #[test]
    fn sine_spaced_inbetweens() {
        let spaced: Vec<f32> = (1..5).map(|i| Ease::SineIn.apply(i as f32 / 5.0)).collect();
        let want = [0.048943, 0.190983, 0.412215, 0.690983];
        for (g, w) in spaced.iter().zip(want) {
            assert!((g - w).abs() < 1e-5, "{spaced:?}");
        }
        assert_eq!(ticks_for(0.5, 60), 30);
        assert_eq!(ticks_for(0.25, 24), 6);
    }
}
