//! The player's verbs: what a left click (walk, run, reach, give), a
//! right click (look) and the keys do, and the camera's controls
//! (right-drag or Q and E orbit, the wheel zooms).

use zoetrope::behaviour::Goal;
use zoetrope::glam::{Vec2, Vec3};
use zoetrope::{Input, KeyCode, MouseButton};

use super::game::{HERO, Orchard, Story};
use super::scene;

/// Where F12 writes screenshots, under the working directory.
const SCREENSHOTS: &str = "screenshots";
/// How long a line saying what a key did stays up.
pub(super) const TOAST_TICKS: u64 = 150;
/// A second left click on the ground this soon (ticks), this near
/// (metres), runs there.
const DOUBLE_CLICK: (u64, f32) = (18, 1.0);
/// Radians a tick Q and E orbit by; radians a pixel a right-drag does.
const TURN_KEY: f32 = 0.03;
const TURN_DRAG: f32 = 0.008;
/// Pixels the cursor must move with the right button down to drag
/// rather than look.
const DRAG_SLOP: f32 = 4.0;

impl Orchard {
    /// The tick's input.
    pub(super) fn input(&mut self, input: &Input) {
        self.window = input.window_size();
        if self.story == Story::Ended {
            // The end screen waits for a click or a key.
            if !input.pressed_all().is_empty() {
                self.restart();
            }
            return;
        }
        for key in [KeyCode::F3, KeyCode::F12, KeyCode::KeyL, KeyCode::KeyM] {
            if input.pressed(key) {
                self.key(key);
            }
        }
        self.steer_camera(input);
        self.hovered = match self.thing_under(input).as_deref() {
            Some("apple") if !self.took_apple => Some("the apple"),
            Some("farmer") => Some("the farmer"),
            Some("gate") => Some("the gate"),
            Some("tree") => Some("the apple tree"),
            Some("house") => Some("the farmer's house"),
            _ => None,
        };
        if input.pressed(MouseButton::Left) {
            self.click(input, false);
        }
        if input.released(MouseButton::Right)
            && !self.right_drag.is_some_and(|(_, dragged)| dragged)
        {
            self.click(input, true);
        }
        if !input.down(MouseButton::Right) {
            self.right_drag = None;
        }
    }

    /// Q and E, right-drag and the wheel.
    fn steer_camera(&mut self, input: &Input) {
        let mut yaw = 0.0;
        if input.down(KeyCode::KeyQ) {
            yaw -= TURN_KEY;
        }
        if input.down(KeyCode::KeyE) {
            yaw += TURN_KEY;
        }
        let cursor = input.cursor();
        if input.pressed(MouseButton::Right) {
            self.right_drag = Some((cursor, false));
        }
        let mut pitch = 0.0;
        if let Some((from, dragged)) = &mut self.right_drag
            && input.down(MouseButton::Right)
        {
            let d = cursor - *from;
            if *dragged || d.length() > DRAG_SLOP {
                *dragged = true;
                yaw -= d.x * TURN_DRAG;
                pitch += d.y * TURN_DRAG;
                *from = cursor;
            }
        }
        if yaw != 0.0 || pitch != 0.0 {
            self.orbit.turn(yaw, pitch);
        }
        let wheel = input.wheel().y;
        if wheel != 0.0 {
            self.orbit.zoom(0.9f32.powf(wheel));
        }
    }

    /// What the cursor's ray hits: the thing (a segment's first name:
    /// `farmer` for `farmer/body`), or `None` for the sky.
    pub(super) fn thing_under(&self, input: &Input) -> Option<String> {
        self.hit_under(input).map(|(thing, _)| thing)
    }

    /// What the cursor's ray hits, and where.
    fn hit_under(&self, input: &Input) -> Option<(String, Vec3)> {
        let (origin, dir) = input.cursor_ray(&self.camera());
        self.file
            .pick_ray(origin, dir, input.meshes())
            .map(|(name, t)| {
                let thing = name.split('/').next().unwrap_or(name).to_owned();
                (thing, origin + dir * t)
            })
    }

