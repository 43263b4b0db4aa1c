//! The θ = θ₀ claim of a term with ln: |ln(eˣ + a) − ln(eˣ)| ≤ L·|a| needs ln's mean-value
//! bounds (a pairwise schema, tested in `axioms.rs`), as exp's claims need exp's; proved with
//! them, and a bound half as large is refuted.

use lac_verify::prove::{Outcome, prove};

fn spec(bounds: &str) -> String {
    format!(
        "pub controller Ln {{ signals x; error e: rate 1; params a in [0, 1];
            lipschitz nl: ln(exp(x) + a) {bounds}; law sign; }}"
    )
}

#[test]
fn the_reference_claim_of_a_log_term_is_proved() {
    let r = prove(&spec("bounds auto"));
    assert!(r.all_proved(), "{r}");
    let r = prove(&spec("bounds {a: 1 / exp(x)}"));
    assert!(r.all_proved(), "{r}");
}

#[test]
fn half_the_bound_is_refuted() {
    let r = prove(&spec("bounds {a: 0.5 / exp(x)}"));
    let v = r.verdict("nl.a").expect("the claim nl.a");
    assert!(matches!(v.outcome, Outcome::Refuted(_)), "{v}");
}
