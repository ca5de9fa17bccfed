//! Paints Meadow's sprite sheets and indexed backgrounds with `image` and
//! synthesises its sounds (effects as WAV, the music as Ogg Vorbis through
//! the small encoder in `vorbis`), into `assets/meadow/` (or the folder
//! given).
//! Everything is computed, nothing downloaded; the output is committed and
//! a test checks that running this again gives the same bytes.
//!
//! cargo run -p meadow --bin meadow-assets [-- OUT_DIR]

mod ogg;
mod vorbis;

use std::f32::consts::TAU;
use std::path::{Path, PathBuf};

use image::{Rgba, RgbaImage};
use zoetrope::audio::wav_bytes;

/// Cel size of the people sheets.
const CEL: (u32, u32) = (16, 24);
/// Cels a row: 4 walk, 1 idle, 3 pick-up.
const COLUMNS: u32 = 8;

type Px = [u8; 4];
const CLEAR: Px = [0, 0, 0, 0];

fn main() {
    let out = std::env::args()
        .nth(1)
        .map_or_else(|| PathBuf::from("assets/meadow"), PathBuf::from);
    if let Err(e) = generate(&out) {
        eprintln!("meadow-assets: {e}");
        std::process::exit(1);
    }
    println!("meadow-assets: wrote {}", out.display());
}

fn generate(out: &Path) -> Result<(), Box<dyn std::error::Error>> {
    std::fs::create_dir_all(out)?;
    person([60, 90, 200, 255], [230, 190, 150, 255], [120, 70, 30, 255])
        .save(out.join("hero.png"))?;
    person(
        [150, 110, 60, 255],
        [220, 180, 140, 255],
        [240, 240, 230, 255],
    )
    .save(out.join("farmer.png"))?;
    bird().save(out.join("bird.png"))?;
    apple().save(out.join("apple.png"))?;
    key().save(out.join("key.png"))?;
    let (sky, sky_palette) = sky();
    write_indexed(&out.join("sky.png"), 640, 200, &sky, &sky_palette)?;
    let (river, river_palette) = river();
    write_indexed(&out.join("river.png"), 640, 40, &river, &river_palette)?;
    for (name, samples) in [
        ("step.wav", step()),
        ("pickup.wav", pickup()),
        ("gate.wav", gate()),
        ("chirp.wav", chirp()),
    ] {
        std::fs::write(out.join(name), wav_bytes(&samples, RATE))?;
    }
    std::fs::write(out.join("music.ogg"), vorbis::encode(&music(), RATE)?)?;
    Ok(())
}

fn fill(img: &mut RgbaImage, x0: i32, y0: i32, w: i32, h: i32, c: Px) {
    for y in y0.max(0)..(y0 + h).min(img.height() as i32) {
        for x in x0.max(0)..(x0 + w).min(img.width() as i32) {
            img.put_pixel(x as u32, y as u32, Rgba(c));
        }
    }
}

fn disc(img: &mut RgbaImage, cx: f32, cy: f32, r: f32, c: Px) {
    for y in 0..img.height() {
        for x in 0..img.width() {
            let (dx, dy) = (x as f32 + 0.5 - cx, y as f32 + 0.5 - cy);
            if dx * dx + dy * dy <= r * r {
                img.put_pixel(x, y, Rgba(c));
            }
        }
    }
}

/// A person sheet: rows south, north, east; in each, 4 walk cels, idle,
/// and 3 pick-up cels (reaching down, holding, back up).
fn person(coat: Px, skin: Px, hair: Px) -> RgbaImage {
    let (w, h) = CEL;
    let mut sheet = RgbaImage::from_pixel(w * COLUMNS, h * 3, Rgba(CLEAR));
    let legs: Px = [50, 50, 70, 255];
    for row in 0..3u32 {
        for col in 0..COLUMNS {
            let mut cel = RgbaImage::from_pixel(w, h, Rgba(CLEAR));
            // Walk: legs apart on cels 0 and 2; pick-up: bent on 5-7.
            let stride = match col {
                0 | 2 => 3,
                _ => 0,
            };
            let bend = match col {
                5 | 7 => 3,
                6 => 6,
                _ => 0,
            };
            let top = bend;
            disc(&mut cel, 8.0, 5.0 + top as f32, 4.0, skin); // head
            if row == 1 {
                disc(&mut cel, 8.0, 5.0 + top as f32, 4.0, hair); // back of the head
            } else {
                fill(&mut cel, 4, 1 + top, 8, 2, hair);
                if row == 0 {
                    fill(&mut cel, 6, 5 + top, 1, 1, [20, 20, 20, 255]);
                    fill(&mut cel, 9, 5 + top, 1, 1, [20, 20, 20, 255]);
                } else {
                    fill(&mut cel, 10, 5 + top, 1, 1, [20, 20, 20, 255]);
                }
            }
            fill(&mut cel, 4, 9 + top, 8, 8 - top.min(2), coat); // body
            let arm = if (5..8).contains(&col) { 4 } else { 0 };
            fill(&mut cel, 3, 10 + top + arm, 2, 5, skin);
            fill(&mut cel, 11, 10 + top + arm, 2, 5, skin);
            let walk_x = if row == 2 { stride } else { 0 };
            let walk_y = if row == 2 { 0 } else { stride / 3 };
            fill(&mut cel, 5 - walk_x, 17, 2, 7 - walk_y, legs);
            fill(
                &mut cel,
                9 + walk_x,
                17,
                2,
                7 - (stride / 3 - walk_y).max(0),
                legs,
            );
            image::imageops::overlay(&mut sheet, &cel, i64::from(col * w), i64::from(row * h));
        }
    }
    sheet
}

