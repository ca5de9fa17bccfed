//! Colour-table animation (described on [`PaletteAnimator`]).

use std::path::Path;

use glam::UVec2;
use thiserror::Error;

use crate::primitive::Color;

/// 256 colours.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Palette(pub [Color; 256]);

impl Default for Palette {
    fn default() -> Self {
        Palette([Color::BLACK; 256])
    }
}

impl Palette {
    /// The palette `t` of the way to `other`, entry by entry.
    pub fn lerp(&self, other: &Palette, t: f32) -> Palette {
        Palette(std::array::from_fn(|i| self.0[i].lerp(other.0[i], t)))
    }
}

/// How a cycling range moves.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum CycleMode {
    /// Colours move up the range (towards `high`), wrapping.
    #[default]
    Forward,
    /// Colours move down the range.
    Reverse,
    /// Forward for a range's length, then back.
    PingPong,
    /// A sine wave a quarter of the range in amplitude.
    Sine1,
    /// A sine wave half the range in amplitude.
    Sine2,
}

impl CycleMode {
    /// Parses `forward`, `reverse`, `pingpong`, `sine1`, `sine2` (any case).
    pub fn parse(word: &str) -> Option<CycleMode> {
        match word.to_ascii_lowercase().as_str() {
            "forward" => Some(CycleMode::Forward),
            "reverse" => Some(CycleMode::Reverse),
            "pingpong" => Some(CycleMode::PingPong),
            "sine1" => Some(CycleMode::Sine1),
            "sine2" => Some(CycleMode::Sine2),
            _ => None,
        }
    }
}

/// A cycling range of palette entries `low..=high`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cycle {
    /// First entry of the range.
    pub low: u8,
    /// Last entry (at least `low`).
    pub high: u8,
    /// Steps per second: one step moves every colour by one entry.
    pub rate: f32,
    /// How it moves.
    pub mode: CycleMode,
    /// Blend neighbouring colours between whole steps.
    pub blend: bool,
}

impl Cycle {
    /// A forward cycle without blending.
    pub fn new(low: u8, high: u8, rate: f32) -> Cycle {
        Cycle {
            low: low.min(high),
            high: low.max(high),
            rate,
            mode: CycleMode::Forward,
            blend: false,
        }
    }

    /// Entries in the range.
    pub fn len(&self) -> usize {
        usize::from(self.high) - usize::from(self.low) + 1
    }

    /// A cycle always has at least one entry.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// How far (in entries, forward) the range has moved `seconds` in.
    pub fn shift(&self, seconds: f64) -> f64 {
        let size = self.len() as f64;
        let steps = seconds * f64::from(self.rate);
        match self.mode {
            CycleMode::Forward => steps.rem_euclid(size),
            CycleMode::Reverse => (-steps).rem_euclid(size),
            CycleMode::PingPong => {
                let a = steps.rem_euclid(size * 2.0);
                if a >= size { size * 2.0 - a } else { a }
            }
            CycleMode::Sine1 | CycleMode::Sine2 => {
                let amplitude = if self.mode == CycleMode::Sine1 {
                    size / 4.0
                } else {
                    size / 2.0
                };
                let wave = (steps * std::f64::consts::TAU / size).sin() + 1.0;
                (wave * amplitude).rem_euclid(size)
            }
        }
    }

    /// Writes the range of `base`, cycled `seconds` in, into `out`.
    pub fn apply(&self, base: &Palette, seconds: f64, out: &mut Palette) {
        let size = self.len();
        let low = usize::from(self.low);
        let shift = self.shift(seconds);
        let whole = shift.floor() as usize % size;
        let frac = if self.blend {
            (shift - shift.floor()) as f32
        } else {
            0.0
        };
        for i in 0..size {
            // Entry i shows the colour that started `whole` entries below it,
            // on its way to the one below that.
            let from = base.0[low + (i + size - whole) % size];
            let next = base.0[low + (i + 2 * size - whole - 1) % size];
            out.0[low + i] = if frac > 0.0 {
                from.lerp(next, frac)
            } else {
                from
            };
        }
    }

