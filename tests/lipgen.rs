//! The `lipgen` command line: `generate` writes a file that compiles and prints the law; a spec
//! with mistakes exits non-zero with `file:line:col` messages and writes nothing; `verify` and
//! `run` exit 0 only when every bound is proved, 1 on a refutation, 2 on an unknown bound.

use std::path::Path;
use std::process::Command;

use lac_generator::diag::short;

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

/// `-o` naming something that is not a regular file — here a named pipe, as `/dev/null` or a
/// terminal would be — is written in place: renaming a temporary file over it (as a regular
/// file is replaced, so a failed run never leaves half a file) would destroy the pipe. (A test
/// on `/dev/null` itself would destroy the machine's when it fails.)
#[test]
fn generate_into_a_pipe_writes_through_it_and_keeps_it() {
    use std::os::unix::fs::FileTypeExt;
    let fifo = temp_dir("lipgen-generate-fifo").join("out.rs");
    let made = Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .expect("mkfifo runs");
    assert!(made.success(), "mkfifo");
    let reader = {
        let fifo = fifo.clone();
        // Opening a pipe for reading waits for its writer; if lipgen replaced the pipe, this
        // thread waits forever and the assertions below fail first.
        std::thread::spawn(move || std::fs::read_to_string(fifo).unwrap())
    };
    let run = lipgen(&[
        "generate",
        "generated/specs/stribeck_53.lac",
        "-o",
        fifo.to_str().unwrap(),
    ]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let kind = std::fs::symlink_metadata(&fifo).unwrap().file_type();
    assert!(kind.is_fifo(), "the pipe was replaced by a {kind:?}");
    let read = reader.join().unwrap();
    let checked_in = std::fs::read_to_string("generated/src/stribeck_53.rs").unwrap();
    assert_eq!(read, checked_in, "the code came through the pipe");
}

#[test]
fn generate_fixed_tuning_writes_the_checked_in_fixed_controllers() {
    let dir = temp_dir("lipgen-generate-fixed");
    let out = dir.join("stribeck_53.rs");
    let run = lipgen(&[
        "generate",
        "generated/specs/stribeck_53.lac",
        "--fixed-tuning",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(run.status.code(), Some(0), "{run:?}");
    let written = std::fs::read_to_string(&out).unwrap();
    let checked_in = std::fs::read_to_string("generated/src/stribeck_53_fixed.rs").unwrap();
    assert_eq!(written, checked_in);
    // The C too.
    let c = lipgen(&[
        "generate",
        "generated/specs/stribeck_53.lac",
        "--fixed-tuning",
        "--lang",
        "c",
        "--header-only",
        "-o",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(c.status.code(), Some(0), "{c:?}");
    let header = std::fs::read_to_string(dir.join("stribeck_53.h")).unwrap();
    let golden = std::fs::read_to_string("generated/c/inline/stribeck_53_fixed.h").unwrap();
    // The same but for the file's name in the include guard.
    assert_eq!(
        header.replace("LAC_STRIBECK_53_H", "LAC_STRIBECK_53_FIXED_H"),
        golden
    );
    // A robot's: Λ, K_D and ε folded into its law.
    let out = dir.join("arm2_95.rs");
    let robot = lipgen(&[
        "generate",
        "generated/specs/arm2_95.lac",
        "--fixed-tuning",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(robot.status.code(), Some(0), "{robot:?}");
    let written = std::fs::read_to_string(&out).unwrap();
    let checked_in = std::fs::read_to_string("generated/src/arm2_95_fixed.rs").unwrap();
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
        "tests/specs/mistakes.lac:7:21: error: unknown parameter `fcc`",
        "tests/specs/mistakes.lac:7:36: error: the bound for `w` of h[0] depends on the parameter `w`",
        "tests/specs/mistakes.lac:8:22: error: ε must be > 0, found -1",
    ] {
        assert!(
            short(&stderr).contains(expected),
            "missing {expected:?} in:\n{stderr}"
        );
    }
    // The suggestion is a help line under the error, as rustc shows its own.
    assert!(
        stderr.contains("unknown parameter `fcc`\n --> tests/specs/mistakes.lac:7:21")
            && stderr.contains("  = help: did you mean `fc`?"),
        "{stderr}"
    );
}

#[test]
fn verify_proves_a_paper_controller_and_refutes_a_wrong_bound() {
    let ok = lipgen(&["verify", "generated/specs/stribeck_53.lac"]);
    assert_eq!(
        ok.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&ok.stderr)
    );
    assert!(String::from_utf8_lossy(&ok.stdout).contains("6 proved, 0 refuted, 0 unknown"));
    let bad = lipgen(&["verify", "tests/specs/half_bound.lac"]);
    assert_eq!(bad.status.code(), Some(1));
    let out = String::from_utf8_lossy(&bad.stdout);
    assert!(
        out.contains("stribeck.h[0].w") && out.contains("REFUTED at v = "),
        "{out}"
    );
    assert!(out.contains("2 refuted"), "{out}");
    let err = String::from_utf8_lossy(&bad.stderr);
    assert!(
        short(&err)
            .contains("tests/specs/half_bound.lac:7:44: error: bound `stribeck.h[0].w` is refuted"),
        "{err}"
    );
    // (62) still holds here (g(x, 0) = 0 and |h| ≤ h̄ = 1, whatever ℓ), and the message says so.
    assert!(
        err.contains("2 declared bound(s) refuted; the guarantee stands on the proved (62)"),
        "{err}"
    );
    // --allow-unknown does not excuse a refutation.
    let still_bad = lipgen(&["verify", "--allow-unknown", "tests/specs/half_bound.lac"]);
    assert_eq!(still_bad.status.code(), Some(1));
}

#[test]
fn an_unknown_bound_exits_2_unless_allowed_and_is_listed_either_way() {
    let spec = "tests/specs/unknown_bound.lac";
    let strict = lipgen(&["verify", spec]);
    let out = String::from_utf8_lossy(&strict.stdout);
    // The claim really is undecided: not proved, not refuted.
    assert!(out.contains("0 proved, 0 refuted, 2 unknown"), "{out}");
    assert_eq!(strict.status.code(), Some(2), "{out}");
    let err = String::from_utf8_lossy(&strict.stderr);
    assert!(
        short(&err).contains(&format!("{spec}:8:48: error: bound `nl.a` is unknown")),
        "{err}"
    );
    // z3 answered (a spurious model) and the boxes ran out: more time would not help.
    assert!(!err.contains("--timeout-ms"), "{err}");

    let allowed = lipgen(&["verify", "--allow-unknown", spec]);
    assert_eq!(allowed.status.code(), Some(0));
    let err = String::from_utf8_lossy(&allowed.stderr);
    for (at, name) in [("8:48", "nl.a"), ("8:19", "nl: θ = 0")] {
        assert!(
            short(&err).contains(&format!("{spec}:{at}: warning: bound `{name}` is unknown")),
            "{err}"
        );
    }
    assert!(
        err.contains("2 bound(s) unknown, accepted by --allow-unknown"),
        "{err}"
    );
}

#[test]
fn run_exits_with_the_verification_status_after_simulating() {
    let dir = temp_dir("lipgen-run-unknown");
    let code = dir.join("undecided.rs");
    let args = |extra: &'static [&'static str]| {
        let mut a = vec![
            "run",
            "tests/specs/unknown_bound.lac",
            "-o",
            code.to_str().unwrap(),
            "--time",
            "1",
        ];
        a.extend_from_slice(extra);
        lipgen(&a)
    };
    let strict = args(&[]);
    assert_eq!(strict.status.code(), Some(2));
    let out = String::from_utf8_lossy(&strict.stdout);
    assert!(out.contains("simulating `Undecided`"), "{out}");
    assert!(code.exists());
    assert_eq!(args(&["--allow-unknown"]).status.code(), Some(0));
}

#[test]
fn nonsensical_budgets_are_rejected_on_the_command_line() {
    let spec = "generated/specs/stribeck_53.lac";
    for (args, flag) in [
        (&["verify", "--timeout-ms", "0", spec][..], "--timeout-ms"),
        (&["verify", "--timeout-ms=-5", spec][..], "--timeout-ms"),
        (&["simulate", "--dt", "0", spec][..], "--dt"),
        (&["simulate", "--time=-1", spec][..], "--time"),
        (&["simulate", "--dt", "NaN", spec][..], "--dt"),
    ] {
        let run = lipgen(args);
        // 64, not 2: a wrong command line must not pass for "unknown".
        assert_eq!(run.status.code(), Some(64), "{args:?}");
        let err = String::from_utf8_lossy(&run.stderr);
        assert!(err.contains("invalid value") && err.contains(flag), "{err}");
        assert!(run.stdout.is_empty(), "{args:?} must not verify anything");
    }
}

#[test]
fn verify_help_states_the_exit_statuses() {
    let help = lipgen(&["verify", "--help"]);
    assert!(help.status.success());
    let text = String::from_utf8_lossy(&help.stdout);
    for part in [
        "0 when every bound is proved",
        "1 when any bound is refuted",
        "2 when any bound is unknown",
        "--allow-unknown",
        "at least 1",
    ] {
        assert!(text.contains(part), "missing {part:?} in:\n{text}");
    }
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
    assert!(out.contains("6 proved, 0 refuted"), "{out}");
    assert!(out.contains("e entered |e| ≤ ε = 0.05 at t = "), "{out}");
    assert!(std::fs::read_to_string(&svg).unwrap().starts_with("<svg"));
    assert!(code.exists());
}

#[test]
fn generate_lang_c_writes_the_checked_in_header_and_source() {
    let dir = temp_dir("lipgen-generate-c");
    let run = lipgen(&[
        "generate",
        "generated/specs/stribeck_53.lac",
        "--lang",
        "c",
        "-o",
        dir.to_str().unwrap(),
    ]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    for ext in ["h", "c"] {
        let written = std::fs::read_to_string(dir.join(format!("stribeck_53.{ext}"))).unwrap();
        let golden =
            std::fs::read_to_string(root.join(format!("generated/c/stribeck_53.{ext}"))).unwrap();
        assert_eq!(written, golden, "stribeck_53.{ext}");
    }
    // The law is printed before the files, as for the Rust.
    let out = String::from_utf8_lossy(&run.stdout);
    assert!(
        out.starts_with("generated/specs/stribeck_53.lac: `StribeckShaft`\n    u = ")
            && out.contains("wrote "),
        "{out}"
    );
    // A robot spec's C is the checked-in one too.
    let robot = temp_dir("lipgen-generate-c-robot");
    let run = lipgen(&[
        "generate",
        "generated/specs/arm2_95.lac",
        "--lang",
        "c",
        "-o",
        robot.to_str().unwrap(),
    ]);
    assert_eq!(run.status.code(), Some(0), "{run:?}");
    for ext in ["h", "c"] {
        let written = std::fs::read_to_string(robot.join(format!("arm2_95.{ext}"))).unwrap();
        let golden =
            std::fs::read_to_string(root.join(format!("generated/c/arm2_95.{ext}"))).unwrap();
        assert_eq!(written, golden, "arm2_95.{ext}");
    }
}

/// `-o firmware/ctrl.c` names the pair: ctrl.h and ctrl.c beside each other, the source
/// including `ctrl.h`; no directory called `ctrl.c` is made.
#[test]
fn generate_lang_c_to_a_c_path_writes_the_pair_beside_it() {
    let dir = temp_dir("lipgen-generate-c-path");
    let target = dir.join("ctrl.c");
    let run = lipgen(&[
        "generate",
        "generated/specs/stribeck_53.lac",
        "--lang",
        "c",
        "-o",
        target.to_str().unwrap(),
    ]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    assert!(target.is_file(), "{} is not a file", target.display());
    let header = std::fs::read_to_string(dir.join("ctrl.h")).unwrap();
    assert!(header.contains("StribeckShaft"), "{header}");
    let source = std::fs::read_to_string(&target).unwrap();
    assert!(source.contains("#include \"ctrl.h\""), "{source}");
}

#[test]
fn generate_header_only_writes_the_checked_in_inline_header_alone() {
    let dir = temp_dir("lipgen-generate-c-inline");
    let run = lipgen(&[
        "generate",
        "generated/specs/stribeck_53.lac",
        "--lang",
        "c",
        "--header-only",
        "-o",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(run.status.code(), Some(0), "{run:?}");
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let written = std::fs::read_to_string(dir.join("stribeck_53.h")).unwrap();
    let golden = std::fs::read_to_string(root.join("generated/c/inline/stribeck_53.h")).unwrap();
    assert_eq!(written, golden);
    assert!(!dir.join("stribeck_53.c").exists(), "no source file");
    // Only C has a header-only form.
    let run = lipgen(&[
        "generate",
        "generated/specs/stribeck_53.lac",
        "--header-only",
    ]);
    assert_eq!(run.status.code(), Some(64), "{run:?}");
    assert!(String::from_utf8_lossy(&run.stderr).contains("--lang c"));
}

#[test]
fn a_refuted_component_bound_says_whether_the_guarantee_stands() {
    // h[1]'s bound lowered below the truth: refuted, but (62) with the law's weights still holds.
    let dir = temp_dir("lipgen-guarantee");
    let source = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("generated/specs/stribeck_53.lac"),
    )
    .unwrap();
    let lowered = source.replace("h: [{w: v^2}, {w: v^2}]", "h: [{w: v^2}, {w: 0.3 * v^2}]");
    assert_ne!(lowered, source);
    let spec = dir.join("lowered.lac");
    std::fs::write(&spec, lowered).unwrap();
    let run = lipgen(&["verify", spec.to_str().unwrap()]);
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert_eq!(run.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("error: bound `stribeck.h[1].w` is refuted"),
        "{stderr}"
    );
    // The derivative that was bounded, with the bound it broke.
    assert!(
        stderr.contains("note: the derivative bounded: |sgn(v)·(v²·exp(−v²·w))| ≤ 0.3·v²"),
        "{stderr}"
    );
    assert!(
        stderr.contains(
            "`stribeck: (62)`, the bound the law's Lyapunov argument uses for `stribeck`, is proved"
        ),
        "{stderr}"
    );
    assert!(
        stderr.contains("the guarantee stands on the proved (62), but fix the bounds"),
        "{stderr}"
    );
    assert!(!stderr.contains("does not hold"), "{stderr}");
    // A Lipschitz term's bound carries the law by itself: refuted, the guarantee is gone.
    let wrong = dir.join("wrong.lac");
    std::fs::write(
        &wrong,
        "pub controller W { signals v; error e: rate 1; params a; lipschitz nl: a * sin(v) bounds {a: 0.5}; law sign; }",
    )
    .unwrap();
    let run = lipgen(&["verify", wrong.to_str().unwrap()]);
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert_eq!(run.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("the law's adaptation rests on this bound: the controller's stability guarantee does not hold"),
        "{stderr}"
    );
}

#[test]
fn no_robot_spec_of_issue_22_exits_as_proved() {
    // Each of these verified with exit 0 before: a period decided in f64, a kink of H in q
    // (its skew claim dropped), a pointwise H ≻ 0 with infimum 0, a link violating the
    // triangle inequality.
    let dir = temp_dir("lipgen-robot-trust");
    let one = |h: &str, c: &str| {
        format!(
            "pub robot One {{ joints 1; params a1, a2; inertia [[{h}]]; coriolis [[{c}]];
             lambda [5]; kd [10]; gains a [5, 5]; law lp; truth a1 = 0.5, a2 = 1;
             desired q1 = sin(t); }}"
        )
    };
    let k = "(1 + 1e-17)";
    let cases = [
        (
            "period.lac",
            one(
                &format!("a1 + a2 * cos(q1) * cos({k} * q1)"),
                &format!(
                    "-a2 * (sin(q1) * cos({k} * q1) + {k} * cos(q1) * sin({k} * q1)) * dq1 / 2"
                ),
            ),
            Some(2),
        ),
        ("kink.lac", one("a1 + a2 * abs(sin(q1))", "0"), None),
        (
            "infimum.lac",
            one("a1 / (1 + q1^2)", "-a1 * q1 / (1 + q1^2)^2 * dq1"),
            Some(1),
        ),
    ];
    for (name, text, code) in cases {
        let spec = dir.join(name);
        std::fs::write(&spec, text).unwrap();
        let run = lipgen(&["verify", spec.to_str().unwrap()]);
        let out = format!(
            "{}{}",
            String::from_utf8_lossy(&run.stdout),
            String::from_utf8_lossy(&run.stderr)
        );
        assert_ne!(run.status.code(), Some(0), "{name}: {out}");
        if let Some(code) = code {
            assert_eq!(run.status.code(), Some(code), "{name}: {out}");
        } else {
            assert!(
                out.contains("H(q) must be differentiable in q"),
                "{name}: {out}"
            );
        }
    }
    let urdf = Path::new(env!("CARGO_MANIFEST_DIR")).join("verify/tests/specs/flat_link.urdf");
    std::fs::copy(urdf, dir.join("flat_link.urdf")).unwrap();
    let spec = dir.join("flat.lac");
    std::fs::write(
        &spec,
        "pub robot Flat { urdf \"flat_link.urdf\" joints [j1]; params standard within 50%;
         lambda [5]; kd [10]; gains a [5]; law lp; desired q1 = sin(t); }",
    )
    .unwrap();
    let run = lipgen(&["verify", spec.to_str().unwrap()]);
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert_eq!(run.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("error: bound `link arm: physical` is refuted"),
        "{stderr}"
    );
    let stdout = String::from_utf8_lossy(&run.stdout);
    assert!(
        stdout.contains("m = ") && stdout.contains("M = "),
        "{stdout}"
    );
}

/// `x / a` with a ∈ [1, 2] (issue 22): the law compares f with f(x, a₀) at a's reference point
/// a₀ = 1, so `lipgen check` prints u = −x − …, never x/0, and names the reference point.
#[test]
fn check_prints_the_law_about_the_reference_point() {
    let dir = temp_dir("lipgen-check-reference");
    let spec = dir.join("quotient.lac");
    std::fs::write(
        &spec,
        "pub controller C { signals x in [-1, 1]; error e: rate 1; params a in [1, 2];\n    lipschitz nl: x / a; law sign; }\n",
    )
    .unwrap();
    let run = lipgen(&["check", spec.to_str().unwrap()]);
    let out = String::from_utf8_lossy(&run.stdout);
    assert!(
        run.status.success(),
        "{out}{}",
        String::from_utf8_lossy(&run.stderr)
    );
    assert!(
        out.contains("    u = −x − sgn(e)·(|x|·θ̂[a])\n") && !out.contains("x/0"),
        "{out}"
    );
    assert!(
        out.contains("reference point (the law compares f(x, θ) with f(x, θ₀), the estimates track θ − θ₀): a₀ = 1\n"),
        "{out}"
    );
}

/// `bounds` and `simulate` on a chain say what to run instead, rather than a parse error that
/// names the chain as an expected item while pointing at it.
#[test]
fn bounds_and_simulate_send_a_chain_to_verify() {
    let spec = "generated/specs/backstep_57.lac";
    for (args, says) in [
        (
            &["bounds", spec][..],
            "a chain's bounds are among its claims",
        ),
        (&["simulate", spec][..], "a chain has neither"),
    ] {
        let out = lipgen(args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {err}");
        assert!(
            err.contains(says) && err.contains("lipgen verify"),
            "{args:?}: {err}"
        );
        assert!(!err.contains("expected `controller"), "{args:?}: {err}");
    }
}
