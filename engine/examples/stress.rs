//! The sprite stress test other engines run: N bouncing 32x32 sprites from
//! one texture, moved on the fixed step, drawn at 1280x720 with vsync off.
//!
//! cargo run --release --example stress -- --sprites 10000 --frames 600 [--headless] [--no-cull]
//!     [--sprite disc|square]
//!
//! The sprite is a soft-edged disc by default — alpha = clamp(15.5 − d, 0, 1)
//! with d the distance of the texel centre from the middle: transparent
//! corners, a one-texel translucent rim, an opaque interior, as real art
//! is — or an opaque square. After 60 warm-up frames it times `--frames`
//! frames and prints mean, p50 and p99 frame time and the adapter.
//! `--no-cull` turns occlusion culling off (it is on for software
//! rasterizers), so every sprite is drawn as other engines draw them.
use std::time::Duration;

use clap::{Parser, ValueEnum};

use zoetrope::Input;
use zoetrope::app::{AppConfig, Game, run_headless, run_window};
use zoetrope::glam::{UVec2, Vec2};
use zoetrope::profile::FrameTimes;
use zoetrope::{Camera2d, DisplayFile, ImageId, Primitive, RenderError, Renderer, Sprite, Tick};

const SIZE: Vec2 = Vec2::new(1280.0, 720.0);
const SIDE: f32 = 32.0;
const WARMUP: u32 = 60;

struct Stress {
    image: ImageId,
    at: Vec<Vec2>,
    /// Where each sprite was when the last tick began: frames between
    /// ticks draw them on their way (render interpolation).
    was_at: Vec<Vec2>,
    velocity: Vec<Vec2>,
    file: DisplayFile,
    camera: Camera2d,
    times: FrameTimes,
    frames: usize,
    adapter: String,
    cull: bool,
    sprite: Art,
}

/// The sprite's texture.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
enum Art {
    /// A soft-edged disc: translucent rim, transparent corners.
    Disc,
    /// An opaque square.
    Square,
}

/// The sprite stress test other engines run.
#[derive(Debug, Parser)]
struct Options {
    /// Sprites bouncing
    #[arg(long, default_value_t = 10_000)]
    sprites: usize,
    /// Frames timed, after 60 of warm-up
    #[arg(long, default_value_t = 600)]
    frames: usize,
    /// Draw offscreen instead of in a window
    #[arg(long)]
    headless: bool,
    /// Turn occlusion culling off
    #[arg(long)]
    no_cull: bool,
    /// The texture
    #[arg(long, value_enum, default_value_t = Art::Disc)]
    sprite: Art,
    /// Blend in linear light (an sRGB target) instead of display space
    #[arg(long)]
    linear_blending: bool,
}

impl Stress {
    fn new(sprites: usize, frames: usize, cull: bool, sprite: Art) -> Stress {
        // A fixed xorshift, so every run starts from the same sprites.
        let mut state = 0x2545_f491_u32;
        let mut unit = move || {
            state ^= state << 13;
            state ^= state >> 17;
            state ^= state << 5;
            state as f32 / u32::MAX as f32
        };
        let max = SIZE - SIDE;
        let at: Vec<Vec2> = (0..sprites)
            .map(|_| Vec2::new(unit(), unit()) * max)
            .collect();
        let velocity = (0..sprites)
            .map(|_| (Vec2::new(unit(), unit()) - 0.5) * 400.0)
            .collect();
        Stress {
            image: ImageId(0),
            was_at: at.clone(),
            at,
            velocity,
            file: DisplayFile::new(),
            camera: Camera2d::new(SIZE.x, SIZE.y),
            times: FrameTimes::new(WARMUP),
            frames,
            adapter: String::new(),
            cull,
            sprite,
        }
    }

