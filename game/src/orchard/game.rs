//! Orchard: a small 3D point-and-click game in an apple orchard. Reach
//! the apple down from the tree, give it to the farmer, who opens the
//! gate, and walk home through it.
//!
//! Where things are made: the layout and the models in `scene.rs`; each
//! person's clips, reach and look in `character.rs`; what clicks and
//! keys do in `verbs.rs`; what the stage's events mean in `story.rs`;
//! the speech and end screen in `hud.rs`.

use std::path::{Path, PathBuf};

use zoetrope::app::Game;
use zoetrope::audio::Audio;
use zoetrope::behaviour::{Actor, ActorId, Commands, Event, Floor, Item, Stage};
use zoetrope::glam::{UVec2, Vec2, Vec3};
use zoetrope::motion::Orbit;
use zoetrope::profile::{FrameTimes, Profiler};
use zoetrope::{Camera2d, Camera3d, Color, DisplayFile, Input, RenderError, Renderer, Tick};

use super::character::Character;
use super::scene::{self, Props};

/// The screen layer's size: the HUD is laid out in these units.
pub const SCREEN: Vec2 = Vec2::new(640.0, 360.0);
pub const HERO: ActorId = ActorId::new(0);
pub const FARMER: ActorId = ActorId::new(1);
/// Ticks the ending lasts (the sun goes down) before the end screen.
pub const ENDING_TICKS: u64 = 150;
/// Seconds a tick.
pub const DT: f32 = 1.0 / 60.0;

/// Where the story is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Story {
    Playing,
    GateOpen,
    Ending(u64),
    Ended,
}

/// The game.
pub struct Orchard {
    pub(super) dir: PathBuf,
    pub(super) file: DisplayFile,
    pub(super) hud: Camera2d,
    pub(super) orbit: Orbit,
    pub(super) stage: Stage,
    /// The stage as loaded, to start again from.
    pub(super) start: Stage,
    pub(super) hero: Character,
    pub(super) farmer: Character,
    pub(super) props: Option<Props>,
    /// The sound and what it was asked to play.
    pub audio: Audio,
    pub(super) tick: u64,
    pub(super) story: Story,
    pub(super) events: Vec<Event>,
    /// The replay's goals and expectations.
    pub(super) replay: Commands,
    pub(super) window: UVec2,
    /// Where the right button went down and whether it has dragged since
    /// (a drag orbits; a click looks).
    pub(super) right_drag: Option<(Vec2, bool)>,
    /// The last left click on the ground: its tick and point (a second
    /// one soon after, near it, runs).
    pub(super) last_click: Option<(u64, Vec2)>,
    /// What the cursor is over, named in the HUD.
    pub(super) hovered: Option<&'static str>,
    pub(super) overlay: bool,
    /// The story's milestones, for `expect` lines.
    pub(super) took_apple: bool,
    /// The hero has stood on the hill's ridge (said once in the log).
    pub(super) on_the_hill: bool,
    pub(super) gave_apple: bool,
    pub(super) farmer_to_gate: bool,
    /// A line saying what a key did, and the tick it goes.
    pub(super) toast: Option<(String, u64)>,
    /// What each actor was last seen saying, to log each line once.
    pub(super) said: Vec<Option<String>>,
    /// The sun's soft shadows (`--no-shadows` and L turn them off).
    pub shadows: bool,
    /// Frame times since the start, for the summary line.
    pub times: FrameTimes,
    /// Screenshots still to take (F12): (tick, path).
    pub(super) screenshots: Vec<(u64, PathBuf)>,
    /// Keep running this many ticks past the replay's last input at most.
    pub patience: u64,
    /// Keep drawing after the end and print the resident memory every
    /// 1,000 frames.
    pub soak: bool,
    frames: u64,
    adapter: String,
    last_profile: Option<(String, String)>,
    /// What happened, a line each, for the replay test and `ORCHARD_LOG`.
    pub log: Vec<String>,
}

/// Why Orchard could not start: the file and what is wrong.
pub fn err(e: impl std::fmt::Display) -> String {
    e.to_string()
}

