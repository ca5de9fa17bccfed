//! A glTF viewer: `cargo run --release --example view_gltf -- FILE.gltf`.
//!
//! Drag with the left button to orbit, the wheel to zoom; the model is
//! framed by its bounds. `--headless --screenshot PATH [--tick N]` writes
//! the frame at tick N; `--camera N` looks through the file's camera N
//! instead (orbit and zoom go on from there). `--cubes N` draws N lit
//! unit cubes on a grid, each turning a step a tick, one sun, a 60-degree
//! camera: the scene other engines' 3D stress tests draw. A file's
//! animations all play together, looping, as glTF viewers do (a file may
//! split one motion over several); `--clip NAME` or `--animation N` plays
//! one, `--still` none. Keys 1 to 9 cross-fade to that clip; `J` shows
//! the joints. Skinned meshes bend with their joints.

use std::path::PathBuf;

use zoetrope::Camera3d;
use zoetrope::app::{AppConfig, Game, RunOptions};
use zoetrope::clap::Parser;
use zoetrope::glam::{Affine3A, Quat, UVec2, Vec2, Vec3};
use zoetrope::model::{Animator, Material, MeshPart, Model, ModelMeshes, Play};
use zoetrope::profile::FrameTimes;
use zoetrope::{
    Attributes, Camera2d, Color, DisplayFile, Input, Primitive, RenderError, Renderer, Tick,
};
use zoetrope::{Light, LightKind};

#[derive(Parser)]
#[command(about = "View a glTF model")]
struct Args {
    /// The .gltf or .glb file
    file: Option<PathBuf>,
    /// Headless: the tick whose frame is written (default 0)
    #[arg(long, default_value_t = 0)]
    tick: u32,
    /// Look through the file's camera N (the first node that holds it)
    /// instead of framing the model
    #[arg(long, value_name = "N")]
    camera: Option<usize>,
    /// Play only the file's animation N, in a loop (default: all of
    /// them together)
    #[arg(long, value_name = "N", conflicts_with_all = ["still", "clip"])]
    animation: Option<usize>,
    /// Play only the animation named NAME, in a loop
    #[arg(long, value_name = "NAME", conflicts_with = "still")]
    clip: Option<String>,
    /// Play no animation: the model as it stands in the file
    #[arg(long)]
    still: bool,
    /// Check every clip against the joint limits in FILE (see
    /// `model::Limits::parse`): print where each leaves them, and stop
    /// (exit 1 when any does)
    #[arg(long, value_name = "FILE")]
    check_limits: Option<PathBuf>,
    /// Instead of a file: N lit unit cubes on a grid, each turning
    #[arg(long, value_name = "N")]
    cubes: Option<u32>,
    /// Time N frames after 60 warm-up ones, print the mean, p50 and p99
    /// frame times, and stop
    #[arg(long, value_name = "N")]
    measure: Option<usize>,
    /// Write a line a tick to FILE when the run ends: the tick and a
    /// hash of every skin's joint matrices and every morph weight (two
    /// runs that play alike write the same file)
    #[arg(long, value_name = "FILE")]
    hash_ticks: Option<PathBuf>,
    #[command(flatten)]
    run: RunOptions,
}

struct Viewer {
    model: Model,
    meshes: ModelMeshes,
    file: DisplayFile,
    hud: Camera2d,
    camera: Camera3d,
    /// Segments that turn a step a tick (the cubes).
    turning: Vec<(String, Affine3A)>,
    cubes: Option<u32>,
    /// What plays: the model's clips on their layers.
    animator: Animator,
    /// The joints of the model's skins, each once, and whether their
    /// markers show.
    joints: Vec<usize>,
    show_joints: bool,
    last_cursor: Vec2,
    times: FrameTimes,
    measure: Option<usize>,
    /// Where `--hash-ticks` writes, and the lines so far.
    hashes: Option<(PathBuf, String)>,
}

