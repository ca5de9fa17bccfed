//! Games that survive what machines do: a GPU device destroyed mid-run
//! (as a driver reset or an unplugged GPU does) is replaced, and every
//! frame after it is the frame a run without the loss draws; a game that
//! panics in `update` ends with an error naming the tick, and its input
//! recording replays to that tick.

#[path = "support/gltf.rs"]
mod gltf_writer;
mod support;

use std::time::Duration;

use gltf_writer::Writer;
use serde_json::json;
use zoetrope::app::{AppConfig, AppError, Game, run_headless};
use zoetrope::behaviour::Commands;
use zoetrope::glam::{Affine3A, UVec2, Vec2, Vec3};
use zoetrope::model::Model;
use zoetrope::{
    Camera2d, Camera3d, Color, DisplayFile, ImageId, Input, PaletteId, Primitive, RenderError,
    Renderer, Sprite, Tick,
};

const SIZE: UVec2 = UVec2::new(192, 128);
const FRAMES: u32 = 40;
/// The tick whose frame the device is lost in.
const LOSS: u64 = 20;
const STEP: Duration = Duration::from_nanos(16_666_667);

/// A scene with something of everything a game registers: an RGBA image
/// rewritten before the loss, a palette-indexed one whose palette is
/// rewritten, a model added from memory and one loaded from a file and
/// reshaped, lit by a sun under a 3D camera, with 2D sprites over it.
/// It keeps every frame.
struct Everything {
    file: DisplayFile,
    camera: Camera2d,
    image: ImageId,
    palette: PaletteId,
    model_file: std::path::PathBuf,
    frames: Vec<image::RgbaImage>,
    frame: u64,
}

fn checker(side: u32, even: [u8; 3], odd: [u8; 3]) -> Vec<u8> {
    (0..side * side)
        .flat_map(|i| {
            let [r, g, b] = if (i % side + i / side).is_multiple_of(2) {
                even
            } else {
                odd
            };
            [r, g, b, 255]
        })
        .collect()
}

fn palette(shift: u8) -> [Color; 256] {
    std::array::from_fn(|i| Color::rgb(i as u8, 255 - i as u8, shift))
}

fn cube_model(rgb: [f32; 3]) -> Writer {
    let mut w = Writer::new();
    let tex = w.png_texture(&checker(4, [255, 255, 255], [90, 90, 90]), 4, 4, None);
    let mat = w.material(json!({"pbrMetallicRoughness": {
        "baseColorFactor": [rgb[0], rgb[1], rgb[2], 1], "metallicFactor": 0,
        "roughnessFactor": 0.7, "baseColorTexture": {"index": tex}}}));
    let mesh = w.cube(0.5, Some(mat));
    let n = w.node(json!({"name": "box", "mesh": mesh}));
    w.root(n);
    w
}

impl Game for Everything {
    fn init(&mut self, r: &mut Renderer) -> Result<(), RenderError> {
        r.clear_color = Color::rgb(20, 30, 50);
        self.image = r.add_image(&checker(8, [250, 40, 40], [40, 40, 250]), UVec2::splat(8))?;
        self.palette = r.add_palette(&palette(0))?;
        let indices: Vec<u8> = (0..64).map(|i| (i * 4) as u8).collect();
        let indexed = r.add_indexed(&indices, UVec2::splat(8), UVec2::splat(8), self.palette)?;
        let red = Model::from_bytes(&cube_model([0.9, 0.2, 0.1]).embedded(), "red.gltf", None)?;
        let meshes = r.add_model(&red)?;
        let at = Affine3A::from_translation(Vec3::new(-0.7, 0.0, 0.0));
        meshes.instantiate(&red, &mut self.file, "red", at)?;
        let (green, meshes) = r.load_model(&self.model_file)?;
        let at = Affine3A::from_translation(Vec3::new(0.7, 0.0, 0.0));
        meshes.instantiate(&green, &mut self.file, "green", at)?;
        // A shape of its own: a cube stretched up to 1.5 its height.
        let mut part = green.meshes[0].parts[0].clone();
        for p in &mut part.positions {
            p.y *= 1.5;
        }
        r.reshape_mesh(meshes.parts[0][0], &part)?;
        self.file
            .put("sun", [Primitive::Light(support::lights::sun(0.0, 3.0))]);
        let sun = support::lights::aimed(Vec3::new(1.0, 2.0, 2.0), Vec3::ZERO);
        self.file.set_transform("sun", sun)?;
        r.camera_3d = Some(Camera3d::perspective(
            Vec3::new(0.0, 1.2, 3.0),
            Vec3::ZERO,
            50f32.to_radians(),
        ));
        self.file.put(
            "sprite",
            [Primitive::Sprite(Sprite::new(
                self.image,
                Vec2::ZERO,
                Vec2::splat(16.0),
            ))],
        );
        self.file.put(
            "indexed",
            [Primitive::Sprite(Sprite::new(
                indexed,
                Vec2::new(70.0, 40.0),
                Vec2::splat(16.0),
            ))],
        );
        Ok(())
    }

    fn update(&mut self, tick: Tick, _input: &Input) {
        let x = 4.0 + tick.index as f32;
        let at = Affine3A::from_translation(Vec3::new(x, 4.0, 0.0));
        self.file.set_transform("sprite", at).unwrap();
    }

