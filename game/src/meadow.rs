//! Meadow: a small point-and-click adventure in the seed's scene — hills,
//! sun, tree and a bird, each a segment. Pick up the apple, give it to the
//! farmer, who hands over his key; use the key on the gate, and walk home.

mod hud;
mod scene;
mod story;
mod timeline;
mod verbs;

use std::path::{Path, PathBuf};
use std::sync::Arc;

pub use verbs::SCREENSHOTS;

use zoetrope::Input;
use zoetrope::anim::{
    AnimSet, ClipPlayer, CostumePlayer, Ease, IndexedImage, PaletteAnimator, Path as Spline,
    ScriptEvent, ScriptPlayer, Track,
};
use zoetrope::app::Game;
use zoetrope::audio::Audio;
use zoetrope::behaviour::{Actor, ActorId, Commands, Event, Floor, Item, Stage};
use zoetrope::editor::TimelineEditor;
use zoetrope::glam::{Affine3A, UVec2, Vec2, Vec3};
use zoetrope::profile::{FrameTimes, Profiler};
use zoetrope::{Camera2d, Color, DisplayFile, ImageId, PaletteId, RenderError, Renderer, Tick};

/// The virtual screen.
pub const SCREEN: Vec2 = Vec2::new(640.0, 360.0);
const HERO: ActorId = ActorId::new(0);
const FARMER: ActorId = ActorId::new(1);
/// Ticks the closing animation lasts.
const ENDING_TICKS: u64 = 150;
/// The shadow pass's field and light map, a fraction of the viewport.
const SHADOW_RESOLUTION: f32 = 0.125;

/// Why Meadow could not start: the file and what is wrong, in one line.
#[derive(Debug)]
pub struct MeadowError(pub String);

impl std::fmt::Display for MeadowError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for MeadowError {}

fn err(e: impl std::fmt::Display) -> MeadowError {
    MeadowError(e.to_string())
}

/// Where the story is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Story {
    Playing,
    GateOpen,
    Ending(u64),
    Ended,
}

/// Images and palettes, registered at init.
#[derive(Default)]
struct Art {
    hero: ImageId,
    farmer: ImageId,
    bird: ImageId,
    apple: ImageId,
    key: ImageId,
    sky: ImageId,
    river: ImageId,
    sky_palette: PaletteId,
    river_palette: PaletteId,
}

/// The game.
pub struct Meadow {
    dir: PathBuf,
    file: DisplayFile,
    camera: Camera2d,
    /// The camera as the tick found it, and as the frame draws it: the
    /// script moves the camera once a tick; frames between ticks show it
    /// on its way, as they show the interpolated segments.
    camera_was: Camera2d,
    drawn_camera: Camera2d,
    stage: Stage,
    sets: [AnimSet; 3],
    sky: PaletteAnimator,
    river: PaletteAnimator,
    script: ScriptPlayer,
    /// The intro script's timeline, opened with F4 to scrub and retime it.
    timeline: TimelineEditor,
    bird_path: Spline,
    bird_clip: Option<ClipPlayer>,
    flap: Arc<zoetrope::anim::Clip>,
    hills: Track<Vec2>,
    art: Art,
    /// The sound and what it was asked to play.
    pub audio: Audio,
    tick: u64,
    /// Where each actor was when the tick began, to place speech between
    /// ticks as the renderer places their interpolated sprites.
    was_at: Vec<Vec2>,
    story: Story,
    events: Vec<Event>,
    /// The replay's goals and expectations (its input reaches the game
    /// through the app).
    replay: Commands,
    /// The world point under the cursor at the last tick.
    cursor: Vec2,
    /// The window's size at the last tick (to place speech in the HUD).
    window: UVec2,
    /// The stage as loaded, to start again from.
    start: Stage,
    /// A line saying what a key did, and the tick it goes.
    toast: Option<(String, u64)>,
    /// What each actor was last seen saying, to log each line once.
    said: Vec<Option<String>>,
    /// Whether vsync is on, as far as F10 presses tell.
    vsync: bool,
    hovered: Option<String>,
    overlay: bool,
    /// The sun's soft shadows (`--no-shadows` and L turn them off).
    pub shadows: bool,
    /// Frame times since the start, for the summary line.
    pub times: FrameTimes,
    /// Screenshots still to take: (tick, path).
    pub screenshots: Vec<(u64, PathBuf)>,
    /// Keep running this many ticks past the replay's last input at most.
    pub patience: u64,
    /// Keep drawing after the story ends (until the frame count runs out)
    /// and print the resident memory every 1,000 frames: a soak test.
    pub soak: bool,
    frames: u64,
    adapter: String,
    last_profile: Option<(String, String)>,
    /// Text log of what happened, for the replay test and `--verbose`.
    pub log: Vec<String>,
}

