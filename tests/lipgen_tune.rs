//! `lipgen tune`: the table before and after, the spec lines to change, the tuned spec written
//! (and compiling, its URDF path moved with it), and the refusal of a controller spec.

use std::path::Path;
use std::process::{Command, Output};

fn lipgen(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_lipgen"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("lipgen runs")
}

#[test]
fn tune_prints_before_and_after_and_writes_the_tuned_spec() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("lipgen-tune");
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("arm2_tuned.lac");
    let run = lipgen(&[
        "tune",
        "generated/specs/arm2_95.lac",
        "--dt",
        "0.002",
        "--time",
        "0.5",
        "--budget",
        "600",
        "-o",
        out.to_str().unwrap(),
    ]);
    let stdout = String::from_utf8_lossy(&run.stdout);
    assert!(
        run.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&run.stderr)
    );
    assert!(
        stdout.starts_with("tuning `Arm2Smooth` for T = 0.002 s: 8 knobs"),
        "{stdout}"
    );
    for line in [
        "    scenario: the spec's truth and trajectory, from rest",
        "RMS q̃ (mrad)",
        "spec lines to change:",
        "wrote ",
    ] {
        assert!(stdout.contains(line), "no `{line}` in\n{stdout}");
    }
    // The spec's own gains diverge at 2 ms; the tuned ones do not.
    let before = stdout
        .lines()
        .find(|l| l.trim_start().starts_with("before"))
        .unwrap();
    let after = stdout
        .lines()
        .find(|l| l.trim_start().starts_with("after"))
        .unwrap();
    assert!(
        before.contains("no — ") && before.contains("diverged"),
        "{before}"
    );
    assert!(after.trim_end().ends_with("yes"), "{after}");
    let text = std::fs::read_to_string(&out).unwrap();
    lac_generator::robot::compile_str("arm2_tuned.lac", &text).unwrap_or_else(|d| panic!("{d}"));
    // Every printed line is in the tuned spec.
    let changed = stdout.split("spec lines to change:\n").nth(1).unwrap();
    for line in changed.lines().take_while(|l| l.starts_with("        ")) {
        assert!(
            text.contains(line.trim()),
            "`{}` not in the tuned spec",
            line.trim()
        );
    }
}

#[test]
fn tune_refuses_what_it_cannot_do() {
    let run = lipgen(&["tune", "generated/specs/stribeck_53.lac", "--dt", "0.001"]);
    assert_eq!(run.status.code(), Some(64));
    assert!(String::from_utf8_lossy(&run.stderr).contains("designs manipulator specs"));
}

#[test]
fn a_urdf_arms_tuned_spec_finds_its_urdf_wherever_it_is_written() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("lipgen-tune-urdf");
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("chain_2_tuned.lac");
    let run = lipgen(&[
        "tune",
        "generated/robots/synthetic/chain_2_95.lac",
        "--dt",
        "0.001",
        "--time",
        "0.05",
        "--budget",
        "0.001",
        "-o",
        out.to_str().unwrap(),
    ]);
    // Over 0.05 s no design settles (exit 1: none admissible), but the spec is written.
    assert_eq!(
        run.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(
        !text.contains("urdf \"chain_2.urdf\""),
        "the URDF path was not moved:\n{text}"
    );
    // Compiled as a file where it stands: its URDF is found relative to it.
    lac_generator::robot::compile_str(out.to_str().unwrap(), &text)
        .unwrap_or_else(|d| panic!("the tuned spec does not find its URDF: {d}"));
}
