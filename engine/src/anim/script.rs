//! Linear-list animation scripts: parsing (the grammar is on [`Script`]).

use std::collections::HashMap;
use std::path::Path;

use glam::Vec2;

use super::ease::Ease;
use super::palette::CycleMode;
use crate::source::{Cursor, Diagnostics, SourceError, Tok, Token, lex};

/// A parsed script.
///
/// Linear-list animation scripts, after the textbook's notation:
///
/// ```text
/// 30, 50 A ROTATE "TREE", 3 BY 45
/// ```
///
/// — between frames 30 and 50 rotate the object TREE about axis 3 by 45
/// degrees, the amount at each frame taken from table A. Frames are fixed
/// ticks counted from the script's start.
///
/// # Grammar
///
/// One statement a line; `#` starts a comment; keywords and table names
/// are case-insensitive, object names (in quotes) are not.
///
/// ```text
/// line      = [ statement | table ] [ "#" comment ]
/// table     = "TABLE" NAME "=" weight { "," weight }
/// statement = FRAME "," FRAME [ NAME ] action       # start, end (end >= start), table
/// action    = "ROTATE" OBJECT "," AXIS "BY" degrees  # AXIS 1 = x, 2 = y, 3 = z (in the picture plane)
///           | "MOVE" OBJECT "BY" dx "," dy
///           | "SCALE" OBJECT "BY" factor [ "," factor_y ]
///           | "FADE" OBJECT "TO" alpha                # 0 (gone) to 1 (opaque)
///           | "SHOW" OBJECT | "HIDE" OBJECT          # at the start frame
///           | "PLAY" OBJECT "," CLIP                  # starts a cel clip (an event)
///           | "CYCLE" PALETTE "," low "," high "BY" rate [ MODE ]   # palette range, steps/s
///           | "MORPH" OBJECT "TO" OBJECT              # polygon in-betweens
///           | "ZOOM" "BY" factor | "PAN" "BY" dx "," dy | "TILT" "BY" degrees   # camera
///           | "SOUND" NAME_STRING                     # an event for the audio layer
/// ```
///
/// **Tables** space an action's amount over its frames. The built-in ones
/// are the easing curves: `LINEAR` (the default), `EASEIN`, `EASEOUT`,
/// `EASE`, `QUADIN`, `QUADOUT`, `QUAD`, `CUBICIN`, `CUBICOUT`, `CUBIC`,
/// `HOLD`. A script's own table lists relative amounts per frame,
/// stretched over the statement's frames: `TABLE A = 1, 2, 3, 2, 1` starts
/// slowly, peaks midway and slows down again. A table may be defined
/// anywhere in the file.
///
/// **Order.** Statements carry their own frames, so statements on different
/// objects or at different times may come in any order. The actions on one
/// object are applied in order of their start frame; two starting on the
/// same frame compose in file order (a ROTATE then a MOVE is not a MOVE then
/// a ROTATE). Rotations and scales turn about the object's centre, where
/// earlier actions have carried it.
///
/// Every error of a file is reported at once, each with
/// `file:line:column`, the line, and a caret under the offending token.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Script {
    /// The statements, in file order.
    pub statements: Vec<Statement>,
}

/// One timed action.
#[derive(Clone, Debug, PartialEq)]
pub struct Statement {
    /// First frame.
    pub start: u32,
    /// Last frame (at least `start`).
    pub end: u32,
    /// How the amount is spread over the frames.
    pub spacing: Spacing,
    /// What happens.
    pub action: Action,
    /// The line it came from (1-based).
    pub line: usize,
}

/// How an action's amount is spread over its frames.
#[derive(Clone, Debug, PartialEq)]
pub enum Spacing {
    /// A built-in curve.
    Ease(Ease),
    /// A table of relative amounts per frame, from the script.
    Table(Vec<f32>),
}

