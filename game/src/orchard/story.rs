//! Where the story is: what the stage's events mean for it (the apple
//! reached and taken, given, the gate opened, the way home), the
//! ending, starting again, and checking a replay's `expect` lines.

use zoetrope::Primitive;
use zoetrope::anim::Ease;
use zoetrope::behaviour::{Event, Goal, GoalFailure, Status};

use super::game::{ENDING_TICKS, FARMER, HERO, Orchard, Story};
use super::scene;

impl Orchard {
    /// Whether the replay's `expect` lines hold; the failures, if not.
    /// Orchard knows `expect ended`, `expect apple taken`, `expect apple
    /// given`, `expect gate open` and `expect carrying ITEM... | nothing`.
    pub fn check_expectations(&self) -> Result<(), Vec<String>> {
        let hero = &self.stage.actors[HERO];
        let gate_open = matches!(
            self.story,
            Story::GateOpen | Story::Ending(_) | Story::Ended
        );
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
                    ["apple", "taken"] if !self.took_apple => "the apple was not taken".into(),
                    ["apple", "given"] if !self.gave_apple => "the apple was not given".into(),
                    ["gate", "open"] if !gate_open => "the gate did not open".into(),
                    ["ended"] | ["apple", "taken" | "given"] | ["gate", "open"] => return None,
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
                        "cannot check `expect {}`; Orchard knows `expect ended`, `apple taken`, \
                         `apple given`, `gate open` and `carrying ITEM... | nothing`",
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
                // The hand is at the apple: it comes off the branch.
                Event::Reached { actor: HERO, .. } if !self.took_apple => {
                    self.took_apple = true;
                    let hero = &mut self.stage.actors[HERO];
                    hero.inventory.push("apple".into());
                    if let Some(apple) = self.stage.items.iter_mut().find(|i| i.name == "apple") {
                        apple.holder = Some(HERO);
                    }
                    scene::apple_in_hand(&mut self.file, "hero");
                    self.audio.play_at("pickup", "hero");
                    self.note(format!("{} took the apple", self.tick));
                    self.stage.command(
                        HERO,
                        Goal::Say {
                            text: "Got it!".into(),
                            ticks: 60,
                        },
                    );
                }
                Event::Gave {
                    item, to: FARMER, ..
                } if item == "apple" => {
                    self.gave_apple = true;
                    self.farmer_to_gate = true;
                    scene::apple_in_hand(&mut self.file, "farmer");
                    self.note(format!("{} gave the apple", self.tick));
                    self.stage.command(
                        FARMER,
                        Goal::Sequence(vec![
                            Goal::Say {
                                text: "Thank you! I'll open the gate for you.".into(),
                                ticks: 120,
                            },
                            Goal::WalkTo(scene::BY_THE_GATE),
                            Goal::Face(zoetrope::anim::Direction::East),
                        ]),
                    );
                }
                Event::Done {
                    actor: FARMER,
                    status: Status::Succeeded,
                } if self.farmer_to_gate => {
                    self.farmer_to_gate = false;
                    self.open_gate();
                }
                Event::Done {
                    actor: HERO,
                    status: Status::Failed(why),
                } => {
                    self.note(format!("{} failed: {why}", self.tick));
                    let line = match why {
                        GoalFailure::StoppedShort(_) if self.story == Story::Playing => {
                            "I can't get past the fence. The gate is latched."
                        }
                        GoalFailure::StoppedShort(_) => "I can't get any closer.",
                        GoalFailure::OutOfReach => "I can't reach that from here.",
                        _ => "I can't do that.",
                    };
                    self.stage.actors[HERO].speech = Some((line.to_owned(), 150));
                }
                Event::Arrived { actor: HERO, at } => {
                    self.note(format!("{} arrived at {:.2} {:.2}", self.tick, at.x, at.y));
                }
                _ => {}
            }
        }
    }

    /// Through the open gate, the hero is on the way home: the ending.
    pub(super) fn check_homeward(&mut self) {
        if self.story == Story::GateOpen && self.stage.actors[HERO].pos.x > scene::HOME_X {
            self.note(format!("{} on the way home", self.tick));
            self.story = Story::Ending(self.tick);
        }
    }

    /// Says in the log when the hero first stands on the hill's ridge:
    /// the walk boxes' heights carried him up it.
    pub(super) fn check_hill(&mut self) {
        let height = self.stage.actors[HERO].height;
        if !self.on_the_hill && height >= scene::RIDGE - 0.01 {
            self.on_the_hill = true;
            self.note(format!("{} on the hill, {height:.1} m up", self.tick));
        }
    }

    /// The farmer lifts the latch: the gate's box opens and it swings.
    fn open_gate(&mut self) {
        if let Some(gate) = self.stage.floor.find("gate") {
            self.stage.floor.set_locked(gate, false);
        }
        if let Some(props) = &mut self.props {
            props.open_gate();
        }
        self.audio.play_at("gate", "gate");
        self.story = Story::GateOpen;
        self.stage.actors[FARMER].speech = Some(("Off you go, then!".into(), 120));
        self.note(format!("{} the gate opened", self.tick));
    }

    /// Logs each line an actor starts saying, when it starts.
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

    /// Back to the start: the stage as loaded, the apple on its branch,
    /// the gate shut, the sun high.
    pub(super) fn restart(&mut self) {
        self.stage = self.start.clone();
        self.story = Story::Playing;
        self.events.clear();
        self.took_apple = false;
        self.on_the_hill = false;
        self.gave_apple = false;
        self.farmer_to_gate = false;
        scene::hang_apple(&mut self.file);
        if let Some(props) = &mut self.props {
            props.close_gate(&mut self.file);
        }
        self.file.put("sun", [Primitive::Light(scene::sun(0.0))]);
        let start = self.stage.actors[HERO].pos;
        self.orbit
            .snap(zoetrope::glam::Vec3::new(start.x, 0.0, start.y));
        self.note(format!("{} restart", self.tick));
    }

    /// Ticks into the ending (all of it once ended); `None` while the
    /// story is still being played.
    pub(super) fn ending_elapsed(&self) -> Option<u64> {
        match self.story {
            Story::Ending(start) => Some(self.tick - start),
            Story::Ended => Some(ENDING_TICKS),
            _ => None,
        }
    }

    /// While the story ends the sun goes down and the shadows lengthen.
    pub(super) fn lower_sun(&mut self) {
        let Story::Ending(start) = self.story else {
            return;
        };
        let elapsed = self.tick - start;
        let t = Ease::SineInOut.apply((elapsed as f32 / ENDING_TICKS as f32).min(1.0));
        self.file.put("sun", [Primitive::Light(scene::sun(t))]);
    }
}
