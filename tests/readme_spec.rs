//! The guide's example spec (docs/guide.md, "A spec, by example") is real: it compiles, derives its bounds, and its law is that of
//! `generated/specs/stribeck_53.lac`, whose bounds are the paper's hand-written ones.

#[test]
fn the_guide_example_derives_controller_53() {
    let guide = include_str!("../docs/guide.md");
    let start = guide
        .find("/// Motor shaft with Stribeck friction, paper §2.8, controller (53).")
        .expect("the guide shows the shaft spec");
    let end = start + guide[start..].find("```").expect("the block ends");
    let example =
        lac_generator::generate_str("guide", &guide[start..end]).unwrap_or_else(|d| panic!("{d}"));
    let paper = lac_generator::generate_str(
        "stribeck_53",
        include_str!("../generated/specs/stribeck_53.lac"),
    )
    .unwrap();
    assert_eq!(example.law, paper.law);
    assert!(
        !guide[start..end].contains("bounds g:") && !guide[start..end].contains("bounds {"),
        "the example leaves its bounds to derivation"
    );
}
