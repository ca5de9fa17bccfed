//! Meadow: a small point-and-click adventure in the seed's scene — hills,
//! sun, tree and a bird, each a segment. Pick up the apple, give it to the
//! farmer, who hands over his key; use the key on the gate, and walk home.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use zoetrope::anim::{
    AnimSet, ClipPlayer, CostumePlayer, Ease, IndexedImage, PaletteAnimator, Path as Spline,
    Script, ScriptEvent, ScriptPlayer, Track,
};
use zoetrope::app::Game;
use zoetrope::audio::Audio;
use zoetrope::behaviour::{Actor, Commands, Event, Floor, Goal, Item, Stage, Status};
use zoetrope::glam::{Affine3A, UVec2, Vec2, Vec3};
use zoetrope::input::{Input, KeyCode, MouseButton};
use zoetrope::profile::{FrameTimes, Profiler};
use zoetrope::{
    Camera2d, Color, DisplayFile, ImageId, PaletteId, Primitive, RenderError, Renderer, Sprite,
    Text, Tick,
};

/// The virtual screen.
pub const SCREEN: Vec2 = Vec2::new(640.0, 360.0);
const HERO: usize = 0;
const FARMER: usize = 1;
/// Ticks the closing animation lasts.
const ENDING_TICKS: u64 = 150;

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
    stage: Stage,
    sets: [AnimSet; 3],
    sky: PaletteAnimator,
    river: PaletteAnimator,
    script: ScriptPlayer,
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
    hovered: Option<String>,
    overlay: bool,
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
        let script = Script::load(dir.join("intro.script")).map_err(err)?;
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
        Ok(Meadow {
            dir: dir.to_owned(),
            file: DisplayFile::new(),
            camera,
            stage,
            sets: [hero_set, farmer_set, bird_set],
            sky,
            river,
            script: ScriptPlayer::new(script),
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
            hovered: None,
            overlay: false,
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

    /// Whether the replay's `expect` lines hold (`expect ended`,
    /// `expect carrying nothing`, `expect carrying apple key`); the
    /// failures, if not.
    pub fn check_expectations(&self) -> Result<(), Vec<String>> {
        let hero = &self.stage.actors[HERO];
        let failures: Vec<String> = self
            .replay
            .expect
            .iter()
            .filter_map(|e| {
                let words: Vec<&str> = e.words.iter().map(String::as_str).collect();
                let failure = match words.as_slice() {
                    ["ended"] if self.story != Story::Ended => {
                        format!("the game did not end (it is at {:?})", self.story)
                    }
                    ["ended"] => return None,
                    ["carrying", items @ ..] if !items.is_empty() => {
                        let want: Vec<&str> = match items {
                            ["nothing"] => Vec::new(),
                            _ => items.to_vec(),
                        };
                        if hero.inventory == want {
                            return None;
                        }
                        format!("the hero carries {:?}, not {:?}", hero.inventory, want)
                    }
                    _ => format!(
                        "cannot check `expect {}`; Meadow knows `expect ended` and \
                         `expect carrying ITEM... | nothing`",
                        e.words.join(" ")
                    ),
                };
                Some(format!("line {}: {failure}", e.line))
            })
            .collect();
        if failures.is_empty() {
            Ok(())
        } else {
            Err(failures)
        }
    }

    fn build_scene(&mut self) -> Result<(), MeadowError> {
        let f = &mut self.file;
        let seg = |f: &mut DisplayFile,
                   name: &str,
                   prio: i32,
                   prims: Vec<Primitive>|
         -> Result<(), MeadowError> {
            f.replace_with(name, prims).map_err(err)?;
            f.set_priority(name, prio).map_err(err)
        };
        let a = &self.art;
        seg(
            f,
            "sky",
            0,
            vec![Primitive::Sprite(Sprite::new(
                a.sky,
                Vec2::ZERO,
                Vec2::new(640.0, 240.0),
            ))],
        )?;
        let sun: Vec<Vec2> = (0..20)
            .map(|i| {
                Vec2::new(520.0, 150.0)
                    + 26.0 * Vec2::from_angle(i as f32 / 20.0 * std::f32::consts::TAU)
            })
            .collect();
        seg(
            f,
            "sun",
            1,
            vec![Primitive::polygon(sun, Color::rgb(250, 214, 80))],
        )?;
        seg(
            f,
            "hills",
            2,
            vec![Primitive::polygon(
                vec![
                    Vec2::new(-20.0, 230.0),
                    Vec2::new(90.0, 150.0),
                    Vec2::new(230.0, 205.0),
                    Vec2::new(380.0, 135.0),
                    Vec2::new(520.0, 190.0),
                    Vec2::new(660.0, 160.0),
                    Vec2::new(660.0, 240.0),
                    Vec2::new(-20.0, 240.0),
                ],
                Color::rgb(80, 140, 70),
            )],
        )?;
        seg(
            f,
            "meadow",
            3,
            vec![Primitive::rect(
                Vec2::new(0.0, 220.0),
                Vec2::new(640.0, 140.0),
                Color::rgb(110, 180, 80),
            )],
        )?;
        seg(
            f,
            "river",
            4,
            vec![Primitive::Sprite(Sprite::new(
                a.river,
                Vec2::new(0.0, 320.0),
                Vec2::new(640.0, 40.0),
            ))],
        )?;
        seg(
            f,
            "tree",
            5,
            vec![
                Primitive::rect(
                    Vec2::new(146.0, 180.0),
                    Vec2::new(12.0, 60.0),
                    Color::rgb(110, 70, 30),
                ),
                Primitive::polygon(
                    vec![
                        Vec2::new(112.0, 190.0),
                        Vec2::new(192.0, 190.0),
                        Vec2::new(152.0, 110.0),
                    ],
                    Color::rgb(40, 120, 50),
                ),
            ],
        )?;
        let post = |x: f32| {
            Primitive::rect(
                Vec2::new(x, 236.0),
                Vec2::new(5.0, 76.0),
                Color::rgb(120, 90, 60),
            )
        };
        seg(
            f,
            "fence",
            5,
            vec![
                post(540.0),
                post(578.0),
                Primitive::rect(
                    Vec2::new(540.0, 236.0),
                    Vec2::new(43.0, 4.0),
                    Color::rgb(120, 90, 60),
                ),
            ],
        )?;
        let plank = |y: f32| {
            Primitive::rect(
                Vec2::new(545.0, y),
                Vec2::new(33.0, 5.0),
                Color::rgb(160, 120, 70),
            )
        };
        seg(
            f,
            "gate",
            6,
            vec![plank(252.0), plank(268.0), plank(284.0), plank(300.0)],
        )?;
        seg(
            f,
            "apple",
            7,
            // About the item's place: the stage puts it where it lies.
            vec![Primitive::Sprite(Sprite::new(
                a.apple,
                Vec2::splat(-4.0),
                Vec2::splat(8.0),
            ))],
        )?;
        // Rebuilt every tick (actors) or frame (the rest); empty until then.
        for name in ["hero", "farmer", "bird", "inventory", "speech", "ending"] {
            f.replace_with(name, []).map_err(err)?;
        }
        // Moved once a tick, drawn smoothly between ticks.
        for name in ["hero", "farmer", "hills"] {
            f.set_interpolated(name, true).map_err(err)?;
        }
        for (name, p) in [
            ("inventory", 1000),
            ("speech", 1001),
            ("ending", 1002),
            ("bird", 2),
        ] {
            f.set_priority(name, p).map_err(err)?;
        }
        f.set_detectability("sky", false).map_err(err)?;
        f.set_detectability("meadow", false).map_err(err)?;
        f.set_detectability("river", false).map_err(err)?;
        f.set_detectability("hills", false).map_err(err)?;
        f.set_detectability("hero", false).map_err(err)?;
        Ok(())
    }

    /// The tick's input: keys, and clicks (left) and looks (right) at
    /// the world point under the cursor.
    fn input(&mut self, input: &Input) {
        self.cursor = input.cursor_world(&self.camera);
        for key in [KeyCode::F3, KeyCode::F12, KeyCode::KeyM] {
            if input.pressed(key) {
                self.key(key);
            }
        }
        if input.pressed(MouseButton::Left) {
            self.click(self.cursor, false);
        }
        if input.pressed(MouseButton::Right) {
            self.click(self.cursor, true);
        }
    }

    /// Turns a click or a look at a world point into a goal.
    fn click(&mut self, point: Vec2, look: bool) {
        if self.story != Story::Playing && self.story != Story::GateOpen {
            return;
        }
        let target = self.file.pick(point).map(str::to_owned);
        self.note(format!(
            "{} {} at {point} on {target:?}",
            self.tick,
            if look { "look" } else { "click" }
        ));
        let hero = &mut self.stage.actors[HERO];
        if look {
            // Looking is a line of speech; it does not stop a walk.
            let text = match target.as_deref() {
                Some("apple") => "A ripe apple.",
                Some("farmer") => "The farmer. He looks hungry.",
                Some("gate" | "fence") if self.story == Story::Playing => "The gate home. Locked.",
                Some("gate" | "fence") => "The gate home, open.",
                Some("tree") => "An apple tree.",
                Some("sun") => "It is a fine day.",
                _ => "Grass, as far as the eye can see.",
            };
            hero.speech = Some((text.to_owned(), 120));
            return;
        }
        let has = |item: &str| hero.inventory.iter().any(|i| i == item);
        let (has_apple, has_key) = (has("apple"), has("key"));
        let say = |text: &str| Goal::Say {
            text: text.into(),
            ticks: 120,
        };
        let goal = match target.as_deref() {
            Some("apple") => Goal::PickUp("apple".into()),
            Some("farmer") if has_apple => Goal::Give {
                item: "apple".into(),
                to: "farmer".into(),
            },
            Some("farmer") => {
                // The farmer answers, unless he is busy (bringing the key).
                let farmer = &self.stage.actors[FARMER];
                if !farmer.busy() {
                    let fed = farmer.inventory.iter().any(|i| i == "apple");
                    let line = if fed {
                        "\"Safe home! The key opens the gate.\""
                    } else {
                        "\"I'd trade my gate key for an apple.\""
                    };
                    self.stage.command(FARMER, say(line));
                    self.note(format!("{} farmer: {line}", self.tick));
                }
                Goal::WalkTo(Vec2::new(400.0, 270.0))
            }
            Some("gate" | "fence") if self.story == Story::Playing && has_key => Goal::Use {
                item: "key".into(),
                target: "gate".into(),
            },
            Some("gate" | "fence") if self.story == Story::Playing => say("The gate is locked."),
            _ => Goal::WalkTo(point),
        };
        self.stage.command(HERO, goal);
    }

    fn key(&mut self, key: KeyCode) {
        match key {
            KeyCode::F3 => self.overlay = !self.overlay,
            KeyCode::F12 => {
                let path = PathBuf::from(format!("meadow-{}.png", self.tick));
                self.note(format!("{} screenshot {}", self.tick, path.display()));
                self.screenshots.push((self.tick, path));
            }
            KeyCode::KeyM => {
                self.audio.toggle_mute();
            }
            _ => {}
        }
    }

    /// Reacts to what the stage reported this tick.
    fn note(&mut self, line: String) {
        if std::env::var_os("MEADOW_LOG").is_some() {
            println!("meadow: {line}");
        }
        self.log.push(line);
    }

    fn story_events(&mut self) {
        for e in std::mem::take(&mut self.events) {
            match &e {
                Event::Cel { actor: HERO, event } => {
                    self.audio.react(&event.event);
                }
                Event::PickedUp { item, .. } => {
                    self.audio.play("pickup");
                    self.note(format!("{} picked up {item}", self.tick));
                }
                Event::Gave {
                    item, to: FARMER, ..
                } if item == "apple" => {
                    self.note(format!("{} gave the apple", self.tick));
                    // The farmer thanks the hero, then walks up with his key.
                    self.stage.command(
                        FARMER,
                        Goal::Sequence(vec![
                            Goal::Say {
                                text: "\"Thank you! Take my key to the gate.\"".into(),
                                ticks: 90,
                            },
                            Goal::Give {
                                item: "key".into(),
                                to: "hero".into(),
                            },
                        ]),
                    );
                }
                Event::Gave { item, to: HERO, .. } => {
                    self.note(format!("{} got the {item}", self.tick));
                }
                Event::Used {
                    actor: HERO,
                    item,
                    target,
                } if item == "key" && target == "gate" => {
                    self.note(format!("{} unlocked the gate", self.tick));
                    // The key stays in the lock.
                    self.stage.actors[HERO].inventory.retain(|i| i != "key");
                    if let Some(gate) = self.stage.floor.find("gate") {
                        self.stage.floor.set_locked(gate, false);
                    }
                    let _ = self.file.set_visibility("gate", false);
                    self.audio.play("gate");
                    self.story = Story::GateOpen;
                }
                Event::Done {
                    actor: HERO,
                    status: Status::Failed(why),
                } => self.note(format!("{} failed: {why}", self.tick)),
                Event::Arrived { actor: HERO, at }
                    if self.story == Story::GateOpen && at.x > 585.0 =>
                {
                    self.note(format!("{} home", self.tick));
                    self.story = Story::Ending(self.tick);
                }
                Event::Arrived { actor: HERO, at } => {
                    self.note(format!("{} arrived at {at}", self.tick));
                }
                _ => {}
            }
        }
    }

    /// The actors, once a tick: their cels about their own origin, and
    /// the segment moved to where they stand (interpolated segments, so
    /// frames between ticks show them on their way).
    fn draw_actors(&mut self) {
        let f = &mut self.file;
        for (id, name, image) in [
            (HERO, "hero", self.art.hero),
            (FARMER, "farmer", self.art.farmer),
        ] {
            let a = &self.stage.actors[id];
            let scale = self.stage.floor.scale_at(a.pos, None) * 1.6;
            let sprites = a.costume.as_ref().map_or(Vec::new(), |c| {
                c.sprites(
                    image,
                    Vec2::new(16.0, 24.0),
                    Vec2::ZERO,
                    scale,
                    Color::WHITE,
                )
            });
            replace(f, name, sprites);
            let _ = f.set_transform(name, Affine3A::from_translation(a.pos.extend(0.0)));
            // Nearer actors (lower on screen) draw over farther ones.
            let _ = f.set_priority(name, 100 + a.pos.y as i32);
        }
    }

    /// The bird, the inventory, speech and the ending, once a frame,
    /// `alpha` of the way from the last tick to the next.
    fn draw_dynamic(&mut self, alpha: f32) {
        let f = &mut self.file;
        let flown = (self.tick as f32 - 1.0 + alpha).max(0.0);
        let u = (flown * 1.2 / self.bird_path.length()).fract();
        let at = self.bird_path.at(u);
        let mut bird = Sprite::new(
            self.art.bird,
            at - Vec2::new(8.0, 4.0),
            Vec2::new(16.0, 8.0),
        );
        bird.cel = self.bird_clip.as_ref().map_or(0, ClipPlayer::cel);
        if self.bird_path.direction(u).x < 0.0 {
            bird = Sprite::ex(
                self.art.bird,
                zoetrope::SpriteParams {
                    pos: at - Vec2::new(8.0, 4.0),
                    size: Vec2::new(16.0, 8.0),
                    cel: bird.cel,
                    flip_x: true,
                    ..Default::default()
                },
            );
        }
        replace(f, "bird", vec![Primitive::Sprite(bird)]);
        let hero = &self.stage.actors[HERO];
        let mut bar = vec![
            Primitive::rect(
                Vec2::ZERO,
                Vec2::new(640.0, 18.0),
                Color::rgba(20, 20, 30, 180),
            ),
            Primitive::Text(Text::new(
                "Inventory:",
                Vec2::new(6.0, 5.0),
                8.0,
                Color::WHITE,
            )),
        ];
        for (i, item) in hero.inventory.iter().enumerate() {
            let (image, size) = match item.as_str() {
                "apple" => (self.art.apple, Vec2::splat(10.0)),
                "key" => (self.art.key, Vec2::new(15.0, 10.0)),
                _ => continue,
            };
            bar.push(Primitive::Sprite(Sprite::new(
                image,
                Vec2::new(96.0 + i as f32 * 18.0, 4.0),
                size,
            )));
        }
        replace(f, "inventory", bar);
        let mut speech = Vec::new();
        for (i, a) in self.stage.actors.iter().enumerate() {
            if let Some((text, _)) = &a.speech {
                let at = self.was_at.get(i).map_or(a.pos, |w| w.lerp(a.pos, alpha));
                let w = text.chars().count() as f32 * 8.0;
                let x = (at.x - w / 2.0).clamp(2.0, 638.0 - w);
                speech.push(Primitive::Text(Text::new(
                    text,
                    Vec2::new(x, at.y - 60.0),
                    8.0,
                    Color::rgb(255, 255, 210),
                )));
            }
        }
        replace(f, "speech", speech);
        let ending = match self.story {
            Story::Ending(start) => ending(self.tick - start),
            Story::Ended => ending(ENDING_TICKS),
            _ => Vec::new(),
        };
        replace(f, "ending", ending);
    }
}

/// Rebuilds segment `name` with `prims` (double-buffered); the segments
/// drawn this way are made in `build_scene`, so this cannot fail.
fn replace(f: &mut DisplayFile, name: &str, prims: Vec<Primitive>) {
    let _ = f.replace_with(name, prims);
}

/// The closing animation `elapsed` ticks in: the scene darkens, then the
/// words appear.
fn ending(elapsed: u64) -> Vec<Primitive> {
    let t = (elapsed as f32 / ENDING_TICKS as f32).min(1.0);
    let dark = Color::rgba(10, 10, 30, (Ease::SineInOut.apply(t) * 230.0) as u8);
    let mut p = vec![Primitive::rect(Vec2::ZERO, SCREEN, dark)];
    if t > 0.5 {
        p.push(Primitive::Text(Text::new(
            "THE END",
            Vec2::new(264.0, 170.0),
            16.0,
            Color::WHITE,
        )));
    }
    p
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
        self.was_at = self.stage.actors.iter().map(|a| a.pos).collect();
        self.tick = tick.index;
        self.input(input);
        self.replay.issue(self.tick, &mut self.stage);
        p.begin("animation");
        for e in self
            .script
            .apply(self.tick as u32, &mut self.file, &mut self.camera)
        {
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
        p.begin("palettes");
        renderer.set_palette(self.art.sky_palette, &self.sky.palette(self.tick).0);
        renderer.set_palette(self.art.river_palette, &self.river.palette(self.tick).0);
        p.end();
        let alpha = renderer.alpha;
        p.scope("display list", |_| self.draw_dynamic(alpha));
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
        (&self.file, &self.camera)
    }

    fn finished(&self) -> bool {
        let ended = self.story == Story::Ended;
        let replaying = !self.replay.input.is_empty() || !self.replay.list.is_empty();
        let out_of_patience = replaying && self.tick > self.patience;
        !self.soak && (ended || out_of_patience)
    }

    fn wants_capture(&self) -> bool {
        self.screenshots.iter().any(|(t, _)| *t <= self.tick)
    }

    fn captured(&mut self, image: image::RgbaImage) {
        let tick = self.tick;
        for (_, path) in self.screenshots.iter().filter(|(t, _)| *t <= tick) {
            match image.save(path) {
                Ok(()) => {
                    if std::env::var_os("MEADOW_LOG").is_some() {
                        println!("meadow: {tick} saved {}", path.display());
                    }
                }
                Err(e) => eprintln!("meadow: {}: {e}", path.display()),
            }
        }
        self.screenshots.retain(|(t, _)| *t > tick);
    }

    fn frame_done(&mut self, profiler: &Profiler) {
        self.frames += 1;
        if self.soak && self.frames.is_multiple_of(1000) {
            match resident_kib() {
                Some(kib) => println!("meadow: frame {} rss {kib} KiB", self.frames),
                None => println!("meadow: frame {} rss unknown", self.frames),
            }
        }
        if self.overlay {
            let _ = profiler.overlay(
                &mut self.file,
                "overlay",
                Vec2::new(420.0, 24.0),
                Vec2::new(210.0, 60.0),
            );
            let _ = self.file.set_visibility("overlay", true);
        } else if self.file.row("overlay").is_some() {
            let _ = self.file.set_visibility("overlay", false);
        }
    }

    fn stopped(&mut self, profiler: &Profiler) {
        if profiler.enabled() {
            self.last_profile = Some((profiler.chrome_trace(), profiler.csv()));
        }
    }
}

/// This process's resident memory in KiB, from `/proc/self/statm` (Linux;
/// `None` elsewhere).
fn resident_kib() -> Option<u64> {
    let statm = std::fs::read_to_string("/proc/self/statm").ok()?;
    let pages: u64 = statm.split_whitespace().nth(1)?.parse().ok()?;
    // Pages are 4 KiB on the x86_64 and aarch64 Linux machines games run on.
    Some(pages * 4)
}