    /// Cycles of an ILBM (IFF) file's `CRNG` chunks, active ones only.
    /// A CRNG rate of 16384 is 60 steps a second; flag bit 1 reverses.
    pub fn from_ilbm(bytes: &[u8]) -> Result<Vec<Cycle>, PaletteError> {
        let bad = |why: &str| PaletteError::Ilbm(why.to_owned());
        if bytes.len() < 12 || &bytes[0..4] != b"FORM" || &bytes[8..12] != b"ILBM" {
            return Err(bad("not an IFF ILBM file (no FORM....ILBM header)"));
        }
        let mut cycles = Vec::new();
        let mut at = 12;
        while at + 8 <= bytes.len() {
            let id = &bytes[at..at + 4];
            let len =
                u32::from_be_bytes([bytes[at + 4], bytes[at + 5], bytes[at + 6], bytes[at + 7]])
                    as usize;
            let body = bytes
                .get(at + 8..at + 8 + len)
                .ok_or_else(|| bad("a chunk runs past the end of the file"))?;
            if id == b"CRNG" {
                if body.len() < 8 {
                    return Err(bad("a CRNG chunk is shorter than 8 bytes"));
                }
                let rate = u16::from_be_bytes([body[2], body[3]]);
                let flags = u16::from_be_bytes([body[4], body[5]]);
                let (low, high) = (body[6], body[7]);
                if flags & 1 != 0 && rate > 0 && high > low {
                    let mut c = Cycle::new(low, high, f32::from(rate) * 60.0 / 16384.0);
                    if flags & 2 != 0 {
                        c.mode = CycleMode::Reverse;
                    }
                    cycles.push(c);
                }
            }
            at += 8 + len + (len & 1); // chunks are padded to even lengths
        }
        Ok(cycles)
    }
}

/// Why a palette or indexed image could not be read.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum PaletteError {
    /// The file could not be read.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// Why.
        source: std::io::Error,
    },
    /// The PNG could not be decoded.
    #[error("{path}: {message}")]
    Png {
        /// The file.
        path: String,
        /// What is wrong.
        message: String,
    },
    /// An ILBM file is malformed.
    #[error("bad ILBM data: {0}")]
    Ilbm(String),
}

/// The largest width or height [`IndexedImage`] reads: 64 MiB of indices
/// at most, four times the side of the largest texture most GPUs take.
/// A larger header is an error before anything is allocated.
pub const MAX_INDEXED_SIDE: u32 = 8192;

/// A palette-indexed image: one index a pixel and the colour table it
/// came with.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct IndexedImage {
    /// Width and height in pixels.
    pub size: UVec2,
    /// One palette index a pixel, rows top to bottom.
    pub indices: Vec<u8>,
    /// The file's own colour table (missing entries black, `tRNS` alpha
    /// applied).
    pub palette: Palette,
}

impl IndexedImage {
    /// Reads an indexed-colour PNG (bit depth 1, 2, 4 or 8) with its
    /// palette.
    pub fn load(path: impl AsRef<Path>) -> Result<IndexedImage, PaletteError> {
        let path = path.as_ref();
        let name = path.display().to_string();
        let file = std::fs::File::open(path).map_err(|source| PaletteError::Io {
            path: name.clone(),
            source,
        })?;
        Self::decode(std::io::BufReader::new(file)).map_err(|message| PaletteError::Png {
            path: name,
            message,
        })
    }

    /// Decodes an indexed PNG from memory (its errors name it
    /// `<memory>`).
    pub fn from_png_bytes(bytes: &[u8]) -> Result<IndexedImage, PaletteError> {
        Self::decode(std::io::Cursor::new(bytes)).map_err(|message| PaletteError::Png {
            path: "<memory>".into(),
            message,
        })
    }

    fn decode(r: impl std::io::BufRead + std::io::Seek) -> Result<IndexedImage, String> {
        let mut decoder = png::Decoder::new(r);
        decoder.set_transformations(png::Transformations::IDENTITY);
        let mut reader = decoder.read_info().map_err(|e| e.to_string())?;
        let info = reader.info();
        if info.color_type != png::ColorType::Indexed {
            return Err(format!(
                "not a palette-indexed PNG (colour type {:?}); save it with an indexed palette",
                info.color_type
            ));
        }
        let mut palette = Palette::default();
        if let Some(p) = &info.palette {
            for (i, rgb) in p.chunks_exact(3).take(256).enumerate() {
                palette.0[i] = Color::rgb(rgb[0], rgb[1], rgb[2]);
            }
        }
        if let Some(t) = &info.trns {
            for (i, &a) in t.iter().take(256).enumerate() {
                palette.0[i].a = a;
            }
        }
        // The header picks the size: refuse a hostile one before any
        // buffer is made for it.
        let (w, h) = (info.width, info.height);
        if w > MAX_INDEXED_SIDE || h > MAX_INDEXED_SIDE {
            return Err(format!(
                "the image is {w}x{h}; indexed images are at most \
                 {MAX_INDEXED_SIDE}x{MAX_INDEXED_SIDE}"
            ));
        }
        let size = reader
            .output_buffer_size()
            .ok_or("the image is too large")?;
        let mut buf = vec![0; size];
        let out = reader.next_frame(&mut buf).map_err(|e| e.to_string())?;
        let bits = out.bit_depth as usize;
        let (w, h) = (out.width as usize, out.height as usize);
        let mut indices = Vec::with_capacity(w * h);
        for row in buf.chunks(out.line_size).take(h) {
            for x in 0..w {
                let bit = x * bits;
                let byte = row[bit / 8];
                let shift = 8 - bits - bit % 8;
                indices.push((byte >> shift) & ((1u16 << bits) - 1) as u8);
            }
        }
        Ok(IndexedImage {
            size: UVec2::new(out.width, out.height),
            indices,
            palette,
        })
    }
}

