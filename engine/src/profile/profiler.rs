//! Nested spans for the phases of a frame, a ring of recent frames for an
//! overlay, and export to Chrome trace JSON (opens in Perfetto) and CSV.

use std::collections::VecDeque;
use std::fmt::Write as _;
use std::time::{Duration, Instant};

use glam::Vec2;

use crate::primitive::{Color, Primitive};
use crate::segment::{DisplayFile, SegmentError};

/// Frames the ring keeps for the overlay: four seconds at 60 Hz.
pub const RING_FRAMES: usize = 240;

/// One timed phase of a frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Span {
    /// The phase, e.g. `"encode"`.
    pub name: &'static str,
    /// Start, from the profiler's creation.
    pub start: Duration,
    /// How long it took.
    pub duration: Duration,
    /// Nesting depth: 0 for a frame's top-level phases.
    pub depth: u32,
    /// A count the phase reports (fixed updates run, sprites drawn); 0 if
    /// none.
    pub count: u64,
}

/// One frame's spans.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FrameRecord {
    /// Frame number.
    pub index: u64,
    /// Start, from the profiler's creation.
    pub start: Duration,
    /// From `begin_frame` to `end_frame`.
    pub total: Duration,
    /// Spans in the order they ended.
    pub spans: Vec<Span>,
    /// GPU time of the frame's 2D pass, from timestamp queries (a recent
    /// frame's: results come back a frame or two late).
    pub gpu: Option<Duration>,
}

/// Where GPU times come from.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum GpuTiming {
    /// GPU pass times come from timestamp queries.
    Timestamps,
    /// Only CPU times are measured, and why.
    CpuOnly(String),
}

/// A frame profiler. Off, every call returns at once.
///
/// ```
/// use zoetrope::profile::Profiler;
/// let mut p = Profiler::new(true);
/// p.begin_frame();
/// p.begin("update");
/// p.end_with_count(2); // two fixed updates ran
/// p.begin("draw");
/// p.end();
/// p.end_frame();
/// assert_eq!(p.last().unwrap().spans.len(), 2);
/// ```
#[derive(Clone, Debug)]
pub struct Profiler {
    enabled: bool,
    origin: Instant,
    frame_start: Option<Instant>,
    open: Vec<(&'static str, Instant)>,
    current: FrameRecord,
    ring: VecDeque<FrameRecord>,
    keep_all: bool,
    all: Vec<FrameRecord>,
    next_index: u64,
    gpu: GpuTiming,
}

impl Default for Profiler {
    /// Off, holding nothing: cheap to make where a profiler is wanted but
    /// nothing is measured.
    fn default() -> Self {
        Profiler::new(false)
    }
}

impl Profiler {
    /// A profiler, on or off. Its ring holds the last [`RING_FRAMES`].
    pub fn new(enabled: bool) -> Self {
        Profiler {
            enabled,
            origin: Instant::now(),
            frame_start: None,
            open: Vec::new(),
            current: FrameRecord::default(),
            ring: if enabled {
                VecDeque::with_capacity(RING_FRAMES)
            } else {
                VecDeque::new()
            },
            keep_all: false,
            all: Vec::new(),
            next_index: 0,
            gpu: GpuTiming::CpuOnly(
                "GPU timestamp queries are not wired into the renderer yet".into(),
            ),
        }
    }

    /// Keeps every frame (not only the ring) for a trace or CSV at the end.
    pub fn record_all(mut self) -> Self {
        self.keep_all = true;
        self
    }

    /// On or off.
    pub fn enabled(&self) -> bool {
        self.enabled
    }

    /// Turns it on or off (an open frame is dropped).
    pub fn set_enabled(&mut self, on: bool) {
        self.enabled = on;
        self.frame_start = None;
        self.open.clear();
    }

    /// Where GPU times come from.
    pub fn gpu_timing(&self) -> &GpuTiming {
        &self.gpu
    }

    /// Says where GPU times come from (the app drivers ask the renderer).
    pub fn set_gpu_timing(&mut self, timing: GpuTiming) {
        self.gpu = timing;
    }