    /// Turns a click (or a look) into a goal.
    fn click(&mut self, input: &Input, look: bool) {
        if !matches!(self.story, Story::Playing | Story::GateOpen) {
            return;
        }
        let hit = self.hit_under(input);
        let thing = hit.as_ref().map(|(thing, _)| thing.clone());
        // The ground walked to: where the ray meets the lawn, the road or
        // the hill; behind a house or a tree, the level ground there.
        let ground = match &hit {
            Some((thing, at)) if matches!(thing.as_str(), "lawn" | "road" | "hill") => Some(*at),
            _ => input.cursor_on_ground(&self.camera(), 0.0),
        };
        self.note(format!(
            "{} {} on {thing:?}",
            self.tick,
            if look { "look" } else { "click" }
        ));
        if look {
            let line = self.look_line(thing.as_deref());
            self.stage.actors[HERO].speech = Some((line.to_owned(), 150));
            return;
        }
        let carrying =
            |o: &Orchard, item: &str| o.stage.actors[HERO].inventory.iter().any(|i| i == item);
        let goal = match thing.as_deref() {
            Some("apple") if !self.took_apple => Goal::ReachFor(scene::apple_on_tree()),
            Some("farmer") if carrying(self, "apple") => Goal::Give {
                item: "apple".into(),
                to: "farmer".into(),
            },
            Some("farmer") if !self.gave_apple => Goal::Say {
                text: "He looks hungry. An apple, maybe?".into(),
                ticks: 150,
            },
            Some("gate") if self.story == Story::GateOpen => Goal::WalkTo(scene::HOMEWARD),
            Some("gate") => Goal::Sequence(vec![
                Goal::WalkTo(scene::BY_THE_GATE),
                Goal::Say {
                    text: "The gate is latched. The farmer has the key.".into(),
                    ticks: 150,
                },
            ]),
            Some("hero") | None => return,
            Some(_) => {
                let Some(p) = ground else { return };
                let at = Vec2::new(p.x, p.z);
                let again = self.last_click.is_some_and(|(t, q)| {
                    self.tick - t <= DOUBLE_CLICK.0 && q.distance(at) <= DOUBLE_CLICK.1
                });
                self.last_click = Some((self.tick, at));
                if again {
                    Goal::RunTo(at)
                } else {
                    Goal::WalkTo(at)
                }
            }
        };
        self.stage.command(HERO, goal);
    }

    /// What the hero says looking at `thing`.
    fn look_line(&self, thing: Option<&str>) -> &'static str {
        match thing {
            Some("apple") => "A ripe apple.",
            Some("tree") => "An old apple tree. One apple left.",
            Some("farmer") if self.gave_apple => "The farmer, munching his apple.",
            Some("farmer") => "The farmer. He looks hungry.",
            Some("house") => "The farmer's house.",
            Some("gate") if self.story == Story::GateOpen => "The gate home, open.",
            Some("gate") => "The gate home. Latched.",
            Some("hero") => "That's me.",
            Some("road") => "The road home.",
            Some("hill") => "A low hill. The farmer's garden is over it.",
            _ => "Grass, and the way home past the gate.",
        }
    }

    /// F3 frame times, F12 screenshot, L shadows, M mute.
    fn key(&mut self, key: KeyCode) {
        let line = match key {
            KeyCode::F3 => {
                self.overlay = !self.overlay;
                format!("frame times {}", if self.overlay { "on" } else { "off" })
            }
            KeyCode::F12 => {
                let n = std::fs::read_dir(SCREENSHOTS).map_or(0, |d| d.count());
                let path = std::path::Path::new(SCREENSHOTS).join(format!("orchard-{n:03}.png"));
                let line = format!("screenshot: {}", path.display());
                self.screenshots.push((self.tick, path));
                line
            }
            KeyCode::KeyL => {
                self.shadows = !self.shadows;
                format!("shadows {}", if self.shadows { "on" } else { "off" })
            }
            KeyCode::KeyM => {
                let muted = self.audio.toggle_mute();
                format!("sound {}", if muted { "off" } else { "on" })
            }
            _ => return,
        };
        self.note(format!("{} {line}", self.tick));
        self.toast = Some((line, self.tick + TOAST_TICKS));
    }
}