impl Spacing {
    /// Fraction of the amount done `k` frames into `n` (both whole).
    pub fn progress(&self, k: u32, n: u32) -> f32 {
        if n == 0 || k >= n {
            return 1.0;
        }
        match self {
            Spacing::Ease(e) => e.apply(k as f32 / n as f32),
            Spacing::Table(w) if w.is_empty() => k as f32 / n as f32,
            Spacing::Table(w) => {
                // Frame j (1..=n) takes the weight of the table entry at the
                // middle of its share of the table.
                let weight = |j: u32| {
                    let at = ((j as f32 - 0.5) / n as f32 * w.len() as f32) as usize;
                    w[at.min(w.len() - 1)]
                };
                let total: f32 = (1..=n).map(weight).sum();
                if total <= 0.0 {
                    return 1.0;
                }
                (1..=k).map(weight).sum::<f32>() / total
            }
        }
    }
}

/// A rotation axis: 1 = x, 2 = y, 3 = z (the picture plane's normal).
pub type Axis = u8;

/// What a statement does.
#[derive(Clone, Debug, PartialEq)]
pub enum Action {
    /// Rotates an object about an axis through its centre.
    Rotate {
        /// The object.
        object: String,
        /// 1, 2 or 3.
        axis: Axis,
        /// Degrees in all.
        degrees: f32,
    },
    /// Moves an object.
    Move {
        /// The object.
        object: String,
        /// Distance in all.
        by: Vec2,
    },
    /// Scales an object about its centre.
    Scale {
        /// The object.
        object: String,
        /// Factor in all, per axis.
        by: Vec2,
    },
    /// Changes an object's opacity.
    Fade {
        /// The object.
        object: String,
        /// Final alpha, 0 to 1.
        to: f32,
    },
    /// Shows an object from the start frame.
    Show {
        /// The object.
        object: String,
    },
    /// Hides an object from the start frame.
    Hide {
        /// The object.
        object: String,
    },
    /// Starts a cel clip on an object (an event at the start frame).
    Play {
        /// The object.
        object: String,
        /// The clip's name.
        clip: String,
    },
    /// Cycles a palette range while the statement lasts.
    Cycle {
        /// The palette's name.
        palette: String,
        /// First entry.
        low: u8,
        /// Last entry.
        high: u8,
        /// Steps per second.
        rate: f32,
        /// How it moves.
        mode: CycleMode,
    },
    /// In-betweens an object's polygon into another object's.
    Morph {
        /// The object whose polygon changes.
        object: String,
        /// The object whose polygon it becomes.
        to: String,
    },
    /// Multiplies the camera's zoom.
    Zoom {
        /// Factor in all.
        by: f32,
    },
    /// Moves the camera's centre.
    Pan {
        /// Distance in all, in world units.
        by: Vec2,
    },
    /// Rolls the camera.
    Tilt {
        /// Degrees in all.
        degrees: f32,
    },
    /// Asks the audio layer for a sound (an event at the start frame).
    Sound {
        /// The sound's name.
        name: String,
    },
}

impl Action {
    /// The object the action changes, if it changes one.
    pub fn object(&self) -> Option<&str> {
        match self {
            Action::Rotate { object, .. }
            | Action::Move { object, .. }
            | Action::Scale { object, .. }
            | Action::Fade { object, .. }
            | Action::Show { object }
            | Action::Hide { object }
            | Action::Play { object, .. }
            | Action::Morph { object, .. } => Some(object),
            _ => None,
        }
    }
}

const ACTIONS: &str =
    "ROTATE, MOVE, SCALE, FADE, SHOW, HIDE, PLAY, CYCLE, MORPH, ZOOM, PAN, TILT or SOUND";
const ACTION_WORDS: [&str; 13] = [
    "ROTATE", "MOVE", "SCALE", "FADE", "SHOW", "HIDE", "PLAY", "CYCLE", "MORPH", "ZOOM", "PAN",
    "TILT", "SOUND",
];

/// The largest frame number a script may use (about 19 hours at 60 Hz).
pub const MAX_FRAME: i64 = 1 << 22;

impl Script {
    /// Reads and parses a script file.
    pub fn load(path: impl AsRef<Path>) -> Result<Script, SourceError> {
        let (name, text) = crate::source::read(path.as_ref())?;
        Script::parse(&name, &text)
    }

