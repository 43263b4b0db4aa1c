//! Where a spec was written, carried inside the generated `SPEC` text, so that what is found
//! in that text later — a refutation by `lac_verify::prove(C::SPEC)` in a test, an error of
//! `lemma_tests!` — is reported at the user's file, line and column.
//!
//! The `SPEC` of a spec file (`build.rs`, `lipgen generate`) is the file's text as written, then
//! a last line naming the file ([`tagged`]): its lines are the file's lines. The `SPEC` of a
//! `controller! { … }` is the macro's input laid out at its own lines and columns, the lines
//! before it blank, then the line naming the Rust file ([`of_tokens`]), so a line of `SPEC` is
//! that line of the user's source. That needs rustc ≥ 1.88, which tells a proc macro where its
//! tokens are; on an older compiler, or for tokens that cannot be laid out (made by another
//! macro), `SPEC` is the tokens re-flowed and names no file: positions are then in `SPEC`.

use proc_macro2::{LineColumn, Span, TokenStream, TokenTree};

/// How the last line of a `SPEC` that names its file begins.
pub const MARK: &str = "// lipschitz-ac spec, written in ";

/// What diagnostics call a `SPEC` that names no file.
pub const UNNAMED: &str = "SPEC";

/// `text` with its lines kept (trailing blank space dropped) and a last line naming `file`.
pub fn tagged(file: &str, text: &str) -> String {
    format!("{}\n{MARK}{file}", text.trim_end())
}

/// The file a `SPEC` names on its last line, if it names one.
pub fn file(spec: &str) -> Option<&str> {
    let last = spec.trim_end().rsplit('\n').next()?;
    last.strip_prefix(MARK).filter(|f| !f.is_empty())
}

/// The name under which a `SPEC`'s diagnostics are shown: its file, else [`UNNAMED`].
pub fn name(spec: &str) -> &str {
    file(spec).unwrap_or(UNNAMED)
}

/// The `SPEC` text of a macro's input: laid out where it was written and [`tagged`] with the
/// source file when the compiler says where that is, else the tokens re-flowed.
pub fn of_tokens(tokens: &TokenStream) -> String {
    match laid_out(tokens) {
        Some((file, text)) => tagged(&file, &text),
        None => tokens.to_string(),
    }
}

/// The source file of `tokens` and their original text at their original lines and columns
/// (earlier lines blank, `//` comments inside groups kept); `None` when the compiler gives no
/// positions or the text would not be the same tokens.
fn laid_out(tokens: &TokenStream) -> Option<(String, String)> {
    let first = tokens.clone().into_iter().next()?;
    let file = first.span().file();
    if first.span().start().line == 0 || file.is_empty() || file.starts_with('<') {
        return None;
    }
    let mut out = Layout {
        text: String::new(),
        at: LineColumn { line: 1, column: 0 },
    };
    for tt in tokens.clone() {
        let span = tt.span();
        if span.file() != file || !out.place(&tt, span)? {
            return None;
        }
    }
    let same = out.text.parse::<TokenStream>().ok()?.to_string() == tokens.to_string();
    same.then_some((file, out.text))
}

/// Text being laid out, and the position after its last character (1-based line, 0-based
/// column in characters, as spans count).
struct Layout {
    text: String,
    at: LineColumn,
}

impl Layout {
    /// Writes `tt`'s source text at its place: `Some(true)` when written or already covered
    /// (the `[doc = …]` of a `///` comment written as the comment), `Some(false)` when it
    /// overlaps what is written or its text does not end where its span does.
    fn place(&mut self, tt: &TokenTree, span: Span) -> Option<bool> {
        let (start, end) = (span.start(), span.end());
        if before(start, self.at) {
            return Some(!before(self.at, end));
        }
        let text = match tt {
            TokenTree::Group(g) if g.delimiter() == proc_macro2::Delimiter::None => return None,
            _ => span.source_text()?,
        };
        self.advance_to(start);
        self.write(&text);
        Some(self.at == end)
    }

    /// Newlines and spaces up to `to`.
    fn advance_to(&mut self, to: LineColumn) {
        while self.at.line < to.line {
            self.text.push('\n');
            self.at = LineColumn {
                line: self.at.line + 1,
                column: 0,
            };
        }
        while self.at.column < to.column {
            self.text.push(' ');
            self.at.column += 1;
        }
    }

    fn write(&mut self, text: &str) {
        for c in text.chars() {
            self.text.push(c);
            if c == '\n' {
                self.at = LineColumn {
                    line: self.at.line + 1,
                    column: 0,
                };
            } else {
                self.at.column += 1;
            }
        }
    }
}

/// Whether `a` comes strictly before `b`.
fn before(a: LineColumn, b: LineColumn) -> bool {
    (a.line, a.column) < (b.line, b.column)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_tagged_text_keeps_its_lines_and_names_its_file() {
        let spec = tagged("specs/shaft.lac", "\n/// doc\npub controller X {}\n\n");
        assert_eq!(
            spec,
            "\n/// doc\npub controller X {}\n// lipschitz-ac spec, written in specs/shaft.lac"
        );
        assert_eq!(file(&spec), Some("specs/shaft.lac"));
        assert_eq!(name(&spec), "specs/shaft.lac");
    }

    #[test]
    fn a_text_without_the_last_line_names_no_file() {
        assert_eq!(file("pub controller X {}"), None);
        assert_eq!(name("pub controller X {}"), UNNAMED);
        // The mark counts on the last line only, and an empty name is no name.
        let inner = format!("{MARK}a.lac\npub controller X {{}}");
        assert_eq!(file(&inner), None);
        assert_eq!(file(MARK), None);
    }

    #[test]
    fn tokens_without_compiler_positions_are_re_flowed_and_name_no_file() {
        // Tokens parsed from a string (not by the compiler) have no source file: the text is
        // theirs re-flowed, as before rustc 1.88.
        let tokens: TokenStream = "pub controller X { signals v ; }".parse().unwrap();
        let spec = of_tokens(&tokens);
        assert_eq!(spec, tokens.to_string());
        assert_eq!(file(&spec), None);
    }
}
