//! The layout rule of the source: no function of `generator/src`, `verify/src` or
//! `src/bin/lipgen` is over 80 lines, not counting the lines inside `quote!` templates (code
//! the generator writes, not code it runs). A function is found at its `fn` line and measured to
//! its closing brace, with comments, strings and character literals blanked first so that a
//! brace inside them does not count.

use std::path::Path;

const LIMIT: usize = 80;

/// The source with comments, string, raw-string and character literals replaced by spaces
/// (newlines kept, so lines keep their numbers).
fn blank_literals(src: &str) -> Vec<u8> {
    let s = src.as_bytes();
    let mut out = s.to_vec();
    let blank = |out: &mut Vec<u8>, a: usize, b: usize| {
        for c in &mut out[a..b.min(s.len())] {
            if *c != b'\n' {
                *c = b' ';
            }
        }
    };
    let ident = |i: usize| i > 0 && (s[i - 1].is_ascii_alphanumeric() || s[i - 1] == b'_');
    let mut i = 0;
    while i < s.len() {
        let rest = &s[i..];
        let end = if rest.starts_with(b"//") {
            rest.iter()
                .position(|&c| c == b'\n')
                .map_or(s.len(), |j| i + j)
        } else if rest.starts_with(b"/*") {
            let (mut depth, mut j) = (1, i + 2);
            while j < s.len() && depth > 0 {
                if s[j..].starts_with(b"/*") {
                    (depth, j) = (depth + 1, j + 2);
                } else if s[j..].starts_with(b"*/") {
                    (depth, j) = (depth - 1, j + 2);
                } else {
                    j += 1;
                }
            }
            j
        } else if rest[0] == b'r'
            && !ident(i)
            && let Some(h) = raw_hashes(rest)
        {
            let close: Vec<u8> = std::iter::once(b'"').chain(vec![b'#'; h]).collect();
            let from = i + 2 + h;
            find(&s[from..], &close).map_or(s.len(), |j| from + j + close.len())
        } else if rest[0] == b'"' {
            let mut j = i + 1;
            while j < s.len() && s[j] != b'"' {
                j += if s[j] == b'\\' { 2 } else { 1 };
            }
            j + 1
        } else if rest[0] == b'\'' {
            char_literal(rest).map_or(i + 1, |n| i + n)
        } else {
            i += 1;
            continue;
        };
        blank(&mut out, i, end);
        i = end.max(i + 1);
    }
    out
}

/// `r"`, `r#"`, …: the number of hashes of a raw string's opening.
fn raw_hashes(rest: &[u8]) -> Option<usize> {
    let h = rest[1..].iter().take_while(|&&c| c == b'#').count();
    (rest.get(1 + h) == Some(&b'"')).then_some(h)
}

/// The length of a character literal at the start of `rest` (`'a'`, `'é'`, `'\n'`,
/// `'\u{1F}'`), or `None` for a lifetime.
fn char_literal(rest: &[u8]) -> Option<usize> {
    if rest.get(1) == Some(&b'\\') {
        let close = rest[2..].iter().position(|&c| c == b'\'')?;
        return Some(close + 3);
    }
    // The UTF-8 length of the character after the quote, from its leading byte.
    let len = match *rest.get(1)? {
        b if b < 0x80 => 1,
        b if b < 0xE0 => 2,
        b if b < 0xF0 => 3,
        _ => 4,
    };
    (rest.get(1 + len) == Some(&b'\'')).then_some(len + 2)
}

fn find(hay: &[u8], needle: &[u8]) -> Option<usize> {
    hay.windows(needle.len()).position(|w| w == needle)
}

/// The index of the bracket closing the one at `open`.
fn closing(s: &[u8], open: usize) -> usize {
    let mut depth = 0i64;
    for (j, &c) in s.iter().enumerate().skip(open) {
        match c {
            b'(' | b'{' | b'[' => depth += 1,
            b')' | b'}' | b']' => {
                depth -= 1;
                if depth == 0 {
                    return j;
                }
            }
            _ => {}
        }
    }
    s.len() - 1
}

