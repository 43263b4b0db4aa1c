//! The `lipgen` command line: `generate` writes a file that compiles and prints the law; a spec
//! with mistakes exits non-zero with `file:line:col` messages and writes nothing.

use std::path::Path;
use std::process::Command;

fn lipgen(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_lipgen"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("lipgen runs")
}

fn temp_dir(name: &str) -> std::path::PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn generate_writes_the_checked_in_controller_and_prints_the_law() {
    let out = temp_dir("lipgen-generate").join("stribeck_53.rs");
    let run = lipgen(&[
        "generate",
        "generated/specs/stribeck_53.lac",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    // With -o the report (the law) goes to standard output.
    let stdout = String::from_utf8_lossy(&run.stdout);
    assert!(
        stdout.contains("u = −e − v + v·fv̂ − sat(e/0.05)·(v²·α̂_stribeck + θ̂_stribeck)"),
        "{stdout}"
    );
    assert!(stdout.contains("θ̂_stribeck' = |e_ε|"), "{stdout}");
    // The written file is byte for byte the module `generated/` compiles (and the golden test
    // keeps fresh), so it compiles.
    let written = std::fs::read_to_string(&out).unwrap();
    let checked_in = std::fs::read_to_string("generated/src/stribeck_53.rs").unwrap();
    assert_eq!(written, checked_in);
}

#[test]
fn a_spec_with_mistakes_exits_non_zero_reports_each_at_its_place_and_writes_nothing() {
    let out = temp_dir("lipgen-errors").join("broken.rs");
    let run = lipgen(&[
        "generate",
        "tests/specs/mistakes.lac",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(run.status.code(), Some(1));
    assert!(
        !out.exists(),
        "nothing may be written for a spec with errors"
    );
    let stderr = String::from_utf8_lossy(&run.stderr);
    for expected in [
        "tests/specs/mistakes.lac:4:19: error: the rate k must be > 0, found 0",
        "tests/specs/mistakes.lac:6:21: error: g has 1 components and h has 2",
        "tests/specs/mistakes.lac:7:21: error: unknown parameter `fcc`; did you mean `fc`?",
        "tests/specs/mistakes.lac:7:36: error: the bound for `w` of h[0] depends on the parameter `w`",
        "tests/specs/mistakes.lac:8:22: error: ε must be > 0, found -1",
    ] {
        assert!(
            stderr.contains(expected),
            "missing {expected:?} in:\n{stderr}"
        );
    }
}

#[test]
fn verify_proves_a_paper_controller_and_refutes_a_wrong_bound() {
    let ok = lipgen(&["verify", "generated/specs/stribeck_53.lac"]);
    assert!(
        ok.status.success(),
        "{}",
        String::from_utf8_lossy(&ok.stderr)
    );
    assert!(String::from_utf8_lossy(&ok.stdout).contains("5 proved, 0 refuted, 0 unknown"));
    let bad = lipgen(&["verify", "tests/specs/half_bound.lac"]);
    assert_eq!(bad.status.code(), Some(1));
    let out = String::from_utf8_lossy(&bad.stdout);
    assert!(
        out.contains("stribeck.h[0].w") && out.contains("REFUTED at v = "),
        "{out}"
    );
    assert!(out.contains("2 refuted"), "{out}");
}

#[test]
fn run_generates_verifies_simulates_and_plots() {
    let dir = temp_dir("lipgen-run");
    let (code, svg) = (dir.join("shaft.rs"), dir.join("shaft.svg"));
    let run = lipgen(&[
        "run",
        "generated/specs/stribeck_53.lac",
        "-o",
        code.to_str().unwrap(),
        "--plot",
        svg.to_str().unwrap(),
    ]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let out = String::from_utf8_lossy(&run.stdout);
    assert!(out.contains("5 proved, 0 refuted"), "{out}");
    assert!(out.contains("e entered |e| ≤ ε = 0.05 at t = "), "{out}");
    assert!(std::fs::read_to_string(&svg).unwrap().starts_with("<svg"));
    assert!(code.exists());
}
