//! Errors for a person: every mistake of a spec at once, each at its token, rendered as
//! rustc renders its own (files: [`render`]) or as `compile_error!` (proc macro):
//!
//! ```text
//! error: bound `stribeck.h[0].w` is refuted: |∂h[0]/∂w| ≤ L fails at v = 1.5, w = 0, w̄ = 0.1
//!  --> specs/shaft.lac:7:44
//!   |
//! 7 |         bounds g: [{fc: 1}, {fs: 1}], h: [{w: v^2 / 2}, {w: v^2 / 2}], hbar: 1;
//!   |                                            ^^^^^^^ the bound declared here
//!   |
//!   = note: the derivative bounded: |sgn(v)·(v²·exp(−v²·w))| ≤ v²/2
//!   = help: …
//! ```
//!
//! The layout is annotate-snippets', the renderer rustc and cargo use, so a `build.rs` failure
//! reads like the compiler's errors around it.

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
    /// How many characters each item's token spans on its line (at least 1), for the carets.
    widths: Vec<usize>,
    /// The source, to show the offending lines.
    source: String,
}

impl Diagnostics {
    /// Locates every error of `err` in `source`.
    pub fn new(file: &str, source: &str, err: syn::Error) -> Self {
        let mut items: Vec<_> = err
            .into_iter()
            .map(|e| {
                let (start, end) = (e.span().start(), e.span().end());
                let width = if end.line == start.line && end.column > start.column {
                    end.column - start.column
                } else {
                    1
                };
                ((start.line.max(1), start.column + 1, e.to_string()), width)
            })
            .collect();
        items.sort();
        items.dedup_by(|a, b| a.0 == b.0);
        let (items, widths) = items.into_iter().unzip();
        Diagnostics {
            file: file.to_owned(),
            items,
            widths,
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
            widths: vec![1],
            source: source.to_owned(),
        }
    }
}

/// How serious a [`Diagnostic`] is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Severity {
    /// Fails the build or the command.
    Error,
    /// Reported, and let pass.
    Warning,
}

/// One message at a place of a spec, with what to show under it: the rustc layout of
/// [`render`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Diagnostic {
    /// Error or warning.
    pub severity: Severity,
    /// The headline, `error: {message}`.
    pub message: String,
    /// 1-based line; 0 for a message with no place in the spec (no snippet is shown).
    pub line: usize,
    /// 1-based column, in characters.
    pub column: usize,
    /// How many characters the carets underline (at least 1).
    pub width: usize,
    /// The label beside the carets.
    pub label: Option<String>,
    /// `= note: …` lines: facts about the failure.
    pub notes: Vec<String>,
    /// `= help: …` lines: what to write or do instead.
    pub help: Vec<String>,
}

impl Diagnostic {
    /// An error at `line:column` with nothing under it yet.
    pub fn error(line: usize, column: usize, message: impl Into<String>) -> Self {
        Diagnostic {
            severity: Severity::Error,
            message: message.into(),
            line,
            column,
            width: 1,
            label: None,
            notes: Vec::new(),
            help: Vec::new(),
        }
    }
}

/// `d` rendered as rustc renders its diagnostics (through annotate-snippets, plain text):
/// the headline, ` --> file:line:col`, the source line with carets under the span and the
/// label, then the notes and the help. A place outside `source` shows the location alone.
pub fn render(file: &str, source: &str, d: &Diagnostic) -> String {
    use annotate_snippets::{Level, Renderer, Snippet};
    let level = match d.severity {
        Severity::Error => Level::Error,
        Severity::Warning => Level::Warning,
    };
    let text = d
        .line
        .checked_sub(1)
        .and_then(|i| source.split('\n').nth(i))
        .map(|l| l.strip_suffix('\r').unwrap_or(l));
    let mut message = level.title(&d.message);
    let origin;
    match text {
        Some(text) => {
            let span = char_span(text, d.column, d.width);
            let mut mark = level.span(span);
            if let Some(label) = &d.label {
                mark = mark.label(label);
            }
            message = message.snippet(
                Snippet::source(text)
                    .line_start(d.line)
                    .origin(file)
                    .annotation(mark),
            );
        }
        None => {
            origin = located(file, d.line, d.column);
            message = message.footer(Level::Note.title(&origin));
        }
    }
    for note in &d.notes {
        message = message.footer(Level::Note.title(note));
    }
    for help in &d.help {
        message = message.footer(Level::Help.title(help));
    }
    Renderer::plain().render(message).to_string()
}

