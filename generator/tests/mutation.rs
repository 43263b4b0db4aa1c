//! Mutation test of the front end: every spec of `generated/specs`, `tests/specs` and the
//! examples, mutated by token deletions, duplications, swaps and insertions, lines deleted,
//! doubled or borrowed from another spec, numbers replaced by 0, -0, 1e308, 1e-308, 4294967296
//! and other edge values, huge exponents (`^2147483647`, `^-2147483648`), deep nesting (an atom
//! or a bracketed group wrapped in 255–300 parentheses or unary minuses), long chains of one
//! operator, expressions at the edges of f64 and of each function's domain, long identifiers,
//! unicode identifiers, Rust keywords and emitted names as identifiers, and invalid UTF-8 bytes
//! (decoded as `lipgen` and `build.rs` read a file).
//!
//! For every mutant, through `check` (`compile_str` and `robot::compile_str`, and `compile` on
//! the tokens), `generate` (`generate_str`) and the proc macro's expansion (`expand`, when the
//! mutant lexes):
//!
//! * no panic (each mutant runs under `catch_unwind` on its own thread with a 2 MiB stack, so a
//!   stack overflow aborts the test binary and cannot pass unnoticed);
//! * every error located: its message reads `mutant.lac:line:col` within the source, its span is
//!   a token of the spec (not the call site, which `Diagnostics` would show at 1:1), and it is
//!   not an internal error;
//! * every successful `generate` output, and every expansion that is not an error, parses with
//!   `syn`;
//! * a sample of the successful outputs compiles: the first 3 accepted mutants of each class of
//!   mutation (every accepted mutant with `LAC_HEAVY=1`) and every accepted input of the corpus,
//!   each a module of a `no_std` scratch crate depending on lac-runtime and nalgebra, built
//!   by one nested `cargo build` (its dependencies are built once, under the target
//!   directory's `tmp/`); an accepted mutant whose output does not compile is written to the
//!   corpus.
//!
//! A second campaign aims at the back ends: declared names renamed everywhere to names of the
//! emitted code and of what it includes (C's and Rust's keywords, math.h, stdint.h, float.h,
//! Rust's prelude, the runtime's `lac_…`, the emitted locals and the controller's C macros,
//! names C99 cannot spell), numbers at the edges of f32, structural mutations, and hostile file
//! stems (the C's base name and include guard). Each mutant goes through `check` and every
//! output mode (Rust f64, f32 and fixed tuning; C f64, f32, fixed tuning and header-only): no
//! panic, every error located, the modes agree with `check`, and every accepted output compiles
//! with a `rustc` or `cc` run of its own (`tests/support`), so one error cannot hide another.
//! 24 mutants (168 generate runs) by default, 800 (5 600) with `LAC_HEAVY=1`,
//! `LAC_MODE_MUTANTS=n` any count.
//!
//! The random generator is seeded, so a run is reproducible. The default run is bounded
//! (1 500 mutants); `LAC_HEAVY=1` runs 20 000, `LAC_MUTANTS=n` any count. A failing mutant is
//! shrunk (tokens deleted while the same class of failure remains) and written to
//! `tests/mutation-corpus/` with a comment line saying what failed; every file there is
//! re-checked on each run. A stack overflow aborts before anything is written: such an input
//! goes into the corpus by hand. An accepted mutant whose code does not compile is written
//! there as found (shrinking would take a build per step).

use std::fmt::Write as _;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};

use proc_macro2::{TokenStream, TokenTree};

mod support;

/// The name every mutant is compiled under: errors must read `mutant.lac:line:col`.
const FILE: &str = "mutant.lac";

// ---- random numbers ----

/// SplitMix64: small, seeded, good enough to pick mutations.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in `0..n` (`n > 0`).
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }

    fn pick<'a, T>(&mut self, items: &'a [T]) -> &'a T {
        &items[self.below(items.len())]
    }
}

// ---- a spec's text as tokens ----

/// A lexical token with the whitespace and comments before it: joining `pre + text` of every
/// token, then `tail`, gives back the source.
#[derive(Clone, Debug)]
struct Tok {
    pre: String,
    text: String,
}

#[derive(Clone, Debug)]
struct Lexed {
    toks: Vec<Tok>,
    tail: String,
}

impl Lexed {
    fn text(&self) -> String {
        let mut s = String::new();
        for t in &self.toks {
            s.push_str(&t.pre);
            s.push_str(&t.text);
        }
        s.push_str(&self.tail);
        s
    }
}

fn is_ident_start(c: char) -> bool {
    c == '_' || c.is_alphabetic()
}

fn is_ident_continue(c: char) -> bool {
    c == '_' || c.is_alphanumeric() || ('\u{300}'..='\u{36f}').contains(&c)
}

fn is_number(s: &str) -> bool {
    s.starts_with(|c: char| c.is_ascii_digit())
}

fn is_ident(s: &str) -> bool {
    s.starts_with(is_ident_start)
}

/// A rough lexer of spec text: identifiers, numbers (with exponents), single punctuation
/// characters; whitespace and comments (doc comments too) go into the next token's `pre`.
fn lex(src: &str) -> Lexed {
    let chars: Vec<char> = src.chars().collect();
    let mut toks = Vec::new();
    let mut pre = String::new();
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        if c.is_whitespace() {
            pre.push(c);
            i += 1;
        } else if c == '/' && chars.get(i + 1) == Some(&'/') {
            while i < chars.len() && chars[i] != '\n' {
                pre.push(chars[i]);
                i += 1;
            }
        } else {
            let start = i;
            if is_ident_start(c) {
                while i < chars.len() && is_ident_continue(chars[i]) {
                    i += 1;
                }
            } else if c.is_ascii_digit() {
                while i < chars.len() {
                    let d = chars[i];
                    let after_e = i > start && matches!(chars[i - 1], 'e' | 'E');
                    if d.is_ascii_alphanumeric() || d == '.' || d == '_' || (after_e && d == '-') {
                        i += 1;
                    } else {
                        break;
                    }
                }
            } else {
                i += 1;
            }
            toks.push(Tok {
                pre: std::mem::take(&mut pre),
                text: chars[start..i].iter().collect(),
            });
        }
    }
    Lexed { toks, tail: pre }
}

// ---- mutations ----

const NUMBERS: &[&str] = &[
    "0",
    "-0",
    "0.0",
    "1e308",
    "1e-308",
    "1e309",
    "4294967296",
    "18446744073709551616",
    "1e99999",
    "1e-400",
    "1e400",
    "4.9e-324",
    "2.2250738585072014e-308",
    "1.7976931348623157e308",
    "0x10",
    "1_000",
    "1f32",
    "1.",
    "1e",
    "00000000000000000000000000000000000000001",
    "0.00000000000000000000000000000000000000000000000000000000000000000000001",
];
const EXPONENTS: &[&str] = &[
    "2147483647",
    "-2147483648",
    "(-2147483648)",
    "4294967296",
    "0",
    "-1",
    "0.5",
];
const UNICODE: &[&str] = &[
    "θ̂",
    "ẋ",
    "変数",
    "ǅx",
    "ℝ",
    "Ω",
    "éé",
    "ı",
    "ß",
    "a\u{200d}b",
    "🙂",
    "\u{feff}",
    "x\u{301}",
];
/// Names that are Rust keywords, raw identifiers, or names of the emitted code and its prelude.
const NAMES: &[&str] = &[
    "r#type", "r#fn", "r#match", "self", "Self", "super", "crate", "_", "async", "dyn", "try",
    "union", "f64", "f32", "core", "Option", "new", "step", "u", "e", "e_eps", "libm", "x", "dt",
    "theta", "state", "sat", "pi", "inf", "NaN",
];
const DEPTHS: &[usize] = &[255, 256, 257, 300];
/// Operators a long chain repeats after an atom: `x / x / x …` nests as deep as it is long.
const CHAIN_OPS: &[&str] = &["/", "*", "+", "-", "*-", "/-", "^2*", "- -"];
/// Expressions put in an atom's place: values at the edges of f64 and of each function's domain.
const SPLICES: &[&str] = &[
    "(1 / 0)",
    "(0 / 0)",
    "(0 ^ 0)",
    "(0 ^ -1)",
    "(0 ^ 0.5)",
    "(1e308 * 1e308)",
    "(1e308 + 1e308)",
    "exp(1e308)",
    "exp(-1e308)",
    "ln(0)",
    "ln(-1)",
    "sqrt(-1)",
    "sqrt(0)",
    "abs(sgn(0))",
    "tanh(1e308)",
    "sin(1e308)",
    "min(1e308, -1e308)",
    "max(0, 0, 0)",
    "min()",
    "exp()",
    "(1 - 1)",
    "(-0 * -0)",
    "(2 ^ 1024)",
    "(10 ^ 400)",
    "(0.1 ^ 400)",
];