    fn prepare(&mut self, r: &mut Renderer) {
        self.frame += 1;
        // Rewritten before the loss: the device after it gets the last
        // texels and colours, not the first.
        if self.frame == 8 {
            r.set_palette(self.palette, &palette(200));
        }
        if self.frame == 12 {
            let texels = checker(8, [250, 250, 40], [40, 200, 40]);
            r.set_image(self.image, &texels).unwrap();
        }
    }

    fn scene(&self) -> (&DisplayFile, &Camera2d) {
        (&self.file, &self.camera)
    }

    fn wants_capture(&self) -> bool {
        true
    }

    fn captured(&mut self, image: image::RgbaImage) {
        self.frames.push(image);
    }
}

/// Every frame of a run, with the device lost at `lose` or not at all.
fn run(lose: Option<u64>, dir: &std::path::Path) -> Vec<image::RgbaImage> {
    let model_file = dir.join("green.glb");
    std::fs::write(&model_file, cube_model([0.2, 0.8, 0.3]).glb()).unwrap();
    let mut game = Everything {
        file: DisplayFile::new(),
        camera: Camera2d::new(96.0, 64.0),
        image: ImageId(0),
        palette: PaletteId(0),
        model_file,
        frames: Vec::new(),
        frame: 0,
    };
    let config = AppConfig {
        size: SIZE,
        lose_device_at: lose,
        ..Default::default()
    };
    run_headless(&config, &mut game, FRAMES, STEP).expect("the run survives");
    game.frames
}

fn temp_dir(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("zoetrope-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The device is destroyed in the frame of tick 20: that frame, drawn
/// again on a new device, and every one after it equal the frames of a
/// run without the loss; the images (with their last texels), the
/// palette (its last colours), both models and the reshaped mesh all
/// still draw.
#[test]
fn a_lost_device_is_replaced_and_the_frames_go_on() {
    let dir = temp_dir("device-loss");
    let kept = run(None, &dir);
    let lost = run(Some(LOSS), &dir);
    assert_eq!(lost.len(), FRAMES as usize, "every frame came");
    assert_eq!(kept.len(), lost.len());
    // The reference run shows what the comparison is of: at the last
    // frame the sprite's rewritten texels (yellow or green, at 2x), the
    // indexed sprite's second palette (blue 200), the red cube and the
    // stretched green one.
    let last = kept.last().unwrap();
    let texel = |x, y| last.get_pixel(x, y).0;
    let sprite = texel(2 * (4 + FRAMES - 1) + 2, 2 * 4 + 2);
    assert!(
        sprite == [250, 250, 40, 255] || sprite == [40, 200, 40, 255],
        "{sprite:?}"
    );
    assert_eq!(texel(2 * 70 + 1, 2 * 40 + 1)[2], 200);
    let has = |f: &dyn Fn([u8; 4]) -> bool| last.pixels().any(|p| f(p.0));
    assert!(has(&|p| p[0] > 120 && p[1] < 60), "the red cube draws");
    assert!(
        has(&|p| p[1] > 120 && p[0] < 60 && p[2] < 100),
        "the green cube draws"
    );
    for (i, (a, b)) in kept.iter().zip(&lost).enumerate() {
        let d = support::difference(a, b);
        assert!(
            d.differing == 0,
            "frame {i} differs after the loss at tick {LOSS}: {} texels ({} unexplained)",
            d.differing,
            d.unexplained
        );
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// A game that panics in `update` at tick 30.
struct Panicky;

impl Game for Panicky {
    fn update(&mut self, tick: Tick, _input: &Input) {
        if tick.index == 30 {
            panic!("the walk box list is empty");
        }
    }

    fn scene(&self) -> (&DisplayFile, &Camera2d) {
        static FILE: std::sync::OnceLock<(DisplayFile, Camera2d)> = std::sync::OnceLock::new();
        let (f, c) = FILE.get_or_init(|| (DisplayFile::new(), Camera2d::new(32.0, 32.0)));
        (f, c)
    }
}

/// The run ends with an error naming the tick and the recording; the
/// recording ends at that tick, so replaying it reaches the panic again.
#[test]
fn a_panic_in_update_leaves_its_recording_and_a_report() {
    let dir = temp_dir("panic");
    let recording = dir.join("crash.replay");
    let config = AppConfig {
        size: UVec2::splat(32),
        record: Some(recording.clone()),
        ..Default::default()
    };
    let err = run_headless(&config, &mut Panicky, 100, STEP).unwrap_err();
    match &err {
        AppError::Panicked {
            tick,
            message,
            recording: Some(r),
        } => {
            assert_eq!(*tick, 30);
            assert_eq!(message, "the walk box list is empty");
            assert_eq!(r, &recording);
        }
        other => panic!("not a panic report: {other}"),
    }
    let report = err.to_string();
    assert_eq!(
        report,
        format!(
            "the game panicked at tick 30: the walk box list is empty; its input up to then \
             is recorded in {0} (replay it with --replay {0})",
            recording.display()
        )
    );
    let replay = Commands::load(&recording).expect("the recording reads back");
    assert_eq!(replay.end(), 30);
    std::fs::remove_dir_all(&dir).ok();
}
