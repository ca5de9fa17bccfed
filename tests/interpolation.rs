//! Render interpolation through the headless driver: a sprite moving at
//! constant velocity, one step a tick at 60 Hz, drawn at a 144 Hz frame
//! rate. Interpolated, it advances the same two pixels every frame;
//! without, it judders (0, then 4 or 5 pixels). At 60 Hz frames both
//! advance one tick's motion every frame.

use std::time::Duration;

use zoetrope::Input;
use zoetrope::app::{AppConfig, Game, run_headless};
use zoetrope::glam::{Affine3A, UVec2, Vec2, Vec3};
use zoetrope::{Camera2d, Color, DisplayFile, Primitive, RenderError, Renderer, Sprite, Tick};

/// 288 px/s: 4.8 px a 60 Hz tick, 2 px a 144 Hz frame.
const SPEED: f32 = 288.0;
/// Where the ball starts: its left edge lands 0.3 px past a pixel edge
/// on every interpolated 144 Hz frame, far from any rounding tie.
const START: f32 = 5.1;
const SIZE: UVec2 = UVec2::new(320, 32);

struct Ball {
    file: DisplayFile,
    camera: Camera2d,
    x: f32,
    interpolated: bool,
    /// The ball's leftmost lit column in each frame.
    edges: Vec<u32>,
}

impl Ball {
    fn new(interpolated: bool) -> Ball {
        Ball {
            file: DisplayFile::new(),
            camera: Camera2d::new(SIZE.x as f32, SIZE.y as f32),
            x: START,
            interpolated,
            edges: Vec::new(),
        }
    }

    fn place(&mut self) {
        let t = Affine3A::from_translation(Vec3::new(self.x, 0.0, 0.0));
        self.file.set_transform("ball", t).unwrap();
    }
}

impl Game for Ball {
    fn init(&mut self, renderer: &mut Renderer) -> Result<(), RenderError> {
        let white = renderer.add_image(&[255; 4 * 4 * 4], UVec2::splat(4))?;
        self.file.create("ball").unwrap();
        self.file
            .append(Primitive::Sprite(Sprite::new(
                white,
                Vec2::new(0.0, 8.0),
                Vec2::splat(16.0),
            )))
            .unwrap();
        self.file.close().unwrap();
        self.place();
        self.file
            .set_interpolated("ball", self.interpolated)
            .unwrap();
        renderer.clear_color = Color::BLACK;
        Ok(())
    }

    fn update(&mut self, tick: Tick, _input: &Input) {
        self.file.begin_tick();
        self.x += SPEED * tick.dt_secs();
        self.place();
    }

    fn scene(&self) -> (&DisplayFile, &Camera2d) {
        (&self.file, &self.camera)
    }

    fn wants_capture(&self) -> bool {
        true
    }

    fn captured(&mut self, image: image::RgbaImage) {
        let edge = (0..image.width())
            .find(|&x| image.get_pixel(x, 16)[0] > 128)
            .expect("the ball is on screen");
        self.edges.push(edge);
    }
}

fn edges(interpolated: bool, frame: Duration, frames: u32) -> Vec<u32> {
    let config = AppConfig {
        size: SIZE,
        ..Default::default()
    };
    let mut ball = Ball::new(interpolated);
    run_headless(&config, &mut ball, frames, frame).unwrap();
    ball.edges
}

fn steps(edges: &[u32]) -> Vec<i64> {
    edges
        .windows(2)
        .map(|w| w[1] as i64 - w[0] as i64)
        .collect()
}

/// 144 Hz frames: the interpolated ball is drawn at
/// START + SPEED * (t - one tick), t the frame's time, so frame j (from 1)
/// has its edge at column 2j from the first frame after the first tick on.
#[test]
fn interpolated_motion_is_even_at_144_hz() {
    let frame = Duration::from_nanos(1_000_000_000 / 144);
    let smooth = edges(true, frame, 100);
    // Frames 1 and 2 come before the first tick (20.8 ms > 16.7 ms): the
    // ball waits at the start.
    assert_eq!(&smooth[..2], &[5, 5]);
    for (i, &edge) in smooth.iter().enumerate().skip(2) {
        assert_eq!(edge, 2 * (i as u32 + 1), "frame {}: {smooth:?}", i + 1);
    }
    assert!(steps(&smooth[2..]).iter().all(|&s| s == 2));
    // Without interpolation the same motion judders: some frames show no
    // tick, others a whole one.
    let judder = steps(&edges(false, frame, 100));
    assert!(judder.contains(&0), "{judder:?}");
    assert!(judder.iter().all(|s| [0, 4, 5].contains(s)), "{judder:?}");
}

/// 60 Hz frames, one tick each: interpolated or not, every frame advances
/// one tick's motion; interpolated frames show the state a tick late
/// (alpha is 0: the tick's start), exactly the frame before's picture.
#[test]
fn one_tick_a_frame_moves_one_tick_a_frame() {
    let frame = Duration::from_nanos(16_666_667);
    let plain = edges(false, frame, 40);
    let smooth = edges(true, frame, 40);
    assert_eq!(smooth[0], 5, "the first frame shows the start");
    assert_eq!(&smooth[1..], &plain[..plain.len() - 1]);
    for (i, s) in steps(&plain).iter().enumerate() {
        assert!([4, 5].contains(s), "frame {i}: {plain:?}");
    }
    // Frame 40 follows 40 ticks of 4.8 px.
    assert_eq!(plain[39], (START + 40.0 * 4.8 - 0.5).ceil() as u32);
}