    /// Records the GPU time of the current frame's pass.
    pub fn gpu_pass(&mut self, duration: Duration) {
        if self.enabled && self.frame_start.is_some() {
            self.current.gpu = Some(duration);
        }
    }

    /// Starts a frame.
    pub fn begin_frame(&mut self) {
        if !self.enabled {
            return;
        }
        let now = Instant::now();
        self.frame_start = Some(now);
        self.open.clear();
        self.current = FrameRecord {
            index: self.next_index,
            start: now - self.origin,
            total: Duration::ZERO,
            spans: Vec::new(),
            gpu: None,
        };
        self.next_index += 1;
    }

    /// Opens a span inside the frame (spans nest).
    pub fn begin(&mut self, name: &'static str) {
        if self.enabled && self.frame_start.is_some() {
            self.open.push((name, Instant::now()));
        }
    }

    /// Closes the innermost span.
    pub fn end(&mut self) {
        self.end_with_count(0);
    }

    /// Closes the innermost span, recording a count with it.
    pub fn end_with_count(&mut self, count: u64) {
        if !self.enabled {
            return;
        }
        let Some((name, start)) = self.open.pop() else {
            return;
        };
        self.current.spans.push(Span {
            name,
            start: start - self.origin,
            duration: start.elapsed(),
            depth: self.open.len() as u32,
            count,
        });
    }

    /// Records a span measured elsewhere (work done between frames, such as
    /// input events), ending now.
    pub fn add_span(&mut self, name: &'static str, duration: Duration) {
        if !self.enabled || self.frame_start.is_none() {
            return;
        }
        let now = Instant::now();
        self.current.spans.push(Span {
            name,
            start: now
                .checked_sub(duration)
                .unwrap_or(self.origin)
                .saturating_duration_since(self.origin),
            duration,
            depth: self.open.len() as u32,
            count: 0,
        });
    }

    /// Times `f` as span `name`.
    pub fn scope<T>(&mut self, name: &'static str, f: impl FnOnce(&mut Self) -> T) -> T {
        self.begin(name);
        let out = f(self);
        self.end();
        out
    }

    /// Ends the frame (closing spans left open) and keeps it.
    pub fn end_frame(&mut self) {
        if !self.enabled {
            return;
        }
        let Some(start) = self.frame_start.take() else {
            return;
        };
        while !self.open.is_empty() {
            self.end();
        }
        self.current.total = start.elapsed();
        let frame = std::mem::take(&mut self.current);
        if self.keep_all {
            self.all.push(frame.clone());
        }
        if self.ring.len() == RING_FRAMES {
            self.ring.pop_front();
        }
        self.ring.push_back(frame);
    }

    /// The recent frames, oldest first.
    pub fn recent(&self) -> impl Iterator<Item = &FrameRecord> {
        self.ring.iter()
    }

    /// The last finished frame.
    pub fn last(&self) -> Option<&FrameRecord> {
        self.ring.back()
    }

    /// Every frame kept: all of them with [`record_all`](Self::record_all),
    /// else the ring's.
    pub fn frames(&self) -> Vec<&FrameRecord> {
        if self.keep_all {
            self.all.iter().collect()
        } else {
            self.ring.iter().collect()
        }
    }

    /// Chrome trace event JSON: a complete event (`"ph": "X"`) per span and
    /// one per frame, times in microseconds.
    pub fn chrome_trace(&self) -> String {
        let us = |d: Duration| d.as_secs_f64() * 1e6;
        let mut out = String::from("{\"traceEvents\":[");
        let mut first = true;
        let mut event = |name: &str, ts: f64, dur: f64, tid: u32, args: String| {
            if !first {
                out.push(',');
            }
            first = false;
            let _ = write!(
                out,
                "{{\"name\":{},\"cat\":\"frame\",\"ph\":\"X\",\"ts\":{ts:.3},\"dur\":{dur:.3},\"pid\":1,\"tid\":{tid},\"args\":{{{args}}}}}",
                json_string(name)
            );
        };
        for f in self.frames() {
            event(
                "frame",
                us(f.start),
                us(f.total),
                1,
                format!("\"frame\":{}", f.index),
            );
            for s in &f.spans {
                let args = format!(
                    "\"frame\":{},\"depth\":{},\"count\":{}",
                    f.index, s.depth, s.count
                );
                event(s.name, us(s.start), us(s.duration), 1, args);
            }
            // The GPU's clock is not the CPU's: its passes go on their own
            // track, placed at the frame's start.
            if let Some(g) = f.gpu {
                event(
                    "gpu: 2d pass",
                    us(f.start),
                    us(g),
                    2,
                    format!("\"frame\":{}", f.index),
                );
            }
        }
        let (timing, why) = match &self.gpu {
            GpuTiming::Timestamps => ("gpu-timestamps", "timestamp queries"),
            GpuTiming::CpuOnly(why) => ("cpu-only", why.as_str()),
        };
        let _ = write!(
            out,
            "],\"displayTimeUnit\":\"ms\",\"otherData\":{{\"timing\":\"{timing}\",\"why\":{}}}}}",
            json_string(why)
        );
        out
    }

