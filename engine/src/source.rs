//! Source text every text loader shares (animation files, scripts, walk
//! box floors, input replays): a bounded read, a line lexer, and
//! diagnostics that point at a token with `file:line:column` and a caret.

use std::fmt;

use thiserror::Error;

/// One lexical token of a line.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Tok {
    /// A number, integer or decimal, maybe negative.
    Num(f64),
    /// A word: letters, digits and `_`, starting with a letter or `_`.
    Word(String),
    /// A quoted string (no escapes; it cannot contain `"`).
    Str(String),
    /// `,`
    Comma,
    /// `=`
    Equals,
}

/// A token and where it is: 1-based line and column (in characters).
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Token {
    pub tok: Tok,
    pub line: usize,
    pub column: usize,
    pub width: usize,
}

impl Token {
    /// The token as a user would quote it in a message.
    pub fn describe(&self) -> String {
        match &self.tok {
            Tok::Num(n) => format!("the number {n}"),
            Tok::Word(w) => format!("`{w}`"),
            Tok::Str(s) => format!("the string \"{s}\""),
            Tok::Comma => "`,`".into(),
            Tok::Equals => "`=`".into(),
        }
    }

    /// The word, upper-cased, when the token is one (keywords are
    /// case-insensitive).
    pub fn keyword(&self) -> Option<String> {
        match &self.tok {
            Tok::Word(w) => Some(w.to_ascii_uppercase()),
            _ => None,
        }
    }
}

/// A problem at a place in a source file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Diagnostic {
    /// 1-based line.
    pub line: usize,
    /// 1-based column, in characters.
    pub column: usize,
    /// Characters the caret underlines (at least 1).
    pub width: usize,
    /// What is wrong, as a short sentence.
    pub message: String,
}

/// Why an animation file or script could not be used.
#[derive(Error)]
#[non_exhaustive]
pub enum SourceError {
    /// The file could not be read.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// Why.
        source: std::io::Error,
    },
    /// The file has errors; every one found is listed.
    #[error("{}", render(file, text, diagnostics))]
    Invalid {
        /// The file's name as given.
        file: String,
        /// Its text, for quoting lines under the messages.
        text: String,
        /// The errors, in file order.
        diagnostics: Vec<Diagnostic>,
    },
}

impl SourceError {
    /// The diagnostics of an invalid file (none for an I/O error).
    pub fn diagnostics(&self) -> &[Diagnostic] {
        match self {
            SourceError::Io { .. } => &[],
            SourceError::Invalid { diagnostics, .. } => diagnostics,
        }
    }

    /// Where each diagnostic points, as (line, column), in order: what a
    /// test of a parser's errors compares.
    pub fn places(&self) -> Vec<(usize, usize)> {
        self.diagnostics()
            .iter()
            .map(|d| (d.line, d.column))
            .collect()
    }
}

/// `file:line:column: message`, the line, and a caret under the token —
/// for every diagnostic.
fn render(file: &str, text: &str, diagnostics: &[Diagnostic]) -> String {
    let lines: Vec<&str> = lines(text).map(|(_, l)| l).collect();
    let mut out = String::new();
    for (i, d) in diagnostics.iter().enumerate() {
        if i > 0 {
            out.push('\n');
        }
        out.push_str(&format!("{file}:{}:{}: {}", d.line, d.column, d.message));
        if let Some(line) = lines.get(d.line.wrapping_sub(1)) {
            // Keep tabs in the padding so the caret lines up under them.
            let pad: String = line
                .chars()
                .take(d.column.saturating_sub(1))
                .map(|c| if c == '\t' { '\t' } else { ' ' })
                .collect();
            out.push_str(&format!(
                "\n    {line}\n    {pad}{}",
                "^".repeat(d.width.max(1))
            ));
        }
    }
    out
}

