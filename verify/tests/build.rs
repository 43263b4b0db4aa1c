//! The verifying `build.rs` path fails at a refuted bound's place, or at an unknown one unless
//! allowed (then a warning with its place), and writes nothing when it fails.

use std::path::{Path, PathBuf};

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
        text.contains(&format!(
            "{file}:7:44: error: bound `stribeck.h[0].w` is refuted"
        )),
        "{text}"
    );
    assert!(
        text.contains(&format!(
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
            text.contains(&format!(
                "{file}:{at}: error: bound `{name}` is neither proved nor refuted"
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
        text.contains(&format!(
            "{file}:11:81: error: bound `joint1.h[0].w1` is refuted: |∂h[0]/∂w1| ≤ L fails at dq1 = "
        )),
        "{text}"
    );
    assert!(!text.contains("joint2"), "{text}");
    assert!(!out.join("arm2_half.rs").exists());
}
