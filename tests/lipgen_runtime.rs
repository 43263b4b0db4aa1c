//! `lipgen generate --runtime PATH`: the code reaches its runtime through PATH — every
//! `::lac_runtime` path rewritten, nothing else changed but line breaks — and a PATH that is not a Rust path is
//! a command-line mistake (exit 64).

use std::process::Command;

/// `lipgen generate` of (53) with `args`: exit code, standard output, standard error.
fn generate(args: &[&str]) -> (Option<i32>, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_lipgen"))
        .args(["generate", "generated/specs/stribeck_53.lac"])
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("lipgen runs");
    let text = |b: &[u8]| String::from_utf8_lossy(b).into_owned();
    (out.status.code(), text(&out.stdout), text(&out.stderr))
}

#[test]
fn the_runtime_path_replaces_lac_runtime_and_nothing_else() {
    let (code, facade, stderr) = generate(&["--runtime", "::lipschitz_ac::runtime"]);
    assert_eq!(code, Some(0), "{stderr}");
    let (_, default, _) = generate(&[]);
    assert!(default.contains("::lac_runtime::sat("), "{default}");
    assert!(!facade.contains("::lac_runtime::"), "{facade}");
    // The longer path may move a line break: compare without white space.
    let squeeze = |s: &str| s.split_whitespace().collect::<String>();
    assert_eq!(
        squeeze(&facade),
        squeeze(&default.replace("::lac_runtime::", "::lipschitz_ac::runtime::")),
        "the two outputs differ elsewhere than the runtime path and line breaks"
    );
}

#[test]
fn a_runtime_that_is_not_a_path_is_refused() {
    let (code, _, stderr) = generate(&["--runtime", "lipschitz ac"]);
    assert_eq!(code, Some(64));
    assert!(
        stderr.contains("the runtime path `lipschitz ac` is not a Rust path"),
        "{stderr}"
    );
}