/// The index of the bracket closing the one at `open`, if `open` is an opening bracket.
fn matching(toks: &[Tok], open: usize) -> Option<usize> {
    let (o, c) = match toks[open].text.as_str() {
        "(" => ("(", ")"),
        "[" => ("[", "]"),
        "{" => ("{", "}"),
        _ => return None,
    };
    let mut depth = 0usize;
    for (j, t) in toks.iter().enumerate().skip(open) {
        if t.text == o {
            depth += 1;
        } else if t.text == c {
            depth -= 1;
            if depth == 0 {
                return Some(j);
            }
        }
    }
    None
}

/// The indices of the tokens satisfying `f`.
fn positions(l: &Lexed, f: impl Fn(&str) -> bool) -> Vec<usize> {
    (0..l.toks.len()).filter(|&i| f(&l.toks[i].text)).collect()
}

/// Applies one random mutation to `l`; its name.
fn mutate_once(l: &mut Lexed, rng: &mut Rng) -> &'static str {
    let n = l.toks.len();
    if n == 0 {
        l.toks.push(Tok {
            pre: String::new(),
            text: "x".into(),
        });
        return "insert";
    }
    match rng.below(16) {
        0 | 1 => {
            let i = rng.below(n);
            l.toks[i].text.clear();
            "delete"
        }
        2 => {
            let i = rng.below(n);
            let t = l.toks[i].text.clone();
            l.toks[i].text = format!("{t} {t}");
            "duplicate"
        }
        3 if n > 1 => {
            let i = rng.below(n - 1);
            let t = std::mem::take(&mut l.toks[i].text);
            l.toks[i].text = std::mem::replace(&mut l.toks[i + 1].text, t);
            "swap"
        }
        4 | 5 => {
            let nums = positions(l, is_number);
            if nums.is_empty() {
                return "none";
            }
            let i = *rng.pick(&nums);
            l.toks[i].text = (*rng.pick(NUMBERS)).into();
            "number"
        }
        6 => {
            // A huge exponent: replace the one after a `^`, or raise an atom to it.
            let e = *rng.pick(EXPONENTS);
            let carets = positions(l, |t| t == "^");
            if !carets.is_empty() && rng.below(2) == 0 {
                let i = *rng.pick(&carets);
                if i + 1 < n {
                    l.toks[i + 1].text = e.into();
                    return "exponent";
                }
            }
            let atoms = positions(l, |t| is_ident(t) || is_number(t) || t == ")");
            if atoms.is_empty() {
                return "none";
            }
            let i = *rng.pick(&atoms);
            l.toks[i].text.push('^');
            l.toks[i].text.push_str(e);
            "exponent"
        }
        7 | 8 => {
            // Deep nesting around an atom or a bracketed group.
            let depth = *rng.pick(DEPTHS);
            let starts = positions(l, |t| is_ident(t) || is_number(t) || t == "(" || t == "[");
            if starts.is_empty() {
                return "none";
            }
            let i = *rng.pick(&starts);
            let j = matching(&l.toks, i).unwrap_or(i);
            match rng.below(3) {
                0 => {
                    l.toks[i].text.insert_str(0, &"(".repeat(depth));
                    l.toks[j].text.push_str(&")".repeat(depth));
                    "nest-parens"
                }
                1 => {
                    l.toks[i].text.insert_str(0, &"-".repeat(depth));
                    "nest-minus"
                }
                _ => {
                    l.toks[i].text.insert_str(0, &"-(".repeat(depth / 2));
                    l.toks[j].text.push_str(&")".repeat(depth / 2));
                    "nest-minus-parens"
                }
            }
        }
        9 => {
            let ids = positions(l, is_ident);
            if ids.is_empty() {
                return "none";
            }
            let i = *rng.pick(&ids);
            let len = *rng.pick(&[256, 4096, 70_000]);
            if rng.below(2) == 0 {
                l.toks[i].text = "a".repeat(len);
            } else {
                let t = l.toks[i].text.clone();
                l.toks[i].text = t.repeat(len / t.len().max(1) + 1);
            }
            "long-ident"
        }
        10 => {
            let ids = positions(l, is_ident);
            if ids.is_empty() {
                return "none";
            }
            let i = *rng.pick(&ids);
            let u = if rng.below(2) == 0 {
                *rng.pick(UNICODE)
            } else {
                *rng.pick(NAMES)
            };
            if rng.below(2) == 0 {
                l.toks[i].text = u.into();
            } else {
                l.toks[i].text.push_str(u);
            }
            "ident"
        }
        12 => {
            let atoms = positions(l, |t| is_ident(t) || is_number(t));
            if atoms.is_empty() {
                return "none";
            }
            let i = *rng.pick(&atoms);
            l.toks[i].text = (*rng.pick(SPLICES)).into();
            "splice"
        }
        14 => {
            // A long chain of one operator over an atom: nested as deep as it is long.
            let atoms = positions(l, |t| is_ident(t) || is_number(t));
            if atoms.is_empty() {
                return "none";
            }
            let i = *rng.pick(&atoms);
            let op = *rng.pick(CHAIN_OPS);
            let len = *rng.pick(&[17, 17, 300, 300, 300, 3_000]);
            let t = l.toks[i].text.clone();
            l.toks[i].text = format!("{t}{}", format!(" {op} {t}").repeat(len));
            "chain"
        }
        13 => {
            // A token of the spec inserted elsewhere.
            let from = rng.below(n);
            let to = rng.below(n);
            let t = l.toks[from].text.clone();
            l.toks[to].text.insert_str(0, &format!("{t} "));
            "insert"
        }
        _ => {
            // Another identifier of the same spec in this one's place (a name used twice, a
            // parameter where a signal was, ...).
            let ids = positions(l, is_ident);
            if ids.len() < 2 {
                return "none";
            }
            let a = *rng.pick(&ids);
            let b = *rng.pick(&ids);
            l.toks[a].text = l.toks[b].text.clone();
            "rename"
        }
    }
}

/// A line of `src` deleted or doubled, or a line of `other` (another spec, or the same)
/// put in: an item missing, given twice, or borrowed from another kind of spec.
fn mutate_lines(src: &str, other: &str, rng: &mut Rng) -> (String, &'static str) {
    let mut lines: Vec<&str> = src.lines().collect();
    if lines.is_empty() {
        return (other.into(), "line-insert");
    }
    let i = rng.below(lines.len());
    let op = match rng.below(3) {
        0 => {
            lines.remove(i);
            "line-delete"
        }
        1 => {
            lines.insert(i, lines[i]);
            "line-duplicate"
        }
        _ => {
            let theirs: Vec<&str> = other.lines().collect();
            lines.insert(i, *rng.pick(&theirs));
            "line-insert"
        }
    };
    (lines.join("\n") + "\n", op)
}