/// The one-line form of every diagnostic in rendered `text`, `file:line:col: error: message`
/// (each a headline directly followed by its ` --> ` line), one per line: what cargo's
/// `--message-format short` shows, for logs and for tests that look for a message at a place.
pub fn short(text: &str) -> String {
    let lines: Vec<&str> = text.lines().collect();
    let items: Vec<String> = lines
        .windows(2)
        .filter_map(|w| {
            let at = w[1].trim_start().strip_prefix("--> ")?;
            let (level, message) = w[0].split_once(": ")?;
            matches!(level, "error" | "warning").then(|| format!("{at}: {level}: {message}"))
        })
        .collect();
    items.join("\n")
}

/// `at file:line:col` (or `in file`) for a message whose place the source does not show.
fn located(file: &str, line: usize, column: usize) -> String {
    if line == 0 {
        format!("in {file}")
    } else {
        format!("at {file}:{line}:{column}")
    }
}

/// The byte range of `width` characters from 1-based character `column` of `line`, clamped
/// to the line (a column past its end marks the end).
fn char_span(line: &str, column: usize, width: usize) -> std::ops::Range<usize> {
    let byte = |k: usize| line.char_indices().nth(k).map_or(line.len(), |(b, _)| b);
    let start = byte(column.saturating_sub(1));
    let end = byte(column.saturating_sub(1) + width.max(1));
    start..end.max(start)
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
        for ((line, col, msg), width) in self.items.iter().zip(&self.widths) {
            let (headline, help) = split_help(msg);
            let d = Diagnostic {
                width: *width,
                help,
                ..Diagnostic::error(*line, *col, headline)
            };
            writeln!(f, "{}\n", render(&self.file, &self.source, &d))?;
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

/// A message's headline and its suggestion, if it ends with one (`…; did you mean `x`?`): the
/// suggestion is shown as a `= help:` line, as rustc shows its own.
fn split_help(message: &str) -> (&str, Vec<String>) {
    let (head, mut help) = match message.find("\nhelp: ") {
        Some(i) => (
            &message[..i],
            message[i + 1..]
                .split("\nhelp: ")
                .map(|h| h.trim_start_matches("help: ").to_string())
                .collect(),
        ),
        None => (message, Vec::new()),
    };
    match head.find("; did you mean ") {
        Some(i) => {
            help.insert(0, head[i + 2..].to_string());
            (&head[..i], help)
        }
        None => (head, help),
    }
}

/// The first bracket of `source` that does not pair up, as (line, column, message), 1-based:
/// an opener closed by the wrong bracket or never closed (located at the opener, where the
/// mistake usually is, naming the closer that came first), or a closer with nothing open.
/// Comments and string literals are skipped. `None` when every bracket pairs.
pub fn unbalanced(source: &str) -> Option<(usize, usize, String)> {
    let mut open: Vec<(char, usize, usize)> = Vec::new();
    let (mut line, mut col) = (1, 0);
    let mut chars = source.chars().peekable();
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
                    if closer_of(o) == c
                        && l != line
                        && starts_line(source, line, col)
                        && indent(source, line) != indent(source, l) =>
                {
                    let want = closer_of(o);
                    return Some((
                        l,
                        k,
                        format!(
                            "this `{o}` is not closed: the `{c}` at {line}:{col} is indented as an outer item's; add `{want}` where this one ends"
                        ),
                    ));
                }
                Some((o, ..)) if closer_of(o) == c => {}
                Some((o, l, k)) => {
                    let want = closer_of(o);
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
                closer_of(o)
            ),
        )
    })
}

/// The bracket closing the opener `c`.
fn closer_of(c: char) -> char {
    match c {
        '(' => ')',
        '[' => ']',
        _ => '}',
    }
}

