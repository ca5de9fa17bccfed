//! The fixed-timestep clock.
//!
//! Games render at whatever rate the display and the machine allow, but a
//! simulation that advances by the wall-clock time of each frame behaves
//! differently on every run: collisions are missed at low frame rates, and
//! a replay diverges after a few seconds. [`FixedClock`] separates the two
//! (G. Fiedler, "Fix Your Timestep!"): frame times are poured into an
//! accumulator, and the simulation runs whole steps of one fixed `dt` while
//! the accumulator holds at least one. The remainder, as a fraction of a
//! step, is the interpolation factor [`FixedClock::alpha`] the renderer uses
//! to blend the previous and the current state.
//!
//! The simulation sees only [`Tick`]s — the fixed `dt` and the tick index —
//! never the wall clock, so the same inputs at the same ticks give the same
//! state on every run, whatever the frame times were.

use std::time::Duration;

/// Default step rate: 60 steps per second, the refresh rate of most
/// displays, so a 60 Hz game runs one step per frame.
pub const DEFAULT_STEP_HZ: u32 = 60;

/// Default clamp on one frame's time: 250 ms.
///
/// A frame that took longer (a breakpoint, a window drag, a slow disk) is
/// treated as if it took 250 ms. Without the clamp, a slow frame asks for
/// many steps, which makes the next frame slow too — the "spiral of death".
/// The game slows down instead of freezing.
pub const DEFAULT_MAX_FRAME: Duration = Duration::from_millis(250);

/// One fixed step of the simulation: which step it is and how long it lasts.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Tick {
    /// Index of this step, counted from 0 since the clock was created.
    pub index: u64,
    /// Length of every step.
    pub dt: Duration,
}

impl Tick {
    /// The step length in seconds, as the `f32` most simulation code wants.
    pub fn dt_secs(&self) -> f32 {
        self.dt.as_secs_f32()
    }

    /// Simulated time at the start of this step, in seconds.
    pub fn time_secs(&self) -> f64 {
        self.index as f64 * self.dt.as_secs_f64()
    }
}

/// The steps one call to [`FixedClock::advance`] asks the game to run.
///
/// It is a plain value (the clock has already counted them), so the caller
/// may borrow the clock, or anything else, while running them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Steps {
    first: u64,
    count: u32,
    dt: Duration,
}

impl Steps {
    /// How many steps to run this frame: 0, 1 or several.
    pub fn len(&self) -> u32 {
        self.count
    }

    /// True when the frame runs no step at all.
    pub fn is_empty(&self) -> bool {
        self.count == 0
    }
}

impl Iterator for Steps {
    type Item = Tick;

    fn next(&mut self) -> Option<Tick> {
        if self.count == 0 {
            return None;
        }
        let tick = Tick {
            index: self.first,
            dt: self.dt,
        };
        self.first += 1;
        self.count -= 1;
        Some(tick)
    }

    fn size_hint(&self) -> (usize, Option<usize>) {
        (self.count as usize, Some(self.count as usize))
    }
}

impl ExactSizeIterator for Steps {}

/// An accumulator that turns variable frame times into fixed steps.
///
/// Games render at whatever rate the display and the machine allow, but a
/// simulation that advances by the wall-clock time of each frame behaves
/// differently on every run: collisions are missed at low frame rates, and
/// a replay diverges after a few seconds. [`FixedClock`] separates the two
/// (G. Fiedler, "Fix Your Timestep!"): frame times are poured into an
/// accumulator, and the simulation runs whole steps of one fixed `dt` while
/// the accumulator holds at least one. The remainder, as a fraction of a
/// step, is the interpolation factor [`FixedClock::alpha`] the renderer uses
/// to blend the previous and the current state.
///
/// The simulation sees only [`Tick`]s — the fixed `dt` and the tick index —
/// never the wall clock, so the same inputs at the same ticks give the same
/// state on every run, whatever the frame times were.
///
/// Each frame, pass the frame's wall-clock time to [`advance`](Self::advance)
/// and run the [`Tick`]s it returns, then render with
/// [`alpha`](Self::alpha). Time is kept in whole nanoseconds, so
/// accumulation is exact and two runs fed the same frame times take their
/// steps on the same frames.
///
/// ```
/// use std::time::Duration;
/// use zoetrope::FixedClock;
///
/// let mut clock = FixedClock::new(50); // 20 ms steps
/// let steps = clock.advance(Duration::from_millis(45));
/// assert_eq!(steps.len(), 2); // 40 ms simulated, 5 ms carried over
/// assert_eq!(clock.alpha(), 0.25);
/// for tick in steps {
///     // update the simulation by tick.dt
///     assert!(tick.index < 2);
/// }
/// ```
#[derive(Clone, Debug)]
pub struct FixedClock {
    step_nanos: u64,
    max_frame: Duration,
    accumulator: u64,
    tick: u64,
    paused: bool,
    queued_steps: u32,
    scale: f64,
}

impl Default for FixedClock {
    fn default() -> Self {
        Self::new(DEFAULT_STEP_HZ)
    }
}

