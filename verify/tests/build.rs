//! The verifying `build.rs` path fails at a refuted bound's place, or at an unknown one unless
//! allowed (then a warning with its place), and writes nothing when it fails.

use std::path::{Path, PathBuf};

use lac_generator::diag::short;
use lac_verify::build::Builder;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn out_dir(name: &str) -> PathBuf {
    let out = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&out);
    std::fs::create_dir_all(&out).unwrap();
    out
}

fn builder(spec: &Path, out: &Path) -> Builder {
    Builder::new()
        .spec(spec)
        .out_dir(out)
        .cargo_directives(false)
}

#[test]
fn a_refuted_bound_fails_the_build_at_its_location() {
    let out = out_dir("verified-build");
    let bad = root().join("tests/specs/half_bound.lac");
    let text = builder(&bad, &out).compile().unwrap_err().to_string();
    let file = bad.display().to_string();
    assert!(
        short(&text).contains(&format!(
            "{file}:7:44: error: bound `stribeck.h[0].w` is refuted"
        )),
        "{text}"
    );
    assert!(
        short(&text).contains(&format!(
            "{file}:7:58: error: bound `stribeck.h[1].w` is refuted"
        )),
        "{text}"
    );
    assert!(!out.join("half_bound.rs").exists());
    // Allowing unknown bounds does not excuse a refuted one.
    let again = builder(&bad, &out).allow_unknown(true).compile();
    assert!(again.is_err());
    assert!(!out.join("half_bound.rs").exists());

    let good = root().join("generated/specs/stribeck_53.lac");
    let written = builder(&good, &out).compile().unwrap();
    assert_eq!(written, vec![out.join("stribeck_53.rs")]);
}

#[test]
fn an_unknown_bound_fails_the_build_unless_allowed_then_warns_at_its_location() {
    let out = out_dir("verified-build-unknown");
    let spec = root().join("tests/specs/unknown_bound.lac");
    let file = spec.display().to_string();
    let text = builder(&spec, &out).compile().unwrap_err().to_string();
    for (at, name) in [("8:48", "nl.a"), ("8:19", "nl: θ = 0")] {
        assert!(
            short(&text).contains(&format!(
                "{file}:{at}: error: bound `{name}` is unknown, neither proved nor refuted"
            )),
            "{text}"
        );
    }
    assert!(text.contains(".allow_unknown(true)"), "{text}");
    assert!(!out.join("unknown_bound.rs").exists());

    let allowed = builder(&spec, &out).allow_unknown(true);
    let warnings = allowed.verify().unwrap();
    assert_eq!(warnings.len(), 2, "{warnings:?}");
    assert!(
        warnings[0].starts_with(&format!("{file}:8:48: bound `nl.a` is unknown")),
        "{warnings:?}"
    );
    assert!(
        warnings[1].starts_with(&format!("{file}:8:19: bound `nl: θ = 0` is unknown")),
        "{warnings:?}"
    );
    assert_eq!(
        allowed.compile().unwrap(),
        vec![out.join("unknown_bound.rs")]
    );
}

#[test]
fn a_robot_spec_is_verified_too() {
    let out = out_dir("verified-build-robot");
    let spec = root().join("tests/specs/arm2_half.lac");
    let text = builder(&spec, &out).compile().unwrap_err().to_string();
    let file = spec.display().to_string();
    assert!(
        short(&text).contains(&format!(
            "{file}:11:81: error: bound `joint1.h[0].w1` is refuted: |Δh[0]| ≤ L·|Δw1| fails at dq1 = "
        )),
        "{text}"
    );
    assert!(!text.contains("joint2"), "{text}");
    assert!(!out.join("arm2_half.rs").exists());
}

#[test]
fn a_refutation_shows_the_source_line_and_a_caret_under_the_bound() {
    let out = out_dir("verified-build-caret");
    let spec = out.join("spec.lac");
    // |∂f/∂a| = |cos(a·v)·v| reaches |v|: the declared 0.5·|v| is wrong.
    let line = "    lipschitz nl: sin(a * v) bounds {a: 0.5 * abs(v)};";
    let source = format!(
        "pub controller C {{\n    signals v;\n    error e: rate 1;\n    params a >= 0;\n{line}\n    law sign;\n}}\n"
    );
    std::fs::write(&spec, &source).unwrap();
    let text = builder(&spec, &out).compile().unwrap_err().to_string();
    // The bound is declared by its entry `a: …` of the bound map: the caret goes under `a`.
    let column = line.find("a: 0.5").unwrap() + 1;
    let lines: Vec<&str> = text.lines().collect();
    let at = lines
        .iter()
        .position(|l| l.starts_with("error: bound `nl.a` is refuted: |Δf| ≤ L·|Δa| fails at "))
        .unwrap_or_else(|| panic!("no refutation of nl.a in:\n{text}"));
    assert_eq!(
        lines[at + 1],
        format!(" --> {}:5:{column}", spec.display()),
        "{text}"
    );
    assert_eq!(lines[at + 2], "  |", "{text}");
    assert_eq!(lines[at + 3], format!("5 | {line}"), "{text}");
    let caret = format!("  | {}^ there ", " ".repeat(column - 1));
    assert!(lines[at + 4].starts_with(&caret), "{text}");
    // The derivative that was bounded, and what to do.
    let rest = lines[at + 5..].join("\n");
    assert!(
        rest.contains("  = note: the derivative bounded: |v·cos(a·v)| ≤ 0.5·|v|\n"),
        "{text}"
    );
    assert!(
        rest.contains("  = help: the declared L(x) must be at least the left side"),
        "{text}"
    );
    assert!(!out.join("spec.rs").exists(), "nothing is written");
}