impl Orchard {
    /// Loads Orchard's files from `dir` (`assets/orchard`): the floor
    /// and the people; the rest needs the renderer.
    pub fn load(dir: &Path, replay: Commands) -> Result<Orchard, String> {
        let floor = Floor::load(dir.join("orchard.floor")).map_err(err)?;
        let hero = scene::load_person(dir, "hero", 0)?;
        let farmer = scene::load_person(dir, "farmer", 90)?;
        let mut stage = Stage::new(floor);
        let person = |name: &str, at: Vec2, heading: f32| {
            let mut a = Actor::new(name, at).drawn_by(name);
            // Metres a tick: the walk and run clips' own speeds, so the
            // feet keep pace at the clips' rate.
            a.walk_speed = 1.4 * DT;
            a.run_speed = 4.0 * DT;
            a.radius = 0.35;
            a.heading = heading;
            a
        };
        let arm = zoetrope::behaviour::Arm::new(
            hero.model.clone(),
            ["upper_arm_r", "forearm_r", "hand_r"]
                .iter()
                .map(|n| hero.node(n))
                .collect::<Result<_, _>>()?,
            hero.limits.clone(),
        );
        stage.add_actor(
            person("hero", scene::HERO_START, 0.0)
                .with_arm(arm)
                .with_legs(hero.legs()?),
        );
        stage.add_actor(
            person("farmer", scene::FARMER_START, std::f32::consts::FRAC_PI_2)
                .with_legs(farmer.legs()?),
        );
        let apple = scene::apple_on_tree();
        stage.add_item(Item::new(
            "apple",
            Vec2::new(apple.x, apple.z),
            Vec2::new(apple.x, apple.z),
        ));
        let mut gate = Item::new("gate", scene::GATE, scene::BY_THE_GATE);
        gate.portable = false;
        stage.add_item(gate);
        let mut audio = Audio::new();
        let sounds = dir.join("../meadow");
        for file in ["step.wav", "pickup.wav", "gate.wav", "music.ogg"] {
            let name = file.split('.').next().unwrap_or(file);
            audio.load(name, sounds.join(file)).map_err(err)?;
        }
        audio.set_music_volume(0.3);
        let mut orbit = Orbit::new(std::f32::consts::PI, 0.5, 10.0);
        orbit.snap(Vec3::new(scene::HERO_START.x, 0.0, scene::HERO_START.y));
        let patience = replay.end() + 1800;
        Ok(Orchard {
            dir: dir.to_owned(),
            file: DisplayFile::new(),
            hud: Camera2d::new(SCREEN.x, SCREEN.y),
            orbit,
            start: stage.clone(),
            stage,
            hero,
            farmer,
            props: None,
            audio,
            tick: 0,
            story: Story::Playing,
            events: Vec::new(),
            replay,
            window: UVec2::new(1280, 720),
            right_drag: None,
            last_click: None,
            hovered: None,
            overlay: false,
            took_apple: false,
            on_the_hill: false,
            gave_apple: false,
            farmer_to_gate: false,
            toast: None,
            said: Vec::new(),
            shadows: true,
            times: FrameTimes::new(0),
            screenshots: Vec::new(),
            patience,
            soak: false,
            frames: 0,
            adapter: String::new(),
            last_profile: None,
            log: Vec::new(),
        })
    }

    /// The adapter's one-line name (after init).
    pub fn adapter(&self) -> &str {
        &self.adapter
    }

    /// The last Chrome trace and CSV the profiler gave, when profiling.
    pub fn profile(&self) -> Option<&(String, String)> {
        self.last_profile.as_ref()
    }

    /// The camera as the last tick left it.
    pub(super) fn camera(&self) -> Camera3d {
        self.orbit.camera(1.0)
    }

    /// Adds a line to the log (and prints it with `ORCHARD_LOG` set).
    pub(super) fn note(&mut self, line: String) {
        if std::env::var_os("ORCHARD_LOG").is_some() {
            println!("orchard: {line}");
        }
        self.log.push(line);
    }

    /// The people's clips, reach and look, then their joints' segments.
    fn animate(&mut self) {
        let hero = &self.stage.actors[HERO];
        let farmer = &self.stage.actors[FARMER];
        // The farmer looks at the hero when he is near, under the head's
        // limits (it turns only so far).
        let near = hero.pos.distance(farmer.pos) < 7.0;
        let look = near.then(|| self.hero.head(hero));
        let steps = [
            ("hero", self.hero.tick(&self.stage, HERO, self.tick, None)),
            (
                "farmer",
                self.farmer.tick(&self.stage, FARMER, self.tick, look),
            ),
        ];
        // Each footstep from the foot's owner, heard at the camera.
        for (who, marks) in steps {
            for mark in marks {
                if mark == "footstep" {
                    self.audio.play_at("step", who);
                }
            }
        }
        self.hero.apply(&mut self.file);
        self.farmer.apply(&mut self.file);
        if let Some(props) = &mut self.props {
            props.tick(&mut self.file);
        }
    }

    /// The camera follows the hero, coming in front of anything between
    /// them (the house, the tree's crown): what the cursor's ray from the
    /// eye hits first, if not the hero.
    fn follow(&mut self, input: &Input) {
        let feet = self.stage.actors[HERO].root().translation.into();
        let (file, meshes) = (&self.file, input.meshes());
        self.orbit.track(feet, DT, |focus, eye| {
            file.pick_ray(eye, focus - eye, meshes)
                .filter(|(name, _)| !name.starts_with("hero"))
                .map(|(_, t)| 1.0 - t)
        });
    }
}

impl Orchard {
    /// The ears at the camera, facing as it does; the people and the
    /// gate where their sounds come from.
    fn place_sounds(&mut self) {
        let camera = self.camera();
        let (_, turn, eye) = camera.view().inverse().to_scale_rotation_translation();
        self.audio.set_listener(eye, turn);
        for (name, actor) in [("hero", HERO), ("farmer", FARMER)] {
            let feet = self.stage.actors[actor].pos;
            self.audio.set_emitter(name, Vec3::new(feet.x, 0.1, feet.y));
        }
        let gate = scene::GATE + Vec2::new(0.0, 1.0);
        self.audio
            .set_emitter("gate", Vec3::new(gate.x, 1.0, gate.y));
    }
}