impl FixedClock {
    /// A clock that runs `steps_per_second` steps per simulated second.
    ///
    /// A rate of 0 is taken as 1, so the clock always has a step.
    pub fn new(steps_per_second: u32) -> Self {
        let hz = u64::from(steps_per_second.max(1));
        // Round down to whole nanoseconds (1/60 s is 16_666_666 ns), so that
        // k/hz seconds of frames always run at least k steps: rounding up
        // would make one second at 60 Hz run only 59.
        Self::with_step(Duration::from_nanos(1_000_000_000 / hz))
    }

    /// A clock with an explicit step length (at least 1 ns).
    pub fn with_step(step: Duration) -> Self {
        Self {
            step_nanos: duration_nanos(step).max(1),
            max_frame: DEFAULT_MAX_FRAME,
            accumulator: 0,
            tick: 0,
            paused: false,
            queued_steps: 0,
            scale: 1.0,
        }
    }

    /// Sets the clamp on one frame's time (see [`DEFAULT_MAX_FRAME`]).
    pub fn set_max_frame(&mut self, max_frame: Duration) {
        self.max_frame = max_frame;
    }

    /// The clamp on one frame's time.
    pub fn max_frame(&self) -> Duration {
        self.max_frame
    }

    /// The fixed step length.
    pub fn dt(&self) -> Duration {
        Duration::from_nanos(self.step_nanos)
    }

    /// Number of steps run since the clock was created: the index the next
    /// step will have.
    pub fn tick(&self) -> u64 {
        self.tick
    }

    /// Simulated time: the number of steps run times the step length.
    pub fn elapsed(&self) -> Duration {
        Duration::from_nanos(self.step_nanos.saturating_mul(self.tick))
    }

    /// How far the simulation is between its last step and the next, in
    /// `[0, 1)`: the factor to interpolate the rendered state by (1 only
    /// while more than `u32::MAX` steps asked for at once are still owed).
    pub fn alpha(&self) -> f32 {
        ((self.accumulator as f64 / self.step_nanos as f64) as f32).min(1.0)
    }

    /// Scales simulated time against wall time: 0.5 is slow motion, 2.0
    /// double speed. Negative or non-finite values are taken as 0. The clamp
    /// applies to the wall-clock frame time, before scaling.
    pub fn set_time_scale(&mut self, scale: f64) {
        self.scale = if scale.is_finite() {
            scale.max(0.0)
        } else {
            0.0
        };
    }

    /// The time scale (1.0 unless changed).
    pub fn time_scale(&self) -> f64 {
        self.scale
    }

    /// Stops simulated time: frames run no steps, and alpha holds still so
    /// the picture freezes where it was.
    pub fn pause(&mut self) {
        self.paused = true;
    }

    /// Lets simulated time run again from where it stopped; the time spent
    /// paused is not caught up.
    pub fn resume(&mut self) {
        self.paused = false;
    }

    /// True while paused.
    pub fn is_paused(&self) -> bool {
        self.paused
    }

    /// While paused, asks the next [`advance`](Self::advance) to run exactly
    /// one step (a debugger's "frame advance"). Calls add up. Has no effect
    /// while running.
    pub fn step_once(&mut self) {
        if self.paused {
            self.queued_steps = self.queued_steps.saturating_add(1);
        }
    }

    /// Adds one frame's wall-clock time and returns the steps to run now.
    pub fn advance(&mut self, frame: Duration) -> Steps {
        let count = if self.paused {
            std::mem::take(&mut self.queued_steps)
        } else {
            let clamped = frame.min(self.max_frame);
            let scaled = (duration_nanos(clamped) as f64 * self.scale).round() as u64;
            self.accumulator = self.accumulator.saturating_add(scaled);
            // More than u32::MAX steps at once (a 1 ns step and a raised
            // clamp) stay owed in the accumulator for the next frames, so
            // none is lost.
            let whole = (self.accumulator / self.step_nanos).min(u64::from(u32::MAX));
            self.accumulator -= whole * self.step_nanos;
            whole as u32
        };
        let steps = Steps {
            first: self.tick,
            count,
            dt: self.dt(),
        };
        self.tick += u64::from(count);
        steps
    }
}

fn duration_nanos(d: Duration) -> u64 {
    u64::try_from(d.as_nanos()).unwrap_or(u64::MAX)
}

/// Drives `update` through a script of frame times, as a headless run does:
/// each frame time is passed to `clock`, and `update` runs once per step.
/// Returns the number of steps run.
///
/// Because the simulation sees only ticks, two runs with the same script —
/// or with any scripts that add up to the same number of steps — end in the
/// same state.
pub fn drive<I, F>(clock: &mut FixedClock, frame_times: I, mut update: F) -> u64
where
    I: IntoIterator<Item = Duration>,
    F: FnMut(Tick),
{
    let mut ran = 0;
    for frame in frame_times {
        for tick in clock.advance(frame) {
            update(tick);
            ran += 1;
        }
    }
    ran
}

#[cfg(test)]
mod tests {
    use super::*;

    const MS: Duration = Duration::from_millis(1);

    fn clock_50hz() -> FixedClock {
        FixedClock::new(50)
    }