/// The lines of a source text, numbered from 0: a leading UTF-8
/// byte-order mark dropped (editors on Windows write one), and lines ended
/// by `\n`, `\r\n` or a lone `\r` (classic Mac OS) alike.
pub(crate) fn lines(text: &str) -> impl Iterator<Item = (usize, &str)> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    text.split('\n')
        .flat_map(|l| l.strip_suffix('\r').unwrap_or(l).split('\r'))
        .enumerate()
}

/// Reads a source file: its name as messages give it, and its text.
pub(crate) fn read(path: &std::path::Path) -> Result<(String, String), SourceError> {
    let name = path.display().to_string();
    let fail = |source: std::io::Error| SourceError::Io {
        path: name.clone(),
        source,
    };
    let bytes = crate::file::read_bounded(path, MAX_SOURCE_BYTES).map_err(fail)?;
    let text = String::from_utf8(bytes).map_err(|e| {
        fail(std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!("not UTF-8 text (byte {})", e.utf8_error().valid_up_to()),
        ))
    })?;
    Ok((name, text))
}

/// The largest script, animation, floor or command file read: 16 MiB,
/// hundreds of times any hand-written one, and a bound on what a hostile
/// file can make the parser hold.
pub const MAX_SOURCE_BYTES: u64 = 16 << 20;

/// The most errors a file reports one by one (the rest are counted).
pub const MAX_DIAGNOSTICS: usize = 50;

/// Collects diagnostics while a file is parsed.
#[derive(Debug, Default)]
pub(crate) struct Diagnostics(pub Vec<Diagnostic>);

impl Diagnostics {
    /// An error at `token`.
    pub fn at(&mut self, token: &Token, message: impl Into<String>) {
        self.0.push(Diagnostic {
            line: token.line,
            column: token.column,
            width: token.width,
            message: message.into(),
        });
    }

    /// An error just past the end of line `line` (a missing token).
    pub fn at_end(&mut self, line: usize, text: &str, message: impl Into<String>) {
        let column = text.trim_end().chars().count() + 1;
        self.0.push(Diagnostic {
            line,
            column,
            width: 1,
            message: message.into(),
        });
    }

    /// `Ok(value)` when nothing went wrong, else every diagnostic in line
    /// order.
    pub fn finish<T>(mut self, file: &str, text: &str, value: T) -> Result<T, SourceError> {
        if self.0.is_empty() {
            return Ok(value);
        }
        self.0.sort_by_key(|d| (d.line, d.column));
        // A file of garbage would list an error a line; after the first
        // MAX_DIAGNOSTICS, one more says how many are left unsaid.
        if self.0.len() > MAX_DIAGNOSTICS {
            let more = self.0.len() - MAX_DIAGNOSTICS;
            self.0.truncate(MAX_DIAGNOSTICS + 1);
            let last = &mut self.0[MAX_DIAGNOSTICS];
            last.message = format!("and {more} more errors from here on");
        }
        Err(SourceError::Invalid {
            file: file.to_owned(),
            text: text.to_owned(),
            diagnostics: self.0,
        })
    }
}