impl Viewer {
    /// A viewer of `model` playing `clips` (each on a layer of its
    /// own, so clips that split one motion all play).
    fn new(
        model: Model,
        cubes: Option<u32>,
        clips: &[usize],
        measure: Option<usize>,
        step_hz: u32,
    ) -> Viewer {
        let mut camera =
            Camera3d::perspective(Vec3::new(1.0, 0.8, 2.0), Vec3::ZERO, 60f32.to_radians());
        camera.frame(&model.bounds());
        let mut animator = Animator::new(&model, step_hz);
        for (i, &clip) in clips.iter().enumerate() {
            let layer = if i == 0 {
                0
            } else {
                animator.add_layer(zoetrope::model::Blend::Override, None)
            };
            // Both exist: the clips were checked, the layer just made.
            let _ = animator.play(layer, Play::clip(clip), 0);
        }
        let mut joints: Vec<usize> = model.skins.iter().flat_map(|s| s.joints.clone()).collect();
        joints.sort_unstable();
        joints.dedup();
        Viewer {
            animator,
            joints,
            show_joints: false,
            model,
            meshes: ModelMeshes::default(),
            file: DisplayFile::new(),
            hud: Camera2d::new(640.0, 360.0),
            camera,
            turning: Vec::new(),
            cubes,
            last_cursor: Vec2::ZERO,
            times: FrameTimes::new(60),
            measure,
            hashes: None,
        }
    }
}

impl Viewer {
    /// Keys 1 to 9 cross-fade the base layer to that clip over a quarter
    /// of a second, the other layers fading out; `J` shows or hides the
    /// joints.
    fn switch_clip(&mut self, input: &Input) {
        use zoetrope::winit::keyboard::KeyCode;
        const DIGITS: [KeyCode; 9] = [
            KeyCode::Digit1,
            KeyCode::Digit2,
            KeyCode::Digit3,
            KeyCode::Digit4,
            KeyCode::Digit5,
            KeyCode::Digit6,
            KeyCode::Digit7,
            KeyCode::Digit8,
            KeyCode::Digit9,
        ];
        for (clip, key) in DIGITS.into_iter().enumerate() {
            if input.pressed(key) && clip < self.model.animations.len() {
                let _ = self.animator.play(0, Play::clip(clip), 15);
                for layer in 1..self.animator.layers() {
                    let _ = self.animator.stop(layer, 15);
                }
            }
        }
        if input.pressed(KeyCode::KeyJ) {
            self.show_joints = !self.show_joints;
            for &j in &self.joints {
                let _ = self
                    .file
                    .set_visibility(format!("joint{j}"), self.show_joints);
            }
        }
    }
}

impl Game for Viewer {
    fn init(&mut self, renderer: &mut Renderer) -> Result<(), RenderError> {
        self.meshes = renderer.add_model(&self.model)?;
        let fail = |e: zoetrope::SegmentError| RenderError::Model {
            path: self.model.path.clone(),
            reason: e.to_string(),
        };
        match self.cubes {
            Some(n) => {
                // A square grid, 1.6 units apart, seen from above and in
                // front so it fills the view.
                let side = (n as f32).sqrt().ceil().max(1.0) as u32;
                for i in 0..n {
                    let at = Vec3::new((i % side) as f32, 0.0, (i / side) as f32) * 1.6
                        - Vec3::new(side as f32 - 1.0, 0.0, side as f32 - 1.0) * 0.8;
                    let t = Affine3A::from_translation(at);
                    let names = self
                        .meshes
                        .instantiate(&self.model, &mut self.file, &format!("cube{i}"), t)
                        .map_err(fail)?;
                    self.turning.extend(names.into_iter().map(|n| (n, t)));
                }
                let reach = side as f32 * 1.6;
                self.camera = Camera3d::perspective(
                    Vec3::new(0.0, reach * 0.55, reach * 0.95),
                    Vec3::ZERO,
                    60f32.to_radians(),
                );
            }
            None => {
                self.meshes
                    .instantiate(&self.model, &mut self.file, "model", Affine3A::IDENTITY)
                    .map_err(fail)?;
                // A small bright cube at each joint, hidden until `J`.
                let b = self.model.bounds();
                let side = (b.max - b.min).max_element().max(1e-3) * 0.015;
                let marker =
                    Model::of_part("joint", MeshPart::cube(side), Color::rgb(250, 210, 60));
                let marker = renderer.add_model(&marker)?;
                for &j in &self.joints {
                    let name = format!("joint{j}");
                    self.file.put(
                        &name,
                        marker.parts[0].iter().map(|&mesh| Primitive::Mesh {
                            mesh,
                            transform: Affine3A::IDENTITY,
                            tint: Color::WHITE,
                        }),
                    );
                    let _ = self.file.set_visibility(&name, false);
                    let _ = self.file.set_casts_shadow(&name, false);
                }
            }
        }
        if self.model.lights.is_empty() {
            // The model brings no light: a sun over the viewer's shoulder.
            let sun = Quat::from_rotation_arc(Vec3::NEG_Z, Vec3::new(-0.4, -1.0, -0.6).normalize());
            self.file.put(
                "sun",
                [Primitive::Light(Light::new(LightKind::Directional, 3.0))],
            );
            let _ = self.file.set_transform("sun", Affine3A::from_quat(sun));
        }
        let label = match self.cubes {
            Some(n) => format!("{n} CUBES"),
            None => self
                .model
                .path
                .rsplit('/')
                .next()
                .unwrap_or("")
                .to_uppercase(),
        };
        let text = Primitive::text(label, Vec2::new(6.0, 6.0), 8.0, Color::WHITE);
        self.file
            .put_with("label", Attributes::screen_layer(), [text]);
        renderer.clear_color = Color::rgb(38, 44, 56);
        Ok(())
    }

