//! Animation files: parsing (the format is on [`AnimSet`]).

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use glam::{UVec2, Vec2};

use super::clip::{Clip, ClipFrame, PlayMode};
use super::costume::{Costume, Direction, Limb};
use super::palette::{Cycle, CycleMode};
use crate::source::{Cursor, Diagnostics, SourceError, Tok, Token, lex};

/// The sprite sheet an animation file describes.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Sheet {
    /// The PNG, resolved against the animation file's folder.
    pub path: PathBuf,
    /// Size of one cel in pixels.
    pub cel_size: UVec2,
}

/// What an animation file holds.
///
/// Animation files: the clips, costumes and colour cycles of one sprite
/// sheet, in a small line-based text file kept beside the sheet's PNG.
///
/// ```text
/// # hero.anim: one statement a line, `#` starts a comment
/// sheet "hero.png" 16 24        # the sheet (beside this file) and its cel size
/// clip walk_e loop              # a clip: once | loop | pingpong
/// frame 0 6 footstep            #   cel 0 for 6 ticks, firing "footstep"
/// frame 1 6
/// clip head_e loop
/// frame 8 12
/// costume hero                  # limbs in drawing order, then animations
/// limb legs -8 -12              #   name, top-left offset from the feet
/// limb head -8 -24
/// anim walk east legs=walk_e head=head_e   # limbs not named are not drawn
/// cycle 32 39 8 forward blend   # palette entries 32..=39, 8 steps/s
/// ```
///
/// Frames belong to the clip above them, limbs and animations to the
/// costume above them. Names are words (letters, digits, `_`). Every
/// error in the file is reported with its line and column.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct AnimSet {
    /// The sheet, if the file names one.
    pub sheet: Option<Sheet>,
    /// Clips by name.
    pub clips: HashMap<String, Arc<Clip>>,
    /// Costumes by name.
    pub costumes: HashMap<String, Arc<Costume>>,
    /// Colour cycles, in file order.
    pub cycles: Vec<Cycle>,
}

impl AnimSet {
    /// Reads and parses an animation file.
    pub fn load(path: impl AsRef<Path>) -> Result<AnimSet, SourceError> {
        let path = path.as_ref();
        let (name, text) = crate::source::read(path)?;
        AnimSet::parse(&name, &text, path.parent().unwrap_or(Path::new("")))
    }

    /// Parses the text of an animation file named `file` (for messages);
    /// the sheet path is resolved against `dir`.
    pub fn parse(file: &str, text: &str, dir: &Path) -> Result<AnimSet, SourceError> {
        let mut errors = Diagnostics::default();
        let mut p = Parser {
            set: AnimSet::default(),
            clip: None,
            costume: None,
            pending: Vec::new(),
        };
        for (i, line) in crate::source::lines(text) {
            let tokens = lex(i + 1, line, &mut errors);
            if tokens.is_empty() {
                continue;
            }
            let mut c = Cursor::new(&tokens, i + 1, line);
            p.statement(&mut c, dir, &mut errors);
        }
        p.finish_clip(&mut errors);
        p.finish_costume();
        p.resolve(&mut errors);
        errors.finish(file, text, p.set)
    }

    /// The clip named `name`.
    pub fn clip(&self, name: &str) -> Option<&Arc<Clip>> {
        self.clips.get(name)
    }

    /// The costume named `name`.
    pub fn costume(&self, name: &str) -> Option<&Arc<Costume>> {
        self.costumes.get(name)
    }
}

/// A clip an animation names, put in its slot once the whole file is
/// read (so clips may come after the costumes that use them).
struct PendingClip {
    costume: String,
    key: (String, Direction),
    limb: usize,
    token: Token,
}

struct Parser {
    set: AnimSet,
    clip: Option<(Clip, Token)>,
    costume: Option<Costume>,
    pending: Vec<PendingClip>,
}