impl Game for Orchard {
    fn init(&mut self, renderer: &mut Renderer) -> Result<(), RenderError> {
        self.adapter = renderer.adapter().to_owned();
        renderer.clear_color = Color::rgb(140, 190, 235);
        // A bright sky's fill: the sides the sun misses are shaded, not
        // black.
        renderer.lighting.ambient = Vec3::new(0.32, 0.36, 0.42);
        // The orchard is small and seen whole: one cascade covers it. As
        // the sun sets, four cascades cost lavapipe 100 ms a frame (the
        // end screen's, 20 ms with one; benches/README.md).
        renderer.shadows_3d.cascades = 1;
        let props = scene::build(
            &self.dir,
            renderer,
            &mut self.file,
            &self.stage.floor,
            &mut [&mut self.hero, &mut self.farmer],
        )?;
        self.props = Some(props);
        scene::hang_apple(&mut self.file);
        self.stage.sync_ground(&mut self.file);
        self.animate();
        self.audio.play_music("music");
        Ok(())
    }

    fn update(&mut self, tick: Tick, input: &Input) {
        self.update_profiled(tick, input, &mut Profiler::default());
    }

    fn update_profiled(&mut self, tick: Tick, input: &Input, p: &mut Profiler) {
        self.file.begin_tick();
        self.tick = tick.index;
        self.input(input);
        self.replay.issue(self.tick, &mut self.stage);
        p.begin("behaviour");
        self.stage.tick(&mut self.events);
        self.story_events();
        self.check_homeward();
        self.check_hill();
        self.note_speech();
        self.stage.sync_ground(&mut self.file);
        p.end();
        p.begin("animation");
        self.animate();
        self.lower_sun();
        p.end();
        self.follow(input);
        self.place_sounds();
        if let Story::Ending(start) = self.story
            && self.tick >= start + ENDING_TICKS
        {
            self.story = Story::Ended;
            self.note(format!("{} the end", self.tick));
        }
    }

    fn prepare(&mut self, renderer: &mut Renderer) {
        self.prepare_profiled(renderer, &mut Profiler::default());
    }

    fn prepare_profiled(&mut self, renderer: &mut Renderer, p: &mut Profiler) {
        self.times.frame();
        // Maps and contact shadows are separate switches; shadows off
        // (L, `--no-shadows`) means both. Contact shadows ground the feet:
        // a renderer on a CPU adapter starts with them off, but Orchard
        // can afford them there (benches/README.md, "Orchard").
        renderer.shadows_3d.enabled = self.shadows;
        renderer.shadows_3d.contact = self.shadows;
        // No 2D lights here: the 3D pass lights and shadows the world.
        renderer.shadows.enabled = false;
        p.begin("skinning");
        self.hero.draw(renderer, &self.file);
        self.farmer.draw(renderer, &self.file);
        p.end();
        p.begin("hud");
        self.draw_hud(renderer.alpha);
        p.end();
    }

    fn scene(&self) -> (&DisplayFile, &Camera2d) {
        (&self.file, &self.hud)
    }

    fn camera_3d(&self, alpha: f32) -> Option<Camera3d> {
        Some(self.orbit.camera(alpha))
    }

    /// A replay ends at the end screen once its input is spent, or when
    /// it has waited its patience out; a player ends the game with Esc.
    fn finished(&self) -> bool {
        let replaying = !self.replay.input.is_empty() || !self.replay.list.is_empty();
        let ended = self.story == Story::Ended && self.tick > self.replay.end();
        !self.soak && replaying && (ended || self.tick > self.patience)
    }

    fn wants_capture(&self) -> bool {
        self.screenshots.iter().any(|(t, _)| *t <= self.tick)
    }

    fn captured(&mut self, image: image::RgbaImage) {
        for saved in zoetrope::app::save_due_screenshots(&mut self.screenshots, self.tick, &image) {
            match saved {
                Ok(path) => println!("orchard: saved {}", path.display()),
                Err(e) => eprintln!("orchard: {e}"),
            }
        }
    }

    fn frame_done(&mut self, profiler: &Profiler) {
        self.frames += 1;
        if self.soak && self.frames.is_multiple_of(1000) {
            match zoetrope::profile::resident_kib() {
                Some(kib) => println!("orchard: frame {} rss {kib} KiB", self.frames),
                None => println!("orchard: frame {} rss unknown", self.frames),
            }
        }
        let _ = profiler.show_overlay(
            &mut self.file,
            "overlay",
            Vec2::new(420.0, 24.0),
            Vec2::new(210.0, 60.0),
            self.overlay,
        );
    }

    fn stopped(&mut self, profiler: &Profiler) {
        if profiler.enabled() {
            self.last_profile = Some((profiler.chrome_trace(), profiler.csv()));
        }
    }
}
