//! The verifying `build.rs` path fails at the refuted bound's place and writes nothing.

use std::path::PathBuf;

#[test]
fn a_refuted_bound_fails_the_build_at_its_location() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    let out = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("verified-build");
    let _ = std::fs::remove_dir_all(&out);
    std::fs::create_dir_all(&out).unwrap();
    let bad = root.join("tests/specs/half_bound.lac");
    let err = lac_verify::build::Builder::new()
        .spec(&bad)
        .out_dir(&out)
        .cargo_directives(false)
        .compile()
        .unwrap_err();
    let text = err.to_string();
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

    let good = root.join("generated/specs/stribeck_53.lac");
    let written = lac_verify::build::Builder::new()
        .spec(&good)
        .out_dir(&out)
        .cargo_directives(false)
        .compile()
        .unwrap();
    assert_eq!(written, vec![out.join("stribeck_53.rs")]);
}
