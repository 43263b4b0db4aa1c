//! A spec's names against the emitted code's (issue 24, repro 5): a signal, the error, a
//! parameter, a term's label, the controller or a robot named like a Rust or C99 keyword, a name
//! of Rust's prelude or of `math.h`, `stdint.h`, `float.h`, one of the runtime's or of the
//! emitted code's own locals, or with characters C99 cannot spell. Each such spec either
//! generates code that compiles in every output mode (Rust f64, f32 and fixed tuning; C f64, f32,
//! fixed tuning and header-only; a robot has no fixed tuning), or is refused in every mode and by
//! `check` alike, with one error at the name's token and a `help:` line.

mod support;

use support::{MODES, Mode, compile, generate};

/// Where a name is put in the spec.
#[derive(Clone, Copy, Debug)]
enum Role {
    Controller,
    Signal,
    Error,
    Param,
    Label,
    /// A robot spec's name (the emitted controller's type, as a controller's).
    Robot,
}

/// The names of the repro 5, and the emitted code's other locals and macros.
const NAMES: &[&str] = &[
    // C: the emitted step's locals, the runtime, math.h, float.h, stdint.h, C99's keywords
    "bad",
    "out",
    "lac_sat",
    "fabs",
    "NAN",
    "INFINITY",
    "DBL_MAX",
    "HUGE_VAL",
    "uint64_t",
    "_Bool",
    "UINT32_MAX",
    "int",
    "double",
    "exp",
    "sin",
    "main",
    "inline",
    // Rust: the prelude, keywords of the 2024 edition, primitive types
    "Some",
    "Ok",
    "Err",
    "None",
    "Option",
    "Default",
    "gen",
    "f64",
    "f32",
    "usize",
    // the emitted code's own locals and arguments
    "k",
    "t",
    "which",
    "next",
    "clipped",
    "w0",
    "in",
    "lac_x",
    // the controller's own name, type and the C macros of its prefix
    "C",
    "C_EPS",
    "C_GUARD",
    "C_GAMMA_FV",
    "C_SIGNALS",
    // a C prefix in the runtime's namespace (`lac_arm_…`, `LAC_ARM_…`)
    "LacArm",
    "Lac",
    // not spellable in C99
    "𝑥",
    "vé",
];

/// A controller with a linear and a product term (whose `Terms` methods unpack the signals
/// beside the arguments `t`, `which` and `k`), with `names` in the place `role`: every name a
/// signal, a parameter of its own linear term, or the label of its own product term; the first
/// name as the controller or the error.
fn spec(role: Role, names: &[&str]) -> String {
    if let Role::Robot = role {
        return format!(
            "pub robot {} {{
    joints 1;
    params a1 in [1, 2], a2 in [0, 0.5];
    inertia [[a1 + a2 * cos(q1)]];
    law lp;
}}
",
            names[0]
        );
    }
    let pick = |r: &str, default: &'static str| {
        if r == format!("{role:?}") {
            names[0].to_owned()
        } else {
            default.to_owned()
        }
    };
    let (ctl, err) = (pick("Controller", "C"), pick("Error", "e"));
    let sigs = match role {
        Role::Signal => names.to_vec(),
        _ => vec!["v"],
    };
    let sig = sigs[0];
    let params = match role {
        Role::Param => names.to_vec(),
        _ => vec!["fv"],
    };
    let labels = match role {
        Role::Label => names.to_vec(),
        _ => vec!["p"],
    };
    let mut body = String::new();
    for (i, p) in params.iter().enumerate() {
        let x = sigs[i % sigs.len()];
        body.push_str(&format!("    linear {p} * (-{x});\n"));
    }
    for (i, x) in sigs.iter().enumerate().skip(params.len()) {
        body.push_str(&format!("    linear {} * {x}^{};\n", params[0], i + 1));
    }
    let mut declared: Vec<String> = params.iter().map(|p| (*p).to_owned()).collect();
    for (i, l) in labels.iter().enumerate() {
        let (fc, fs, wd) = (format!("fc{i}"), format!("fs{i}"), format!("wd{i}"));
        body.push_str(&format!(
            "    product {l}: -[{fc}, {fs}] * [sgn({sig})*(1 - exp(-{sig}^2*{wd})), sgn({sig})*exp(-{sig}^2*{wd})]
        bounds g: [{{{fc}: 1}}, {{{fs}: 1}}], h: [{{{wd}: {sig}^2}}, {{{wd}: {sig}^2}}], hbar: 1;\n"
        ));
        declared.extend([
            format!("{fc} >= 0"),
            format!("{fs} >= 0"),
            format!("{wd} >= 0"),
        ]);
    }
    format!(
        "pub controller {ctl} {{
    signals {}, w;
    error {err}: rate 1, known {err} + w;
    params {};
{body}    law smooth(eps = 0.05);
    estimator scalar;
}}
",
        sigs.join(", "),
        declared.join(", ")
    )
}

