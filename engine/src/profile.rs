//! Frame-time measurement: [`FrameTimes`] for the summary a stress test or
//! the demo prints on exit, and [`Profiler`] for nested spans per phase of
//! a frame, an overlay graph and Chrome trace / CSV export.

mod profiler;

pub use profiler::{FrameRecord, GpuTiming, Profiler, RING_FRAMES, Span};

/// This process's resident memory in KiB, from `/proc/self/statm`
/// (Linux; `None` elsewhere): what a soak test prints every so many
/// frames to see memory stay flat.
pub fn resident_kib() -> Option<u64> {
    let statm = std::fs::read_to_string("/proc/self/statm").ok()?;
    let pages: u64 = statm.split_whitespace().nth(1)?.parse().ok()?;
    // Pages are 4 KiB on the x86_64 and aarch64 Linux machines games run on.
    Some(pages * 4)
}

use std::fmt;
use std::time::{Duration, Instant};

/// Frame times, recorded one per frame after a warm-up.
///
/// Call [`frame`](Self::frame) once per frame; the first call only starts
/// the clock, and the first `warmup` intervals (shader compilation, buffer
/// growth, caches) are not kept. The latest [`FRAMES_KEPT`] to twice that
/// are kept for the statistics, so a game left running for days does not
/// grow.
///
/// ```
/// use zoetrope::profile::FrameTimes;
///
/// let mut times = FrameTimes::new(0);
/// for _ in 0..3 {
///     times.frame(); // once a frame, first thing
/// }
/// let summary = times.summary().unwrap();
/// assert_eq!(summary.frames, 2); // two whole frames between three marks
/// println!("{summary}"); // frames 2 mean … p50 … p99 … max … 1% low …
/// ```
#[derive(Clone, Debug)]
pub struct FrameTimes {
    warmup: u32,
    last: Option<Instant>,
    samples: Vec<Duration>,
    recorded: usize,
    /// Sum and maximum over every frame recorded, kept or not.
    total: Duration,
    max: Duration,
}

/// Frame times [`FrameTimes`] keeps at least: 32,768, nine minutes at 60 Hz.
pub const FRAMES_KEPT: usize = 1 << 15;

impl FrameTimes {
    /// A recorder that drops the first `warmup` frames.
    pub fn new(warmup: u32) -> Self {
        FrameTimes {
            warmup,
            last: None,
            samples: Vec::new(),
            recorded: 0,
            total: Duration::ZERO,
            max: Duration::ZERO,
        }
    }

    /// Marks the start of a frame: the time since the previous mark is one
    /// frame.
    pub fn frame(&mut self) {
        let now = Instant::now();
        if let Some(last) = self.last.replace(now) {
            self.record(now - last);
        }
    }

    /// Records one frame's duration directly.
    pub fn record(&mut self, frame: Duration) {
        if self.warmup > 0 {
            self.warmup -= 1;
        } else {
            if self.samples.len() == 2 * FRAMES_KEPT {
                self.samples.drain(..FRAMES_KEPT);
            }
            self.samples.push(frame);
            self.recorded += 1;
            self.total += frame;
            self.max = self.max.max(frame);
        }
    }

    /// Frames recorded so far after the warm-up, kept or since dropped.
    pub fn len(&self) -> usize {
        self.recorded
    }

    /// True before any frame is kept.
    pub fn is_empty(&self) -> bool {
        self.samples.is_empty()
    }

    /// The kept frame times (the latest), in order.
    pub fn samples(&self) -> &[Duration] {
        &self.samples
    }

