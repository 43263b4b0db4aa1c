//! Specs and command lines that used to be accepted and then did nothing, panicked or pointed at
//! the wrong file: each is refused with a located message that says what would be right, and
//! `check` and `generate` agree on it.

use std::path::Path;
use std::process::Command;

fn lipgen(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_lipgen"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("lipgen runs")
}

/// Writes `text` as `name` in a fresh directory of its own and returns its path.
fn spec(dir: &str, name: &str, text: &str) -> String {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join(dir);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    let path = d.join(name);
    std::fs::write(&path, text).unwrap();
    path.display().to_string()
}

/// `check` and `generate` (Rust and C) of `path` both fail with status 1 and a message
/// containing `message` at `line:col`.
fn refused_everywhere(path: &str, message: &str, at: &str) {
    for args in [
        vec!["check", path],
        vec!["generate", path],
        vec!["generate", path, "--lang", "c"],
    ] {
        let out = lipgen(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {err}");
        assert!(err.contains(message), "{args:?}: {err}");
        assert!(err.contains(at), "{args:?}: not at {at}: {err}");
        assert!(
            out.stdout.is_empty() || !args.contains(&"generate"),
            "{args:?} wrote code"
        );
    }
}

#[test]
fn a_gain_on_a_linear_term_is_refused_where_it_is_written() {
    let path = spec(
        "refusal_linear_gain",
        "c.lac",
        "pub controller C {\n    signals v;\n    error e: rate 1;\n    params a;\n    linear a * v gain 50;\n    law smooth(eps = 0.1);\n}\n",
    );
    refused_everywhere(
        &path,
        "a linear term has no estimate of its own",
        "c.lac:5:18",
    );
    // Where the gain belongs, it is taken.
    let ok = spec(
        "refusal_linear_gain_ok",
        "c.lac",
        "pub controller C {\n    signals v;\n    error e: rate 1;\n    params a gain 50;\n    linear a * v;\n    law smooth(eps = 0.1);\n}\n",
    );
    let out = lipgen(&["generate", &ok]);
    assert!(out.status.success());
    assert!(String::from_utf8_lossy(&out.stdout).contains("50.0"));
}

#[test]
fn a_negative_percentage_is_refused_not_a_panic() {
    let urdf = Path::new(env!("CARGO_MANIFEST_DIR")).join("generated/robots/panda/panda.urdf");
    let text = format!(
        "pub robot P {{\n    urdf {:?}\n        lock [panda_finger_joint1, panda_finger_joint2];\n    params standard within -5%;\n    law smooth(eps = [0.05, 0.05, 0.05, 0.05, 0.05, 0.05, 0.05]);\n}}\n",
        urdf.display().to_string()
    );
    let path = spec("refusal_within", "p.lac", &text);
    refused_everywhere(
        &path,
        "`within -5%`: the percentage must be a finite number from 0",
        "p.lac:4:28",
    );
}

#[test]
fn an_output_in_a_missing_directory_names_the_path_given() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("refusal_no_such_dir");
    let _ = std::fs::remove_dir_all(&dir);
    let target = dir.join("x.rs");
    let out = lipgen(&[
        "generate",
        "generated/specs/stribeck_53.lac",
        "-o",
        target.to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains(&format!(
            "{}: cannot write it: the directory {} does not exist",
            target.display(),
            dir.display()
        )),
        "{err}"
    );
    assert!(!err.contains(".tmp"), "an internal file is named: {err}");
}

#[test]
fn names_neither_back_end_can_emit_are_refused_at_their_token() {
    let controller = |name: &str, signal: &str| {
        format!(
            "pub controller {name} {{\n    signals {signal};\n    error e: rate 1;\n    params a;\n    linear a * {signal};\n    law smooth(eps = 0.1);\n}}\n"
        )
    };
    for (name, signal, message, at) in [
        (
            "int",
            "v",
            "`int` is a C keyword, and it would name the emitted controller's type",
            "c.lac:1:16",
        ),
        (
            "Option",
            "v",
            "`Option` is a name of Rust's prelude",
            "c.lac:1:16",
        ),
        (
            "C",
            "lac_v",
            "`lac_v` is in the runtime's namespace",
            "c.lac:2:13",
        ),
        ("C", "𝑥", "`𝑥` is not a C99 identifier", "c.lac:2:13"),
    ] {
        let dir = format!("refusal_name_{name}_{}", signal.len());
        let path = spec(&dir, "c.lac", &controller(name, signal));
        refused_everywhere(&path, message, at);
    }
}

#[test]
fn a_constant_f32_cannot_hold_is_refused_for_rust_and_c_alike() {
    let controller = |term: &str, law: &str| {
        format!(
            "pub controller C {{\n    signals v;\n    error e: rate 1;\n    params a;\n    {term}\n    {law}\n}}\n"
        )
    };
    for (dir, text, message, at) in [
        (
            "refusal_f32_big",
            controller("linear a * (1e39 * v);", "law smooth(eps = 0.1);"),
            "this term needs the constant 1e39",
            "c.lac:5:12",
        ),
        (
            "refusal_f32_tiny",
            controller("linear a * v;", "law smooth(eps = 1e-50);"),
            "ε needs the constant 1e-50",
            "c.lac:1:16",
        ),
    ] {
        let path = spec(dir, "c.lac", &text);
        for lang in ["rust", "c"] {
            let out = lipgen(&["generate", &path, "--real", "f32", "--lang", lang]);
            let err = String::from_utf8_lossy(&out.stderr);
            assert_eq!(out.status.code(), Some(1), "{lang}: {err}");
            assert!(err.contains(message) && err.contains(at), "{lang}: {err}");
            assert!(err.contains("f32::MAX"), "{lang}: {err}");
        }
        // In f64 both constants are fine.
        let out = lipgen(&["generate", &path, "--lang", "c"]);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
}

#[test]
fn a_stem_with_spaces_and_punctuation_gives_c_that_compiles() {
    let path = spec(
        "stem_punctuation",
        "my spec+1 (v2).lac",
        "pub controller C {\n    signals v;\n    error e: rate 1;\n    params a;\n    linear a * v;\n    law smooth(eps = 0.1);\n}\n",
    );
    let dir = Path::new(&path).parent().unwrap().join("c");
    let out = lipgen(&[
        "generate",
        &path,
        "--lang",
        "c",
        "-o",
        dir.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let header = dir.join("my spec+1 (v2).h");
    let text = std::fs::read_to_string(&header).unwrap();
    assert!(text.contains("#ifndef LAC_MY_SPEC_1__V2__H"), "{text}");
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".into());
    let built = Command::new(cc)
        .args([
            "-std=c99",
            "-pedantic",
            "-Wall",
            "-Wextra",
            "-Werror",
            "-fsyntax-only",
            "-I",
        ])
        .arg(&dir)
        .arg(dir.join("my spec+1 (v2).c"))
        .output()
        .unwrap();
    assert!(
        built.status.success(),
        "{}",
        String::from_utf8_lossy(&built.stderr)
    );
}

#[test]
fn robot_names_neither_back_end_can_emit_are_refused_at_their_token() {
    let robot = |name: &str| {
        format!(
            "pub robot {name} {{\n    joints 1;\n    params a1 in [1, 2], a2 in [0, 0.5];\n    inertia [[a1 + a2 * cos(q1)]];\n    law lp;\n}}\n"
        )
    };
    for (name, message) in [
        (
            "int",
            "`int` is a C keyword, and it would name the emitted controller's type",
        ),
        ("double", "`double` is a C keyword"),
        ("f64", "`f64` is a name of Rust's prelude"),
        ("Option", "`Option` is a name of Rust's prelude"),
        ("exp", "`exp` is a name the C library headers"),
        (
            "LacArm",
            "`LacArm` would prefix the emitted C's functions with `lac_arm_`",
        ),
    ] {
        let path = spec(&format!("refusal_robot_{name}"), "r.lac", &robot(name));
        refused_everywhere(&path, message, "r.lac:1:11");
    }
}
