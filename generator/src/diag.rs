//! Errors for a person: every mistake of a spec at once, each at its token, rendered as
//! `file:line:col: error: …` with the offending line (files) or as `compile_error!` (proc macro).

use std::fmt;

use proc_macro2::Span;

/// Collects errors instead of stopping at the first (serde_derive's `Ctxt`).
#[derive(Default)]
pub struct Ctxt {
    errors: Vec<syn::Error>,
}

impl Ctxt {
    /// An empty context.
    pub fn new() -> Self {
        Self::default()
    }

    /// Records an error at a span.
    pub fn error(&mut self, span: Span, message: impl fmt::Display) {
        self.errors.push(syn::Error::new(span, message));
    }

    /// How many errors were recorded so far.
    pub fn error_count(&self) -> usize {
        self.errors.len()
    }

    /// Whether any error was recorded.
    pub fn has_errors(&self) -> bool {
        !self.errors.is_empty()
    }

    /// All errors as one `syn::Error`, or `Ok` when there were none.
    pub fn check(self) -> syn::Result<()> {
        let mut it = self.errors.into_iter();
        match it.next() {
            None => Ok(()),
            Some(mut first) => {
                first.extend(it);
                Err(first)
            }
        }
    }
}

/// Spec errors located in a source text, for `build.rs` and `lipgen`.
#[derive(Clone, PartialEq, Eq)]
pub struct Diagnostics {
    /// The file name shown before each message.
    pub file: String,
    /// `(line, column, message)`, 1-based, in source order.
    pub items: Vec<(usize, usize, String)>,
    /// The source, to show the offending lines.
    source: String,
}

impl Diagnostics {
    /// Locates every error of `err` in `source`.
    pub fn new(file: &str, source: &str, err: syn::Error) -> Self {
        let mut items: Vec<_> = err
            .into_iter()
            .map(|e| {
                let start = e.span().start();
                (start.line.max(1), start.column + 1, e.to_string())
            })
            .collect();
        items.sort();
        items.dedup();
        Diagnostics {
            file: file.to_owned(),
            items,
            source: source.to_owned(),
        }
    }
}

impl Diagnostics {
    /// One error at `line:col` (1-based) of `source`.
    pub fn at(file: &str, source: &str, line: usize, col: usize, message: String) -> Self {
        Diagnostics {
            file: file.to_owned(),
            items: vec![(line, col, message)],
            source: source.to_owned(),
        }
    }
}

/// A spec file's bytes as text, or the error at the first byte that is not UTF-8 (its line, and
/// its column counted in characters, as every other error).
pub fn decode(file: &str, bytes: Vec<u8>) -> Result<String, Diagnostics> {
    match String::from_utf8(bytes) {
        Ok(text) => Ok(text),
        Err(e) => {
            let bytes = e.as_bytes();
            let at = e.utf8_error().valid_up_to();
            let valid = std::str::from_utf8(&bytes[..at]).unwrap_or_default();
            let line_start = valid.rfind('\n').map_or(0, |i| i + 1);
            let line = valid.matches('\n').count() + 1;
            let col = valid[line_start..].chars().count() + 1;
            let shown = String::from_utf8_lossy(bytes);
            Err(Diagnostics::at(
                file,
                &shown,
                line,
                col,
                format!(
                    "the spec is not UTF-8 text: byte 0x{:02x} (offset {at}) is invalid",
                    bytes[at]
                ),
            ))
        }
    }
}

impl fmt::Display for Diagnostics {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, (line, col, msg)) in self.items.iter().enumerate() {
            if i > 0 {
                writeln!(f)?;
            }
            writeln!(f, "{}:{line}:{col}: error: {msg}", self.file)?;
            if let Some(text) = self.source.lines().nth(line - 1) {
                let pad = text
                    .chars()
                    .take(col - 1)
                    .map(|c| if c == '\t' { '\t' } else { ' ' });
                writeln!(f, "    | {text}")?;
                write!(f, "    | {}^", pad.collect::<String>())?;
                writeln!(f)?;
            }
        }
        let n = self.items.len();
        write!(
            f,
            "{n} error{} in {}",
            if n == 1 { "" } else { "s" },
            self.file
        )
    }
}

impl fmt::Debug for Diagnostics {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Display::fmt(self, f)
    }
}

impl std::error::Error for Diagnostics {}

