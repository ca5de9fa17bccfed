//! A tile map of a million tiles (1000 x 1000 cels of 16 pixels from one
//! indexed sheet, its water colour-cycled), scrolled and zoomed.
//!
//! cargo run --release --example tiles [-- --width 1000 --height 1000]
//!     [--headless --frames 600 --screenshot tiles.png] [--scroll 4]
//!
//! Arrows or WASD scroll, Q and E (or the wheel) zoom, a left drag pans,
//! a right click plants a flower on the tile under the cursor (the map
//! picks the tile; one chunk is rebuilt). With `--frames` it scrolls by
//! itself, `--scroll` pixels a frame, back and forth across the map, and
//! prints the frame times (mean, p50, p99, max), the chunks drawn and the
//! process's peak memory.

use std::time::Duration;

use clap::Parser;

use zoetrope::anim::{Cycle, Palette, PaletteAnimator};
use zoetrope::app::{AppConfig, Game, run_headless, run_window};
use zoetrope::glam::{UVec2, Vec2};
use zoetrope::profile::FrameTimes;
use zoetrope::tiles::TileMap;
use zoetrope::{
    Camera2d, Color, DisplayFile, Input, KeyCode, MouseButton, PaletteId, RenderError, Renderer,
    Tick,
};

const SIZE: UVec2 = UVec2::new(1280, 720);
const TILE: f32 = 16.0;
const WARMUP: u32 = 60;

/// Cels of the sheet.
const GRASS: u32 = 0;
const MEADOW: u32 = 1;
const SAND: u32 = 2;
const WATER: u32 = 3;
const DEEP: u32 = 4;
const FOREST: u32 = 5;
const ROCK: u32 = 6;
const FLOWER: u32 = 7;

/// A tile map of a million tiles, scrolled and zoomed.
#[derive(Debug, Parser)]
struct Options {
    /// Map width in tiles
    #[arg(long, default_value_t = 1000)]
    width: u32,
    /// Map height in tiles
    #[arg(long, default_value_t = 1000)]
    height: u32,
    /// Time this many frames (after 60 of warm-up), scrolling by itself
    #[arg(long)]
    frames: Option<usize>,
    /// Draw offscreen instead of in a window
    #[arg(long)]
    headless: bool,
    /// Pixels a frame the camera scrolls with --frames
    #[arg(long, default_value_t = 4.0)]
    scroll: f32,
    /// With --headless, write the last frame to this PNG
    #[arg(long)]
    screenshot: Option<std::path::PathBuf>,
}

struct Tiles {
    file: DisplayFile,
    camera: Camera2d,
    map: Option<TileMap>,
    size: UVec2,
    palette: Option<(PaletteId, PaletteAnimator)>,
    tick: u64,
    drag: Option<Vec2>,
    times: FrameTimes,
    frames: Option<usize>,
    scroll: f32,
    frame: u64,
    drawn: u32,
    adapter: String,
}

/// The sheet: eight 16x16 cels in a row, one byte a texel, and the
/// palette (entries 16..24 are the water's blues, which cycle).
fn sheet() -> (Vec<u8>, Palette) {
    let mut p = Palette::default();
    let colours: [(u8, Color); 12] = [
        (1, Color::rgb(70, 150, 60)),
        (2, Color::rgb(54, 128, 48)),
        (3, Color::rgb(96, 170, 70)),
        (4, Color::rgb(214, 196, 130)),
        (5, Color::rgb(190, 170, 110)),
        (6, Color::rgb(30, 90, 40)),
        (7, Color::rgb(20, 64, 30)),
        (8, Color::rgb(120, 120, 128)),
        (9, Color::rgb(90, 90, 100)),
        (10, Color::rgb(240, 220, 60)),
        (11, Color::rgb(230, 80, 120)),
        (12, Color::rgb(250, 250, 250)),
    ];
    for (i, c) in colours {
        p.0[usize::from(i)] = c;
    }
    for k in 0..8u8 {
        let wave = [0u8, 20, 40, 60, 70, 60, 40, 20][usize::from(k)];
        p.0[16 + usize::from(k)] = Color::rgb(40 + wave / 2, 90 + wave, 200 + wave / 2);
    }
    let side = TILE as usize;
    let mut texels = vec![0u8; 8 * side * side];
    for y in 0..side {
        for x in 0..8 * side {
            let (cel, u) = ((x / side) as u32, x % side);
            let speck = (u * 7 + y * 13) % 11 == 0;
            let ring = {
                let d = (u as f32 - 7.5).hypot(y as f32 - 7.5);
                d < 3.0
            };
            texels[y * 8 * side + x] = match cel {
                GRASS => 1 + u8::from(speck),
                MEADOW => 1 + 2 * u8::from(speck),
                SAND => 4 + u8::from(speck),
                WATER => 16 + ((u + 2 * y) % 8) as u8,
                DEEP => 16 + ((u + 2 * y + 4) % 8) as u8 / 2,
                FOREST => 6 + u8::from(ring || speck),
                ROCK => 8 + u8::from((u + y) % 5 == 0),
                _ => {
                    if ring {
                        10 + u8::from((u + y) % 2 == 0)
                    } else {
                        1
                    }
                }
            };
        }
    }
    (texels, p)
}