impl Parser {
    fn statement(&mut self, c: &mut Cursor<'_>, dir: &Path, errors: &mut Diagnostics) {
        let Some(kw_token) = c.word(
            "a statement (sheet, clip, frame, costume, limb, anim, cycle)",
            errors,
        ) else {
            return;
        };
        let kw = kw_token.keyword().unwrap_or_default();
        match kw.as_str() {
            "SHEET" => {
                let Some(path) = c.string("the sheet's file name in quotes", errors) else {
                    return;
                };
                let Some(w) = c.integer("the cel width", 1..=4096, errors) else {
                    return;
                };
                let Some(h) = c.integer("the cel height", 1..=4096, errors) else {
                    return;
                };
                if self.set.sheet.is_some() {
                    errors.at(
                        kw_token,
                        "a file describes one sheet; this is the second `sheet`",
                    );
                }
                self.set.sheet = Some(Sheet {
                    path: dir.join(path),
                    cel_size: UVec2::new(w as u32, h as u32),
                });
            }
            "CLIP" => {
                self.finish_clip(errors);
                let Some(name) = c.word("the clip's name", errors) else {
                    return;
                };
                let mode = match c.peek() {
                    None => PlayMode::Loop,
                    Some(t) => match t.keyword().as_deref() {
                        Some("ONCE") => PlayMode::Once,
                        Some("LOOP") => PlayMode::Loop,
                        Some("PINGPONG") => PlayMode::PingPong,
                        _ => {
                            c.expected("once, loop or pingpong", errors);
                            return;
                        }
                    },
                };
                c.next();
                let name_str = word(name);
                if self.set.clips.contains_key(&name_str) {
                    errors.at(name, format!("there is already a clip named {name_str}"));
                }
                self.clip = Some((
                    Clip {
                        name: name_str,
                        frames: Vec::new(),
                        mode,
                    },
                    name.clone(),
                ));
            }
            "FRAME" => {
                let Some(cel) = c.integer("the cel number", 0..=65535, errors) else {
                    return;
                };
                let Some(ticks) = c.integer("the ticks it shows for", 1..=1_000_000, errors) else {
                    return;
                };
                let event = if c.is_done() {
                    None
                } else {
                    let Some(t) = c.word("an event name", errors) else {
                        return;
                    };
                    Some(word(t))
                };
                match &mut self.clip {
                    Some((clip, _)) => clip.frames.push(ClipFrame {
                        cel: cel as u32,
                        ticks: ticks as u32,
                        event,
                    }),
                    None => errors.at(kw_token, "a frame needs a `clip` line above it"),
                }
            }
            "COSTUME" => {
                self.finish_clip(errors);
                self.finish_costume();
                let Some(name) = c.word("the costume's name", errors) else {
                    return;
                };
                let name_str = word(name);
                if self.set.costumes.contains_key(&name_str) {
                    errors.at(name, format!("there is already a costume named {name_str}"));
                }
                self.costume = Some(Costume {
                    name: name_str,
                    ..Default::default()
                });
            }
            "LIMB" => {
                let Some(name) = c.word("the limb's name", errors) else {
                    return;
                };
                let Some(x) = c.number("the limb's x offset", errors) else {
                    return;
                };
                let Some(y) = c.number("the limb's y offset", errors) else {
                    return;
                };
                match &mut self.costume {
                    Some(costume) => costume.limbs.push(Limb {
                        name: word(name),
                        offset: Vec2::new(x as f32, y as f32),
                    }),
                    None => errors.at(kw_token, "a limb needs a `costume` line above it"),
                }
            }
            "ANIM" => {
                // Reads to the end of the line itself.
                self.anim(c, kw_token, errors);
                return;
            }
            "CYCLE" => {
                let Some(low) = c.integer("the first palette entry", 0..=255, errors) else {
                    return;
                };
                let Some(high) = c.integer("the last palette entry", low..=255, errors) else {
                    return;
                };
                let Some(rate) = c.number("the rate in steps per second", errors) else {
                    return;
                };
                let mut cycle = Cycle::new(low as u8, high as u8, rate as f32);
                if let Some(t) = c.peek().filter(|t| t.keyword().as_deref() != Some("BLEND")) {
                    match t.keyword().as_deref().and_then(CycleMode::parse) {
                        Some(m) => cycle.mode = m,
                        None => {
                            c.expected("forward, reverse, pingpong, sine1 or sine2", errors);
                            return;
                        }
                    }
                    c.next();
                }
                if c.peek().and_then(Token::keyword).as_deref() == Some("BLEND") {
                    cycle.blend = true;
                    c.next();
                }
                self.set.cycles.push(cycle);
            }
            _ => {
                errors.at(
                    kw_token,
                    format!(
                        "unknown statement {}; expected sheet, clip, frame, costume, limb, anim or cycle",
                        kw_token.describe()
                    ),
                );
                return;
            }
        }
        c.end(errors);
    }

    /// `anim NAME DIRECTION limb=clip ...`
    fn anim(&mut self, c: &mut Cursor<'_>, kw: &Token, errors: &mut Diagnostics) {
        let Some(name) = c.word("the animation's name", errors) else {
            return;
        };
        let Some(dir_token) = c.word("a direction (north, south, east, west)", errors) else {
            return;
        };
        let Some(direction) = Direction::parse(&word(dir_token)) else {
            errors.at(
                dir_token,
                format!(
                    "{} is not a direction; use north, south, east or west",
                    dir_token.describe()
                ),
            );
            return;
        };
        let Some(costume) = &mut self.costume else {
            errors.at(kw, "an anim needs a `costume` line above it");
            return;
        };
        let key = (word(name), direction);
        let slots = vec![None; costume.limbs.len()];
        while !c.is_done() {
            let Some(limb) = c.word("limb=clip", errors) else {
                return;
            };
            if c.punct(Tok::Equals, "`=` and a clip name", errors)
                .is_none()
            {
                return;
            }
            let Some(clip) = c.word("a clip name", errors) else {
                return;
            };
            let Some(index) = costume.limbs.iter().position(|l| l.name == word(limb)) else {
                errors.at(
                    limb,
                    format!("costume {} has no limb {}", costume.name, word(limb)),
                );
                continue;
            };
            self.pending.push(PendingClip {
                costume: costume.name.clone(),
                key: key.clone(),
                limb: index,
                token: clip.clone(),
            });
        }
        costume.animations.insert(key, slots);
    }