    /// Parses script text; `file` names it in messages.
    pub fn parse(file: &str, text: &str) -> Result<Script, SourceError> {
        let mut errors = Diagnostics::default();
        let mut tables: HashMap<String, Vec<f32>> = HashMap::new();
        // Statements whose table is named, resolved once all tables are known.
        let mut named: Vec<(usize, Token)> = Vec::new();
        let mut script = Script::default();
        for (i, line) in crate::source::lines(text) {
            let tokens = lex(i + 1, line, &mut errors);
            if tokens.is_empty() {
                continue;
            }
            let mut c = Cursor::new(&tokens, i + 1, line);
            if tokens[0].keyword().as_deref() == Some("TABLE") {
                c.next();
                if let Some((name, weights)) = table(&mut c, &mut errors) {
                    let key = name.keyword().unwrap_or_default();
                    if Ease::parse(&key).is_some() || tables.contains_key(&key) {
                        errors.at(name, format!("table {key} is already defined"));
                    } else {
                        tables.insert(key, weights);
                    }
                }
                continue;
            }
            if let Some((st, table_name)) = statement(&mut c, i + 1, &mut errors) {
                if let Some(t) = table_name {
                    named.push((script.statements.len(), t));
                }
                script.statements.push(st);
            }
        }
        for (index, token) in named {
            let key = token.keyword().unwrap_or_default();
            let spacing = match Ease::parse(&key) {
                Some(e) => Spacing::Ease(e),
                None => match tables.get(&key) {
                    Some(w) => Spacing::Table(w.clone()),
                    None => {
                        errors.at(
                            &token,
                            format!("there is no table {key}; define it with `TABLE {key} = 1, 2, 1` or use LINEAR, EASEIN, EASEOUT, EASE"),
                        );
                        continue;
                    }
                },
            };
            script.statements[index].spacing = spacing;
        }
        errors.finish(file, text, script)
    }

    /// The last frame any statement uses.
    pub fn end(&self) -> u32 {
        self.statements.iter().map(|s| s.end).max().unwrap_or(0)
    }
}

/// `NAME = w, w, ...` after `TABLE`.
fn table<'a>(c: &mut Cursor<'a>, errors: &mut Diagnostics) -> Option<(&'a Token, Vec<f32>)> {
    let name = c.word("the table's name", errors)?;
    c.punct(Tok::Equals, "`=`", errors)?;
    let mut weights = Vec::new();
    loop {
        let at = c.peek();
        let w = c.number("a relative amount", errors)?;
        if w < 0.0 {
            errors.at(at?, "table amounts cannot be negative");
            return None;
        }
        weights.push(w as f32);
        if !c.eat(&Tok::Comma) {
            break;
        }
    }
    if weights.iter().all(|&w| w == 0.0) {
        errors.at(name, "a table needs an amount above 0");
        return None;
    }
    c.end(errors);
    Some((name, weights))
}