    /// A frame shorter than a step runs no step and carries its time over.
    #[test]
    fn short_frame_runs_zero_steps() {
        let mut c = clock_50hz();
        assert_eq!(c.advance(10 * MS).len(), 0);
        assert_eq!(c.alpha(), 0.5);
        assert_eq!(c.advance(10 * MS).len(), 1);
        assert_eq!(c.alpha(), 0.0);
        assert_eq!(c.tick(), 1);
    }

    /// A frame of exactly one step runs one step.
    #[test]
    fn one_step_frame() {
        let mut c = clock_50hz();
        let steps: Vec<Tick> = c.advance(20 * MS).collect();
        assert_eq!(
            steps,
            vec![Tick {
                index: 0,
                dt: 20 * MS
            }]
        );
    }

    /// A long frame runs many steps with consecutive indices.
    #[test]
    fn long_frame_runs_many_steps() {
        let mut c = clock_50hz();
        c.advance(5 * MS);
        let idx: Vec<u64> = c.advance(100 * MS).map(|t| t.index).collect();
        assert_eq!(idx, vec![0, 1, 2, 3, 4]);
        assert_eq!(c.alpha(), 0.25);
        assert_eq!(c.elapsed(), 100 * MS);
    }

    /// Half a step plus 1 ms, twice, is one step and 2 ms over (bevy_time's
    /// classic check).
    #[test]
    fn half_step_plus_a_millisecond() {
        let mut c = clock_50hz();
        assert_eq!(c.advance(11 * MS).len(), 0);
        assert_eq!(c.advance(11 * MS).len(), 1);
        assert!((c.alpha() - 0.1).abs() < 1e-6);
    }

    /// A one-second frame is clamped to 250 ms: 12 steps, 10 ms left over.
    #[test]
    fn clamp_stops_the_spiral_of_death() {
        let mut c = clock_50hz();
        assert_eq!(c.advance(Duration::from_secs(1)).len(), 12);
        assert_eq!(c.alpha(), 0.5);
        c.set_max_frame(40 * MS);
        assert_eq!(c.advance(Duration::from_secs(10)).len(), 2);
    }

    /// Paused frames run nothing; step_once runs exactly one step.
    #[test]
    fn pause_and_single_step() {
        let mut c = clock_50hz();
        c.advance(30 * MS);
        c.pause();
        assert_eq!(c.advance(100 * MS).len(), 0);
        assert_eq!(c.alpha(), 0.5, "alpha holds while paused");
        c.step_once();
        c.step_once();
        let steps: Vec<u64> = c.advance(MS).map(|t| t.index).collect();
        assert_eq!(steps, vec![1, 2]);
        assert_eq!(c.advance(MS).len(), 0);
        c.resume();
        c.step_once(); // ignored while running
        assert_eq!(c.advance(10 * MS).len(), 1);
        assert_eq!(c.tick(), 4);
    }

    /// Time scale multiplies simulated time after the clamp.
    #[test]
    fn time_scale() {
        let mut c = clock_50hz();
        c.set_time_scale(0.5);
        assert_eq!(c.advance(40 * MS).len(), 1);
        c.set_time_scale(2.0);
        assert_eq!(c.advance(Duration::from_secs(5)).len(), 25);
        c.set_time_scale(f64::NAN);
        assert_eq!(c.advance(Duration::from_secs(5)).len(), 0);
    }

    /// Step rates round to whole nanoseconds and never reach zero.
    #[test]
    fn step_lengths() {
        assert_eq!(FixedClock::new(60).dt(), Duration::from_nanos(16_666_666));
        assert_eq!(FixedClock::new(64).dt(), Duration::from_micros(15_625));
        assert_eq!(FixedClock::new(0).dt(), Duration::from_secs(1));
        assert_eq!(FixedClock::with_step(Duration::ZERO).dt().as_nanos(), 1);
        let mut c = FixedClock::new(60);
        assert_eq!(c.advance(Duration::from_secs(1) / 5).len(), 12);
    }

    /// drive() runs one update per step and counts them.
    #[test]
    fn drive_counts_steps() {
        let mut c = clock_50hz();
        let mut seen = Vec::new();
        let ran = drive(&mut c, [15 * MS, 15 * MS, 50 * MS], |t| seen.push(t.index));
        assert_eq!(ran, 4);
        assert_eq!(seen, vec![0, 1, 2, 3]);
    }

    /// More steps than one `Steps` holds (a 1 ns step, a 10 s frame) are
    /// owed, not dropped: 5e9 steps arrive as u32::MAX and then the rest.
    #[test]
    fn a_huge_frame_owes_steps_instead_of_dropping_them() {
        let mut c = FixedClock::with_step(Duration::from_nanos(1));
        c.set_max_frame(Duration::from_secs(10));
        let first = c.advance(Duration::from_secs(5)).len();
        assert_eq!(first, u32::MAX);
        assert_eq!(c.alpha(), 1.0, "steps are still owed");
        let rest = c.advance(Duration::ZERO).len();
        assert_eq!(u64::from(first) + u64::from(rest), 5_000_000_000);
        assert_eq!(c.tick(), 5_000_000_000);
        assert_eq!(c.alpha(), 0.0);
    }
}
