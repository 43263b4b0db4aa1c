//! The sampled-data check of a chain (`lac_verify::simulate::chain`) on (57),
//! `generated/specs/backstep_57.lac`: it passes at 0.1 ms and fails at 1 ms, as
//! docs/backstepping.md's stiffness note says, with the failing scenario's reason.

use lac_verify::simulate::chain::{Options, check};

fn generalized_57() -> lac_generator::backstep::CompiledChain {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../generated/specs/backstep_57.lac"
    );
    let source = std::fs::read_to_string(path).expect("the example's spec");
    lac_generator::backstep::compile_str("backstep_57.lac", &source)
        .unwrap_or_else(|d| panic!("{d}"))
}

/// A shorter campaign than `lipgen verify --dt` runs (two scenarios of 5 s), so the test is
/// quick; the failure at 1 ms comes at t ≈ 1.1 s of the second scenario.
fn campaign() -> Options {
    Options {
        t_end: 5.0,
        scenarios: 2,
        ..Options::default()
    }
}

#[test]
fn the_57_loop_passes_at_a_tenth_of_a_millisecond() {
    let v = check(&generalized_57(), 1e-4, &campaign());
    assert!(v.passed(), "{:?}", v.outcomes);
    assert_eq!(v.outcomes.len(), 2);
}

#[test]
fn the_57_loop_fails_at_a_millisecond_with_the_bound_it_broke() {
    let v = check(&generalized_57(), 1e-3, &campaign());
    assert!(!v.passed(), "{:?}", v.outcomes);
    let why = v.outcomes.last().unwrap().failure.as_deref().unwrap();
    assert!(
        why.contains("exceeds V(0)·e^−λt + c/λ") || why.contains("left the reals"),
        "{why}"
    );
}