/// One statement; the table token is returned for resolving later.
fn statement<'a>(
    c: &mut Cursor<'a>,
    line: usize,
    errors: &mut Diagnostics,
) -> Option<(Statement, Option<Token>)> {
    let start_token = c.peek();
    let start = c.integer("the start frame", 0..=MAX_FRAME, errors)? as u32;
    c.punct(Tok::Comma, "`,` and the end frame", errors)?;
    let end_token = c.peek();
    let end = c.integer("the end frame", 0..=MAX_FRAME, errors)? as u32;
    if end < start {
        errors.at(
            end_token?,
            format!("the end frame {end} comes before the start frame {start}"),
        );
        let _ = start_token;
        return None;
    }
    let mut word = c.word(&format!("an action ({ACTIONS})"), errors)?;
    let mut table = None;
    if !ACTION_WORDS.contains(&word.keyword()?.as_str()) {
        // A table name, then the action.
        if c.peek()
            .and_then(Token::keyword)
            .is_some_and(|k| ACTION_WORDS.contains(&k.as_str()))
        {
            table = Some(word.clone());
            word = c.word("an action", errors)?;
        } else {
            errors.at(
                word,
                format!("unknown action {}; expected {ACTIONS}", word.describe()),
            );
            return None;
        }
    }
    let object = |c: &mut Cursor<'a>, errors: &mut Diagnostics| -> Option<String> {
        c.string("an object name in quotes", errors)
            .map(str::to_owned)
    };
    let vec2 = |c: &mut Cursor<'a>, errors: &mut Diagnostics| -> Option<Vec2> {
        let x = c.number("an x amount", errors)?;
        c.punct(Tok::Comma, "`,` and a y amount", errors)?;
        let y = c.number("a y amount", errors)?;
        Some(Vec2::new(x as f32, y as f32))
    };
    let action = match word.keyword()?.as_str() {
        "ROTATE" => {
            let object = object(c, errors)?;
            c.punct(Tok::Comma, "`,` and an axis (1, 2 or 3)", errors)?;
            let axis = c.integer("an axis", 1..=3, errors)? as Axis;
            c.keyword("BY", errors)?;
            let degrees = c.number("an angle in degrees", errors)? as f32;
            Action::Rotate {
                object,
                axis,
                degrees,
            }
        }
        "MOVE" => {
            let object = object(c, errors)?;
            c.keyword("BY", errors)?;
            Action::Move {
                object,
                by: vec2(c, errors)?,
            }
        }
        "SCALE" => {
            let object = object(c, errors)?;
            c.keyword("BY", errors)?;
            let x = c.number("a scale factor", errors)? as f32;
            let y = if c.eat(&Tok::Comma) {
                c.number("a y scale factor", errors)? as f32
            } else {
                x
            };
            Action::Scale {
                object,
                by: Vec2::new(x, y),
            }
        }
        "FADE" => {
            let object = object(c, errors)?;
            c.keyword("TO", errors)?;
            let at = c.peek();
            let to = c.number("an alpha from 0 to 1", errors)? as f32;
            if !(0.0..=1.0).contains(&to) {
                errors.at(at?, "alpha must be from 0 (gone) to 1 (opaque)");
                return None;
            }
            Action::Fade { object, to }
        }
        "SHOW" => Action::Show {
            object: object(c, errors)?,
        },
        "HIDE" => Action::Hide {
            object: object(c, errors)?,
        },
        "PLAY" => {
            let object = object(c, errors)?;
            c.punct(Tok::Comma, "`,` and a clip name", errors)?;
            let clip = c.string("a clip name in quotes", errors)?.to_owned();
            Action::Play { object, clip }
        }
        "CYCLE" => {
            let palette = c.string("a palette name in quotes", errors)?.to_owned();
            c.punct(Tok::Comma, "`,` and the first entry", errors)?;
            let low = c.integer("the first palette entry", 0..=255, errors)?;
            c.punct(Tok::Comma, "`,` and the last entry", errors)?;
            let high = c.integer("the last palette entry", low..=255, errors)?;
            c.keyword("BY", errors)?;
            let rate = c.number("a rate in steps per second", errors)? as f32;
            let mode = match c.peek() {
                None => CycleMode::Forward,
                Some(t) => match t.keyword().as_deref().and_then(CycleMode::parse) {
                    Some(m) => {
                        c.next();
                        m
                    }
                    None => {
                        c.expected("a mode (forward, reverse, pingpong, sine1, sine2)", errors);
                        return None;
                    }
                },
            };
            Action::Cycle {
                palette,
                low: low as u8,
                high: high as u8,
                rate,
                mode,
            }
        }
        "MORPH" => {
            let object = object(c, errors)?;
            c.keyword("TO", errors)?;
            Action::Morph {
                object,
                to: c.string("the target object in quotes", errors)?.to_owned(),
            }
        }
        "ZOOM" => {
            c.keyword("BY", errors)?;
            let at = c.peek();
            let by = c.number("a zoom factor", errors)? as f32;
            if by <= 0.0 {
                errors.at(at?, "a zoom factor must be above 0");
                return None;
            }
            Action::Zoom { by }
        }
        "PAN" => {
            c.keyword("BY", errors)?;
            Action::Pan {
                by: vec2(c, errors)?,
            }
        }
        "TILT" => {
            c.keyword("BY", errors)?;
            Action::Tilt {
                degrees: c.number("an angle in degrees", errors)? as f32,
            }
        }
        "SOUND" => Action::Sound {
            name: c.string("a sound name in quotes", errors)?.to_owned(),
        },
        _ => unreachable!("ACTION_WORDS lists every action"),
    };
    c.end(errors);
    Some((
        Statement {
            start,
            end,
            spacing: Spacing::Ease(Ease::Linear),
            action,
            line,
        },
        table,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The seed's statement, and one of every action.
    #[test]
    fn parse_tree() {
        let text = r#"
# the seed's example
30, 50 A ROTATE "TREE", 2 BY 45
TABLE A = 1, 2, 1
0, 10 move "bird" by 5, -2.5
0,0 SHOW "sun"
5, 9 EASE SCALE "sun" BY 2
1, 2 FADE "sun" TO 0.5
3, 3 HIDE "x"
0, 20 PLAY "bird", "flap"
0, 600 CYCLE "sky", 16, 31 BY 8 PINGPONG
10, 40 MORPH "a" TO "b"
0, 30 ZOOM BY 2
0, 30 PAN BY 10, 0
0, 30 TILT BY 5
12, 12 SOUND "chirp"
"#;
        let s = Script::parse("t.script", text).unwrap();
        assert_eq!(s.statements.len(), 13);
        assert_eq!(
            s.statements[0],
            Statement {
                start: 30,
                end: 50,
                spacing: Spacing::Table(vec![1.0, 2.0, 1.0]),
                action: Action::Rotate {
                    object: "TREE".into(),
                    axis: 2,
                    degrees: 45.0
                },
                line: 3,
            }
        );
        assert_eq!(
            s.statements[1].action,
            Action::Move {
                object: "bird".into(),
                by: Vec2::new(5.0, -2.5)
            }
        );
        assert_eq!(s.statements[3].spacing, Spacing::Ease(Ease::SineInOut));
        assert_eq!(
            s.statements[3].action,
            Action::Scale {
                object: "sun".into(),
                by: Vec2::splat(2.0)
            }
        );
        assert_eq!(
            s.statements[7].action,
            Action::Cycle {
                palette: "sky".into(),
                low: 16,
                high: 31,
                rate: 8.0,
                mode: CycleMode::PingPong
            }
        );
        assert_eq!(
            s.statements[12].action,
            Action::Sound {
                name: "chirp".into()
            }
        );
        assert_eq!(s.end(), 600);
    }

    /// Every error of a file, each at its token.
    #[test]
    fn error_positions() {
        let text = r#"30, 50 A ROTATE "TREE", 4 BY 45
10, 5 MOVE "x" BY 1, 1
0, 10 SPIN "x"
0, 10 MOVE "x" BY 1
0, 10 FADE "x" TO 2
0, 10 B MOVE "x" BY 1, 2
TABLE C = 0, 0
0, 1 SOUND "a" "b"
"#;
        let err = Script::parse("bad.script", text).unwrap_err();
        let at = err.places();
        assert_eq!(
            at,
            [
                (1, 25),
                (2, 5),
                (3, 7),
                (4, 20),
                (5, 19),
                (6, 7),
                (7, 7),
                (8, 16)
            ],
            "{err}"
        );
        let text = err.to_string();
        assert!(
            text.contains("bad.script:1:25: expected an axis: a whole number from 1 to 3\n    30, 50 A ROTATE \"TREE\", 4 BY 45\n                            ^"),
            "{text}"
        );
        assert!(
            text.contains("bad.script:6:7: there is no table B"),
            "{text}"
        );
    }

    /// A table spreads the amount: 1, 2, 1 over 4 frames.
    #[test]
    fn table_progress() {
        let t = Spacing::Table(vec![1.0, 2.0, 1.0]);
        let p: Vec<f32> = (0..=4).map(|k| t.progress(k, 4)).collect();
        // Frames take weights 1, 2, 2, 1 (the middle entry spans two).
        assert_eq!(p, [0.0, 1.0 / 6.0, 0.5, 5.0 / 6.0, 1.0]);
        assert_eq!(Spacing::Ease(Ease::Linear).progress(1, 4), 0.25);
        assert_eq!(Spacing::Ease(Ease::Linear).progress(0, 0), 1.0);
        // An empty table (only code can make one) spreads evenly.
        assert_eq!(Spacing::Table(Vec::new()).progress(1, 4), 0.25);
    }
}