/// The 1-based line and column of the first `name` of `source` standing as a whole token.
fn token_at(source: &str, name: &str) -> (usize, usize) {
    for (i, line) in source.lines().enumerate() {
        let mut from = 0;
        while let Some(j) = line[from..].find(name).map(|j| j + from) {
            let end = j + name.len();
            let ident = |c: char| c.is_alphanumeric() || c == '_';
            let before = line[..j].chars().next_back().is_some_and(ident);
            let after = line[end..].chars().next().is_some_and(ident);
            if !before && !after {
                return (i + 1, line[..j].chars().count() + 1);
            }
            from = end;
        }
    }
    panic!("`{name}` is not a token of\n{source}");
}

/// What happened to one spec: accepted (and compiled) in every mode, or refused everywhere.
#[derive(Debug, PartialEq, Eq)]
enum Verdict {
    Compiles,
    Refused,
}

/// Runs `source` through `check` and every mode: each refusal is one error at `name`'s token
/// with a `help:`, `check` and every mode agree, and each accepted output compiles when
/// `compiled`. `Err` says what went wrong.
fn verdict(case: &str, source: &str, name: &str, compiled: bool) -> Result<Verdict, String> {
    // A robot has no fixed tuning (refused at its name whatever the name).
    let (checked, modes) = if lac_generator::robot::is_robot(source) {
        let checked = lac_generator::robot::compile_str("case.lac", source).map(drop);
        (checked, &ROBOT_MODES[..])
    } else {
        (
            lac_generator::compile_str("case.lac", source).map(drop),
            &MODES[..],
        )
    };
    let mut verdicts = Vec::new();
    for &mode in modes {
        let what = format!("{case} (`{name}`) in {}", mode.name());
        match generate(mode, "case.lac", source) {
            Ok(out) => {
                if checked.is_err() {
                    return Err(format!("{what}: generated, but check refuses it"));
                }
                if compiled {
                    let module = format!("{case}_{}", mode.name());
                    compile(&module, &out).map_err(|e| {
                        format!("{what}: accepted, but does not compile:\n{e}\n{source}")
                    })?;
                }
                verdicts.push(Verdict::Compiles);
            }
            Err(d) => {
                let Err(c) = &checked else {
                    return Err(format!("{what}: refused, but check accepts it:\n{d}"));
                };
                if c.items != d.items {
                    return Err(format!("{what}: check and generate disagree:\n{c}\n{d}"));
                }
                let (line, col, _) = &d.items[0];
                if d.items.len() != 1 || (*line, *col) != token_at(source, name) {
                    return Err(format!("{what}: not one error at the name:\n{d}"));
                }
                if !d.to_string().contains("= help: ") {
                    return Err(format!("{what}: no help:\n{d}"));
                }
                verdicts.push(Verdict::Refused);
            }
        }
    }
    let first = verdicts.remove(0);
    if verdicts.iter().any(|v| *v != first) {
        return Err(format!("{case} (`{name}`): the modes disagree"));
    }
    Ok(first)
}

/// The output modes of a robot spec: every mode but fixed tuning.
const ROBOT_MODES: [Mode; 5] = [
    Mode::RustF64,
    Mode::RustF32,
    Mode::C,
    Mode::CF32,
    Mode::CHeader,
];

/// Whether every accepted name is compiled on its own (`LAC_HEAVY=1`), not only together.
fn heavy() -> bool {
    std::env::var_os("LAC_HEAVY").is_some_and(|v| v != "0")
}