/// The first bracket of `source` that does not pair up, as (line, column, message), 1-based:
/// an opener closed by the wrong bracket or never closed (located at the opener, where the
/// mistake usually is, naming the closer that came first), or a closer with nothing open.
/// Comments and string literals are skipped. `None` when every bracket pairs.
pub fn unbalanced(source: &str) -> Option<(usize, usize, String)> {
    let mut open: Vec<(char, usize, usize)> = Vec::new();
    let (mut line, mut col) = (1, 0);
    let mut chars = source.chars().peekable();
    let closer = |c: char| match c {
        '(' => ')',
        '[' => ']',
        _ => '}',
    };
    // Consumes up to and including `end` (a newline counts lines), for comments and strings.
    let skip_to = |chars: &mut std::iter::Peekable<std::str::Chars>,
                   line: &mut usize,
                   col: &mut usize,
                   end: &str| {
        let mut prev = ' ';
        let mut escaped = false;
        for d in chars.by_ref() {
            *col += 1;
            if d == '\n' {
                *line += 1;
                *col = 0;
            }
            let done = match end {
                "\n" => d == '\n',
                "*/" => prev == '*' && d == '/',
                _ => d == '"' && !escaped,
            };
            if done {
                return;
            }
            escaped = d == '\\' && !escaped;
            prev = d;
        }
    };
    while let Some(c) = chars.next() {
        col += 1;
        match c {
            '\n' => {
                line += 1;
                col = 0;
            }
            '/' if chars.peek() == Some(&'/') => skip_to(&mut chars, &mut line, &mut col, "\n"),
            '/' if chars.peek() == Some(&'*') => {
                chars.next();
                col += 1;
                skip_to(&mut chars, &mut line, &mut col, "*/");
            }
            '"' => skip_to(&mut chars, &mut line, &mut col, "\""),
            '(' | '[' | '{' => open.push((c, line, col)),
            ')' | ']' | '}' => match open.pop() {
                // A closer that starts its line but is indented unlike the opener's line closes
                // an outer item: the bracket it seems to pair with was left open.
                Some((o, l, k))
                    if closer(o) == c
                        && l != line
                        && starts_line(source, line, col)
                        && indent(source, line) != indent(source, l) =>
                {
                    let want = closer(o);
                    return Some((
                        l,
                        k,
                        format!(
                            "this `{o}` is not closed: the `{c}` at {line}:{col} is indented as an outer item's; add `{want}` where this one ends"
                        ),
                    ));
                }
                Some((o, ..)) if closer(o) == c => {}
                Some((o, l, k)) => {
                    let want = closer(o);
                    return Some((
                        l,
                        k,
                        format!(
                            "this `{o}` is not closed: the `{c}` at {line}:{col} comes first; add `{want}` before it"
                        ),
                    ));
                }
                None => {
                    return Some((
                        line,
                        col,
                        format!("this `{c}` closes nothing: remove it or add its opening bracket"),
                    ));
                }
            },
            _ => {}
        }
    }
    open.pop().map(|(o, l, k)| {
        (
            l,
            k,
            format!(
                "this `{o}` is never closed: add `{}` where it ends",
                closer(o)
            ),
        )
    })
}

/// The indentation (leading spaces and tabs) of 1-based `line` of `source`.
fn indent(source: &str, line: usize) -> usize {
    source
        .lines()
        .nth(line - 1)
        .map_or(0, |l| l.len() - l.trim_start_matches([' ', '\t']).len())
}

/// Whether the character at 1-based (`line`, `col`) is the first non-blank of its line.
fn starts_line(source: &str, line: usize, col: usize) -> bool {
    source
        .lines()
        .nth(line - 1)
        .is_some_and(|l| l.chars().take(col - 1).all(|c| c == ' ' || c == '\t'))
}

/// The closest of `candidates` to `name`, if one is close enough to be a likely typo.
pub fn suggest<'a>(name: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    candidates
        .into_iter()
        .map(|c| (edit_distance(name, c), c))
        .filter(|&(d, c)| d <= 2.min(c.len().max(name.len()) / 2).max(1))
        .min()
        .map(|(_, c)| c)
}

fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut prev = row[0];
        row[0] = i + 1;
        for (j, &cb) in b.iter().enumerate() {
            let cur = row[j + 1];
            row[j + 1] = (prev + usize::from(ca != cb)).min(row[j] + 1).min(cur + 1);
            prev = cur;
        }
    }
    row[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn invalid_utf8_is_located_at_its_first_bad_byte() {
        let d = decode(
            "x.lac",
            b"controller C {\n  signals \xce\xbd, \xff;\n}".to_vec(),
        )
        .unwrap_err();
        assert_eq!(d.items.len(), 1);
        let (line, col, msg) = &d.items[0];
        assert_eq!((*line, *col), (2, 14), "{msg}");
        assert!(msg.contains("0xff"), "{msg}");
        assert!(d.to_string().starts_with("x.lac:2:14: error: "), "{d}");
        assert_eq!(decode("x.lac", b"ok".to_vec()).unwrap(), "ok");
    }

    #[test]
    fn suggests_near_names_only() {
        assert_eq!(suggest("fcc", ["fc", "fs", "w"]), Some("fc"));
        assert_eq!(suggest("velocity", ["fc", "fs", "w"]), None);
    }
}