/// Bytes that are not UTF-8, put at a random offset of `src` (on a character boundary, so the
/// rest stays text).
fn invalid_utf8(src: &str, rng: &mut Rng) -> Vec<u8> {
    const BAD: &[&[u8]] = &[
        b"\xff",
        b"\xc0\x80",
        b"\x80",
        b"\xe2\x82",
        b"\xed\xa0\x80",
        b"\xf8\x88\x80\x80\x80",
    ];
    let boundaries: Vec<usize> = src
        .char_indices()
        .map(|(i, _)| i)
        .chain([src.len()])
        .collect();
    let at = *rng.pick(&boundaries);
    let mut out = src.as_bytes()[..at].to_vec();
    out.extend_from_slice(BAD[rng.below(BAD.len())]);
    out.extend_from_slice(&src.as_bytes()[at..]);
    out
}

// ---- the oracle ----

/// What one mutant did.
#[derive(Clone, Debug, PartialEq, Eq)]
enum Outcome {
    /// `generate` succeeded (its output parsed): the generated code.
    Accepted(String),
    /// Every stage that failed gave a located error.
    Rejected,
    /// A failure: its class and a description.
    Failed(Failure, String),
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Failure {
    Panic,
    Unlocated,
    Unparsable,
    /// Accepted, but the generated code does not compile (found by the compiled sample).
    Uncompilable,
}

impl Failure {
    fn name(self) -> &'static str {
        match self {
            Failure::Panic => "panic",
            Failure::Unlocated => "unlocated",
            Failure::Unparsable => "unparsable",
            Failure::Uncompilable => "uncompilable",
        }
    }
}

/// Whether `s` contains `mutant.lac:<digits>:<digits>`.
fn has_location(s: &str) -> bool {
    has_location_in(s, FILE)
}

/// Whether `s` contains `file:<digits>:<digits>`.
fn has_location_in(s: &str, file: &str) -> bool {
    let pat = format!("{file}:");
    s.match_indices(&pat).any(|(i, _)| {
        let rest = &s[i + pat.len()..];
        let line = rest.bytes().take_while(u8::is_ascii_digit).count();
        if line == 0 || rest.as_bytes().get(line) != Some(&b':') {
            return false;
        }
        rest[line + 1..].starts_with(|c: char| c.is_ascii_digit())
    })
}

/// Why the diagnostics `d` of `source` are not properly located, if they are not.
fn unlocated(stage: &str, source: &str, d: &lac_generator::Diagnostics) -> Option<String> {
    unlocated_in(stage, FILE, source, d)
}

/// [`unlocated`] for the spec file `file`.
fn unlocated_in(
    stage: &str,
    file: &str,
    source: &str,
    d: &lac_generator::Diagnostics,
) -> Option<String> {
    let shown = d.to_string();
    let lines = source.split('\n').count();
    if d.items.is_empty() || !has_location_in(&shown, file) {
        return Some(format!("{stage}: error without a location:\n{shown}"));
    }
    for (line, col, msg) in &d.items {
        if msg.contains("does not parse") {
            return Some(format!("{stage}: emitted code does not parse:\n{shown}"));
        }
        if *line == 0 || *col == 0 || *line > lines || msg.contains("internal error") {
            return Some(format!(
                "{stage}: error not at a place of the spec:\n{shown}"
            ));
        }
    }
    None
}

/// The failure class of an [`unlocated`] message.
fn class_of(message: String) -> (Failure, String) {
    if message.contains("does not parse") {
        (Failure::Unparsable, message)
    } else {
        (Failure::Unlocated, message)
    }
}

/// The oracle for one text: the generated code if `generate` succeeded, `None` if every stage
/// gave a located error; `Err` on the first failure.
fn check_text(source: &str) -> Result<Option<String>, (Failure, String)> {
    for (stage, r) in [
        (
            "check",
            lac_generator::compile_str(FILE, source).map(|_| ()),
        ),
        (
            "check (robot)",
            lac_generator::robot::compile_str(FILE, source).map(|_| ()),
        ),
    ] {
        if let Err(d) = r {
            unlocated(stage, source, &d).map_or(Ok(()), |m| Err(class_of(m)))?;
        }
    }
    // The same stages on tokens: every error's span must be a place of the spec, not the
    // call site (which `Diagnostics` would show at 1:1).
    if let Ok(tokens) = source.parse::<TokenStream>() {
        for (stage, r) in [
            ("compile", lac_generator::compile(tokens.clone()).err()),
            (
                "compile (robot)",
                lac_generator::robot::compile(tokens).err(),
            ),
        ] {
            for e in r.into_iter().flatten() {
                if e.span().source_text().is_none() {
                    return Err((
                        Failure::Unlocated,
                        format!("{stage}: error spanned at no token of the spec: {e}"),
                    ));
                }
            }
        }
    }
    let accepted = match lac_generator::generate_str(FILE, source) {
        Ok(g) => {
            if let Err(e) = syn::parse_file(&g.code) {
                return Err((
                    Failure::Unparsable,
                    format!("generate: output does not parse: {e}"),
                ));
            }
            Some(g.code)
        }
        Err(d) => {
            unlocated("generate", source, &d).map_or(Ok(()), |m| Err(class_of(m)))?;
            None
        }
    };
    if let Ok(tokens) = source.parse::<TokenStream>() {
        let out = lac_generator::expand(tokens);
        check_expansion(out)?;
    }
    Ok(accepted)
}

/// An expansion is either `compile_error!`s, each spanned at a place of the spec (line ≥ 1 with
/// span locations on), or items that parse as a file.
fn check_expansion(out: TokenStream) -> Result<(), (Failure, String)> {
    let mut errors = 0;
    let mut toks = out.clone().into_iter().peekable();
    while let Some(tt) = toks.next() {
        let TokenTree::Ident(id) = &tt else { continue };
        if id == "compile_error" {
            errors += 1;
            let start = id.span().start();
            let message = toks.nth(1).map(|g| g.to_string()).unwrap_or_default();
            if message.contains("internal error") {
                // The expansion's own output did not lex: emitted code that does not parse.
                return Err((Failure::Unparsable, format!("expand: {message}")));
            }
            if id.span().source_text().is_none() {
                return Err((
                    Failure::Unlocated,
                    format!(
                        "expand: error at {}:{}: {message}",
                        start.line, start.column
                    ),
                ));
            }
        }
    }
    if errors == 0 {
        syn::parse2::<syn::File>(out).map_err(|e| {
            (
                Failure::Unparsable,
                format!("expand: output does not parse: {e}"),
            )
        })?;
    }
    Ok(())
}

/// The oracle for a spec file's bytes, as `lipgen` reads them.
fn check_bytes(bytes: &[u8]) -> Result<Option<String>, (Failure, String)> {
    match lac_generator::diag::decode(FILE, bytes.to_vec()) {
        Ok(text) => check_text(&text),
        Err(d) => {
            let shown = String::from_utf8_lossy(bytes);
            unlocated("decode", &shown, &d).map_or(Ok(None), |m| Err((Failure::Unlocated, m)))
        }
    }
}

/// Runs the oracle on a fresh thread with a 2 MiB stack (the default of spawned threads; a
/// stack overflow aborts the test binary) and with panics caught. A fresh thread per input
/// also keeps the span source map of `proc-macro2`, one per thread, from growing over a run.
fn outcome(bytes: &[u8]) -> Outcome {
    let bytes = bytes.to_vec();
    isolated(move || check_bytes(&bytes))
}

/// Runs `f` as [`outcome`] runs the oracle.
fn isolated(
    f: impl FnOnce() -> Result<Option<String>, (Failure, String)> + Send + 'static,
) -> Outcome {
    match on_thread(f) {
        Ok(Ok(Some(code))) => Outcome::Accepted(code),
        Ok(Ok(None)) => Outcome::Rejected,
        Ok(Err((f, m))) => Outcome::Failed(f, m),
        Err(msg) => Outcome::Failed(Failure::Panic, format!("panic: {msg}")),
    }
}

