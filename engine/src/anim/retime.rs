//! Rewriting a statement's frames in script text, touching nothing else:
//! what the timeline editor writes back when a bar's end is dragged, so a
//! hand-written file keeps its comments, spacing and line endings.

use thiserror::Error;

use super::script::MAX_FRAME;
use crate::source::{Diagnostics, Tok, lex, lines};

/// Why a statement's frames could not be rewritten.
#[derive(Clone, Debug, Error, PartialEq, Eq)]
#[non_exhaustive]
pub enum RetimeError {
    /// The text has no such line.
    #[error("line {line}: there is no such line ({lines} lines)")]
    NoLine {
        /// The line asked for (1-based).
        line: usize,
        /// Lines the text has.
        lines: usize,
    },
    /// The line does not start with `START, END`.
    #[error("line {line}: not a statement (it does not start with `START, END`)")]
    NotStatement {
        /// The line (1-based).
        line: usize,
    },
    /// The frames asked for are not a statement's.
    #[error(
        "line {line}: frames {start}, {end} are not a statement's (0 <= start <= end <= {MAX_FRAME})"
    )]
    Frames {
        /// The line (1-based).
        line: usize,
        /// The start asked for.
        start: u32,
        /// The end asked for.
        end: u32,
    },
}

/// `text` with the statement on `line` (1-based, as
/// [`Statement::line`](super::Statement::line)) running from `start` to
/// `end`: only its two frame numbers change. When they grow or shrink,
/// the spaces before a comment on that line give or take the difference
/// (keeping one at least), so aligned comments stay aligned.
///
/// ```
/// let text = "0, 60 MOVE \"sun\" BY 0, -70  # rise\n90, 90 SOUND \"chirp\"\n";
/// let out = zoetrope::anim::retime(text, 1, 10, 120).unwrap();
/// assert_eq!(out, "10, 120 MOVE \"sun\" BY 0, -70 # rise\n90, 90 SOUND \"chirp\"\n");
/// ```
pub fn retime(text: &str, line: usize, start: u32, end: u32) -> Result<String, RetimeError> {
    if start > end || i64::from(end) > MAX_FRAME {
        return Err(RetimeError::Frames { line, start, end });
    }
    let (count, found) = lines(text).fold((0, None), |(n, found), (i, l)| {
        (n + 1, if i + 1 == line { Some(l) } else { found })
    });
    let found = found.ok_or(RetimeError::NoLine { line, lines: count })?;
    // `lines` hands out slices of `text`: where this one starts in it.
    let line_at = found.as_ptr() as usize - text.as_ptr() as usize;
    let tokens = lex(line, found, &mut Diagnostics::default());
    let (first, second) = match tokens.as_slice() {
        [a, comma, b, ..]
            if matches!(a.tok, Tok::Num(_))
                && comma.tok == Tok::Comma
                && matches!(b.tok, Tok::Num(_)) =>
        {
            (a, b)
        }
        _ => return Err(RetimeError::NotStatement { line }),
    };
    // Token columns count characters (1-based); the text is cut in bytes.
    let byte = |column: usize| {
        found
            .char_indices()
            .nth(column - 1)
            .map_or(found.len(), |(b, _)| b)
    };
    let span = |t: &crate::source::Token| byte(t.column)..byte(t.column + t.width);
    let (a, b) = (span(first), span(second));
    let (start, end) = (start.to_string(), end.to_string());
    let grown = (start.len() + end.len()) as isize - (a.len() + b.len()) as isize;
    let mut out = String::with_capacity(found.len() + 8);
    out.push_str(&found[..a.start]);
    out.push_str(&start);
    out.push_str(&found[a.end..b.start]);
    out.push_str(&end);
    let rest = &found[b.end..];
    out.push_str(&keep_comment_column(rest, grown));
    let mut whole = String::with_capacity(text.len() + 8);
    whole.push_str(&text[..line_at]);
    whole.push_str(&out);
    whole.push_str(&text[line_at + found.len()..]);
    Ok(whole)
}

/// `rest` of a line whose start grew by `grown` characters, with the
/// spaces before its comment (if it has one outside quotes) taking up
/// the difference, one space kept at least.
fn keep_comment_column(rest: &str, grown: isize) -> String {
    let Some(hash) = comment_at(rest) else {
        return rest.to_owned();
    };
    let before = &rest[..hash];
    let code = before.trim_end_matches(' ');
    let spaces = (before.len() - code.len()) as isize;
    if code.is_empty() || spaces == 0 {
        return rest.to_owned();
    }
    let keep = (spaces - grown).max(1) as usize;
    format!("{code}{}{}", " ".repeat(keep), &rest[hash..])
}

/// Where a `#` comment starts, outside quoted strings.
fn comment_at(text: &str) -> Option<usize> {
    let mut quoted = false;
    for (i, c) in text.char_indices() {
        match c {
            '"' => quoted = !quoted,
            '#' if !quoted => return Some(i),
            _ => {}
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_the_two_numbers_change() {
        let text =
            "# head\r\n0, 240 EASEOUT ZOOM BY 0.8   # zoom\r\n200, 230 ROTATE \"tree\", 3 BY 2\r\n";
        let out = retime(text, 3, 5, 9).unwrap();
        assert_eq!(
            out,
            "# head\r\n0, 240 EASEOUT ZOOM BY 0.8   # zoom\r\n5, 9 ROTATE \"tree\", 3 BY 2\r\n"
        );
        // Longer numbers take from the spaces before the comment.
        let out = retime(text, 2, 1000, 2400).unwrap();
        assert!(
            out.contains("1000, 2400 EASEOUT ZOOM BY 0.8 # zoom\r\n"),
            "{out}"
        );
        // Shorter ones give them back.
        let out = retime(text, 2, 0, 9).unwrap();
        assert!(
            out.contains("0, 9 EASEOUT ZOOM BY 0.8     # zoom\r\n"),
            "{out}"
        );
    }

    #[test]
    fn a_hash_in_quotes_is_not_a_comment() {
        let text = "0, 10 SOUND \"a#b\"  # c";
        assert_eq!(
            retime(text, 1, 100, 110).unwrap(),
            "100, 110 SOUND \"a#b\" # c"
        );
    }

    #[test]
    fn bad_requests_are_errors() {
        let text = "TABLE T = 1, 2\n0, 10 HIDE \"x\"\n";
        assert_eq!(
            retime(text, 1, 0, 1),
            Err(RetimeError::NotStatement { line: 1 })
        );
        assert_eq!(
            retime(text, 9, 0, 1),
            Err(RetimeError::NoLine { line: 9, lines: 3 })
        );
        assert!(matches!(
            retime(text, 2, 5, 4),
            Err(RetimeError::Frames { .. })
        ));
    }
}