    /// One row per frame: frame, total ms, then each phase's ms (summed
    /// when a phase runs several times in a frame), columns in the order
    /// phases first appear.
    pub fn csv(&self) -> String {
        let frames = self.frames();
        let mut names: Vec<&'static str> = Vec::new();
        for f in &frames {
            for s in &f.spans {
                if !names.contains(&s.name) {
                    names.push(s.name);
                }
            }
        }
        let gpu = frames.iter().any(|f| f.gpu.is_some());
        let mut out = String::from("frame,total_ms");
        for n in &names {
            let _ = write!(out, ",{n}_ms");
        }
        if gpu {
            out.push_str(",gpu_pass_ms");
        }
        out.push('\n');
        let ms = |d: Duration| d.as_secs_f64() * 1e3;
        for f in &frames {
            let _ = write!(out, "{},{:.4}", f.index, ms(f.total));
            for n in &names {
                let sum: Duration = f
                    .spans
                    .iter()
                    .filter(|s| s.name == *n)
                    .map(|s| s.duration)
                    .sum();
                let _ = write!(out, ",{:.4}", ms(sum));
            }
            if gpu {
                match f.gpu {
                    Some(g) => {
                        let _ = write!(out, ",{:.4}", ms(g));
                    }
                    None => out.push(','),
                }
            }
            out.push('\n');
        }
        out
    }

    /// [`overlay`](Self::overlay) while `shown`, drawn anew each frame;
    /// segment `name` hidden otherwise (left alone if it was never
    /// made): what a game's frame-time key (F3) does, from
    /// [`Game::frame_done`](crate::app::Game::frame_done).
    pub fn show_overlay(
        &self,
        file: &mut DisplayFile,
        name: &str,
        origin: Vec2,
        size: Vec2,
        shown: bool,
    ) -> Result<(), SegmentError> {
        if shown {
            self.overlay(file, name, origin, size)?;
            file.set_visibility(name, true)
        } else if file.row(name).is_some() {
            file.set_visibility(name, false)
        } else {
            Ok(())
        }
    }