/// Runs `f` on a fresh `mutant` thread with a 2 MiB stack, its panic caught: `Err` holds the
/// panic's message.
fn on_thread<T: Send + 'static>(f: impl FnOnce() -> T + Send + 'static) -> Result<T, String> {
    static QUIET: std::sync::Once = std::sync::Once::new();
    QUIET.call_once(|| {
        // Caught panics of mutants are counted and reported; printing each would only add noise.
        let default = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if std::thread::current().name() != Some("mutant") {
                default(info);
            }
        }));
    });
    let joined = std::thread::Builder::new()
        .name("mutant".into())
        .stack_size(2 << 20)
        .spawn(move || catch_unwind(AssertUnwindSafe(f)))
        .expect("spawn a mutant thread")
        .join();
    match joined {
        Ok(Ok(t)) => Ok(t),
        Ok(Err(payload)) | Err(payload) => Err(payload
            .downcast_ref::<&str>()
            .map(|s| (*s).to_owned())
            .or_else(|| payload.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "non-string panic".into())),
    }
}

// ---- shrinking and the corpus ----

/// Deletes tokens (runs of them, then single ones) while the same class of failure remains.
fn shrink(source: &str, class: Failure) -> String {
    shrink_while(
        source,
        |text| matches!(outcome(text.as_bytes()), Outcome::Failed(f, _) if f == class),
    )
}

/// Deletes tokens of `source` while `fails` holds.
fn shrink_while(source: &str, fails: impl Fn(&str) -> bool) -> String {
    let same = |l: &Lexed| fails(&l.text());
    let mut l = lex(source);
    let mut budget = 3_000usize;
    let mut chunk = l.toks.len().div_ceil(2).max(1);
    loop {
        let mut i = 0;
        while i < l.toks.len() && budget > 0 {
            let mut cand = l.clone();
            let end = (i + chunk).min(cand.toks.len());
            cand.toks.drain(i..end);
            budget -= 1;
            if same(&cand) {
                l = cand;
            } else {
                i += chunk;
            }
        }
        if chunk == 1 || budget == 0 {
            break;
        }
        chunk = chunk.div_ceil(2);
    }
    // Comments and whitespace runs are not the failure: keep single spaces and newlines.
    let mut compact = l.clone();
    for t in &mut compact.toks {
        t.pre = if t.pre.contains('\n') {
            "\n"
        } else if t.pre.is_empty() {
            ""
        } else {
            " "
        }
        .into();
    }
    compact.tail = "\n".into();
    if same(&compact) {
        compact.text()
    } else {
        l.text()
    }
}

fn corpus_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/mutation-corpus")
}

/// Writes a minimal failing input to the corpus, a comment line on top saying what failed; its
/// path relative to the crate.
fn save(bytes: &[u8], class: Failure, what: &str) -> String {
    let dir = corpus_dir();
    std::fs::create_dir_all(&dir).expect("corpus directory");
    let hash = bytes.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x100_0000_01b3)
    });
    let first = what.lines().next().unwrap_or_default();
    let mut text = format!("// mutation test found: {first}\n").into_bytes();
    text.extend_from_slice(bytes);
    let kind = class.name();
    let name = format!("{kind}-{hash:016x}.lac");
    std::fs::write(dir.join(&name), text).expect("corpus file");
    format!("tests/mutation-corpus/{name}")
}

// ---- compiling a sample of the accepted ----

/// The directory of the scratch crates the sample is compiled in, and of their shared target
/// directory (kept between runs, so the dependencies are built once).
fn compile_dir() -> PathBuf {
    Path::new(env!("CARGO_TARGET_TMPDIR")).join("mutation-compile")
}

/// Compiles every `(name, code)` of `cases` with rustc, each as a module `name` of one `no_std`
/// library crate `crate_name` that depends on lac-runtime and nalgebra (as the workspace pins
/// it), as generated code does: one nested `cargo build`. Returns the names whose module has an
/// error, each with its error lines; `Err` when the build failed but no module has an error.
fn compile_cases(
    crate_name: &str,
    cases: &[(String, String)],
) -> Result<std::collections::BTreeMap<String, Vec<String>>, String> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let workspace = std::fs::read_to_string(root.join("Cargo.toml")).expect("workspace manifest");
    let nalgebra = workspace
        .lines()
        .find(|l| l.starts_with("nalgebra ="))
        .expect("the workspace pins nalgebra");
    let dir = compile_dir().join(crate_name);
    let src = dir.join("src");
    let _ = std::fs::remove_dir_all(&src);
    std::fs::create_dir_all(&src).expect("scratch crate");
    let runtime = root.join("generator/runtime");
    std::fs::write(
        dir.join("Cargo.toml"),
        format!(
            "[package]\nname = \"{crate_name}\"\nversion = \"0.1.0\"\nedition = \"2024\"\n\n\
             [dependencies]\nlac-runtime = {{ path = {:?} }}\n{nalgebra}\n\n[workspace]\n",
            runtime.display().to_string()
        ),
    )
    .expect("scratch manifest");
    // The workspace's lock: the same versions, all of them already downloaded.
    std::fs::copy(root.join("Cargo.lock"), dir.join("Cargo.lock")).expect("lock file");
    let mut lib = String::from("#![no_std]\n");
    for (name, code) in cases {
        let _ = writeln!(lib, "pub mod {name};");
        std::fs::write(src.join(format!("{name}.rs")), code).expect("module");
    }
    std::fs::write(src.join("lib.rs"), lib).expect("lib.rs");
    let out = std::process::Command::new(env!("CARGO"))
        .args([
            "build",
            "--lib",
            "--offline",
            "--quiet",
            "--message-format",
            "short",
        ])
        .arg("--target-dir")
        .arg(compile_dir().join("target"))
        .current_dir(&dir)
        .output()
        .expect("cargo runs");
    let stderr = String::from_utf8_lossy(&out.stderr);
    let mut failing: std::collections::BTreeMap<String, Vec<String>> = Default::default();
    for line in stderr.lines() {
        // `src/<name>.rs:12:5: error[E0425]: cannot find value `inf` in this scope`
        let Some(rest) = line.strip_prefix("src/") else {
            continue;
        };
        let Some((name, _)) = rest.split_once(".rs:") else {
            continue;
        };
        if line.contains(": error") && cases.iter().any(|(n, _)| n == name) {
            failing
                .entry(name.to_owned())
                .or_default()
                .push(line.to_owned());
        }
    }
    if !out.status.success() && failing.is_empty() {
        return Err(format!("the scratch crate did not build:\n{stderr}"));
    }
    Ok(failing)
}

/// Per class of mutation: how many mutants it made, how many of those were accepted, and the
/// first accepted ones (their source and generated code), which are compiled.
#[derive(Default)]
struct Class {
    mutants: usize,
    accepted: usize,
    sample: Vec<(String, String)>,
}

/// How many accepted mutants of each class are compiled: 3, every one with `LAC_HEAVY=1`.
fn compiled_per_class() -> usize {
    if std::env::var_os("LAC_HEAVY").is_some_and(|v| v != "0") {
        usize::MAX
    } else {
        3
    }
}

/// The module name of the `i`-th sample of class `op`.
fn module_name(op: &str, i: usize) -> String {
    format!("{}_{i}", op.replace('-', "_"))
}

// ---- the specs ----

fn specs() -> Vec<(String, String)> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let mut out = Vec::new();
    for dir in [
        "generated/specs",
        "tests/specs",
        "examples/motor-buildrs/specs",
    ] {
        let mut files: Vec<_> = std::fs::read_dir(root.join(dir))
            .unwrap_or_else(|e| panic!("{dir}: {e}"))
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|x| x == "lac"))
            .collect();
        files.sort();
        for p in files {
            let name = format!("{dir}/{}", p.file_name().unwrap().to_string_lossy());
            out.push((name, std::fs::read_to_string(&p).unwrap()));
        }
    }
    out
}

/// The text of the spec whose file is `name`.
fn spec(name: &str) -> String {
    specs()
        .into_iter()
        .find(|(n, _)| n.ends_with(name))
        .unwrap_or_else(|| panic!("no spec {name}"))
        .1
}

// ---- the run ----