/// Consumes `chars` up to and including `end` (`"\n"`, `"*/"` or an unescaped `"`), counting
/// `line` and `col` as it goes: a comment or a string literal skipped.
fn skip_to(
    chars: &mut std::iter::Peekable<std::str::Chars>,
    line: &mut usize,
    col: &mut usize,
    end: &str,
) {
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
        assert!(
            d.to_string().starts_with("error: the spec is not UTF-8"),
            "{d}"
        );
        assert!(d.to_string().contains("\n --> x.lac:2:14\n"), "{d}");
        assert_eq!(decode("x.lac", b"ok".to_vec()).unwrap(), "ok");
    }

    #[test]
    fn suggests_near_names_only() {
        assert_eq!(suggest("fcc", ["fc", "fs", "w"]), Some("fc"));
        assert_eq!(suggest("velocity", ["fc", "fs", "w"]), None);
    }
}

#[cfg(test)]
mod render_tests {
    use super::*;

    #[test]
    fn renders_as_rustc_does() {
        let source = "line one\n  let x = bad + 1;\n";
        let mut d = Diagnostic::error(2, 11, "unknown name `bad`");
        d.width = 3;
        d.label = Some("not declared".into());
        d.notes.push("names are declared in `signals`".into());
        d.help.push("write `good`".into());
        assert_eq!(
            render("f.lac", source, &d),
            "error: unknown name `bad`\n --> f.lac:2:11\n  |\n2 |   let x = bad + 1;\n  |           ^^^ not declared\n  |\n  = note: names are declared in `signals`\n  = help: write `good`"
        );
    }

    #[test]
    fn a_suggestion_is_a_help_line() {
        let d = Diagnostics::at(
            "f.lac",
            "params fc;\nlinear fcc * v;\n",
            2,
            8,
            "unknown parameter `fcc`; did you mean `fc`?".into(),
        );
        let text = d.to_string();
        assert!(
            text.starts_with("error: unknown parameter `fcc`\n --> f.lac:2:8\n"),
            "{text}"
        );
        assert!(text.contains("\n  = help: did you mean `fc`?"), "{text}");
        assert_eq!(
            split_help("no suggestion here"),
            ("no suggestion here", Vec::new())
        );
        // `\nhelp: ` lines become help lines, after a "did you mean".
        assert_eq!(
            split_help("bad `x`; did you mean `y`?\nhelp: one\nhelp: two"),
            (
                "bad `x`",
                vec!["did you mean `y`?".to_string(), "one".into(), "two".into()]
            )
        );
    }

    #[test]
    fn carets_count_characters_not_bytes() {
        let d = Diagnostic {
            width: 2,
            ..Diagnostic::error(1, 6, "here")
        };
        let shown = render("f.lac", "θ̂ = ab;", &d);
        assert!(shown.contains(" --> f.lac:1:6\n"), "{shown}");
        // θ̂ is two characters (θ and the combining hat), one column wide to the eye: `ab`,
        // the 6th and 7th characters, are underlined at the 5th and 6th columns of the text.
        let lines: Vec<&str> = shown.lines().collect();
        assert_eq!(lines[3], "1 | θ̂ = ab;", "{shown}");
        assert_eq!(lines[4], "  |     ^^", "{shown}");
    }

    #[test]
    fn the_short_form_pairs_each_headline_with_its_place() {
        let source = "a\nb\nc\nd\ne\nf\ng\nh\ni\nj\nk\n";
        let text = format!(
            "{}\n\n{}",
            render("f.lac", source, &Diagnostic::error(2, 1, "first: x")),
            render(
                "f.lac",
                source,
                &Diagnostic {
                    severity: Severity::Warning,
                    ..Diagnostic::error(11, 1, "second")
                }
            )
        );
        assert_eq!(
            short(&text),
            "f.lac:2:1: error: first: x\nf.lac:11:1: warning: second"
        );
        assert_eq!(short("error: no place\n = note: x"), "");
    }

    #[test]
    fn a_place_past_the_source_is_named_without_a_snippet() {
        let shown = render("f.lac", "x", &Diagnostic::error(9, 1, "past the end"));
        assert_eq!(shown, "error: past the end\n = note: at f.lac:9:1");
    }
}