/// Splits line `line` (1-based) into tokens; `#` starts a comment. A bad
/// character or an unterminated string is a diagnostic, and the rest of
/// the line is dropped.
pub(crate) fn lex(line: usize, text: &str, errors: &mut Diagnostics) -> Vec<Token> {
    let chars: Vec<char> = text.chars().collect();
    let mut tokens = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        let start = i;
        let tok = match c {
            '#' => break,
            c if c.is_whitespace() => {
                i += 1;
                continue;
            }
            ',' => {
                i += 1;
                Tok::Comma
            }
            '=' => {
                i += 1;
                Tok::Equals
            }
            '"' => {
                let Some(len) = chars[i + 1..].iter().position(|&c| c == '"') else {
                    errors.0.push(Diagnostic {
                        line,
                        column: start + 1,
                        width: chars.len() - start,
                        message: "this string has no closing `\"`".into(),
                    });
                    break;
                };
                let s: String = chars[i + 1..i + 1 + len].iter().collect();
                i += len + 2;
                Tok::Str(s)
            }
            c if c.is_ascii_digit()
                || ((c == '-' || c == '.')
                    && chars
                        .get(i + 1)
                        .is_some_and(|n| n.is_ascii_digit() || *n == '.')) =>
            {
                i += 1;
                while i < chars.len() && (chars[i].is_ascii_digit() || chars[i] == '.') {
                    i += 1;
                }
                let s: String = chars[start..i].iter().collect();
                // Every number of these files is kept as an f32: one
                // that overflows it would be infinity, and poses NaN.
                match s.parse::<f64>().ok().filter(|n| n.is_finite()) {
                    Some(n) if (n as f32).is_finite() => Tok::Num(n),
                    parsed => {
                        let message = match parsed {
                            Some(_) => format!(
                                "`{s}` is too large: numbers here are at most {:e}",
                                f32::MAX
                            ),
                            None => format!("`{s}` is not a number"),
                        };
                        errors.0.push(Diagnostic {
                            line,
                            column: start + 1,
                            width: i - start,
                            message,
                        });
                        continue;
                    }
                }
            }
            c if c.is_alphabetic() || c == '_' => {
                while i < chars.len() && (chars[i].is_alphanumeric() || chars[i] == '_') {
                    i += 1;
                }
                Tok::Word(chars[start..i].iter().collect())
            }
            other => {
                errors.0.push(Diagnostic {
                    line,
                    column: start + 1,
                    width: 1,
                    message: format!("unexpected character `{other}`"),
                });
                break;
            }
        };
        tokens.push(Token {
            tok,
            line,
            column: start + 1,
            width: i - start,
        });
    }
    tokens
}

/// Reads tokens of one line in order, reporting what was expected when the
/// line does not deliver it.
pub(crate) struct Cursor<'a> {
    tokens: &'a [Token],
    at: usize,
    line: usize,
    text: &'a str,
}

impl<'a> Cursor<'a> {
    pub fn new(tokens: &'a [Token], line: usize, text: &'a str) -> Self {
        Cursor {
            tokens,
            at: 0,
            line,
            text,
        }
    }