/// Two 16x8 cels: wings up, wings down.
fn bird() -> RgbaImage {
    let mut img = RgbaImage::from_pixel(32, 8, Rgba(CLEAR));
    let ink: Px = [30, 30, 40, 255];
    for x in 0..16i32 {
        let d = (x - 8).abs();
        let up = 1 + d / 3;
        let down = 6 - d / 3;
        fill(&mut img, x, 7 - up.min(7), 1, 2, ink);
        fill(&mut img, 16 + x, down.min(6), 1, 2, ink);
    }
    fill(&mut img, 7, 3, 2, 2, ink);
    fill(&mut img, 23, 3, 2, 2, ink);
    img
}

fn apple() -> RgbaImage {
    let mut img = RgbaImage::from_pixel(8, 8, Rgba(CLEAR));
    disc(&mut img, 4.0, 4.5, 3.5, [200, 30, 30, 255]);
    fill(&mut img, 4, 0, 1, 2, [90, 60, 20, 255]);
    fill(&mut img, 5, 1, 2, 1, [60, 150, 50, 255]);
    img
}

/// The farmer's gate key, 12x8: a ring, a shaft and two teeth.
fn key() -> RgbaImage {
    let mut img = RgbaImage::from_pixel(12, 8, Rgba(CLEAR));
    let brass: Px = [220, 180, 60, 255];
    disc(&mut img, 3.5, 4.0, 3.2, brass);
    disc(&mut img, 3.5, 4.0, 1.5, CLEAR);
    fill(&mut img, 7, 3, 5, 2, brass);
    fill(&mut img, 9, 5, 1, 2, brass);
    fill(&mut img, 11, 5, 1, 3, brass);
    img
}

/// Sky: 16 bands of blue (entries 16..=31), lighter towards the horizon,
/// with wisps of cloud in entries 32..=35 that the cycle moves.
fn sky() -> (Vec<u8>, Vec<[u8; 3]>) {
    let (w, h) = (640usize, 200usize);
    let mut px = vec![0u8; w * h];
    for y in 0..h {
        for x in 0..w {
            let band = (y * 16 / h) as u8;
            let wisp = ((x as f32 / 37.0).sin() + (y as f32 / 9.0 + x as f32 / 90.0).sin()) > 1.6
                && y < 120;
            px[y * w + x] = if wisp {
                32 + ((x / 6 + y / 3) % 4) as u8
            } else {
                16 + band
            };
        }
    }
    let mut pal = vec![[0u8; 3]; 256];
    for i in 0..16 {
        let t = i as f32 / 15.0;
        pal[16 + i] = [
            (70.0 + 110.0 * t) as u8,
            (120.0 + 90.0 * t) as u8,
            (200.0 + 40.0 * t) as u8,
        ];
    }
    for i in 0..4 {
        let v = 225 + i as u8 * 10;
        pal[32 + i] = [v, v, v.saturating_add(5)];
    }
    (px, pal)
}

/// The river: diagonal ripples over entries 48..=55, which the palette
/// cycle sets flowing.
fn river() -> (Vec<u8>, Vec<[u8; 3]>) {
    let (w, h) = (640usize, 40usize);
    let mut px = vec![0u8; w * h];
    for y in 0..h {
        for x in 0..w {
            px[y * w + x] = 48 + ((x / 3 + y * 2) % 8) as u8;
        }
    }
    let mut pal = vec![[0u8; 3]; 256];
    for i in 0..8 {
        let t = ((i as f32 / 8.0) * TAU).sin() * 0.5 + 0.5;
        pal[48 + i] = [
            (30.0 + 60.0 * t) as u8,
            (90.0 + 70.0 * t) as u8,
            (170.0 + 60.0 * t) as u8,
        ];
    }
    (px, pal)
}