#[derive(Default)]
struct Counts {
    mutants: usize,
    accepted: usize,
    rejected: usize,
    panics: usize,
    unlocated: usize,
    unparsable: usize,
}

fn mutant_count() -> usize {
    if let Some(n) = std::env::var("LAC_MUTANTS")
        .ok()
        .and_then(|s| s.parse().ok())
    {
        return n;
    }
    if std::env::var_os("LAC_HEAVY").is_some_and(|v| v != "0") {
        20_000
    } else {
        1_500
    }
}

#[test]
fn mutants_of_every_spec_never_panic_and_every_error_is_located() {
    let count = mutant_count();
    let per_class = compiled_per_class();
    let (counts, failures, mut classes, elapsed) = {
        let started = std::time::Instant::now();
        let specs = specs();
        let mut rng = Rng(0x1ac_5eed);
        let mut counts = Counts::default();
        let mut failures: Vec<String> = Vec::new();
        let mut seen: Vec<(Failure, String)> = Vec::new();
        let mut classes: std::collections::BTreeMap<&str, Class> = Default::default();
        for _ in 0..count {
            let (name, src) = rng.pick(&specs);
            let (bytes, mut ops) = if rng.below(40) == 0 {
                (invalid_utf8(src, &mut rng), vec!["invalid-utf8"])
            } else if rng.below(8) == 0 {
                let (_, other) = rng.pick(&specs);
                let (text, op) = mutate_lines(src, other, &mut rng);
                (text.into_bytes(), vec![op])
            } else {
                let mut l = lex(src);
                let k = [1, 1, 1, 2, 3][rng.below(5)];
                let ops: Vec<_> = (0..k).map(|_| mutate_once(&mut l, &mut rng)).collect();
                (l.text().into_bytes(), ops)
            };
            ops.sort_unstable();
            ops.dedup();
            for op in &ops {
                classes.entry(op).or_default().mutants += 1;
            }
            counts.mutants += 1;
            match outcome(&bytes) {
                Outcome::Accepted(code) => {
                    counts.accepted += 1;
                    for op in ops.iter().filter(|&&op| op != "none") {
                        let class = classes.get_mut(op).expect("counted above");
                        class.accepted += 1;
                        if class.sample.len() < per_class {
                            let source = String::from_utf8_lossy(&bytes).into_owned();
                            class.sample.push((source, code.clone()));
                        }
                    }
                }
                Outcome::Rejected => counts.rejected += 1,
                Outcome::Failed(f, m) => {
                    match f {
                        Failure::Panic => counts.panics += 1,
                        Failure::Unlocated => counts.unlocated += 1,
                        Failure::Unparsable => counts.unparsable += 1,
                        Failure::Uncompilable => unreachable!("the oracle compiles nothing"),
                    }
                    // Shrink and save the first few of each distinct message head.
                    let head: String = m
                        .lines()
                        .next()
                        .unwrap_or_default()
                        .chars()
                        .take(80)
                        .collect();
                    if seen.len() < 20 && !seen.iter().any(|(g, h)| *g == f && *h == head) {
                        seen.push((f, head));
                        let min = match std::str::from_utf8(&bytes) {
                            Ok(text) => shrink(text, f).into_bytes(),
                            Err(_) => bytes.clone(),
                        };
                        let what = match outcome(&min) {
                            Outcome::Failed(_, m) => m,
                            _ => m.clone(),
                        };
                        let saved = save(&min, f, &what);
                        failures.push(format!(
                            "{} in a mutant of {name} ({}): {m}\n  minimal input: {saved}",
                            f.name(),
                            ops.join(", ")
                        ));
                    }
                }
            }
        }
        (counts, failures, classes, started.elapsed())
    };
    // A sample of the accepted, the first `per_class` of each class, compiled with rustc.
    let started = std::time::Instant::now();
    let cases: Vec<(String, String)> = classes
        .iter()
        .flat_map(|(op, c)| {
            c.sample
                .iter()
                .enumerate()
                .map(|(i, (_, code))| (module_name(op, i), code.clone()))
        })
        .collect();
    // In crates of at most 200 modules (about 0.06 s each), so a heavy run's thousands stay
    // within a build's memory.
    let mut uncompilable = std::collections::BTreeMap::new();
    for chunk in cases.chunks(200) {
        uncompilable.extend(compile_cases("mutants", chunk).unwrap_or_else(|e| panic!("{e}")));
    }
    let compile_time = started.elapsed();
    let mut uncompiled = Vec::new();
    let mut table = String::new();
    let (mut sampled, mut compiled) = (0, 0);
    for (op, c) in &mut classes {
        let mut ok = 0;
        for (i, (source, _)) in c.sample.iter().enumerate() {
            match uncompilable.get(&module_name(op, i)) {
                None => ok += 1,
                Some(errors) => {
                    let saved = save(source.as_bytes(), Failure::Uncompilable, &errors[0]);
                    uncompiled.push(format!(
                        "an accepted `{op}` mutant does not compile:\n  {}\n  input: {saved}",
                        errors.join("\n  ")
                    ));
                }
            }
        }
        sampled += c.sample.len();
        compiled += ok;
        let _ = write!(
            table,
            "\n  {op:<18} {:>6} mutants {:>6} accepted {:>3} compiled",
            c.mutants, c.accepted, ok
        );
    }
    println!(
        "mutation test: {} mutants in {:.1} s: {} accepted, {} rejected with a located error, \
         {} panics, {} unlocated errors, {} unparsable outputs; {compiled} of {sampled} \
         accepted ({}) compiled with rustc in {:.1} s\n  \
         per class of mutation (a mutant may use several):{table}",
        counts.mutants,
        elapsed.as_secs_f64(),
        counts.accepted,
        counts.rejected,
        counts.panics,
        counts.unlocated,
        counts.unparsable,
        if per_class == usize::MAX {
            "all".to_owned()
        } else {
            format!("up to {per_class} per class")
        },
        compile_time.as_secs_f64(),
    );
    assert!(
        counts.accepted > 0 && counts.rejected > 0,
        "the mutants should both pass and fail"
    );
    assert!(
        failures.is_empty(),
        "{} failing mutants; the first of each kind:\n{}",
        counts.panics + counts.unlocated + counts.unparsable,
        failures.join("\n")
    );
    assert!(uncompiled.is_empty(), "{}", uncompiled.join("\n"));
    // The default run has accepted mutants to compile in most classes (with this seed, 15 of 19).
    let classes_compiled = classes.values().filter(|c| !c.sample.is_empty()).count();
    if count >= 1_500 {
        assert!(
            classes_compiled >= 12,
            "only {classes_compiled} classes had an accepted mutant to compile"
        );
    }
    assert!(compiled > 0, "nothing was compiled");
}

/// Every `.lac` file of `dir` through the oracle, and the accepted ones compiled (in the scratch
/// crate `crate_name`): the number of files, of accepted ones, and each failure.
fn check_corpus(dir: &Path, crate_name: &str) -> (usize, usize, Vec<String>) {
    let mut files: Vec<_> = match std::fs::read_dir(dir) {
        Ok(d) => d
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|x| x == "lac"))
            .collect(),
        Err(_) => Vec::new(),
    };
    files.sort();
    let results: Vec<_> = files
        .into_iter()
        .map(|p| {
            let bytes = std::fs::read(&p).unwrap();
            let name = p.file_name().unwrap().to_string_lossy().into_owned();
            (name, outcome(&bytes))
        })
        .collect();
    let module = |name: &str| {
        let stem = name.trim_end_matches(".lac");
        format!(
            "m_{}",
            stem.replace(|c: char| !c.is_ascii_alphanumeric(), "_")
        )
    };
    let cases: Vec<(String, String)> = results
        .iter()
        .filter_map(|(name, o)| match o {
            Outcome::Accepted(code) => Some((module(name), code.clone())),
            _ => None,
        })
        .collect();
    let uncompilable = compile_cases(crate_name, &cases).unwrap_or_else(|e| panic!("{e}"));
    let bad = results
        .iter()
        .filter_map(|(name, o)| match o {
            Outcome::Failed(f, m) => Some(format!("{name}: {}: {m}", f.name())),
            Outcome::Accepted(_) => uncompilable
                .get(&module(name))
                .map(|errors| format!("{name}: does not compile:\n  {}", errors.join("\n  "))),
            Outcome::Rejected => None,
        })
        .collect();
    (results.len(), cases.len(), bad)
}