/// A smooth pseudo-random height in 0..1 at a cell, from hashed lattice
/// values (value noise, two octaves): the same map every run.
fn height(x: u32, y: u32) -> f32 {
    fn lattice(x: i64, y: i64) -> f32 {
        let mut h = (x.wrapping_mul(374_761_393) ^ y.wrapping_mul(668_265_263)) as u64;
        h = (h ^ (h >> 13)).wrapping_mul(1_274_126_177);
        ((h ^ (h >> 16)) & 0xffff) as f32 / 65_535.0
    }
    let octave = |scale: f32| {
        let (fx, fy) = (x as f32 / scale, y as f32 / scale);
        let (x0, y0) = (fx.floor() as i64, fy.floor() as i64);
        let (tx, ty) = (fx - fx.floor(), fy - fy.floor());
        let s = |t: f32| t * t * (3.0 - 2.0 * t);
        let (sx, sy) = (s(tx), s(ty));
        let top = lattice(x0, y0) + (lattice(x0 + 1, y0) - lattice(x0, y0)) * sx;
        let bottom = lattice(x0, y0 + 1) + (lattice(x0 + 1, y0 + 1) - lattice(x0, y0 + 1)) * sx;
        top + (bottom - top) * sy
    };
    0.7 * octave(24.0) + 0.3 * octave(7.0)
}

fn terrain(cell: UVec2) -> Option<u32> {
    let h = height(cell.x, cell.y);
    Some(match h {
        h if h < 0.28 => DEEP,
        h if h < 0.36 => WATER,
        h if h < 0.40 => SAND,
        h if h < 0.58 => {
            if (cell.x * 31 + cell.y * 17).is_multiple_of(23) {
                MEADOW
            } else {
                GRASS
            }
        }
        h if h < 0.70 => FOREST,
        _ => ROCK,
    })
}

impl Tiles {
    fn world_size(&self) -> Vec2 {
        self.size.as_vec2() * TILE
    }

    /// Keeps the view's centre over the map.
    fn clamp(&mut self) {
        let half = self.camera.virtual_size * 0.5 / self.camera.zoom;
        let world = self.world_size();
        let lo = half.min(world * 0.5);
        let hi = (world - half).max(world * 0.5);
        self.camera.center = self.camera.center.clamp(lo, hi);
    }

    fn report(&self) {
        let memory = std::fs::read_to_string("/proc/self/status")
            .ok()
            .and_then(|s| {
                s.lines()
                    .find(|l| l.starts_with("VmHWM"))
                    .map(|l| l.split_whitespace().nth(1).unwrap_or("?").to_owned())
            })
            .and_then(|kb| kb.parse::<f64>().ok())
            .map_or("unknown".to_owned(), |kb| format!("{:.0} MB", kb / 1024.0));
        match self.times.summary() {
            Some(s) => println!(
                "tiles: {} x {} tiles, {s}, {} segments drawn, peak memory {memory}, on {}",
                self.size.x, self.size.y, self.drawn, self.adapter,
            ),
            None => println!("tiles: no frames measured"),
        }
    }
}

impl Game for Tiles {
    fn init(&mut self, renderer: &mut Renderer) -> Result<(), RenderError> {
        let (texels, palette) = sheet();
        let id = renderer.add_palette(&palette.0)?;
        let side = TILE as u32;
        let image =
            renderer.add_indexed(&texels, UVec2::new(8 * side, side), UVec2::splat(side), id)?;
        let mut animator = PaletteAnimator::new(palette, 60);
        animator.cycles.push(Cycle::new(16, 23, 6.0));
        self.palette = Some((id, animator));
        let made = TileMap::new(
            &mut self.file,
            "ground",
            image,
            self.size,
            Vec2::splat(TILE),
        )
        .and_then(|mut map| {
            map.fill(terrain);
            map.sync(&mut self.file)?;
            Ok(map)
        });
        match made {
            Ok(map) => self.map = Some(map),
            Err(e) => eprintln!("tiles: {e}"),
        }
        self.adapter = renderer.adapter().to_owned();
        Ok(())
    }