impl Meadow {
    /// Loads Meadow's files from `dir` (`assets/meadow`): everything but
    /// the images, which need the renderer.
    pub fn load(dir: &Path, replay: Commands) -> Result<Meadow, MeadowError> {
        let anim = |name: &str| AnimSet::load(dir.join(name)).map_err(err);
        let hero_set = anim("hero.anim")?;
        let farmer_set = anim("farmer.anim")?;
        let bird_set = anim("bird.anim")?;
        let sky_cycles = anim("sky.anim")?.cycles;
        let river_cycles = anim("river.anim")?.cycles;
        let floor = Floor::load(dir.join("meadow.floor")).map_err(err)?;
        let mut timeline =
            TimelineEditor::load(dir.join("intro.script"), Vec2::ZERO, SCREEN.x - 16.0)
                .map_err(err)?;
        // Along the bottom of the screen, 8 pixels in.
        timeline.set_origin(Vec2::new(8.0, SCREEN.y - 8.0 - timeline.view().size.y));
        let script = timeline.script().clone();
        let costume = |set: &AnimSet, name: &str, file: &str| {
            set.costume(name).cloned().ok_or_else(|| {
                MeadowError(format!(
                    "{}: no costume named {name}",
                    dir.join(file).display()
                ))
            })
        };
        let mut stage = Stage::new(floor);
        let mut hero = Actor::new("hero", Vec2::new(60.0, 290.0));
        let mut hero_look = CostumePlayer::new(costume(&hero_set, "hero", "hero.anim")?);
        hero_look.play("idle", zoetrope::anim::Direction::East);
        hero.costume = Some(hero_look);
        stage.add_actor(hero);
        let mut farmer = Actor::new("farmer", Vec2::new(430.0, 262.0));
        let mut farmer_look = CostumePlayer::new(costume(&farmer_set, "farmer", "farmer.anim")?);
        farmer_look.play("idle", zoetrope::anim::Direction::South);
        farmer.costume = Some(farmer_look);
        farmer.inventory.push("key".into());
        stage.add_actor(farmer);
        let mut apple = Item::new("apple", Vec2::new(164.0, 246.0), Vec2::new(150.0, 256.0));
        apple.segment = Some("apple".into());
        stage.items.push(apple);
        let mut gate = Item::new("gate", Vec2::new(560.0, 276.0), Vec2::new(530.0, 280.0));
        gate.portable = false; // its segment is the story's to hide, not the stage's
        stage.items.push(gate);

        let flap = bird_set.clip("flap").cloned().ok_or_else(|| {
            MeadowError(format!(
                "{}: no clip named flap",
                dir.join("bird.anim").display()
            ))
        })?;
        let bird_path = Spline::catmull_rom(
            &[
                Vec2::new(-30.0, 80.0),
                Vec2::new(200.0, 50.0),
                Vec2::new(420.0, 110.0),
                Vec2::new(680.0, 60.0),
                Vec2::new(400.0, 30.0),
                Vec2::new(120.0, 120.0),
            ],
            true,
        )
        .ok_or_else(|| MeadowError("the bird's path needs points".into()))?;
        let mut sky = PaletteAnimator::new(Default::default(), 60);
        sky.cycles = sky_cycles;
        let mut river = PaletteAnimator::new(Default::default(), 60);
        river.cycles = river_cycles;
        let mut camera = Camera2d::new(SCREEN.x, SCREEN.y);
        camera.integer_scale = false;
        // Silent, with one warning, where there is no sound device.
        let mut audio = Audio::new();
        for file in [
            "step.wav",
            "pickup.wav",
            "gate.wav",
            "chirp.wav",
            "music.ogg",
        ] {
            let name = file.split('.').next().unwrap_or(file);
            audio.load(name, dir.join(file)).map_err(err)?;
        }
        audio.on("footstep", "step");
        audio.set_music_volume(0.4);
        let patience = replay.end() + 1800;
        let start = stage.clone();
        Ok(Meadow {
            dir: dir.to_owned(),
            file: DisplayFile::new(),
            camera_was: camera,
            drawn_camera: camera,
            camera,
            stage,
            sets: [hero_set, farmer_set, bird_set],
            sky,
            river,
            script: ScriptPlayer::new(script),
            timeline,
            bird_path,
            bird_clip: None,
            flap,
            hills: Track::new()
                .key(0, Vec2::ZERO, Ease::SineInOut)
                .key(900, Vec2::new(-12.0, 0.0), Ease::SineInOut)
                .key(1800, Vec2::ZERO, Ease::Linear),
            art: Art::default(),
            audio,
            tick: 0,
            was_at: Vec::new(),
            story: Story::Playing,
            events: Vec::new(),
            replay,
            cursor: Vec2::ZERO,
            window: SCREEN.as_uvec2(),
            start,
            toast: None,
            said: Vec::new(),
            vsync: true,
            hovered: None,
            overlay: false,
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
}

impl Game for Meadow {
    fn init(&mut self, renderer: &mut Renderer) -> Result<(), RenderError> {
        self.adapter = renderer.adapter().to_owned();
        let sheet = |set: &AnimSet, fallback: &str| {
            set.sheet.as_ref().map_or_else(
                || (self.dir.join(fallback), UVec2::new(16, 24)),
                |s| (s.path.clone(), s.cel_size),
            )
        };
        let (hero, hero_cel) = sheet(&self.sets[0], "hero.png");
        self.art.hero = renderer.load_image(hero, Some(hero_cel))?;
        let (farmer, farmer_cel) = sheet(&self.sets[1], "farmer.png");
        self.art.farmer = renderer.load_image(farmer, Some(farmer_cel))?;
        let (bird, bird_cel) = sheet(&self.sets[2], "bird.png");
        self.art.bird = renderer.load_image(bird, Some(bird_cel))?;
        self.art.apple = renderer.load_image(self.dir.join("apple.png"), None)?;
        self.art.key = renderer.load_image(self.dir.join("key.png"), None)?;
        for (name, which) in [("sky.png", 0), ("river.png", 1)] {
            let path = self.dir.join(name);
            let img = IndexedImage::load(&path).map_err(|e| RenderError::ImageFile {
                path: path.display().to_string(),
                source: image::ImageError::IoError(std::io::Error::other(e.to_string())),
            })?;
            let palette = renderer.add_palette(&img.palette.0)?;
            let id = renderer.add_indexed(&img.indices, img.size, img.size, palette)?;
            if which == 0 {
                (self.art.sky, self.art.sky_palette, self.sky.base) = (id, palette, img.palette);
            } else {
                (self.art.river, self.art.river_palette, self.river.base) =
                    (id, palette, img.palette);
            }
        }
        renderer.clear_color = Color::rgb(20, 24, 40);
        // The sun is large and its shadows soft: a light texel per 8x8
        // pixels draws them nearly as a quarter's 4x4 does, at a quarter
        // of the texels (frame with shadows ~1.8x the frame without,
        // against ~3x; benches/README.md).
        renderer.shadows.resolution = SHADOW_RESOLUTION;
        if let Err(e) = self.build_scene() {
            eprintln!("meadow: {e}");
        }
        self.audio.play_music("music");
        Ok(())
    }

    fn update(&mut self, tick: Tick, input: &Input) {
        self.update_profiled(tick, input, &mut Profiler::default());
    }

    fn update_profiled(&mut self, tick: Tick, input: &Input, p: &mut Profiler) {
        self.file.begin_tick();
        self.camera_was = self.camera;
        self.was_at = self.stage.actors.iter().map(|a| a.pos).collect();
        self.tick = tick.index;
        self.input(input);
        self.replay.issue(self.tick, &mut self.stage);
        p.begin("animation");
        self.follow_timeline(input);
        for e in self
            .script
            .apply(self.script_frame(), &mut self.file, &mut self.camera)
        {
            if self.timeline.is_open() && !self.timeline.is_playing() {
                // Scrubbing and stepping show frames; they play no sounds.
                continue;
            }
            match e {
                ScriptEvent::Sound { name } => {
                    self.audio.play(&name);
                }
                ScriptEvent::Play { object, .. } if object == "bird" => {
                    self.bird_clip = Some(ClipPlayer::new(self.flap.clone()))
                }
                ScriptEvent::Play { .. } => {}
            }
        }
        self.lower_sun();
        if let Some(c) = &mut self.bird_clip {
            c.advance();
        }
        if let Some(d) = self.hills.sample((self.tick % 1800) as f64) {
            let _ = self.file.set_transform(
                "hills",
                Affine3A::from_translation(Vec3::new(d.x, d.y, 0.0)),
            );
        }
        p.end();
        p.begin("behaviour");
        self.stage.tick(&mut self.events);
        self.story_events();
        self.note_speech();
        self.stage.sync(&mut self.file);
        self.draw_actors();
        p.end();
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
        renderer.shadows.enabled = self.shadows;
        p.begin("palettes");
        renderer.set_palette(self.art.sky_palette, &self.sky.palette(self.tick).0);
        renderer.set_palette(self.art.river_palette, &self.river.palette(self.tick).0);
        p.end();
        let alpha = renderer.alpha;
        self.drawn_camera = self.camera_was.lerp(&self.camera, alpha);
        p.scope("display list", |_| {
            self.draw_bird(alpha);
            self.draw_ending();
            self.draw_hud(alpha);
        });
        p.begin("pick");
        let hovered = self
            .file
            .pick(self.cursor)
            .filter(|n| matches!(*n, "apple" | "farmer" | "gate" | "tree"))
            .map(str::to_owned);
        if hovered != self.hovered {
            if let Some(old) = &self.hovered {
                let _ = self.file.set_highlighting(old, false);
            }
            if let Some(new) = &hovered {
                let _ = self.file.set_highlighting(new, true);
            }
            self.hovered = hovered;
        }
        p.end();
    }

    fn scene(&self) -> (&DisplayFile, &Camera2d) {
        (&self.file, &self.drawn_camera)
    }

    /// A player ends the game from the end screen (Esc or closing the
    /// window); a replay ends at the end screen once its input is spent,
    /// or when it has waited its patience out.
    fn finished(&self) -> bool {
        let replaying = !self.replay.input.is_empty() || !self.replay.list.is_empty();
        let ended = self.story == Story::Ended && self.tick > self.replay.end();
        let out_of_patience = self.tick > self.patience;
        !self.soak && replaying && (ended || out_of_patience)
    }

    fn wants_capture(&self) -> bool {
        self.screenshots.iter().any(|(t, _)| *t <= self.tick)
    }

    fn captured(&mut self, image: image::RgbaImage) {
        let tick = self.tick;
        for saved in zoetrope::app::save_due_screenshots(&mut self.screenshots, tick, &image) {
            match saved {
                // F12's toast said where; the log and stdout say it too.
                Ok(path) if path.parent() == Some(Path::new(SCREENSHOTS)) => {
                    println!("meadow: saved {}", path.display())
                }
                Ok(path) => {
                    if std::env::var_os("MEADOW_LOG").is_some() {
                        println!("meadow: {tick} saved {}", path.display());
                    }
                }
                Err(e) => eprintln!("meadow: {e}"),
            }
        }
    }

    fn frame_done(&mut self, profiler: &Profiler) {
        self.frames += 1;
        if self.soak && self.frames.is_multiple_of(1000) {
            match zoetrope::profile::resident_kib() {
                Some(kib) => println!("meadow: frame {} rss {kib} KiB", self.frames),
                None => println!("meadow: frame {} rss unknown", self.frames),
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