/// A palette over time: a base palette with cycling ranges, and on top a
/// fade to another palette and a flash, all functions of the tick so a
/// replay shows the same colours.
///
/// Colour-table animation: 256-entry palettes whose ranges cycle, fade and
/// flash while the index pixels stay as they are. Only the palette changes,
/// so a frame uploads 1 KiB (see [`Renderer::set_palette`]).
///
/// Cycles follow Canvas Cycle (after Mark Ferrari's art): `{low, high,
/// rate, mode}` with rate in steps per second, modes forward, reverse,
/// ping-pong and two sine waves (amplitudes a quarter and a half of the
/// range), and an optional blend between neighbouring colours so a slow
/// cycle moves smoothly between whole steps.
///
/// ```
/// use zoetrope::anim::{Cycle, Palette, PaletteAnimator};
/// use zoetrope::Color;
///
/// let mut base = Palette([Color::BLACK; 256]);
/// base.0[1] = Color::rgb(0, 0, 255); // water: entries 1..=3 cycle
/// base.0[2] = Color::rgb(0, 128, 255);
/// base.0[3] = Color::rgb(128, 192, 255);
/// let mut water = PaletteAnimator::new(base, 60);
/// water.cycles.push(Cycle::new(1, 3, 1.0)); // one step a second
/// assert_eq!(water.palette(0).0[2], Color::rgb(0, 128, 255));
/// assert_eq!(water.palette(60).0[2], Color::rgb(0, 0, 255)); // a second on, moved one up
/// ```
///
/// [`Renderer::set_palette`]: crate::Renderer::set_palette
#[derive(Clone, Debug, PartialEq)]
pub struct PaletteAnimator {
    /// The palette as painted.
    pub base: Palette,
    /// Ranges that cycle.
    pub cycles: Vec<Cycle>,
    /// Fixed steps per second, to turn ticks into seconds.
    pub step_hz: u32,
    fade: Option<Fade>,
    flash: Option<Flash>,
}

#[derive(Clone, Debug, PartialEq)]
struct Fade {
    to: Palette,
    start: u64,
    ticks: u64,
}

#[derive(Clone, Copy, Debug, PartialEq)]
struct Flash {
    color: Color,
    start: u64,
    ticks: u64,
}

impl PaletteAnimator {
    /// Animates `base` at `step_hz` ticks a second, with no cycles yet.
    pub fn new(base: Palette, step_hz: u32) -> Self {
        PaletteAnimator {
            base,
            cycles: Vec::new(),
            step_hz: step_hz.max(1),
            fade: None,
            flash: None,
        }
    }

    /// Fades from the (cycled) base to `to` over `ticks` ticks from `start`,
    /// then stays at `to`.
    pub fn fade_to(&mut self, to: Palette, start: u64, ticks: u64) {
        self.fade = Some(Fade { to, start, ticks });
    }

    /// Flashes every entry to `color` at `start`, returning to normal over
    /// `ticks` ticks.
    pub fn flash(&mut self, color: Color, start: u64, ticks: u64) {
        self.flash = Some(Flash {
            color,
            start,
            ticks,
        });
    }