/// An 8-bit indexed PNG; entry 0 is transparent.
fn write_indexed(
    path: &Path,
    w: u32,
    h: u32,
    px: &[u8],
    pal: &[[u8; 3]],
) -> Result<(), Box<dyn std::error::Error>> {
    let file = std::io::BufWriter::new(std::fs::File::create(path)?);
    let mut enc = png::Encoder::new(file, w, h);
    enc.set_color(png::ColorType::Indexed);
    enc.set_depth(png::BitDepth::Eight);
    enc.set_palette(pal.iter().flatten().copied().collect::<Vec<u8>>());
    enc.set_trns(vec![0u8]);
    let mut writer = enc.write_header()?;
    writer.write_image_data(px)?;
    Ok(())
}

const RATE: u32 = 22_050;

fn seconds(s: f32) -> usize {
    (s * RATE as f32) as usize
}

/// Deterministic noise in −1..1.
fn noise(i: usize) -> f32 {
    let mut x = (i as u32).wrapping_mul(0x9E37_79B9) ^ 0x85EB_CA6B;
    x ^= x >> 15;
    x = x.wrapping_mul(0x2C1B_3C6D);
    x ^= x >> 12;
    (x as f32 / u32::MAX as f32) * 2.0 - 1.0
}

fn step() -> Vec<f32> {
    (0..seconds(0.08))
        .map(|i| noise(i) * 0.5 * (-(i as f32) / (RATE as f32 * 0.015)).exp())
        .collect()
}

fn pickup() -> Vec<f32> {
    (0..seconds(0.25))
        .map(|i| {
            let t = i as f32 / RATE as f32;
            let f = 500.0 + 1500.0 * t / 0.25;
            (t * f * TAU).sin() * 0.4 * (1.0 - t / 0.25)
        })
        .collect()
}

fn gate() -> Vec<f32> {
    (0..seconds(0.6))
        .map(|i| {
            let t = i as f32 / RATE as f32;
            let f = 180.0 - 120.0 * t;
            let saw = (t * f).fract() * 2.0 - 1.0;
            saw * 0.3 * (1.0 - t / 0.6) + noise(i) * 0.03
        })
        .collect()
}

fn chirp() -> Vec<f32> {
    (0..seconds(0.15))
        .map(|i| {
            let t = i as f32 / RATE as f32;
            (t * (2600.0 + 1800.0 * (t * 40.0).sin()) * TAU).sin() * 0.25 * (1.0 - t / 0.15)
        })
        .collect()
}

/// Four bars of a gentle arpeggio, 4 seconds, looping cleanly.
fn music() -> Vec<f32> {
    let notes = [261.63, 329.63, 392.0, 523.25, 392.0, 329.63, 293.66, 349.23];
    let len = seconds(4.0);
    let per = len / (notes.len() * 2);
    (0..len)
        .map(|i| {
            let k = i / per;
            let f = notes[k % notes.len()];
            let local = (i % per) as f32 / RATE as f32;
            let env = (1.0 - local / (per as f32 / RATE as f32)).max(0.0);
            let t = i as f32 / RATE as f32;
            ((t * f * TAU).sin() * 0.18 + (t * f * 0.5 * TAU).sin() * 0.08) * env
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use kira::sound::static_sound::StaticSoundData;

    /// The committed music decodes (through kira, as the game loads it) to
    /// the synthesised samples: same length, and close.
    #[test]
    fn music_ogg_decodes_to_the_synthesis() {
        let source = music();
        let ogg = vorbis::encode(&source, RATE).unwrap();
        let wav_len = wav_bytes(&source, RATE).len();
        let data = StaticSoundData::from_cursor(std::io::Cursor::new(ogg.clone())).unwrap();
        assert_eq!(data.sample_rate, RATE);
        assert_eq!(data.frames.len(), source.len());
        let (mut signal, mut noise) = (0.0f64, 0.0f64);
        for (s, f) in source.iter().zip(data.frames.iter()) {
            signal += f64::from(*s).powi(2);
            noise += f64::from(s - f.left).powi(2);
        }
        let snr = 10.0 * (signal / noise).log10();
        eprintln!(
            "music: {} bytes ogg, {} wav, SNR {snr:.1} dB",
            ogg.len(),
            wav_len
        );
        assert!(snr > 45.0, "SNR {snr:.1} dB");
        assert!(ogg.len() * 4 < wav_len, "{} bytes", ogg.len());
    }
}