/// Each function of `src` as (name, first line, lines outside `quote!` bodies).
fn functions(src: &str) -> Vec<(String, usize, usize)> {
    let s = blank_literals(src);
    let line_at: Vec<usize> = std::iter::once(1)
        .chain(s.iter().scan(1, |l, &c| {
            *l += usize::from(c == b'\n');
            Some(*l)
        }))
        .collect();
    let text = String::from_utf8_lossy(&s).into_owned();
    let mut quoted = std::collections::BTreeSet::new();
    for (at, _) in text.match_indices("quote!") {
        if let Some(open) = s[at + 6..].iter().position(|c| !c.is_ascii_whitespace()) {
            let open = at + 6 + open;
            if matches!(s[open], b'(' | b'{' | b'[') {
                quoted.extend(line_at[open] + 1..line_at[closing(&s, open)]);
            }
        }
    }
    let mut out = Vec::new();
    for (at, _) in text.match_indices("fn ") {
        let word_start = at == 0 || !(s[at - 1].is_ascii_alphanumeric() || s[at - 1] == b'_');
        let name: String = text[at + 3..]
            .chars()
            .take_while(|c| c.is_alphanumeric() || *c == '_')
            .collect();
        if !word_start || name.is_empty() || quoted.contains(&line_at[at]) {
            continue;
        }
        // The body: the first `{` at bracket depth 0 after the signature, unless a `;` ends it.
        let mut depth = 0i64;
        let mut body = None;
        for (j, &c) in s.iter().enumerate().skip(at) {
            match c {
                b'(' | b'[' => depth += 1,
                b')' | b']' => depth -= 1,
                b';' if depth == 0 => break,
                b'{' if depth == 0 => {
                    body = Some(j);
                    break;
                }
                _ => {}
            }
        }
        let Some(body) = body else { continue };
        let (first, last) = (line_at[at], line_at[closing(&s, body)]);
        let lines = (first..=last).filter(|l| !quoted.contains(l)).count();
        out.push((name, first, lines));
    }
    out
}

fn rust_files(dir: &Path, out: &mut Vec<std::path::PathBuf>) {
    let mut entries: Vec<_> = std::fs::read_dir(dir)
        .expect("a source folder")
        .flatten()
        .collect();
    entries.sort_by_key(|e| e.path());
    for e in entries {
        let p = e.path();
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

#[test]
fn no_function_of_the_pipeline_is_over_80_lines() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = Vec::new();
    for dir in ["generator/src", "verify/src", "src/bin/lipgen"] {
        rust_files(&root.join(dir), &mut files);
    }
    let mut long = Vec::new();
    let mut scanned = 0;
    for f in &files {
        let src = std::fs::read_to_string(f).expect("a source file");
        for (name, line, lines) in functions(&src) {
            scanned += 1;
            if lines > LIMIT {
                let at = f.strip_prefix(root).unwrap_or(f).display();
                long.push(format!("{at}:{line}: fn {name}, {lines} lines"));
            }
        }
    }
    assert!(
        scanned > 1000,
        "only {scanned} functions found: the scan is broken"
    );
    assert!(long.is_empty(), "over {LIMIT} lines:\n{}", long.join("\n"));
}

#[test]
fn the_scan_measures_to_the_closing_brace_and_skips_what_cannot_count() {
    let body: String = (0..85).map(|k| format!("    let x{k} = {k};\n")).collect();
    let long = format!("fn long() {{\n{body}}}\n");
    assert_eq!(functions(&long), [("long".to_string(), 1, 87)]);
    // Braces in strings, characters and comments do not end the body early.
    let tricky = "fn f() {\n    let s = \"}\";\n    let c = '}';\n    // }\n    /* } */ let r = r#\"}\"#;\n}\nfn g<'a>(x: &'a str) -> &'a str { x }\n";
    assert_eq!(
        functions(tricky),
        [("f".to_string(), 1, 6), ("g".to_string(), 7, 1)]
    );
    // The lines of a quote! template are not the function's own, and a `fn` inside is no
    // function of the generator's.
    let template = format!(
        "fn emit() {{\n    quote! {{\n        fn step() {{\n{body}        }}\n    }}\n}}\n"
    );
    assert_eq!(functions(&template), [("emit".to_string(), 1, 4)]);
    // A declaration without a body is not measured.
    assert!(functions("trait T {\n    fn f(&self);\n}\n").is_empty());
}
