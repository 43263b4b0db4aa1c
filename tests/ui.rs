//! Spec mistakes in the proc macro: each `tests/ui/<mistake>.rs` must fail to compile with the
//! message in its `.stderr`, pointing at the offending token (reviewed by eye; regenerate with
//! `TRYBUILD=overwrite cargo test --test ui` after changing a message).

#[test]
fn spec_mistakes() {
    trybuild::TestCases::new().compile_fail("tests/ui/*.rs");
}
