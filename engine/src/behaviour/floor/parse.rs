//! Floor files: one walk box a line, read with the shared lexer.

use std::path::Path;

use glam::Vec2;

use super::{Floor, FloorError, Slope, WalkBox};
use crate::source::{Cursor, Diagnostics, SourceError, Tok, lex};

/// Floor text without a file (named `<floor>` in messages).
///
/// ```
/// use zoetrope::behaviour::Floor;
///
/// let floor: Floor = "box lawn 1  0 0  100 0  100 50  0 50".parse()?;
/// assert_eq!(floor.boxes().len(), 1);
/// # Ok::<(), zoetrope::source::SourceError>(())
/// ```
impl std::str::FromStr for Floor {
    type Err = SourceError;

    fn from_str(text: &str) -> Result<Floor, SourceError> {
        Floor::parse("<floor>", text)
    }
}

impl Floor {
    /// Reads a floor file (the format is on [`parse`](Self::parse)).
    pub fn load(path: impl AsRef<Path>) -> Result<Floor, SourceError> {
        let (name, text) = crate::source::read(path.as_ref())?;
        Floor::parse(&name, &text)
    }

    /// Parses the text of a floor file named `file` (`"floor".parse()`
    /// parses text that has no file, naming it `<floor>`): one box a line, in
    /// the animation files' lexer (`#` comments, errors by line and
    /// column).
    ///
    /// ```text
    /// # name  scale  x y  x y  x y ...   [heights h ...] [locked] [invisible]
    /// box lawn 1.0   0 200  300 200  300 260  0 260
    /// box door 0.9   300 200  330 200  330 260  300 260  locked
    /// box ramp 1.0   0 0  4 0  4 2  0 2  heights 0 1 1 0
    /// ```
    ///
    /// `heights` gives the ground's height at each corner, in order, on
    /// one plane (a ramp), or one height for the whole box (a landing);
    /// without it a box lies flat at 0. Neighbours must meet at the same
    /// height along their shared edge.
    pub fn parse(file: &str, text: &str) -> Result<Floor, SourceError> {
        let mut errors = Diagnostics::default();
        let mut boxes = Vec::new();
        let mut lines = Vec::new();
        let mut names = Vec::new();
        for (i, line) in crate::source::lines(text) {
            let tokens = lex(i + 1, line, &mut errors);
            if tokens.is_empty() {
                continue;
            }
            let mut c = Cursor::new(&tokens, i + 1, line);
            if c.keyword("BOX", &mut errors).is_none() {
                continue;
            }
            let Some(name) = c.word("the box's name", &mut errors) else {
                continue;
            };
            let Some(scale) = c.number("the actor scale", &mut errors) else {
                continue;
            };
            let name_str = match &name.tok {
                Tok::Word(w) => w.clone(),
                _ => String::new(),
            };
            let mut b = WalkBox::new(&name_str, Vec::new());
            b.scale = scale as f32;
            // After `heights`, numbers are heights, not corners.
            let mut heights_at = None;
            let mut ok = true;
            while let Some(t) = c.peek() {
                match t.keyword().as_deref() {
                    Some("LOCKED") => b.locked = true,
                    Some("INVISIBLE") => b.invisible = true,
                    Some("HEIGHTS") if heights_at.is_none() => heights_at = Some(t),
                    Some(_) => {
                        errors.at(
                            t,
                            format!(
                                "expected a corner's x, `heights`, `locked` or `invisible`, found {}",
                                t.describe()
                            ),
                        );
                        ok = false;
                        break;
                    }
                    None if heights_at.is_some() => {
                        let Some(h) = c.number("a corner's height", &mut errors) else {
                            ok = false;
                            break;
                        };
                        b.heights.push(h as f32);
                        continue;
                    }
                    None => {
                        let Some(x) = c.number("a corner's x", &mut errors) else {
                            ok = false;
                            break;
                        };
                        let Some(y) = c.number("a corner's y", &mut errors) else {
                            ok = false;
                            break;
                        };
                        b.points.push(Vec2::new(x as f32, y as f32));
                        continue;
                    }
                }
                c.next();
            }
            if let Some(t) = heights_at.filter(|_| ok && b.heights.is_empty()) {
                errors.at(t, "`heights` needs one height, or one a corner");
                ok = false;
            }
            if !ok {
                continue;
            }
            if scale <= 0.0 {
                errors.at(&tokens[2], "the actor scale must be above 0");
            } else if !b.is_convex() {
                errors.at(
                    name,
                    format!(
                        "box {} is not a convex polygon of 3 or more corners",
                        b.name
                    ),
                );
            } else if boxes.iter().any(|o: &WalkBox| o.name == b.name) {
                errors.at(name, format!("there is already a box named {}", b.name));
            } else if let Err(why) = Slope::of(&b) {
                errors.at(heights_at.unwrap_or(name), format!("box {}: {why}", b.name));
            } else {
                lines.push(i + 1);
                names.push(b.name.clone());
                boxes.push(b);
            }
        }
        let floor = Floor::new(boxes);
        match floor {
            Ok(f) => errors.finish(file, text, f),
            Err(e) => {
                // A step is the second box's line: where it was written
                // not to meet the first.
                let line = match &e {
                    FloorError::Step { to, .. } => {
                        names.iter().position(|n| n == to).map(|i| lines[i])
                    }
                    _ => None,
                };
                let line = line.or(lines.last().copied()).unwrap_or(1);
                errors.at_end(line, "", e.to_string());
                errors.finish(file, text, Floor::empty())
            }
        }
    }
}
