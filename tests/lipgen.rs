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
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(
        stderr.contains("u = −e − v + v·fv̂ − sat(e/0.05)·(v²·α̂_stribeck + θ̂_stribeck)"),
        "{stderr}"
    );
    assert!(stderr.contains("θ̂_stribeck' = |e_ε|"), "{stderr}");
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
