//! The README's example spec is real: it compiles, derives its bounds, and its law is that of
//! `generated/specs/stribeck_53.lac`, whose bounds are the paper's hand-written ones.

#[test]
fn the_readme_example_derives_controller_53() {
    let readme = include_str!("../README.md");
    let start = readme
        .find("/// Motor shaft with Stribeck friction, paper §2.8, controller (53).")
        .expect("the README shows the shaft spec");
    let end = start + readme[start..].find("```").expect("the block ends");
    let example = lac_generator::generate_str("README", &readme[start..end])
        .unwrap_or_else(|d| panic!("{d}"));
    let paper = lac_generator::generate_str(
        "stribeck_53",
        include_str!("../generated/specs/stribeck_53.lac"),
    )
    .unwrap();
    assert_eq!(example.law, paper.law);
    assert!(
        !readme[start..end].contains("bounds g:") && !readme[start..end].contains("bounds {"),
        "the example leaves its bounds to derivation"
    );
}
