//! `lipgen init NAME`: the crate it writes builds, is clippy- and rustfmt-clean, runs its
//! closed loop and passes its own tests (proofs, lemmas, closed loop) — real offline Cargo
//! runs in a target directory the user-crate tests share — and it refuses a directory that is
//! taken and a name that is not a crate name.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// A fresh, empty directory for one test.
fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("lipgen-init")
        .join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// `lipgen ARGS` in `dir`.
fn lipgen(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_lipgen"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("lipgen runs")
}

/// `cargo ARGS --offline` in `dir` with the shared target directory; its standard output,
/// after asserting that it succeeded.
fn cargo(dir: &Path, args: &[&str]) -> String {
    let (command, rest) = args.split_first().expect("a cargo command");
    let out = Command::new(env!("CARGO"))
        .args([command, "--offline"])
        .args(rest)
        .current_dir(dir)
        .env(
            "CARGO_TARGET_DIR",
            Path::new(env!("CARGO_TARGET_TMPDIR")).join("user-crates"),
        )
        .output()
        .expect("cargo runs");
    assert!(
        out.status.success(),
        "cargo {args:?} fails in the new crate:\n{}\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

#[test]
fn the_new_crate_builds_runs_and_passes_its_tests() {
    let dir = scratch("demo");
    let out = lipgen(&dir, &["init", "demo"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let demo = dir.join("demo");
    let manifest = std::fs::read_to_string(demo.join("Cargo.toml")).unwrap();
    let line = format!(
        "lipschitz-ac = {{ path = {:?}, version = \"{}\" }}",
        env!("CARGO_MANIFEST_DIR"),
        env!("CARGO_PKG_VERSION")
    );
    assert!(manifest.contains(&line), "no `{line}` in\n{manifest}");
    std::fs::copy(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("Cargo.lock"),
        demo.join("Cargo.lock"),
    )
    .unwrap();

    let tests = cargo(&demo, &["test"]);
    for test in [
        "every_bound_is_proved ... ok",
        "lemmas_hold_at_random_states ... ok",
        "the_error_enters_its_boundary_layer ... ok",
    ] {
        assert!(tests.contains(test), "no `{test}` in\n{tests}");
    }
    let report = cargo(&demo, &["run", "--quiet"]);
    assert!(
        report.starts_with("`StribeckShaft` on its plant, 20 s at dt = 0.001 s:")
            && report.contains("e entered |e| ≤ ε at t = "),
        "{report}"
    );
    cargo(
        &demo,
        &["clippy", "--all-targets", "--quiet", "--", "-D", "warnings"],
    );
    let tree = cargo(&demo, &["tree", "-e", "normal"]);
    assert!(
        !tree.contains("z3") && tree.contains("lac-runtime"),
        "{tree}"
    );
}

#[test]
fn the_new_crate_is_formatted() {
    let dir = scratch("formatted");
    assert!(lipgen(&dir, &["init", "formatted"]).status.success());
    let out = Command::new("rustfmt")
        .args(["--check", "--edition", "2024"])
        .args([
            "build.rs",
            "src/lib.rs",
            "src/main.rs",
            "tests/controller.rs",
        ])
        .current_dir(dir.join("formatted"))
        .output()
        .expect("rustfmt runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
}

#[test]
fn a_directory_that_is_taken_is_refused_with_exit_2() {
    let dir = scratch("taken");
    std::fs::create_dir(dir.join("demo")).unwrap();
    std::fs::write(dir.join("demo/notes.txt"), "mine").unwrap();
    let out = lipgen(&dir, &["init", "demo"]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("lipgen init: `demo` already exists and is not empty"),
        "{stderr}"
    );
    let left: Vec<_> = std::fs::read_dir(dir.join("demo")).unwrap().collect();
    assert_eq!(left.len(), 1, "init wrote into a taken directory");
    assert_eq!(
        std::fs::read_to_string(dir.join("demo/notes.txt")).unwrap(),
        "mine"
    );
}

#[test]
fn an_empty_directory_is_filled() {
    let dir = scratch("empty");
    std::fs::create_dir(dir.join("demo")).unwrap();
    assert!(lipgen(&dir, &["init", "demo"]).status.success());
    assert!(dir.join("demo/specs/shaft.lac").is_file());
}

#[test]
fn names_that_are_not_crate_names_are_refused_with_exit_64() {
    let dir = scratch("names");
    for (name, says) in [
        ("1demo", "starts with `1`: give a crate name"),
        ("my crate", "has ` `: give a crate name"),
        ("a/b", "has `/`: give a crate name"),
        (
            "fn",
            "is a Rust keyword or the name of a crate it would depend on",
        ),
        (
            "lipschitz-ac",
            "is a Rust keyword or the name of a crate it would depend on",
        ),
        ("", "the name is empty: give a crate name"),
    ] {
        let out = lipgen(&dir, &["init", name]);
        assert_eq!(out.status.code(), Some(64), "`{name}`");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(stderr.contains(says), "`{name}`: {stderr}");
    }
    assert_eq!(
        std::fs::read_dir(&dir).unwrap().count(),
        0,
        "a refused name wrote files"
    );
}

#[test]
fn a_path_that_is_not_a_checkout_is_refused() {
    let dir = scratch("path");
    let out = lipgen(&dir, &["init", "demo", "--path", "."]);
    assert_eq!(out.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("is not a lipschitz-ac checkout"),
        "{stderr}"
    );
    assert!(!dir.join("demo").exists());
}

/// `lipgen init NAME --spec FILE` in a fresh directory, the lock file beside it; the crate.
fn init_around(test: &str, name: &str, spec: &str) -> PathBuf {
    let dir = scratch(test);
    let spec = Path::new(env!("CARGO_MANIFEST_DIR")).join(spec);
    let out = lipgen(&dir, &["init", name, "--spec", spec.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let krate = dir.join(name);
    std::fs::copy(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("Cargo.lock"),
        krate.join("Cargo.lock"),
    )
    .unwrap();
    krate
}

#[test]
fn a_crate_around_your_own_controller_simulates_its_plant_block() {
    // The tracking tutorial's spec (docs/guide.md, "Tracking a reference").
    let krate = init_around("own-controller", "own", "examples/tracking/joint.lac");
    assert!(krate.join("specs/joint.lac").is_file());
    let tests = cargo(&krate, &["test"]);
    for test in [
        "every_bound_is_proved ... ok",
        "lemmas_hold_at_random_states ... ok",
        "the_closed_loop_settles ... ok",
    ] {
        assert!(tests.contains(test), "no `{test}` in\n{tests}");
    }
    // The loop is the plant block's, emitted: it settles as `lipgen simulate` says it does
    // (0.164 s there, with 4 RK4 sub-steps to the crate's 10).
    let report = cargo(&krate, &["run", "--quiet"]);
    assert!(
        report.starts_with("`TrackingJoint` on its plant, 20 s at dt = 0.001 s:")
            && report.contains("e entered |e| ≤ ε = 0.05 at t = 0.16"),
        "{report}"
    );
    cargo(
        &krate,
        &["clippy", "--all-targets", "--quiet", "--", "-D", "warnings"],
    );
}

#[test]
fn a_crate_around_your_own_robot_tracks_its_trajectory() {
    let krate = init_around("own-robot", "arm", "generated/specs/arm2_95.lac");
    let tests = cargo(&krate, &["test"]);
    for test in [
        "every_bound_is_proved ... ok",
        "the_arm_tracks_its_trajectory ... ok",
    ] {
        assert!(tests.contains(test), "no `{test}` in\n{tests}");
    }
    let report = cargo(&krate, &["run", "--quiet"]);
    assert!(
        report
            .starts_with("`Arm2Smooth` on its model, 10 s at dt = 0.0002 s, from rest at q_d(0):")
            && report.contains("joint 2: max |q̃| over the second half = "),
        "{report}"
    );
    cargo(
        &krate,
        &["clippy", "--all-targets", "--quiet", "--", "-D", "warnings"],
    );
    let out = Command::new("rustfmt")
        .args(["--check", "--edition", "2024"])
        .args([
            "build.rs",
            "src/lib.rs",
            "src/main.rs",
            "src/closed_loop.rs",
            "tests/robot.rs",
        ])
        .current_dir(&krate)
        .output()
        .expect("rustfmt runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
}

#[test]
fn a_spec_without_a_plant_block_is_refused_with_what_to_add() {
    let dir = scratch("own-no-plant");
    std::fs::write(
        dir.join("bare.lac"),
        "pub controller Bare {\n    signals v;\n    error e: rate 1;\n    params a;\n    linear a * v;\n    law smooth(eps = 0.1);\n}\n",
    )
    .unwrap();
    let out = lipgen(&dir, &["init", "bare", "--spec", "bare.lac"]);
    assert_eq!(out.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("bare.lac: the crate simulates the closed loop on the spec's plant, and it has no `plant { … }` block"),
        "{stderr}"
    );
    assert!(!dir.join("bare").exists(), "a refused init wrote files");
}