    fn update(&mut self, tick: Tick, input: &Input) {
        let cursor = input.cursor();
        if input.down(zoetrope::winit::event::MouseButton::Left) {
            let d = cursor - self.last_cursor;
            self.camera.orbit(-d.x * 0.01, -d.y * 0.01);
        }
        self.last_cursor = cursor;
        let wheel = input.wheel().y;
        if wheel != 0.0 {
            self.camera.zoom(0.9f32.powf(wheel));
        }
        self.switch_clip(input);
        if self.cubes.is_none() {
            self.animator.tick(&self.model);
            let pose = self.animator.pose();
            let _ = pose.apply(&self.model, &mut self.file, "model", Affine3A::IDENTITY);
            if let Some((_, lines)) = &mut self.hashes {
                use std::fmt::Write as _;
                let _ = writeln!(
                    lines,
                    "{} {:016x}",
                    tick.index,
                    tick_hash(&self.model, pose)
                );
            }
            if self.show_joints {
                let world = pose.world(&self.model);
                for &j in &self.joints {
                    let at = Affine3A::from_translation(world[j].translation.into());
                    let _ = self.file.set_transform(format!("joint{j}"), at);
                }
            }
        }
        let angle = tick.index as f32 * 0.02;
        for (name, at) in &self.turning {
            let t = *at * Affine3A::from_rotation_y(angle);
            let _ = self.file.set_transform(name, t);
        }
    }

    fn prepare(&mut self, renderer: &mut Renderer) {
        renderer.camera_3d = Some(self.camera);
        let morphs = self.model.meshes.iter().any(|m| !m.weights.is_empty());
        if self.cubes.is_none() && (morphs || !self.model.skins.is_empty()) {
            // The joints have moved and the weights changed: the meshes
            // follow, morphed, then bent.
            let pose = self.animator.pose();
            if let Err(e) =
                renderer.pose_model(&self.model, &self.meshes, &self.file, "model", pose)
            {
                log::warn!("{e}");
            }
        }
        self.times.frame();
    }

    fn finished(&self) -> bool {
        self.measure.is_some_and(|n| self.times.len() >= n)
    }

    fn stopped(&mut self, _: &zoetrope::profile::Profiler) {
        if let Some((path, lines)) = &self.hashes
            && let Err(e) = std::fs::write(path, lines)
        {
            eprintln!("view_gltf: {}: {e}", path.display());
        }
        if let (Some(_), Some(s)) = (self.measure, self.times.summary()) {
            println!(
                "view_gltf: mean {:.2} ms p50 {:.2} ms p99 {:.2} ms ({} frames)",
                s.mean.as_secs_f64() * 1e3,
                s.p50.as_secs_f64() * 1e3,
                s.p99.as_secs_f64() * 1e3,
                s.frames
            );
        }
    }

    fn scene(&self) -> (&DisplayFile, &Camera2d) {
        (&self.file, &self.hud)
    }
}

fn main() -> std::process::ExitCode {
    env_logger::init();
    // Errors as one line (their Display), not as Rust prints them.
    match run() {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("view_gltf: {e}");
            std::process::ExitCode::FAILURE
        }
    }
}