    fn update(&mut self, _tick: Tick, input: &Input) {
        self.tick += 1;
        let speed = 8.0 / self.camera.zoom;
        let mut pan = Vec2::ZERO;
        for (keys, dir) in [
            ([KeyCode::ArrowLeft, KeyCode::KeyA], Vec2::NEG_X),
            ([KeyCode::ArrowRight, KeyCode::KeyD], Vec2::X),
            ([KeyCode::ArrowUp, KeyCode::KeyW], Vec2::NEG_Y),
            ([KeyCode::ArrowDown, KeyCode::KeyS], Vec2::Y),
        ] {
            if keys.iter().any(|&k| input.down(k)) {
                pan += dir;
            }
        }
        self.camera.center += pan * speed;
        let mut zoom = 1.0;
        if input.down(KeyCode::KeyQ) {
            zoom /= 1.03;
        }
        if input.down(KeyCode::KeyE) {
            zoom *= 1.03;
        }
        zoom *= 1.1f32.powf(input.wheel().y);
        self.camera.zoom = (self.camera.zoom * zoom).clamp(0.125, 8.0);
        // A left drag moves the map with the cursor.
        let cursor = input.cursor_world(&self.camera);
        if input.down(MouseButton::Left) {
            if let Some(grabbed) = self.drag {
                self.camera.center += grabbed - cursor;
            } else {
                self.drag = Some(cursor);
            }
        } else {
            self.drag = None;
        }
        if input.pressed(MouseButton::Right)
            && let Some(map) = &mut self.map
            && let Some(cell) = map.cell_at(&self.file, cursor)
        {
            let _ = map.set(cell, Some(FLOWER));
            if let Err(e) = map.sync(&mut self.file) {
                eprintln!("tiles: {e}");
            }
        }
        self.clamp();
    }

    fn prepare(&mut self, renderer: &mut Renderer) {
        self.times.frame();
        self.frame += 1;
        if self.frames.is_some() {
            // Back and forth along a diagonal, `scroll` pixels a frame.
            let world = self.world_size();
            let half = self.camera.virtual_size * 0.5;
            let span = (world - 2.0 * half).max(Vec2::ZERO);
            let travelled = self.frame as f32 * self.scroll;
            let along = |span: f32| {
                if span <= 0.0 {
                    0.0
                } else {
                    let t = travelled % (2.0 * span);
                    if t > span { 2.0 * span - t } else { t }
                }
            };
            self.camera.center = half + Vec2::new(along(span.x), along(span.y));
            self.clamp();
        }
        if let Some((id, animator)) = &self.palette {
            renderer.set_palette(*id, &animator.palette(self.tick).0);
        }
        self.drawn = renderer.stats().segments;
    }

    fn scene(&self) -> (&DisplayFile, &Camera2d) {
        (&self.file, &self.camera)
    }

    fn finished(&self) -> bool {
        self.frames.is_some_and(|n| self.times.len() >= n)
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    env_logger::Builder::from_env(env_logger::Env::default().default_filter_or("warn")).init();
    let o = Options::parse();
    let config = AppConfig {
        title: format!("Zoetrope tiles: {} x {}", o.width, o.height),
        size: SIZE,
        vsync: o.frames.is_none(),
        ..Default::default()
    };
    let mut camera = Camera2d::new(SIZE.x as f32, SIZE.y as f32);
    camera.center = camera.virtual_size * 0.5;
    let mut game = Tiles {
        file: DisplayFile::new(),
        camera,
        map: None,
        size: UVec2::new(o.width, o.height),
        palette: None,
        tick: 0,
        drag: None,
        times: FrameTimes::new(WARMUP),
        frames: o.frames,
        scroll: o.scroll,
        frame: 0,
        drawn: 0,
        adapter: String::new(),
    };
    if o.headless {
        let total = WARMUP + o.frames.unwrap_or(600) as u32 + 1;
        game.frames.get_or_insert(600);
        let last = run_headless(
            &config,
            &mut game,
            total,
            Duration::from_secs_f64(1.0 / 60.0),
        )?;
        game.report();
        if let Some(path) = o.screenshot {
            last.save(&path)?;
        }
        return Ok(());
    }
    let game = run_window(config, game)?;
    if game.frames.is_some() {
        game.report();
    }
    Ok(())
}
