//! Where the story is: what the stage's events mean for it, the ending,
//! starting again, and checking a replay's `expect` lines.

use zoetrope::anim::Ease;
use zoetrope::behaviour::{Event, Goal, GoalFailure, Status};
use zoetrope::glam::{Affine3A, Vec2, Vec3};
use zoetrope::{Color, Primitive};

use super::{ENDING_TICKS, FARMER, HERO, Meadow, SCREEN, Story};

/// How far the sun goes down while the story ends (virtual pixels): from
/// high in the sky to behind the hills.
const SUN_SETS_BY: f32 = 140.0;

impl Meadow {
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

    /// Reacts to what the stage reported this tick.
    pub(super) fn story_events(&mut self) {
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
                } => {
                    self.note(format!("{} failed: {why}", self.tick));
                    // A walk that stopped short says why, as a person would.
                    if matches!(why, GoalFailure::StoppedShort(_)) {
                        let line = if self.story == Story::Playing {
                            "I can't get past the locked gate."
                        } else {
                            "I can't get any closer."
                        };
                        self.stage.actors[HERO].speech = Some((line.to_owned(), 120));
                        self.note(format!("{} hero: {line}", self.tick));
                    }
                }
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

    /// Logs each line an actor starts saying, when it starts (whoever
    /// made them say it: a look, the farmer's thanks, a goal's `say`).
    pub(super) fn note_speech(&mut self) {
        self.said.resize(self.stage.actors.len(), None);
        for i in 0..self.stage.actors.len() {
            let now = self.stage.actors[i].speech.as_ref().map(|(t, _)| t.clone());
            if now != self.said[i] {
                if let Some(text) = &now {
                    let who = &self.stage.actors[i].name;
                    self.note(format!("{} {who} says: {text}", self.tick));
                }
                self.said[i] = now;
            }
        }
    }

    /// Back to the start: the stage as it was loaded, the gate shut, the
    /// apple under the tree. The intro does not play again.
    pub(super) fn restart(&mut self) {
        self.stage = self.start.clone();
        self.story = Story::Playing;
        self.events.clear();
        let _ = self.file.set_visibility("gate", true);
        for name in ["hero", "farmer"] {
            let _ = self.file.snap(name);
        }
        self.note(format!("{} restart", self.tick));
    }

    /// Ticks into the closing animation (all of it once ended); `None`
    /// while the story is still being played.
    pub(super) fn ending_elapsed(&self) -> Option<u64> {
        match self.story {
            Story::Ending(start) => Some(self.tick - start),
            Story::Ended => Some(ENDING_TICKS),
            _ => None,
        }
    }

    /// While the story ends the sun goes down behind the hills, and the
    /// shadows lengthen: on top of where the script put it this tick.
    pub(super) fn lower_sun(&mut self) {
        let Some(elapsed) = self.ending_elapsed() else {
            return;
        };
        let t = Ease::SineInOut.apply((elapsed as f32 / ENDING_TICKS as f32).min(1.0));
        if let Some(row) = self.file.row("sun") {
            let placed = row.attributes.transform;
            let down = Affine3A::from_translation(Vec3::new(0.0, SUN_SETS_BY * t, 0.0));
            let _ = self.file.set_transform("sun", down * placed);
        }
    }

    /// The darkening over the world while the story ends.
    pub(super) fn draw_ending(&mut self) {
        let Some(elapsed) = self.ending_elapsed() else {
            self.file.put("ending", []);
            return;
        };
        let t = (elapsed as f32 / ENDING_TICKS as f32).min(1.0);
        let dark = Color::rgba(10, 10, 30, (Ease::SineInOut.apply(t) * 230.0) as u8);
        self.file
            .put("ending", [Primitive::rect(Vec2::ZERO, SCREEN, dark)]);
    }
}
