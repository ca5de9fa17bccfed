//! Recorded input for Meadow: clicks and keys at ticks, and what must
//! hold when the run ends.
//!
//! ```text
//! 30 click 160 246      # left click at a world point (640x360 screen)
//! 40 look 420 262       # right click
//! 90 key F3             # a key
//! expect ended          # the closing animation has played
//! expect carrying apple # the hero carries it (`nothing`: carries none)
//! ```

use std::fmt;
use std::path::Path;

use zoetrope::glam::Vec2;

/// One input at a tick.
#[derive(Clone, Debug, PartialEq)]
pub enum Input {
    /// Left click at a world point.
    Click(Vec2),
    /// Right click at a world point.
    Look(Vec2),
    /// A key, by name (`F3`, `M`...).
    Key(String),
}

/// What the end of a replay must show.
#[derive(Clone, Debug, PartialEq)]
pub enum Expect {
    /// The game reached its end.
    Ended,
    /// The hero carries exactly these items (none for `nothing`).
    Carrying(Vec<String>),
}

/// A parsed replay file.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Replay {
    /// Inputs in tick order.
    pub inputs: Vec<(u64, Input)>,
    /// Expectations.
    pub expect: Vec<Expect>,
}

/// A replay file error: the file, the line, what is wrong.
#[derive(Debug)]
pub struct ReplayError {
    file: String,
    line: usize,
    message: String,
}

impl fmt::Display for ReplayError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}: {}", self.file, self.line, self.message)
    }
}

impl std::error::Error for ReplayError {}

impl Replay {
    /// Reads a replay file.
    pub fn load(path: &Path) -> Result<Replay, ReplayError> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| ReplayError {
            file: file.clone(),
            line: 0,
            message: e.to_string(),
        })?;
        Replay::parse(&file, &text)
    }

    /// Parses replay text (the first error is reported).
    pub fn parse(file: &str, text: &str) -> Result<Replay, ReplayError> {
        let mut replay = Replay::default();
        for (i, raw) in text.lines().enumerate() {
            let err = |message: String| ReplayError {
                file: file.to_owned(),
                line: i + 1,
                message,
            };
            let line = raw.split('#').next().unwrap_or("").trim();
            let words: Vec<&str> = line.split_whitespace().collect();
            match words.as_slice() {
                [] => {}
                ["expect", "ended"] => replay.expect.push(Expect::Ended),
                ["expect", "carrying", "nothing"] => {
                    replay.expect.push(Expect::Carrying(Vec::new()))
                }
                ["expect", "carrying", items @ ..] if !items.is_empty() => replay.expect.push(
                    Expect::Carrying(items.iter().map(|s| s.to_string()).collect()),
                ),
                [tick, verb, rest @ ..] => {
                    let tick: u64 = tick
                        .parse()
                        .map_err(|_| err(format!("`{tick}` is not a tick number")))?;
                    let point = || -> Result<Vec2, ReplayError> {
                        match rest {
                            [x, y] => match (x.parse::<f32>(), y.parse::<f32>()) {
                                (Ok(x), Ok(y)) => Ok(Vec2::new(x, y)),
                                _ => Err(err(format!("`{x} {y}` is not a point"))),
                            },
                            _ => Err(err(format!("{verb} needs a point: x y"))),
                        }
                    };
                    let input = match *verb {
                        "click" => Input::Click(point()?),
                        "look" => Input::Look(point()?),
                        "key" if rest.len() == 1 => Input::Key(rest[0].to_owned()),
                        other => {
                            return Err(err(format!(
                                "unknown input `{other}`; use click, look or key"
                            )));
                        }
                    };
                    replay.inputs.push((tick, input));
                }
                _ => {
                    return Err(err(format!(
                        "cannot read `{line}`; see assets/walkthrough.replay"
                    )));
                }
            }
        }
        replay.inputs.sort_by_key(|(t, _)| *t);
        Ok(replay)
    }

    /// The inputs due at `tick`.
    pub fn due(&self, tick: u64) -> impl Iterator<Item = &Input> {
        let from = self.inputs.partition_point(|(t, _)| *t < tick);
        self.inputs[from..]
            .iter()
            .take_while(move |(t, _)| *t == tick)
            .map(|(_, i)| i)
    }

    /// The last tick with input.
    pub fn last_tick(&self) -> u64 {
        self.inputs.last().map_or(0, |(t, _)| *t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_inputs_and_expectations() {
        let r = Replay::parse(
            "w",
            "5 look 1 2\n1 click 3 4 # c\nexpect ended\n9 key F3\nexpect carrying apple\n",
        )
        .unwrap();
        assert_eq!(r.inputs[0], (1, Input::Click(Vec2::new(3.0, 4.0))));
        assert_eq!(
            r.due(5).collect::<Vec<_>>(),
            [&Input::Look(Vec2::new(1.0, 2.0))]
        );
        assert_eq!(
            r.expect,
            [Expect::Ended, Expect::Carrying(vec!["apple".into()])]
        );
        assert_eq!(r.last_tick(), 9);
        let e = Replay::parse("w.replay", "1 click 1\n").unwrap_err();
        assert_eq!(e.to_string(), "w.replay:1: click needs a point: x y");
    }
}