    pub fn peek(&self) -> Option<&'a Token> {
        self.tokens.get(self.at)
    }

    pub fn next(&mut self) -> Option<&'a Token> {
        let t = self.tokens.get(self.at);
        self.at += usize::from(t.is_some());
        t
    }

    pub fn is_done(&self) -> bool {
        self.at >= self.tokens.len()
    }

    /// Reports `what` was expected at the next token (or the line's end).
    pub fn expected(&self, what: &str, errors: &mut Diagnostics) {
        match self.peek() {
            Some(t) => errors.at(t, format!("expected {what}, found {}", t.describe())),
            None => errors.at_end(self.line, self.text, format!("expected {what}")),
        }
    }

    /// A number, or a diagnostic.
    pub fn number(&mut self, what: &str, errors: &mut Diagnostics) -> Option<f64> {
        match self.peek() {
            Some(Token {
                tok: Tok::Num(n), ..
            }) => {
                self.at += 1;
                Some(*n)
            }
            _ => {
                self.expected(what, errors);
                None
            }
        }
    }

    /// A whole number in `range`, or a diagnostic.
    pub fn integer(
        &mut self,
        what: &str,
        range: std::ops::RangeInclusive<i64>,
        errors: &mut Diagnostics,
    ) -> Option<i64> {
        let token = self.peek();
        let n = self.number(what, errors)?;
        if n.fract() != 0.0 || !range.contains(&(n as i64)) {
            if let Some(t) = token {
                errors.at(
                    t,
                    format!(
                        "expected {what}: a whole number from {} to {}",
                        range.start(),
                        range.end()
                    ),
                );
            }
            return None;
        }
        Some(n as i64)
    }

    /// A quoted string, or a diagnostic.
    pub fn string(&mut self, what: &str, errors: &mut Diagnostics) -> Option<&'a str> {
        match self.peek() {
            Some(Token {
                tok: Tok::Str(s), ..
            }) => {
                self.at += 1;
                Some(s)
            }
            _ => {
                self.expected(what, errors);
                None
            }
        }
    }

    /// A bare word, or a diagnostic.
    pub fn word(&mut self, what: &str, errors: &mut Diagnostics) -> Option<&'a Token> {
        match self.peek() {
            Some(
                t @ Token {
                    tok: Tok::Word(_), ..
                },
            ) => {
                self.at += 1;
                Some(t)
            }
            _ => {
                self.expected(what, errors);
                None
            }
        }
    }

    /// Consumes `tok` or reports it missing.
    pub fn punct(&mut self, tok: Tok, what: &str, errors: &mut Diagnostics) -> Option<()> {
        if self.peek().is_some_and(|t| t.tok == tok) {
            self.at += 1;
            Some(())
        } else {
            self.expected(what, errors);
            None
        }
    }

    /// Consumes the keyword `kw` (any case) or reports it missing.
    pub fn keyword(&mut self, kw: &str, errors: &mut Diagnostics) -> Option<()> {
        if self.peek().and_then(Token::keyword).as_deref() == Some(kw) {
            self.at += 1;
            Some(())
        } else {
            self.expected(&format!("`{kw}`"), errors);
            None
        }
    }

    /// True (and consumed) when the next token is `tok`.
    pub fn eat(&mut self, tok: &Tok) -> bool {
        let hit = self.peek().is_some_and(|t| &t.tok == tok);
        self.at += usize::from(hit);
        hit
    }

    /// Reports anything left on the line.
    pub fn end(&self, errors: &mut Diagnostics) {
        if let Some(t) = self.peek() {
            errors.at(
                t,
                format!("{} is left over at the end of the statement", t.describe()),
            );
        }
    }
}

impl fmt::Display for Diagnostic {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}: {}", self.line, self.column, self.message)
    }
}

/// The message itself, so `fn main() -> Result<(), Box<dyn Error>>`
/// (which prints errors with `Debug`) shows file, line and reason.
impl std::fmt::Debug for SourceError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        std::fmt::Display::fmt(self, f)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn toks(s: &str) -> Vec<Tok> {
        let mut e = Diagnostics::default();
        let t = lex(1, s, &mut e);
        assert!(e.0.is_empty(), "{:?}", e.0);
        t.into_iter().map(|t| t.tok).collect()
    }

    /// Numbers, words, strings and punctuation, with comments dropped.
    #[test]
    fn lexes_a_statement() {
        assert_eq!(
            toks(r#"30, 50 A ROTATE "TREE", 2 BY -4.5 # why"#),
            vec![
                Tok::Num(30.0),
                Tok::Comma,
                Tok::Num(50.0),
                Tok::Word("A".into()),
                Tok::Word("ROTATE".into()),
                Tok::Str("TREE".into()),
                Tok::Comma,
                Tok::Num(2.0),
                Tok::Word("BY".into()),
                Tok::Num(-4.5),
            ]
        );
    }

    /// A caret goes under the offending token, and every error is shown.
    #[test]
    fn report_points_at_tokens() {
        let text = "ok line\n  bad $ here\n\"open";
        let mut e = Diagnostics::default();
        for (i, line) in text.lines().enumerate() {
            lex(i + 1, line, &mut e);
        }
        let err = e.finish("x.zs", text, ()).unwrap_err();
        assert_eq!(
            err.to_string(),
            "x.zs:2:7: unexpected character `$`\n      bad $ here\n          ^\n\
             x.zs:3:1: this string has no closing `\"`\n    \"open\n    ^^^^^"
        );
    }
}