#[test]
fn every_input_of_the_mutation_corpus_now_passes() {
    let (inputs, accepted, bad) = check_corpus(&corpus_dir(), "corpus");
    println!("mutation corpus: {inputs} inputs, {accepted} accepted and compiled");
    assert!(
        bad.is_empty(),
        "corpus inputs that fail again:\n{}",
        bad.join("\n")
    );
}

#[test]
fn the_lexer_gives_back_the_source() {
    for (name, src) in specs() {
        assert_eq!(lex(&src).text(), src, "{name}");
    }
}

// ---- the oracle itself ----

#[test]
fn the_oracle_sees_panics_unlocated_errors_and_unparsable_output() {
    assert!(matches!(
        isolated(|| panic!("boom")),
        Outcome::Failed(Failure::Panic, m) if m.contains("boom")
    ));
    assert!(has_location("mutant.lac:12:7: error: x"));
    assert!(!has_location("mutant.lac: error: x"));
    assert!(!has_location("other.lac:1:2: error: x"));
    // A `compile_error!` at the call site is at no place of the spec.
    let at_call_site =
        syn::Error::new(proc_macro2::Span::call_site(), "somewhere").to_compile_error();
    assert!(matches!(
        check_expansion(at_call_site),
        Err((Failure::Unlocated, _))
    ));
    let tokens: TokenStream = "pub controller X {}".parse().unwrap();
    let at_token = syn::Error::new_spanned(&tokens, "here").to_compile_error();
    assert_eq!(check_expansion(at_token), Ok(()));
    let bad: TokenStream = "pub struct { }".parse().unwrap();
    assert!(matches!(
        check_expansion(bad),
        Err((Failure::Unparsable, _))
    ));
    // Diagnostics at 1:1 of a one-line spec are located; an internal error is not.
    let d = lac_generator::Diagnostics::at(FILE, "x", 1, 1, "internal error: oops".into());
    assert!(unlocated("check", "x", &d).is_some());
    let d = lac_generator::Diagnostics::at(FILE, "x", 1, 1, "expected `pub`".into());
    assert!(unlocated("check", "x", &d).is_none());
    let d = lac_generator::Diagnostics::at(FILE, "x", 9, 1, "past the end".into());
    assert!(unlocated("check", "x", &d).is_some());
    // Invalid UTF-8 is located by `decode`.
    assert_eq!(outcome(b"pub controller \xff X {}"), Outcome::Rejected);
}

/// The compiled sample can fail: code with a bare `inf` (what `generate` once emitted for a
/// non-finite constant such as `1e309 * abs(v)`) is caught, and only in its own module.
#[test]
fn the_compile_check_catches_uncompilable_output() {
    let src = spec("stribeck_53.lac");
    let Outcome::Accepted(code) = outcome(src.as_bytes()) else {
        panic!("stribeck_53 is accepted");
    };
    assert_eq!(code.matches("eps: 0.05,").count(), 1);
    let bad = code.replace("eps: 0.05,", "eps: inf,");
    let cases = [("good".to_owned(), code), ("bad".to_owned(), bad)];
    let failing = compile_cases("selftest", &cases).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(failing.keys().collect::<Vec<_>>(), ["bad"], "{failing:?}");
    let errors = &failing["bad"];
    assert!(
        errors
            .iter()
            .any(|e| e.contains("error[E0425]") && e.contains("`inf`")),
        "{errors:?}"
    );
}

#[test]
fn the_base_specs_pass_the_oracle_unmutated() {
    for (name, src) in specs() {
        let o = outcome(src.as_bytes());
        assert!(!matches!(o, Outcome::Failed(..)), "{name}: {o:?}");
    }
}

// ---- regressions found by the test ----

/// A chain of divisions nested as deep as it was long in lowering (a stack overflow from about
/// 3 000 divisions, `overflow-division-chain.lac`); it is now one balanced product over another.
/// It still means what it says: `x / y * z` is `(x / y) * z`, never `x / (y * z)`.
#[test]
fn a_long_chain_of_divisions_keeps_its_meaning() {
    let law = |e: &str| {
        let spec = format!(
            "pub controller C {{ signals v; error e: rate 1; params a; linear a * ({e}); law sign; }}"
        );
        lac_generator::generate_str("c.lac", &spec)
            .unwrap_or_else(|d| panic!("{d}"))
            .law
    };
    // 9 × (/ 2 * 4): 2⁹ = 512, over 19 operands (a long chain).
    assert_eq!(law(&format!("v{}", " / 2 * 4".repeat(9))), law("512 * v"));
    // 2¹⁸ / 2 / 2 … (18 divisions): v, not v / 2³⁶ or v · 2³⁶.
    assert_eq!(law(&format!("v * 262144{}", " / 2".repeat(18))), law("v"));
}

#[test]
fn shrinking_keeps_only_what_the_failure_needs() {
    let src = spec("stribeck_53.lac");
    let min = shrink_while(&src, |t| t.contains("fs") && t.contains("hbar"));
    let mut left: Vec<_> = min.split_whitespace().collect();
    left.sort_unstable();
    assert_eq!(left, ["fs", "hbar"], "{min:?}");
}

/// A raw identifier as a label became part of the emitted names (`r#match_hat`), code that did
/// not parse (`unparsable-raw-identifier-label.lac`); it is now refused where it stands.
#[test]
fn a_raw_identifier_is_an_error_at_its_place() {
    let spec = "pub controller C {\n    signals v;\n    error e: rate 1;\n    params a;\n    \
                lipschitz r#match: a * v;\n    law sign;\n}\n";
    for d in [
        lac_generator::generate_str("c.lac", spec).err(),
        lac_generator::compile_str("c.lac", spec).err(),
    ] {
        let d = d.expect("a raw identifier is refused");
        assert_eq!(d.items.len(), 1, "{d}");
        let (line, col, msg) = &d.items[0];
        assert_eq!((*line, *col), (5, 15), "{d}");
        assert!(msg.contains("raw identifier `r#match`"), "{d}");
    }
    let out = lac_generator::expand(spec.parse().unwrap()).to_string();
    assert!(
        out.contains("compile_error") && out.contains("raw identifier"),
        "{out}"
    );
}

/// Robot specs the heavy run found accepted with code that did not compile (`theta`, `dq2` or
/// `inf` not in scope: a parameter where the law has only q and q̇, q̇ where only q or t is, an
/// ε whose derived ((√3−1)ε)² overflows): each `uncompilable-robot-*.lac` of the corpus is now
/// one error, at the offending token, saying what the item may depend on.
#[test]
fn the_uncompilable_robot_inputs_are_errors_at_the_offending_token() {
    // (file, the line's item, the token on that line, the message's start)
    let cases = [
        (
            "uncompilable-robot-eps-1e308.lac",
            "law smooth",
            "1e308",
            "a derived constant overflows f64: ε must be at most 1.831e154",
        ),
        (
            "uncompilable-robot-parameter-in-coriolis.lac",
            "coriolis",
            "d1",
            "C(q, q̇) may depend on q, q̇ and the parameters a only, not on θ (`d1` is a parameter of the nonlinear friction",
        ),
        (
            "uncompilable-robot-parameter-in-friction-sign.lac",
            "friction",
            "w1",
            "the friction Zα may depend on q, q̇ and the parameters α only, not on θ (`w1`",
        ),
        (
            "uncompilable-robot-parameter-in-product-bound.lac",
            "nonlinear 2",
            "d1^2",
            "bounds must be functions of q and q̇ alone, not of θ (`d1`",
        ),
        (
            "uncompilable-robot-velocity-in-desired.lac",
            "desired",
            "dq2",
            "the desired trajectory q_d(t) may depend on t only, not on q̇ (`dq2` is a joint velocity)",
        ),
        (
            "uncompilable-robot-velocity-in-inertia.lac",
            "inertia",
            "dq2",
            "H(q) may depend on q and the parameters a only, not on q̇ (`dq2` is a joint velocity)",
        ),
    ];
    for (file, item, token, message) in cases {
        let src = std::fs::read_to_string(corpus_dir().join(file)).expect(file);
        let (line, text) = src
            .lines()
            .enumerate()
            .find(|(_, l)| l.trim_start().starts_with(item))
            .unwrap_or_else(|| panic!("{file}: no `{item}` line"));
        let col = text[..text.find(token).expect("the token is on the line")]
            .chars()
            .count()
            + 1;
        for d in [
            lac_generator::generate_str(FILE, &src).err(),
            lac_generator::robot::compile_str(FILE, &src).err(),
        ] {
            let d = d.unwrap_or_else(|| panic!("{file} is accepted"));
            assert_eq!(d.items.len(), 1, "{file}: {d}");
            let (l, c, msg) = &d.items[0];
            assert_eq!((*l, *c), (line + 1, col), "{file}: {d}");
            assert!(msg.starts_with(message), "{file}: {d}");
        }
    }
}

