//! Recorded commands and input read from a file (the format is on
//! [`Commands`]).

use std::fmt::Write as _;
use std::path::Path;

use glam::{UVec2, Vec2, Vec3};

use super::goal::Goal;
use super::stage::Stage;
use crate::anim::Direction;
use crate::input::{Control, InputEvent};
use crate::source::SourceError;
use crate::source::{Cursor, Diagnostics, Tok, lex};

/// A goal for an actor at a tick.
#[derive(Clone, Debug, PartialEq)]
pub struct Command {
    /// When.
    pub tick: u64,
    /// Who (by name).
    pub actor: String,
    /// What.
    pub goal: Goal,
}

/// A line a game checks when a replay ends (`expect carrying apple`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Expectation {
    /// Its line in the file.
    pub line: usize,
    /// The words after `expect`, as written.
    pub words: Vec<String>,
}

/// Recorded goals and input, in tick order: one file format for
/// walkthroughs, replays and regression tests.
///
/// A line is a tick and either an actor's goal or an input event (the
/// words `window`, `cursor`, `press`, `release`, `wheel` and `end` are
/// input, so no actor may have those names); `expect` lines say what the game
/// must show when the run ends, in words the game defines. `#` starts a
/// comment.
///
/// ```text
/// # tick  actor  goal
/// 0    hero  walk 300 200
/// 90   hero  run 100 220
/// 200  hero  pickup apple
/// 260  hero  use key gate
/// 300  hero  give apple farmer
/// 320  hero  face north
/// 330  hero  say "Hello!" 90
/// 420  hero  reach 12 1.6 4      # a 3D point: x, height, and the floor's y
/// # tick  input (what the app records: physical pixels of the window)
/// 0    window 1280 720 1     # inner size and scale factor
/// 30   cursor 320 492
/// 30   press MouseLeft       # MouseLeft, MouseRight, MouseMiddle, or a
/// 31   release MouseLeft     #   key: KeyM, F3, Space, ArrowLeft...
/// 40   wheel 0 -1            # lines, x and y
/// 600  end                   # the recorded run stopped here
/// expect ended
/// ```
///
/// ```
/// use zoetrope::behaviour::Commands;
/// use zoetrope::{Control, InputEvent, KeyCode};
///
/// let c = Commands::parse("walk.replay", "5 press KeyM\n0 hero walk 10 20\nexpect ended\n")?;
/// assert_eq!(c.input, [(5, InputEvent::Press(Control::Key(KeyCode::KeyM)))]);
/// assert_eq!((c.list.len(), c.end(), c.expect[0].words.join(" ")), (1, 5, "ended".into()));
/// // What a recording writes reads back the same.
/// assert_eq!(Commands::parse("again", &c.input_text())?.input, c.input);
/// # Ok::<(), zoetrope::source::SourceError>(())
/// ```
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Commands {
    /// The goals, sorted by tick (file order within a tick).
    pub list: Vec<Command>,
    /// The input events, sorted by tick (file order within a tick).
    pub input: Vec<(u64, InputEvent)>,
    /// The `expect` lines, in file order.
    pub expect: Vec<Expectation>,
    /// The tick of the last `end` line: where the recorded run stopped.
    pub stop: Option<u64>,
}

impl Commands {
    /// Reads a command file.
    pub fn load(path: impl AsRef<Path>) -> Result<Commands, SourceError> {
        let (name, text) = crate::source::read(path.as_ref())?;
        Commands::parse(&name, &text)
    }

    /// Parses command text; `file` names it in messages.
    pub fn parse(file: &str, text: &str) -> Result<Commands, SourceError> {
        let mut errors = Diagnostics::default();
        let (mut list, mut input, mut expect) = (Vec::new(), Vec::new(), Vec::new());
        let mut stop = None;
        for (i, line) in crate::source::lines(text) {
            let tokens = lex(i + 1, line, &mut errors);
            if tokens.is_empty() {
                continue;
            }
            let mut c = Cursor::new(&tokens, i + 1, line);
            if tokens[0].keyword().as_deref() == Some("EXPECT") {
                c.next();
                let mut words = Vec::new();
                while let Some(t) = c.next() {
                    words.push(match &t.tok {
                        Tok::Word(w) | Tok::Str(w) => w.clone(),
                        Tok::Num(n) => n.to_string(),
                        _ => continue,
                    });
                }
                if words.is_empty() {
                    errors.at(
                        &tokens[0],
                        "expect needs what to expect, e.g. `expect ended`",
                    );
                }
                expect.push(Expectation { line: i + 1, words });
                continue;
            }
            match line_item(&mut c, &mut errors) {
                Some(Item::Goal(cmd)) => {
                    c.end(&mut errors);
                    list.push(cmd);
                }
                Some(Item::Input(tick, event)) => {
                    c.end(&mut errors);
                    input.push((tick, event));
                }
                Some(Item::Stop(tick)) => {
                    c.end(&mut errors);
                    stop = stop.max(Some(tick));
                }
                None => {}
            }
        }
        list.sort_by_key(|c: &Command| c.tick);
        input.sort_by_key(|(tick, _)| *tick);
        errors.finish(
            file,
            text,
            Commands {
                list,
                input,
                expect,
                stop,
            },
        )
    }

