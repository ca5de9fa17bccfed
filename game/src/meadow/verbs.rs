//! The player's verbs: clicks (walk, pick up, give, use), looks (right
//! click) and keys, from the tick's input.

use std::path::Path;

use zoetrope::behaviour::Goal;
use zoetrope::glam::Vec2;
use zoetrope::{Input, KeyCode, MouseButton};

use super::{FARMER, HERO, Meadow, Story};

/// Where F12 writes screenshots, under the working directory (made when
/// the first is taken).
pub const SCREENSHOTS: &str = "screenshots";
/// How long a line saying what a key did stays up.
pub(super) const TOAST_TICKS: u64 = 150;

impl Meadow {
    /// The tick's input: keys, and clicks (left) and looks (right) at
    /// the world point under the cursor.
    pub(super) fn input(&mut self, input: &Input) {
        self.cursor = input.cursor_world(&self.camera);
        self.window = input.window_size();
        if self.story == Story::Ended {
            // The end screen waits for any click or key.
            if !input.pressed_all().is_empty() {
                self.restart();
            }
            return;
        }
        for key in [
            KeyCode::F3,
            KeyCode::F4,
            KeyCode::F10,
            KeyCode::F12,
            KeyCode::KeyL,
            KeyCode::KeyM,
        ] {
            if input.pressed(key) {
                self.key(key);
            }
        }
        // A click on the open timeline is the timeline's.
        if self.timeline.covers(input.cursor_layer(&self.camera)) {
            return;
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
        let fed = self.fed();
        let hero = &mut self.stage.actors[HERO];
        if look {
            // Looking is a line of speech; it does not stop a walk.
            let text = match target.as_deref() {
                Some("apple") => "A ripe apple.",
                Some("farmer") if fed => "The farmer, fed and smiling.",
                Some("farmer") => "The farmer. He looks hungry.",
                Some("gate" | "fence") if self.story == Story::Playing => "The gate home. Locked.",
                Some("gate" | "fence") => "The gate home, open.",
                Some("tree") => "An apple tree.",
                Some("sun") => "It is a fine day.",
                _ => "Grass, as far as the eye can see.",
            };
            hero.speech = Some((text.to_owned(), 120));
            self.note(format!("{} hero: {text}", self.tick));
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
            // Walk up to it first, then find it locked.
            Some("gate" | "fence") if self.story == Story::Playing => Goal::Sequence(vec![
                Goal::WalkTo(Vec2::new(530.0, 280.0)),
                say("The gate is locked."),
            ]),
            _ => Goal::WalkTo(point),
        };
        self.stage.command(HERO, goal);
    }

    fn key(&mut self, key: KeyCode) {
        let said = match key {
            KeyCode::F3 => {
                self.overlay = !self.overlay;
                return;
            }
            KeyCode::F4 => {
                let now = self.script_frame();
                self.timeline.toggle(now);
                return;
            }
            KeyCode::F10 => {
                // The app switches vsync on F10; this says so on screen.
                self.vsync = !self.vsync;
                format!("vsync {}", if self.vsync { "on" } else { "off" })
            }
            KeyCode::F12 => {
                let path = Path::new(SCREENSHOTS).join(format!("meadow-{}.png", self.tick));
                self.screenshots.push((self.tick, path.clone()));
                format!("screenshot: {}", path.display())
            }
            KeyCode::KeyL => {
                self.shadows = !self.shadows;
                format!("shadows {}", if self.shadows { "on" } else { "off" })
            }
            KeyCode::KeyM if !self.audio.is_audible() => "no sound device: nothing to mute".into(),
            KeyCode::KeyM => {
                let muted = self.audio.toggle_mute();
                format!("sound {}", if muted { "off" } else { "on" })
            }
            _ => return,
        };
        self.note(format!("{} {said}", self.tick));
        self.toast = Some((said, self.tick + TOAST_TICKS));
    }

    /// Whether the farmer has had his apple.
    fn fed(&self) -> bool {
        self.stage.actors[FARMER]
            .inventory
            .iter()
            .any(|i| i == "apple")
    }

    /// Logs a step of the story (printed with `MEADOW_LOG` set).
    pub(super) fn note(&mut self, line: String) {
        if std::env::var_os("MEADOW_LOG").is_some() {
            println!("meadow: {line}");
        }
        self.log.push(line);
    }
}