/// What the new robot errors leave allowed compiles: ε at both ends of its range (the derived
/// ((√3−1)ε)² just within f64), and a friction weight and a q̈_d just within f64.
#[test]
fn robot_specs_at_the_edges_of_what_is_allowed_compile() {
    let (lo, hi) = lac_generator::robot::arc::Arc::eps_range();
    let eps = format!("eps = [{lo:e}, {hi:e}]");
    let cases = [
        (
            "eps_89",
            spec("arm2_89.lac").replace("eps = [0.05, 0.05]", &eps),
        ),
        (
            "eps_95",
            spec("arm2_95.lac").replace("eps = [0.05, 0.05]", &eps),
        ),
        (
            "weight_95",
            spec("arm2_95.lac")
                .replacen("g: [{d1: 1}]", "g: [{d1: 1e154}]", 1)
                .replacen("hbar: 1;", "hbar: 1e154;", 1),
        ),
        (
            "desired_95",
            spec("arm2_95.lac").replace("cos(t))", "cos(1e150 * t))"),
        ),
    ];
    let mut code = Vec::new();
    for (name, text) in cases {
        match outcome(text.as_bytes()) {
            Outcome::Accepted(c) => code.push((name.to_owned(), c)),
            other => panic!("{name} is not accepted: {other:?}"),
        }
    }
    let failing = compile_cases("edges", &code).unwrap_or_else(|e| panic!("{e}"));
    assert!(failing.is_empty(), "{failing:?}");
}

// ---- every output mode, compiled ----

/// Names of the emitted code and of what it includes, put in a declared name's place (every
/// occurrence): the C's locals, the runtime's, math.h's, float.h's and stdint.h's names, C99's
/// and Rust's keywords, Rust's prelude, the emitted code's own arguments and locals, the C macros
/// of a controller's prefix, and names C99 cannot spell.
const HOSTILE_NAMES: &[&str] = &[
    "bad",
    "out",
    "lac_sat",
    "fabs",
    "NAN",
    "INFINITY",
    "DBL_MAX",
    "uint64_t",
    "_Bool",
    "UINT32_MAX",
    "𝑥",
    "int",
    "double",
    "exp",
    "sin",
    "Some",
    "Ok",
    "Err",
    "None",
    "gen",
    "k",
    "f64",
    "f32",
    "Option",
    "Default",
    "t",
    "which",
    "next",
    "clipped",
    "w0",
    "r1",
    "in",
    "STRIBECK_SHAFT_EPS",
    "STRIBECK_SHAFT_GUARD",
    "C_EPS",
    "main",
    "errno",
    "lac_x",
    "self_",
    "__x",
    "_X",
    "x_",
    "é",
];
/// Constants at and beyond the edges of f32: its largest value and just past it, its smallest
/// normal and subnormal values and what rounds to 0.
const F32_EXTREMES: &[&str] = &[
    "3.4028235e38",
    "3.4028236e38",
    "3.5e38",
    "1e39",
    "1.1754944e-38",
    "1e-38",
    "1.4e-45",
    "1e-45",
    "7e-46",
    "1e-46",
    "1e-50",
    "6e-39",
];
/// Spec file stems: the C's base name and include guard come from them.
const STEMS: &[&str] = &[
    "my spec",
    "a+b",
    "x (1)",
    "it's",
    "a,b",
    "#1",
    "~x",
    "@home",
    "a=b",
    "wow!",
    "50%",
    "tab\there",
    "ünï",
    "1st",
    "int",
    "-dash",
    "a.b.c",
    "lac",
    "__init",
    "x\"y",
];

/// One mutation aimed at the back ends: a declared name renamed everywhere to one of
/// [`HOSTILE_NAMES`], a number replaced by one of [`F32_EXTREMES`], or a structural mutation
/// ([`mutate_once`]).
fn mutate_for_modes(l: &mut Lexed, rng: &mut Rng) -> &'static str {
    match rng.below(5) {
        0 | 1 => {
            // A name used more than once is a declared one: rename each use.
            let ids = positions(l, is_ident);
            let repeated: Vec<usize> = ids
                .iter()
                .copied()
                .filter(|&i| {
                    ids.iter()
                        .filter(|&&j| l.toks[j].text == l.toks[i].text)
                        .count()
                        > 1
                })
                .collect();
            if repeated.is_empty() {
                return "none";
            }
            let from = l.toks[*rng.pick(&repeated)].text.clone();
            let to = *rng.pick(HOSTILE_NAMES);
            for t in l.toks.iter_mut().filter(|t| t.text == from) {
                t.text = to.into();
            }
            "hostile-name"
        }
        2 | 3 => {
            let nums = positions(l, is_number);
            if nums.is_empty() {
                return "none";
            }
            let i = *rng.pick(&nums);
            l.toks[i].text = (*rng.pick(F32_EXTREMES)).into();
            "f32-extreme"
        }
        _ => mutate_once(l, rng),
    }
}

/// What one mode did with a mutant.
#[derive(Debug)]
enum ModeOutcome {
    Generated(support::Output),
    Refused(lac_generator::Diagnostics),
    Panicked(String),
}

/// `check` (what `lipgen check` runs: Rust f64 `generate`) and every mode of `source`, as the
/// file `file`, each on its own thread.
fn all_modes(file: &str, source: &str) -> Vec<(support::Mode, ModeOutcome)> {
    support::MODES
        .into_iter()
        .map(|mode| {
            let (f, s) = (file.to_owned(), source.to_owned());
            let out = match on_thread(move || support::generate(mode, &f, &s)) {
                Ok(Ok(out)) => ModeOutcome::Generated(out),
                Ok(Err(d)) => ModeOutcome::Refused(d),
                Err(panic) => ModeOutcome::Panicked(panic),
            };
            (mode, out)
        })
        .collect()
}

/// The failures of one mutant's modes before compiling: panics, unlocated errors, and modes
/// that disagree with `check` (Rust f64): refused by check, every mode refuses with the same
/// errors (fixed tuning may add its own refusal of a robot); accepted by check, the C in f64
/// accepts too (f32 and fixed tuning may refuse, located).
fn mode_failures(file: &str, source: &str, outs: &[(support::Mode, ModeOutcome)]) -> Vec<String> {
    use support::Mode;
    let check = &outs[0].1;
    let mut failures = Vec::new();
    for (mode, out) in outs {
        let what = mode.name();
        match (out, check) {
            (ModeOutcome::Panicked(p), _) => failures.push(format!("{what}: panic: {p}")),
            (ModeOutcome::Refused(d), _) => {
                if let Some(m) = unlocated_in(what, file, source, d) {
                    failures.push(m);
                }
                match check {
                    ModeOutcome::Refused(c)
                        if c.items != d.items
                            && !matches!(mode, Mode::RustFixed | Mode::CFixed) =>
                    {
                        failures.push(format!("{what}: refuses otherwise than check:\n{d}\n{c}"));
                    }
                    ModeOutcome::Generated(_) if matches!(mode, Mode::C | Mode::CHeader) => {
                        failures.push(format!("{what}: check accepts, the C refuses:\n{d}"));
                    }
                    _ => {}
                }
            }
            (ModeOutcome::Generated(_), ModeOutcome::Refused(c)) => {
                failures.push(format!("{what}: generated, but check refuses:\n{c}"));
            }
            (ModeOutcome::Generated(_), _) => {}
        }
    }
    failures
}