    /// The input events due at `tick`, in order.
    pub fn input_at(&self, tick: u64) -> impl Iterator<Item = InputEvent> + '_ {
        let from = self.input.partition_point(|(t, _)| *t < tick);
        self.input[from..]
            .iter()
            .take_while(move |(t, _)| *t == tick)
            .map(|(_, e)| *e)
    }

    /// The input events as lines of this format (what a recording
    /// writes): numbers in the shortest form that reads back exactly.
    pub fn input_text(&self) -> String {
        let mut out = input_lines(&self.input);
        if let Some(t) = self.stop {
            let _ = writeln!(out, "{t} end");
        }
        out
    }

    /// Gives `stage` the commands due at `tick`; unknown actors are
    /// skipped (the file was checked against another stage).
    pub fn issue(&self, tick: u64, stage: &mut Stage) {
        let from = self.list.partition_point(|c| c.tick < tick);
        for c in self.list[from..].iter().take_while(|c| c.tick == tick) {
            if let Some(id) = stage.actor(&c.actor) {
                stage.command(id, c.goal.clone());
            }
        }
    }

    /// The last tick with a goal, an input event or an `end` line.
    pub fn end(&self) -> u64 {
        let goals = self.list.last().map_or(0, |c| c.tick);
        let input = self.input.last().map_or(0, |(t, _)| *t);
        goals.max(input).max(self.stop.unwrap_or(0))
    }
}

/// Input events as lines of the format (see [`Commands`]), in order:
/// what a recording writes as the run goes.
pub(crate) fn input_lines(events: &[(u64, InputEvent)]) -> String {
    let mut out = String::new();
    for (tick, e) in events {
        let _ = match e {
            InputEvent::Window { size, scale } => {
                writeln!(out, "{tick} window {} {} {scale}", size.x, size.y)
            }
            InputEvent::Cursor(p) => writeln!(out, "{tick} cursor {} {}", p.x, p.y),
            InputEvent::Press(c) | InputEvent::Release(c) => match c.name() {
                Some(name) => {
                    let verb = if matches!(e, InputEvent::Press(_)) {
                        "press"
                    } else {
                        "release"
                    };
                    writeln!(out, "{tick} {verb} {name}")
                }
                None => Ok(()),
            },
            InputEvent::Wheel(d) => writeln!(out, "{tick} wheel {} {}", d.x, d.y),
        };
    }
    out
}

/// Command text without a file (named `<commands>` in messages).
impl std::str::FromStr for Commands {
    type Err = SourceError;

    fn from_str(text: &str) -> Result<Commands, SourceError> {
        Commands::parse("<commands>", text)
    }
}

/// What one line holds.
enum Item {
    Goal(Command),
    Input(u64, InputEvent),
    Stop(u64),
}

/// The largest window side an input file may give, in pixels: far past
/// any display, small enough that nothing sized by it overflows.
const MAX_WINDOW_SIDE: i64 = 1 << 16;