    fn finish_clip(&mut self, errors: &mut Diagnostics) {
        if let Some((clip, token)) = self.clip.take() {
            if clip.frames.is_empty() {
                errors.at(&token, format!("clip {} has no frames", clip.name));
            }
            self.set.clips.insert(clip.name.clone(), Arc::new(clip));
        }
    }

    fn finish_costume(&mut self) {
        if let Some(costume) = self.costume.take() {
            self.set
                .costumes
                .insert(costume.name.clone(), Arc::new(costume));
        }
    }

    /// Puts the named clips into the costumes' animation slots.
    fn resolve(&mut self, errors: &mut Diagnostics) {
        for p in std::mem::take(&mut self.pending) {
            let name = word(&p.token);
            let Some(clip) = self.set.clips.get(&name).cloned() else {
                errors.at(&p.token, format!("there is no clip named {name}"));
                continue;
            };
            let slot = self
                .set
                .costumes
                .get_mut(&p.costume)
                .and_then(|c| Arc::make_mut(c).animations.get_mut(&p.key))
                .and_then(|slots| slots.get_mut(p.limb));
            match slot {
                Some(slot) => *slot = Some(clip),
                // A later costume of the same name, with fewer limbs,
                // replaced the one this line was written for (found by
                // fuzzing: it indexed past the limbs).
                None => errors.at(
                    &p.token,
                    format!(
                        "costume {} has no limb {} for clip {name} (is the costume defined twice?)",
                        p.costume,
                        p.limb + 1
                    ),
                ),
            }
        }
    }
}

fn word(t: &Token) -> String {
    match &t.tok {
        Tok::Word(w) => w.clone(),
        _ => String::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const HERO: &str = "\
# the hero
sheet \"hero.png\" 16 24
clip walk_e loop
frame 0 6 footstep
frame 1 6
costume hero
limb legs -8 -12
limb head -8 -24
anim walk east legs=walk_e head=head_e
clip head_e pingpong
frame 8 12
cycle 32 39 8 pingpong blend
cycle 40 47 2.5
";

    /// Every kind of statement, clips named before or after their use.
    #[test]
    fn parses_a_file() {
        let set = AnimSet::parse("hero.anim", HERO, Path::new("assets")).unwrap();
        let sheet = set.sheet.as_ref().unwrap();
        assert_eq!(sheet.path, Path::new("assets/hero.png"));
        assert_eq!(sheet.cel_size, UVec2::new(16, 24));
        let walk = set.clip("walk_e").unwrap();
        assert_eq!(walk.mode, PlayMode::Loop);
        assert_eq!(walk.frames.len(), 2);
        assert_eq!(walk.frames[0].event.as_deref(), Some("footstep"));
        assert_eq!(set.clip("head_e").unwrap().mode, PlayMode::PingPong);
        let hero = set.costume("hero").unwrap();
        assert_eq!(hero.limbs[1].offset, Vec2::new(-8.0, -24.0));
        let (clips, mirrored) = hero.clips("walk", Direction::West).unwrap();
        assert!(mirrored);
        assert_eq!(clips[1].as_ref().unwrap().name, "head_e");
        assert_eq!(set.cycles.len(), 2);
        assert_eq!(set.cycles[0].mode, CycleMode::PingPong);
        assert!(set.cycles[0].blend);
        assert_eq!(
            (set.cycles[1].rate, set.cycles[1].mode),
            (2.5, CycleMode::Forward)
        );
    }

    /// Errors name the line and column, all of them at once.
    #[test]
    fn reports_every_error() {
        let text = "\
frame 0 6
clip walk sideways
clip run loop
frame 0 zero
costume c
limb arm 0 0
anim wave up arm=run
anim wave east leg=run arm=nothing
cycle 10 5 1
dance
";
        let err = AnimSet::parse("bad.anim", text, Path::new("")).unwrap_err();
        let got = err.places();
        assert_eq!(
            got,
            [
                (1, 1),
                (2, 11),
                (3, 6),
                (4, 9),
                (7, 11),
                (8, 16),
                (8, 28),
                (9, 10),
                (10, 1)
            ],
            "{err}"
        );
        let text = err.to_string();
        assert!(
            text.starts_with(
                "bad.anim:1:1: a frame needs a `clip` line above it\n    frame 0 6\n    ^^^^^"
            ),
            "{text}"
        );
        assert!(
            text.contains("bad.anim:8:28: there is no clip named nothing"),
            "{text}"
        );
    }
}