/// The counts of a campaign over every output mode.
#[derive(Default, Debug)]
struct ModeCounts {
    mutants: usize,
    generate_runs: usize,
    accepted: usize,
    compiled: usize,
    failures: usize,
}

/// How many mutants the campaign over every mode makes: 24, 800 with `LAC_HEAVY=1` (5 600
/// generate runs), `LAC_MODE_MUTANTS=n` any count.
fn mode_mutant_count() -> usize {
    if let Some(n) = std::env::var("LAC_MODE_MUTANTS")
        .ok()
        .and_then(|s| s.parse().ok())
    {
        return n;
    }
    if std::env::var_os("LAC_HEAVY").is_some_and(|v| v != "0") {
        800
    } else {
        24
    }
}

/// Mutants of every spec (hostile names, f32 extremes, structural mutations, under hostile file
/// stems) through `check` and every output mode: no panic, every error located, the modes agree
/// with `check`, and every accepted output compiles, each with a compiler run of its own (equal
/// outputs once).
#[test]
fn mutants_in_every_output_mode_compile_or_are_refused_alike() {
    let specs = specs();
    let mut rng = Rng(0x00de_51ac);
    let mut counts = ModeCounts::default();
    let mut failures: Vec<String> = Vec::new();
    let mut compiled: std::collections::HashMap<String, Result<(), String>> = Default::default();
    let started = std::time::Instant::now();
    for m in 0..mode_mutant_count() {
        let (name, src) = rng.pick(&specs);
        let mut l = lex(src);
        let k = [1, 1, 2][rng.below(3)];
        let ops: Vec<_> = (0..k).map(|_| mutate_for_modes(&mut l, &mut rng)).collect();
        let source = l.text();
        let stem = if rng.below(3) == 0 {
            *rng.pick(STEMS)
        } else {
            "mutant"
        };
        let file = format!("{stem}.lac");
        counts.mutants += 1;
        let outs = all_modes(&file, &source);
        counts.generate_runs += outs.len();
        let mut found = mode_failures(&file, &source, &outs);
        for (mode, out) in &outs {
            let ModeOutcome::Generated(out) = out else {
                continue;
            };
            counts.accepted += 1;
            let key = match out {
                support::Output::Rust(code) => code.clone(),
                support::Output::C { base, files } => format!("{base}\n{files:?}"),
            };
            let result = compiled.entry(key).or_insert_with(|| {
                counts.compiled += 1;
                support::compile(&format!("mode_{m}_{}", mode.name()), out)
            });
            if let Err(e) = result {
                found.push(format!("{}: accepted, does not compile:\n{e}", mode.name()));
            }
        }
        if !found.is_empty() {
            counts.failures += 1;
            failures.push(format!(
                "{name} mutated by {ops:?}, as `{file}`:\n{}\n--- spec:\n{source}",
                found.join("\n")
            ));
        }
    }
    println!(
        "every-mode campaign: {} mutants, {} generate runs, {} accepted, {} compiled \
         (distinct outputs), {} failing mutants, {:.1} s",
        counts.mutants,
        counts.generate_runs,
        counts.accepted,
        counts.compiled,
        counts.failures,
        started.elapsed().as_secs_f64()
    );
    assert!(counts.accepted > 0, "nothing accepted: {counts:?}");
    assert!(
        failures.is_empty(),
        "{} failing mutants:\n\n{}",
        failures.len(),
        failures
            .iter()
            .take(8)
            .cloned()
            .collect::<Vec<_>>()
            .join("\n\n")
    );
}

/// Runs `source` as `file` through `check` and every mode and compiles what they accept; the
/// failures, and how many modes accepted it.
fn every_mode(case: &str, file: &str, source: &str) -> (Vec<String>, usize) {
    let outs = all_modes(file, source);
    let mut found = mode_failures(file, source, &outs);
    let mut accepted = 0;
    for (mode, out) in &outs {
        if let ModeOutcome::Generated(out) = out {
            accepted += 1;
            if let Err(e) = support::compile(&format!("{case}_{}", mode.name()), out) {
                found.push(format!("{case} in {}: does not compile:\n{e}", mode.name()));
            }
        }
    }
    (found, accepted)
}

/// What the campaign found: a plant state named like a C macro (the controller's own
/// `STRIBECK_SHAFT_GUARD`, stdint.h's `UINT32_MAX`) or a local met the emitted C's
/// `const double … = lac_x[1]`; such a state is now spelled otherwise, in Rust and C alike.
#[test]
fn a_plant_state_named_like_the_emitted_code_compiles_in_every_mode() {
    let src = spec("stribeck_53.lac");
    let mut failures = Vec::new();
    for (i, name) in [
        "UINT32_MAX",
        "STRIBECK_SHAFT_GUARD",
        "NAN",
        "bad",
        "out",
        "k",
        "int",
        "Some",
    ]
    .iter()
    .enumerate()
    {
        let mut l = lex(&src);
        for t in l.toks.iter_mut().filter(|t| t.text == "xd") {
            t.text = (*name).into();
        }
        let (found, accepted) = every_mode(&format!("state_{i}"), FILE, &l.text());
        assert_eq!(accepted, support::MODES.len(), "`{name}`: {found:?}");
        failures.extend(found);
    }
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

/// A plant state named `t` or `u` was silently the plant's time or input wherever it was used
/// (`signal v = t` read the time); it is now refused at its token, in every mode alike.
#[test]
fn a_plant_state_named_t_or_u_is_refused_at_its_token() {
    let src = spec("stribeck_53.lac");
    for name in ["t", "u"] {
        let mut l = lex(&src);
        for t in l.toks.iter_mut().filter(|t| t.text == "xd") {
            t.text = name.into();
        }
        let text = l.text();
        let (found, accepted) = every_mode(&format!("state_{name}"), FILE, &text);
        assert!(found.is_empty(), "{found:?}");
        assert_eq!(accepted, 0, "`{name}` is accepted");
        let d = lac_generator::compile_str(FILE, &text)
            .err()
            .expect("refused");
        let line = text
            .lines()
            .position(|l| l.trim_start().starts_with("states"))
            .unwrap()
            + 1;
        assert_eq!(d.items.len(), 1, "{d}");
        assert_eq!(d.items[0].0, line, "{d}");
        assert!(
            d.to_string()
                .contains(&format!("= help: call it `{name}_`")),
            "{d}"
        );
    }
}

/// What the campaign found: a spec file whose stem holds `"` gave `#include "x"y.h"`; the C's
/// files are now named with it as `_` ([`lac_generator::emit::c::file_base`]), and every stem
/// of [`STEMS`] gives C that compiles.
#[test]
fn every_hostile_stem_gives_c_that_compiles() {
    assert_eq!(lac_generator::emit::c::file_base("x\"y\\z\tw"), "x_y_z_w");
    let src = spec("stribeck_53.lac");
    let mut failures = Vec::new();
    for (i, stem) in STEMS.iter().enumerate() {
        let file = format!("{stem}.lac");
        let (found, accepted) = every_mode(&format!("stem_{i}"), &file, &src);
        assert_eq!(accepted, support::MODES.len(), "`{file}`: {found:?}");
        failures.extend(found);
    }
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}
