//! A spec's names against the emitted code's (issue 24, repro 5): a signal, the error, a
//! parameter, a term's label or the controller named like a Rust or C99 keyword, a name of
//! Rust's prelude or of `math.h`, `stdint.h`, `float.h`, one of the runtime's or of the emitted
//! code's own locals, or with characters C99 cannot spell. Each such spec either generates code
//! that compiles in every output mode (Rust f64, f32 and fixed tuning; C f64, f32, fixed tuning
//! and header-only), or is refused in every mode and by `check` alike, with one error at the
//! name's token and a `help:` line.

mod support;

use support::{MODES, compile, generate};

/// Where a name is put in the spec.
#[derive(Clone, Copy, Debug)]
enum Role {
    Controller,
    Signal,
    Error,
    Param,
    Label,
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
    "C_LIMIT",
    "C_GAMMA_FV",
    "C_SIGNALS",
    // not spellable in C99
    "𝑥",
    "vé",
];

/// A controller with a linear and a product term (whose `Terms` methods unpack the signals
/// beside the arguments `t`, `which` and `k`), with `names` in the place `role`: every name a
/// signal, a parameter of its own linear term, or the label of its own product term; the first
/// name as the controller or the error.
fn spec(role: Role, names: &[&str]) -> String {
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
    let checked = lac_generator::compile_str("case.lac", source);
    let mut verdicts = Vec::new();
    for mode in MODES {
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
            "C_LIMIT",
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