/// Runs every name of [`NAMES`] in `role`, each in a spec of its own: the verdicts, by name.
/// The accepted ones are compiled: all of them together in one spec where the role takes many
/// names (signals, parameters, labels), else (the error, the controller) each name of `sample`,
/// or every name with [`heavy`]. Panics with every failure.
fn run(role: Role, sample: &[&str]) -> Vec<(&'static str, Verdict)> {
    let mut failures = Vec::new();
    let mut verdicts = Vec::new();
    let many = matches!(role, Role::Signal | Role::Param | Role::Label);
    for (i, name) in NAMES.iter().enumerate() {
        if matches!(role, Role::Controller) && *name == "C" {
            continue;
        }
        let source = spec(role, &[name]);
        let case = format!("{role:?}_{i}").to_lowercase();
        let compiled = heavy() || (!many && sample.contains(name));
        match verdict(&case, &source, name, compiled) {
            Ok(v) => verdicts.push((*name, v)),
            Err(e) => failures.push(e),
        }
    }
    if many {
        let accepted = with(&verdicts, Verdict::Compiles);
        let source = spec(role, &accepted);
        let case = format!("{role:?}_all").to_lowercase();
        match verdict(&case, &source, accepted[0], true) {
            Ok(Verdict::Compiles) => {}
            Ok(Verdict::Refused) => failures.push(format!("{case}: refused:\n{source}")),
            Err(e) => failures.push(e),
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
    verdicts
}

/// The names of `verdicts` with the verdict `v`.
fn with(verdicts: &[(&'static str, Verdict)], v: Verdict) -> Vec<&'static str> {
    verdicts
        .iter()
        .filter(|(_, w)| *w == v)
        .map(|(n, _)| *n)
        .collect()
}

/// The names refused as a signal, the error, a parameter or a label: the spec language's
/// functions (`exp`, `sin`), a Rust keyword the parser takes as one (`in`), the runtime's
/// namespace (`lac_…`), C's reserved prefixes (`_Bool`) and what C99 cannot spell.
const REFUSED: &[&str] = &["lac_sat", "_Bool", "exp", "sin", "in", "lac_x", "𝑥", "vé"];

/// Names of each kind compiled one by one in the default run: the emitted C's locals, a macro
/// of math.h, a stdint.h type, a C keyword, Rust's prelude and a keyword, the controller's C
/// macro.
const SAMPLE: &[&str] = &[
    "bad", "k", "next", "NAN", "uint64_t", "int", "Some", "gen", "C_EPS",
];

#[test]
fn a_signal_named_like_the_emitted_code_is_spelled_otherwise() {
    let v = run(Role::Signal, SAMPLE);
    assert_eq!(with(&v, Verdict::Refused), REFUSED);
}

#[test]
fn the_error_named_like_the_emitted_code_is_spelled_otherwise() {
    let v = run(Role::Error, SAMPLE);
    assert_eq!(with(&v, Verdict::Refused), REFUSED);
}

#[test]
fn a_parameter_named_like_the_emitted_code_needs_no_spelling_of_its_own() {
    let v = run(Role::Param, SAMPLE);
    assert_eq!(with(&v, Verdict::Refused), REFUSED);
}

#[test]
fn a_label_named_like_the_emitted_code_needs_no_spelling_of_its_own() {
    let v = run(Role::Label, SAMPLE);
    // A label is no name in the spec's scope: the functions' names are free for it.
    let refused: Vec<_> = REFUSED
        .iter()
        .copied()
        .filter(|n| !["exp", "sin"].contains(n))
        .collect();
    assert_eq!(with(&v, Verdict::Refused), refused);
}

/// The controller's name is the emitted type's, which the caller spells: every taken name is
/// refused at it; the emitted code's locals and macros of another prefix are fine.
#[test]
fn a_controller_named_like_the_emitted_code_is_refused_at_its_name() {
    let v = run(Role::Controller, &["bad", "next", "k"]);
    assert_eq!(
        with(&v, Verdict::Compiles),
        [
            "bad",
            "out",
            "k",
            "t",
            "which",
            "next",
            "clipped",
            "w0",
            "C_EPS",
            "C_GUARD",
            "C_GAMMA_FV",
            "C_SIGNALS"
        ]
    );
}

/// A robot's name is the emitted type's too: refused at it as a controller's is (the C
/// prefix `lac_…` as well), the same names accepted.
#[test]
fn a_robot_named_like_the_emitted_code_is_refused_at_its_name() {
    let v = run(Role::Robot, &["bad", "next", "C_EPS"]);
    assert_eq!(
        with(&v, Verdict::Compiles),
        [
            "bad",
            "out",
            "k",
            "t",
            "which",
            "next",
            "clipped",
            "w0",
            "C",
            "C_EPS",
            "C_GUARD",
            "C_GAMMA_FV",
            "C_SIGNALS"
        ]
    );
}

/// The compile check can fail, in each language: the case `a signal named NAN` with the
/// mangled name put back in the Rust and the C.
#[test]
fn the_compile_check_sees_a_name_that_meets_the_emitted_code() {
    let source = spec(Role::Signal, &["NAN"]);
    for mode in [support::Mode::RustF64, support::Mode::C] {
        let out = generate(mode, "case.lac", &source).unwrap_or_else(|d| panic!("{d}"));
        compile(&format!("meets_ok_{}", mode.name()), &out).unwrap();
        let broken = match out {
            support::Output::Rust(code) => support::Output::Rust(code.replace("NAN_", "gen")),
            support::Output::C { base, mut files } => {
                let c = files.source.take().expect("a source file");
                files.source = Some(c.replace("NAN_", "NAN"));
                support::Output::C { base, files }
            }
        };
        let err = compile(&format!("meets_bad_{}", mode.name()), &broken).unwrap_err();
        assert!(err.contains("error"), "{err}");
    }
}

// ---- the table of the emitted code's locals, against the emitted code ----

/// The identifiers and punctuation of emitted Rust or C, without comments, strings and
/// character literals (raw strings too).
fn tokens(code: &str) -> Vec<String> {
    let c: Vec<char> = code.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    let starts = |i: usize, s: &str| c[i..].iter().take(s.len()).copied().eq(s.chars());
    while i < c.len() {
        if starts(i, "//") {
            while i < c.len() && c[i] != '\n' {
                i += 1;
            }
        } else if starts(i, "/*") {
            i += 2;
            while i < c.len() && !starts(i, "*/") {
                i += 1;
            }
            i += 2;
        } else if c[i] == 'r' && (starts(i + 1, "\"") || starts(i + 1, "#")) {
            let hashes = c[i + 1..].iter().take_while(|&&h| h == '#').count();
            let close: String = std::iter::once('"')
                .chain("#".repeat(hashes).chars())
                .collect();
            i += 2 + hashes;
            while i < c.len() && !starts(i, &close) {
                i += 1;
            }
            i += close.len();
        } else if c[i] == '"' || (c[i] == '\'' && c.get(i + 2) == Some(&'\'')) {
            let q = c[i];
            i += 1;
            while i < c.len() && c[i] != q {
                i += if c[i] == '\\' { 2 } else { 1 };
            }
            i += 1;
        } else if c[i].is_ascii_alphabetic() || c[i] == '_' {
            let s = i;
            while i < c.len() && (c[i].is_ascii_alphanumeric() || c[i] == '_') {
                i += 1;
            }
            out.push(c[s..i].iter().collect());
        } else {
            if !c[i].is_whitespace() {
                out.push(c[i].to_string());
            }
            i += 1;
        }
    }
    out
}

/// The index after the bracket group opening at `open`.
fn group_end(t: &[String], open: usize) -> usize {
    let (o, c) = match t[open].as_str() {
        "(" => ("(", ")"),
        "[" => ("[", "]"),
        _ => ("{", "}"),
    };
    let mut depth = 0;
    for (j, s) in t.iter().enumerate().skip(open) {
        if s == o {
            depth += 1;
        } else if s == c {
            depth -= 1;
            if depth == 0 {
                return j + 1;
            }
        }
    }
    t.len()
}

/// Each function's declared names (its parameters and locals): Rust's `fn name(…) … { … }`
/// with `name: type` parameters, `let`, `let mut` and `let [a, b]`; C's top-level
/// `name(…) { … }` with a type before each parameter and local.
fn declared(code: &str, c: bool) -> Vec<Vec<String>> {
    let t = tokens(code);
    let ident = |s: &str| s.starts_with(|ch: char| ch.is_ascii_alphabetic() || ch == '_');
    let types = ["double", "float", "int", "uint64_t"];
    let mut fns = Vec::new();
    let mut i = 0;
    let mut depth = 0;
    while i + 1 < t.len() {
        let rust_fn = !c && t[i] == "fn" && t.get(i + 2).is_some_and(|p| p == "(");
        let c_fn = c && depth == 0 && ident(&t[i]) && t[i + 1] == "(";
        if !(rust_fn || c_fn) {
            depth += i32::from(t[i] == "{") - i32::from(t[i] == "}");
            i += 1;
            continue;
        }
        let open = if rust_fn { i + 2 } else { i + 1 };
        let close = group_end(&t, open);
        let Some(body) = (close..t.len()).find(|&j| t[j] == "{" || t[j] == ";") else {
            break;
        };
        if t[body] == ";" || (c && body != close) {
            i = close;
            continue;
        }
        let end = group_end(&t, body);
        let mut names = Vec::new();
        for j in open + 1..end {
            let (prev, next) = (&t[j - 1], t.get(j + 1).map_or("", String::as_str));
            let param = j < close
                && ident(&t[j])
                && if c {
                    matches!(next, "," | ")" | "[")
                        && (types.contains(&prev.as_str()) || prev == "*")
                } else {
                    next == ":" && t.get(j + 2).is_none_or(|n| n != ":")
                };
            let local = j > body
                && ident(&t[j])
                && if c {
                    types.contains(&prev.as_str()) && matches!(next, "=" | ";" | "[" | ",")
                } else {
                    (prev == "let" && t[j] != "mut") || (prev == "mut" && t[j - 2] == "let")
                };
            let unpacked = !c && j > body && ident(&t[j]) && in_let_array(&t, j);
            if param || local || unpacked {
                names.push(t[j].clone());
            }
        }
        fns.push(names);
        i = end;
    }
    fns
}

/// Whether the token `j` is a name of a `let [a, b, …] =` pattern.
fn in_let_array(t: &[String], j: usize) -> bool {
    let mut k = j;
    while k > 0
        && (t[k - 1] == "," || t[k - 1].starts_with(|c: char| c.is_alphanumeric() || c == '_'))
    {
        k -= 1;
    }
    k >= 2 && t[k - 1] == "[" && t[k - 2] == "let"
}

/// Every name the emitted controllers declare where a signal or the error is in scope is the
/// spec's (as the plan spells it), numbered, or in [`lac_generator::plan::names::EMITTED_LOCALS`],
/// which holds no name the code does not declare: the table cannot go stale.
#[test]
fn the_table_of_emitted_locals_is_the_emitted_code_s() {
    use lac_generator::plan::names::{EMITTED_LOCALS, inputs, is_emitted_local};
    let source = spec(Role::Signal, &["sig", "k", "next"]);
    let compiled =
        lac_generator::compile_str("case.lac", &source).unwrap_or_else(|d| panic!("{d}"));
    let fields: Vec<String> = compiled
        .law
        .estimates
        .iter()
        .map(|e| e.field.clone())
        .collect();
    let spelled = inputs(&compiled.model, &fields);
    let mut spec_names = spelled.signals.clone();
    spec_names.push(spelled.error.clone());
    assert_eq!(spec_names, ["sig", "k_", "next_", "w", "e"]);
    let mut seen = std::collections::BTreeSet::new();
    for mode in MODES {
        let out = generate(mode, "case.lac", &source).unwrap_or_else(|d| panic!("{d}"));
        let texts: Vec<(String, bool)> = match out {
            support::Output::Rust(code) => vec![(code, false)],
            support::Output::C { files, .. } => files
                .files()
                .iter()
                .map(|(_, text)| ((*text).to_owned(), true))
                .collect(),
        };
        for (text, c) in texts {
            for names in declared(&text, c) {
                let is_spec = |n: &str| spec_names.iter().any(|s| s == n || format!("_{s}") == n);
                if !names.iter().any(|n| is_spec(n) || n == "xs") {
                    continue;
                }
                for n in names.iter().filter(|n| !is_spec(n)) {
                    assert!(
                        is_emitted_local(n),
                        "{}: `{n}` is declared beside the signals but not in the table",
                        mode.name()
                    );
                    seen.insert(n.clone());
                }
            }
        }
    }
    let unused: Vec<_> = EMITTED_LOCALS
        .iter()
        .filter(|n| !seen.contains(**n))
        .collect();
    assert!(
        unused.is_empty(),
        "in the table but never declared: {unused:?}"
    );
}