    /// The palette at `tick`.
    pub fn palette(&self, tick: u64) -> Palette {
        let seconds = tick as f64 / f64::from(self.step_hz);
        let mut out = self.base;
        for c in &self.cycles {
            c.apply(&self.base, seconds, &mut out);
        }
        let progress = |start: u64, ticks: u64| {
            if tick < start {
                None
            } else if ticks == 0 {
                Some(1.0)
            } else {
                Some(((tick - start) as f32 / ticks as f32).min(1.0))
            }
        };
        if let Some(f) = &self.fade
            && let Some(t) = progress(f.start, f.ticks)
        {
            out = out.lerp(&f.to, t);
        }
        if let Some(f) = self.flash
            && let Some(t) = progress(f.start, f.ticks)
        {
            out = Palette(std::array::from_fn(|i| f.color.lerp(out.0[i], t)));
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Entries 10..=13 hold grey levels 0, 1, 2, 3; the rest are white.
    fn ramp() -> Palette {
        let mut p = Palette([Color::WHITE; 256]);
        for i in 0..4u8 {
            p.0[10 + usize::from(i)] = Color::rgb(i, i, i);
        }
        p
    }

    fn range(p: &Palette) -> [u8; 4] {
        std::array::from_fn(|i| p.0[10 + i].r)
    }

    /// 2 steps a second on 4 entries: after 0.5 s one step, after 2 s all
    /// the way round; entries outside the range never change.
    #[test]
    fn forward_and_reverse_steps() {
        let mut a = PaletteAnimator::new(ramp(), 60);
        a.cycles.push(Cycle::new(10, 13, 2.0));
        assert_eq!(range(&a.palette(0)), [0, 1, 2, 3]);
        assert_eq!(range(&a.palette(30)), [3, 0, 1, 2]);
        assert_eq!(range(&a.palette(60)), [2, 3, 0, 1]);
        assert_eq!(range(&a.palette(120)), [0, 1, 2, 3]);
        assert_eq!(a.palette(45).0[9], Color::WHITE);
        a.cycles[0].mode = CycleMode::Reverse;
        assert_eq!(range(&a.palette(30)), [1, 2, 3, 0]);
    }

    /// Ping-pong goes 4 steps forward then back; sine stays within its
    /// amplitude.
    #[test]
    fn ping_pong_and_sine() {
        let mut c = Cycle::new(10, 13, 1.0);
        c.mode = CycleMode::PingPong;
        let shifts: Vec<f64> = (0..9).map(|s| c.shift(f64::from(s))).collect();
        assert_eq!(shifts, [0.0, 1.0, 2.0, 3.0, 4.0, 3.0, 2.0, 1.0, 0.0]);
        c.mode = CycleMode::Sine1;
        assert!((c.shift(0.0) - 1.0).abs() < 1e-9); // (sin 0 + 1) * 4/4
        assert!((c.shift(1.0) - 2.0).abs() < 1e-9); // quarter period: peak
        c.mode = CycleMode::Sine2;
        assert!((c.shift(3.0) - 0.0).abs() < 1e-9); // trough
    }

    /// Blending moves a colour part of the way to its neighbour.
    #[test]
    fn blend_between_steps() {
        let mut base = Palette::default();
        base.0[0] = Color::rgb(0, 0, 0);
        base.0[1] = Color::rgb(100, 100, 100);
        let mut c = Cycle::new(0, 1, 1.0);
        c.blend = true;
        let mut out = base;
        c.apply(&base, 0.25, &mut out);
        assert_eq!(out.0[0].r, 25); // black, a quarter towards the grey below it
        assert_eq!(out.0[1].r, 75);
    }

    /// Fades and flashes are functions of the tick.
    #[test]
    fn fade_and_flash() {
        let mut a = PaletteAnimator::new(Palette([Color::BLACK; 256]), 60);
        a.fade_to(Palette([Color::rgb(200, 100, 0); 256]), 10, 20);
        assert_eq!(a.palette(10).0[5], Color::BLACK);
        assert_eq!(a.palette(20).0[5], Color::rgb(100, 50, 0));
        assert_eq!(a.palette(99).0[5], Color::rgb(200, 100, 0));
        a.flash(Color::WHITE, 40, 4);
        assert_eq!(a.palette(40).0[0], Color::WHITE);
        assert_eq!(a.palette(42).0[0], Color::rgb(228, 178, 128));
        assert_eq!(a.palette(44).0[0], Color::rgb(200, 100, 0));
    }

    /// CRNG chunks of an ILBM: active ranges only, rate 16384 = 60 steps/s.
    #[test]
    fn ilbm_crng() {
        let crng = |rate: u16, flags: u16, low: u8, high: u8| {
            let mut c = b"CRNG\0\0\0\x08\0\0".to_vec();
            c.extend(rate.to_be_bytes());
            c.extend(flags.to_be_bytes());
            c.extend([low, high]);
            c
        };
        let mut body = b"ILBM".to_vec();
        body.extend(b"BMHD\0\0\0\x03abc\0"); // odd length, padded
        body.extend(crng(16384, 1, 32, 47));
        body.extend(crng(8192, 3, 48, 55));
        body.extend(crng(8192, 0, 60, 70)); // inactive
        let mut file = b"FORM".to_vec();
        file.extend((body.len() as u32).to_be_bytes());
        file.extend(body);
        let cycles = Cycle::from_ilbm(&file).unwrap();
        assert_eq!(cycles.len(), 2);
        assert_eq!(
            (cycles[0].low, cycles[0].high, cycles[0].rate),
            (32, 47, 60.0)
        );
        assert_eq!((cycles[1].rate, cycles[1].mode), (30.0, CycleMode::Reverse));
        assert!(Cycle::from_ilbm(b"RIFF....WAVE").is_err());
    }
}