    /// Frame count, mean and slowest frame of every frame recorded;
    /// percentiles and the 1% low of the kept (latest) frames. `None`
    /// before any frame is kept.
    pub fn summary(&self) -> Option<Summary> {
        if self.samples.is_empty() {
            return None;
        }
        let mut sorted = self.samples.clone();
        sorted.sort_unstable();
        let n = sorted.len();
        // Nearest rank: the smallest time at or above p of the frames.
        let rank = |p: f64| sorted[((p * n as f64).ceil() as usize).clamp(1, n) - 1];
        let mean = |s: &[Duration]| s.iter().sum::<Duration>() / s.len() as u32;
        let worst = n.div_ceil(100);
        Some(Summary {
            frames: self.recorded,
            mean: Duration::from_nanos((self.total.as_nanos() / self.recorded as u128) as u64),
            p50: rank(0.50),
            p99: rank(0.99),
            max: self.max,
            low_1pct: mean(&sorted[n - worst..]),
        })
    }
}

/// Frame-time statistics. Display prints one line in milliseconds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Summary {
    /// Frames measured.
    pub frames: usize,
    /// Mean frame time, of every frame measured.
    pub mean: Duration,
    /// Median (nearest rank), of the latest frames ([`FRAMES_KEPT`] or more).
    pub p50: Duration,
    /// 99th percentile (nearest rank), of the latest frames.
    pub p99: Duration,
    /// Slowest frame of all.
    pub max: Duration,
    /// "1% low": the mean of the slowest 1% of the latest frames (at
    /// least one).
    pub low_1pct: Duration,
}

impl fmt::Display for Summary {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let ms = |d: Duration| d.as_secs_f64() * 1000.0;
        write!(
            f,
            "frames {} mean {:.2} ms p50 {:.2} ms p99 {:.2} ms max {:.2} ms 1% low {:.2} ms",
            self.frames,
            ms(self.mean),
            ms(self.p50),
            ms(self.p99),
            ms(self.max),
            ms(self.low_1pct)
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ms(v: u64) -> Duration {
        Duration::from_millis(v)
    }

    /// Warm-up frames are dropped; the statistics use nearest ranks.
    #[test]
    fn summary_of_known_frames() {
        let mut t = FrameTimes::new(2);
        t.record(ms(500));
        t.record(ms(400));
        // 1..=200 ms: mean 100.5, p50 100, p99 198, worst 1% = {199, 200}.
        for v in (1..=200).rev() {
            t.record(ms(v));
        }
        let s = t.summary().unwrap();
        assert_eq!(s.frames, 200);
        assert_eq!(s.mean, Duration::from_micros(100_500));
        assert_eq!(s.p50, ms(100));
        assert_eq!(s.p99, ms(198));
        assert_eq!(s.max, ms(200));
        assert_eq!(s.low_1pct, Duration::from_micros(199_500));
        assert_eq!(
            s.to_string(),
            "frames 200 mean 100.50 ms p50 100.00 ms p99 198.00 ms max 200.00 ms 1% low 199.50 ms"
        );
    }

    /// One frame is its own mean, median and 1% low; none gives no summary.
    #[test]
    fn tiny_runs() {
        let mut t = FrameTimes::new(0);
        assert_eq!(t.summary(), None);
        t.record(ms(7));
        let s = t.summary().unwrap();
        assert_eq!(
            (s.mean, s.p50, s.p99, s.low_1pct),
            (ms(7), ms(7), ms(7), ms(7))
        );
    }

    /// A long run keeps a bounded window of the latest frames while
    /// counting them all.
    #[test]
    fn kept_frames_are_bounded() {
        let mut t = FrameTimes::new(0);
        for i in 0..5 * FRAMES_KEPT as u64 {
            t.record(Duration::from_micros(i));
        }
        assert_eq!(t.len(), 5 * FRAMES_KEPT);
        assert!((FRAMES_KEPT..=2 * FRAMES_KEPT).contains(&t.samples().len()));
        let last = *t.samples().last().unwrap();
        assert_eq!(last, Duration::from_micros(5 * FRAMES_KEPT as u64 - 1));
        let summary = t.summary().unwrap();
        assert_eq!(summary.max, last);
        assert_eq!(summary.frames, 5 * FRAMES_KEPT);
        // The mean is of every frame: 0, 1, ... n-1 microseconds.
        let n = 5 * FRAMES_KEPT as u64;
        assert_eq!(summary.mean, Duration::from_nanos((n - 1) * 1000 / 2));
    }
}
