//! Recorded commands read from a file (the format is on [`Commands`]).

use std::path::Path;

use glam::Vec2;

use super::stage::{Goal, Stage};
use crate::anim::source::{Cursor, Diagnostics, Tok, lex};
use crate::anim::{Direction, SourceError};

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

/// Commands in tick order.
///
/// Recorded commands: goals given to actors at chosen ticks, read from a
/// file, so a walkthrough replays exactly.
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
/// ```
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Commands {
    /// The commands, sorted by tick (file order within a tick).
    pub list: Vec<Command>,
}

impl Commands {
    /// Reads a command file.
    pub fn load(path: impl AsRef<Path>) -> Result<Commands, SourceError> {
        let (name, text) = crate::anim::source::read(path.as_ref())?;
        Commands::parse(&name, &text)
    }

    /// Parses command text; `file` names it in messages.
    pub fn parse(file: &str, text: &str) -> Result<Commands, SourceError> {
        let mut errors = Diagnostics::default();
        let mut list = Vec::new();
        for (i, line) in crate::anim::source::lines(text) {
            let tokens = lex(i + 1, line, &mut errors);
            if tokens.is_empty() {
                continue;
            }
            let mut c = Cursor::new(&tokens, i + 1, line);
            if let Some(cmd) = command(&mut c, &mut errors) {
                c.end(&mut errors);
                list.push(cmd);
            }
        }
        list.sort_by_key(|c: &Command| c.tick);
        errors.finish(file, text, Commands { list })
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

    /// The last tick with a command.
    pub fn end(&self) -> u64 {
        self.list.last().map_or(0, |c| c.tick)
    }
}

fn command(c: &mut Cursor<'_>, errors: &mut Diagnostics) -> Option<Command> {
    let tick = c.integer("the tick", 0..=i64::from(u32::MAX), errors)? as u64;
    let actor = name(c.word("the actor's name", errors)?);
    let verb = c.word("a goal (walk, run, face, pickup, use, give, say)", errors)?;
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
        "SAY" => {
            let text = c.string("the words in quotes", errors)?.to_owned();
            let ticks = c.integer("for how many ticks", 1..=i64::from(u32::MAX), errors)? as u32;
            Goal::Say { text, ticks }
        }
        _ => {
            errors.at(
                verb,
                format!(
                    "unknown goal {}; expected walk, run, face, pickup, use, give or say",
                    verb.describe()
                ),
            );
            return None;
        }
    };
    Some(Command { tick, actor, goal })
}

fn name(t: &crate::anim::source::Token) -> String {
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
        let at: Vec<(usize, usize)> = err
            .diagnostics()
            .iter()
            .map(|d| (d.line, d.column))
            .collect();
        assert_eq!(at, [(1, 1), (2, 8), (3, 13)], "{err}");
    }
}