fn run() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = Args::parse();
    let model = match (&args.file, args.cubes) {
        (_, Some(_)) => {
            let paint = Material {
                base_color: zoetrope::glam::Vec4::new(0.8, 0.35, 0.2, 1.0),
                metallic: 0.0,
                roughness: 0.5,
                ..Material::default()
            };
            Model::of_parts("cube", vec![MeshPart::cube(0.5)], paint)
        }
        (Some(path), None) => Model::load(path)?,
        (None, None) => return Err("give a .gltf or .glb file, or --cubes N".into()),
    };
    if let Some(path) = &args.check_limits {
        let limits = zoetrope::model::Limits::load(&model, path)?;
        return check_limits(&model, &limits);
    }
    let camera = match args.camera {
        Some(n) => Some(file_camera(&model, n)?),
        None => None,
    };
    if args.run.headless && args.run.frames.is_none() {
        args.run.frames = Some(match args.measure {
            Some(n) => n as u32 + 61,
            None => args.tick + 1,
        });
    }
    let config = AppConfig {
        title: "Zoetrope glTF viewer".into(),
        size: UVec2::new(1280, 720),
        // Frame times measure drawing, not waiting for the display.
        vsync: args.measure.is_none(),
        ..AppConfig::default()
    };
    let clips: Vec<usize> = match (args.still, args.animation, &args.clip) {
        (true, ..) => Vec::new(),
        (false, Some(n), _) if n >= model.animations.len() => {
            return Err(format!(
                "{}: no animation {n} (the file has {})",
                model.path,
                model.animations.len()
            )
            .into());
        }
        (false, Some(n), _) => vec![n],
        (false, None, Some(name)) => {
            let found = model.animations.iter().position(|a| &a.name == name);
            let Some(n) = found else {
                let names: Vec<&str> = model.animations.iter().map(|a| a.name.as_str()).collect();
                return Err(format!("{}: no clip {name:?} (it has {names:?})", model.path).into());
            };
            vec![n]
        }
        (false, None, None) => (0..model.animations.len()).collect(),
    };
    let step_hz = config.step_hz;
    let mut viewer = Viewer::new(model, args.cubes, &clips, args.measure, step_hz);
    if let Some(c) = camera {
        viewer.camera = c;
    }
    viewer.hashes = args.hash_ticks.map(|p| (p, String::new()));
    args.run.run(config, viewer)?;
    Ok(())
}

/// FNV-1a over the bits of every skin's joint matrices (each skinned
/// mesh's node's) and every morph weight of `pose`.
fn tick_hash(model: &Model, pose: &zoetrope::model::Pose) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let mut eat = |x: f32| {
        for b in x.to_bits().to_le_bytes() {
            h = (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3);
        }
    };
    let world = pose.world(model);
    for (node, n) in model.nodes.iter().enumerate() {
        let Some(skin) = n.skin.and_then(|s| model.skins.get(s)) else {
            continue;
        };
        let matrices = skin.joint_matrices(world[node], |j| world.get(j).copied());
        matrices
            .iter()
            .flat_map(|m| m.to_cols_array())
            .for_each(&mut eat);
    }
    pose.all_weights().iter().copied().for_each(&mut eat);
    h
}

/// Plays every clip of `model` at 60 ticks a second and prints, per clip
/// and joint, when it first holds the joint outside its limit (a
/// thousandth of a radian of slack); an error when any does.
fn check_limits(
    model: &Model,
    limits: &zoetrope::model::Limits,
) -> Result<(), Box<dyn std::error::Error>> {
    let mut broken = 0;
    for a in &model.animations {
        let ticks = (a.duration() * 60.0).ceil() as u32;
        let mut first: Vec<Option<f32>> = vec![None; model.nodes.len()];
        for k in 0..=ticks {
            let t = k as f32 / 60.0;
            let mut pose = zoetrope::model::Pose::rest(model);
            a.sample(t, &mut pose);
            for n in limits.broken(&pose, 1e-3) {
                first[n].get_or_insert(t);
            }
        }
        for (n, t) in first.iter().enumerate() {
            if let Some(t) = t {
                broken += 1;
                println!(
                    "{}: clip {:?} holds {:?} outside its limit from {t:.3} s",
                    model.path, a.name, model.nodes[n].name
                );
            }
        }
    }
    if broken > 0 {
        return Err(format!("{broken} of the clips' joints leave their limits").into());
    }
    println!(
        "{}: every clip keeps its joints inside their limits",
        model.path
    );
    Ok(())
}

/// The camera of the first node that holds the model's camera `n`, posed
/// by that node; an error naming the file when there is none.
fn file_camera(model: &Model, n: usize) -> Result<Camera3d, String> {
    let projection = model.cameras.get(n).copied();
    let node = model.nodes.iter().position(|node| node.camera == Some(n));
    match (projection, node) {
        (Some(p), Some(node)) => Ok(Camera3d::from_transform(&model.world_transforms()[node], p)),
        (Some(_), None) => Err(format!("{}: no node holds camera {n}", model.path)),
        (None, _) => Err(format!(
            "{}: no camera {n} (it has {})",
            model.path,
            model.cameras.len()
        )),
    }
}