    /// Draws the recent frame times as a graph into segment `name` (made or
    /// replaced) in the [screen layer](crate::Attributes::screen): frame
    /// times joined by a line, labelled guides at 16.7 ms (60 Hz) and
    /// 33.3 ms (30 Hz), the scale's top (50 ms), and the last frame's
    /// time with the graph's mean and max. `origin` is the graph's
    /// top-left in layer units, `size` its extent.
    pub fn overlay(
        &self,
        file: &mut DisplayFile,
        name: &str,
        origin: Vec2,
        size: Vec2,
    ) -> Result<(), SegmentError> {
        let full_ms = 50.0;
        let y_of = |ms: f32| origin.y + size.y * (1.0 - (ms / full_ms).min(1.0));
        let mut prims = vec![Primitive::rect(origin, size, Color::rgba(0, 0, 0, 160))];
        // The axis: the frame budgets at 60 and 30 Hz, labelled, and the
        // top of the scale.
        for (ms, label, color) in [
            (1000.0 / 60.0, "16.7 ms 60 Hz", Color::rgb(80, 200, 80)),
            (1000.0 / 30.0, "33.3 ms 30 Hz", Color::rgb(220, 80, 60)),
        ] {
            let y = y_of(ms);
            prims.push(Primitive::polyline(
                vec![Vec2::new(origin.x, y), Vec2::new(origin.x + size.x, y)],
                1.0,
                color,
            ));
            let at = Vec2::new(origin.x + size.x - 6.0 * label.len() as f32 - 2.0, y - 7.0);
            prims.push(Primitive::text(label, at, 6.0, color));
        }
        let top = Vec2::new(origin.x + size.x - 32.0, origin.y + 2.0);
        prims.push(Primitive::text(
            "50 ms",
            top,
            6.0,
            Color::rgb(160, 160, 160),
        ));
        let n = self.ring.len().max(2);
        let step = size.x / (RING_FRAMES - 1) as f32;
        let skip = RING_FRAMES.saturating_sub(n);
        let line: Vec<Vec2> = self
            .ring
            .iter()
            .enumerate()
            .map(|(i, f)| {
                Vec2::new(
                    origin.x + (i + skip) as f32 * step,
                    y_of(f.total.as_secs_f32() * 1000.0),
                )
            })
            .collect();
        if line.len() >= 2 {
            prims.push(Primitive::polyline(line, 1.5, Color::rgb(250, 230, 120)));
        }
        if let Some(last) = self.last() {
            // The numbers: this frame, and the mean and worst of the graph.
            let ms = |d: std::time::Duration| d.as_secs_f64() * 1000.0;
            let frames = self.ring.len().max(1) as f64;
            let mean = self.ring.iter().map(|f| ms(f.total)).sum::<f64>() / frames;
            let max = self.ring.iter().map(|f| ms(f.total)).fold(0.0, f64::max);
            let label = format!("{:.1} ms  mean {mean:.1}  max {max:.1}", ms(last.total));
            prims.push(Primitive::text(
                label,
                origin + Vec2::new(4.0, 4.0),
                6.0,
                Color::WHITE,
            ));
        }
        file.replace_with(name, prims)?;
        file.set_priority(name, i32::MAX)?;
        file.set_screen(name, true)
    }
}

/// A JSON string literal.
fn json_string(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 2);
    out.push('"');
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if (c as u32) < 0x20 => {
                let _ = write!(out, "\\u{:04x}", c as u32);
            }
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frame(p: &mut Profiler) {
        p.begin_frame();
        p.begin("update");
        p.end_with_count(3);
        p.scope("draw", |p| {
            p.begin("encode");
            p.end();
        });
        p.end_frame();
    }

    /// Spans nest, counts stick, the ring keeps the last 240 frames.
    #[test]
    fn spans_and_ring() {
        let mut p = Profiler::new(true);
        for _ in 0..300 {
            frame(&mut p);
        }
        assert_eq!(p.recent().count(), RING_FRAMES);
        let last = p.last().unwrap();
        assert_eq!(last.index, 299);
        let names: Vec<(&str, u32, u64)> = last
            .spans
            .iter()
            .map(|s| (s.name, s.depth, s.count))
            .collect();
        assert_eq!(names, [("update", 0, 3), ("encode", 1, 0), ("draw", 0, 0)]);
        let draw = &last.spans[2];
        assert!(draw.duration >= last.spans[1].duration && last.total >= draw.duration);
    }

    /// Off, nothing is recorded.
    #[test]
    fn off_records_nothing() {
        let mut p = Profiler::new(false);
        frame(&mut p);
        assert!(p.last().is_none());
        assert!(p.chrome_trace().contains("\"traceEvents\":[]"));
    }

    /// CSV: a header of phases and a row per frame.
    #[test]
    fn csv_rows() {
        let mut p = Profiler::new(true).record_all();
        for _ in 0..3 {
            frame(&mut p);
        }
        let csv = p.csv();
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(lines[0], "frame,total_ms,update_ms,encode_ms,draw_ms");
        assert_eq!(lines.len(), 4);
        assert!(lines[3].starts_with("2,"));
        assert_eq!(lines[1].split(',').count(), 5);
        assert_eq!(json_string("a\"b\\\n"), "\"a\\\"b\\\\\\u000a\"");
    }
}