    fn report(&self) {
        match self.times.summary() {
            Some(s) => println!(
                "stress: {} sprites, mean {:.2} ms p50 {:.2} ms p99 {:.2} ms ({} frames) on {}, {:?}, culling {}",
                self.at.len(),
                s.mean.as_secs_f64() * 1e3,
                s.p50.as_secs_f64() * 1e3,
                s.p99.as_secs_f64() * 1e3,
                s.frames,
                self.adapter,
                self.sprite,
                if self.cull { "on" } else { "off" }
            ),
            None => println!("stress: no frames measured"),
        }
    }
}

impl Game for Stress {
    fn init(&mut self, renderer: &mut Renderer) -> Result<(), RenderError> {
        let side = SIDE as u32;
        let pixels: Vec<u8> = (0..side * side)
            .flat_map(|i| {
                let (x, y) = (i % side, i / side);
                let alpha = match self.sprite {
                    Art::Square => 255,
                    Art::Disc => {
                        let d =
                            (Vec2::new(x as f32, y as f32) + 0.5).distance(Vec2::splat(SIDE / 2.0));
                        ((15.5 - d).clamp(0.0, 1.0) * 255.0).round() as u8
                    }
                };
                [(x * 8) as u8, (y * 8) as u8, 200, alpha]
            })
            .collect();
        self.image = renderer.add_image(&pixels, UVec2::splat(side))?;
        // The renderer's own choice (on for software rasterizers) unless
        // --no-cull; the report says which ran.
        renderer.occlusion_culling &= self.cull;
        self.cull = renderer.occlusion_culling;
        self.adapter = renderer.adapter().to_owned();
        Ok(())
    }

    fn update(&mut self, tick: Tick, _input: &Input) {
        let dt = tick.dt_secs();
        let max = SIZE - SIDE;
        self.was_at.clone_from(&self.at);
        for (p, v) in self.at.iter_mut().zip(&mut self.velocity) {
            *p += *v * dt;
            // Reflect off the walls, staying inside.
            if p.x < 0.0 || p.x > max.x {
                v.x = -v.x;
                p.x = p.x.clamp(0.0, max.x);
            }
            if p.y < 0.0 || p.y > max.y {
                v.y = -v.y;
                p.y = p.y.clamp(0.0, max.y);
            }
        }
    }

    /// Once a frame, however many ticks ran: rebuild the one segment,
    /// each sprite `alpha` of the way from the last tick's start.
    fn prepare(&mut self, renderer: &mut Renderer) {
        self.times.frame();
        let image = self.image;
        let alpha = renderer.alpha;
        let sprites = self.was_at.iter().zip(&self.at).map(|(&from, &to)| {
            let p = from.lerp(to, alpha);
            Primitive::Sprite(Sprite::new(image, p, Vec2::splat(SIDE)))
        });
        if let Err(e) = self.file.replace_with("sprites", sprites) {
            eprintln!("stress: {e}");
        }
    }

    fn scene(&self) -> (&DisplayFile, &Camera2d) {
        (&self.file, &self.camera)
    }

    fn finished(&self) -> bool {
        self.times.len() >= self.frames
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // The engine's messages (F10's vsync, the window it opened): RUST_LOG=info.
    env_logger::Builder::from_env(env_logger::Env::default().default_filter_or("warn")).init();
    let o = Options::parse();
    let (sprites, frames) = (o.sprites, o.frames);
    let config = AppConfig {
        title: format!("Zoetrope stress: {sprites} sprites"),
        size: SIZE.as_uvec2(),
        vsync: false,
        linear_blending: o.linear_blending,
        ..Default::default()
    };
    let mut game = Stress::new(sprites, frames, !o.no_cull, o.sprite);
    if o.headless {
        // One frame more than measured: the first only starts the clock.
        let total = WARMUP + frames as u32 + 1;
        run_headless(
            &config,
            &mut game,
            total,
            Duration::from_secs_f64(1.0 / 60.0),
        )?;
        game.report();
        return Ok(());
    }
    run_window(config, game)?.report();
    Ok(())
}