fn line_item(c: &mut Cursor<'_>, errors: &mut Diagnostics) -> Option<Item> {
    let tick = c.integer("the tick", 0..=i64::from(u32::MAX), errors)? as u64;
    let who = c.word(
        "an actor's name, or input (window, cursor, press, release, wheel)",
        errors,
    )?;
    let pair = |c: &mut Cursor<'_>, errors: &mut Diagnostics, a: &str, b: &str| {
        let x = c.number(a, errors)?;
        let y = c.number(b, errors)?;
        Some(Vec2::new(x as f32, y as f32))
    };
    let event = match who.keyword()?.as_str() {
        "END" => return Some(Item::Stop(tick)),
        "WINDOW" => {
            let w = c.integer("the width in pixels", 1..=MAX_WINDOW_SIDE, errors)?;
            let h = c.integer("the height in pixels", 1..=MAX_WINDOW_SIDE, errors)?;
            let at = c.peek();
            let scale = c.number("the scale factor", errors)?;
            if !(scale > 0.0 && scale <= 16.0) {
                if let Some(t) = at {
                    errors.at(
                        t,
                        format!("the scale factor {scale} is not above 0 and at most 16"),
                    );
                }
                return None;
            }
            InputEvent::Window {
                size: UVec2::new(w as u32, h as u32),
                scale: scale as f32,
            }
        }
        "CURSOR" => InputEvent::Cursor(pair(c, errors, "x", "y")?),
        "WHEEL" => InputEvent::Wheel(pair(c, errors, "x lines", "y lines")?),
        kw @ ("PRESS" | "RELEASE") => {
            let t = c.word("a button or key (MouseLeft, KeyM, F3...)", errors)?;
            let control = match &t.tok {
                Tok::Word(w) => Control::parse(w),
                _ => None,
            };
            let Some(control) = control else {
                errors.at(
                    t,
                    format!(
                        "{} is not a button or key; use MouseLeft, MouseRight, MouseMiddle, \
                         or a key such as KeyM, Digit1, F3, Space, Enter, ArrowLeft",
                        t.describe()
                    ),
                );
                return None;
            };
            if kw == "PRESS" {
                InputEvent::Press(control)
            } else {
                InputEvent::Release(control)
            }
        }
        _ => return command(tick, name(who), c, errors).map(Item::Goal),
    };
    Some(Item::Input(tick, event))
}

fn command(
    tick: u64,
    actor: String,
    c: &mut Cursor<'_>,
    errors: &mut Diagnostics,
) -> Option<Command> {
    let verb = c.word(
        "a goal (walk, run, face, pickup, use, give, say, reach)",
        errors,
    )?;
    let point = |c: &mut Cursor<'_>, errors: &mut Diagnostics| -> Option<Vec2> {
        let x = c.number("x", errors)?;
        let y = c.number("y", errors)?;
        Some(Vec2::new(x as f32, y as f32))
    };
    let goal = match verb.keyword()?.as_str() {
        "WALK" => Goal::WalkTo(point(c, errors)?),
        "RUN" => Goal::RunTo(point(c, errors)?),
        "FACE" => {
            let t = c.word("a direction (north, south, east, west)", errors)?;
            match Direction::parse(&name(t)) {
                Some(d) => Goal::Face(d),
                None => {
                    errors.at(
                        t,
                        format!(
                            "{} is not a direction; use north, south, east or west",
                            t.describe()
                        ),
                    );
                    return None;
                }
            }
        }
        "PICKUP" => Goal::PickUp(name(c.word("the item's name", errors)?)),
        "USE" => {
            let item = name(c.word("the item's name", errors)?);
            let target = name(c.word("what to use it on", errors)?);
            Goal::Use { item, target }
        }
        "GIVE" => {
            let item = name(c.word("the item's name", errors)?);
            let to = name(c.word("who gets it", errors)?);
            Goal::Give { item, to }
        }
        "REACH" => {
            let (x, y) = (c.number("x", errors)?, c.number("height", errors)?);
            let z = c.number("the floor's y", errors)?;
            Goal::ReachFor(Vec3::new(x as f32, y as f32, z as f32))
        }
        "SAY" => {
            let text = c.string("the words in quotes", errors)?.to_owned();
            let ticks = c.integer("for how many ticks", 1..=i64::from(u32::MAX), errors)? as u32;
            Goal::Say { text, ticks }
        }
        _ => {
            errors.at(
                verb,
                format!(
                    "unknown goal {}; expected walk, run, face, pickup, use, give, say or reach",
                    verb.describe()
                ),
            );
            return None;
        }
    };
    Some(Command { tick, actor, goal })
}

fn name(t: &crate::source::Token) -> String {
    match &t.tok {
        Tok::Word(w) => w.clone(),
        _ => String::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every goal, sorted by tick; errors at their tokens.
    #[test]
    fn parses_and_reports() {
        let text =
            "30 hero pickup apple\n0 hero walk 10 20\n40 hero say \"Hi\" 60\n50 hero face north\n";
        let c = Commands::parse("w.replay", text).unwrap();
        assert_eq!(c.list[0].goal, Goal::WalkTo(Vec2::new(10.0, 20.0)));
        assert_eq!(c.list[1].goal, Goal::PickUp("apple".into()));
        assert_eq!(
            c.list[2].goal,
            Goal::Say {
                text: "Hi".into(),
                ticks: 60
            }
        );
        assert_eq!(c.list[3].goal, Goal::Face(Direction::North));
        assert_eq!(c.end(), 50);
        let err = Commands::parse(
            "w.replay",
            "x hero walk 1 2\n5 hero fly 1 2\n5 hero face up\n",
        )
        .unwrap_err();
        let at = err.places();
        assert_eq!(at, [(1, 1), (2, 8), (3, 13)], "{err}");
    }
}
