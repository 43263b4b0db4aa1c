//! Claims are about the spec's real numbers: constants are the exact rationals of their
//! decimal text, folded exactly, and π is known by an enclosure, never by its f64 value alone.

use lac_verify::prove::{Outcome, Report, prove};

fn spec(f: &str, bounds: &str) -> String {
    format!(
        "pub controller C {{ signals x; error e: rate 1; params a;
            lipschitz nl: {f} bounds {{{bounds}}};
            law sign; }}"
    )
}

fn outcome(report: &Report, claim: &str) -> Outcome {
    report
        .verdicts
        .iter()
        .find(|v| v.claim.name == claim)
        .unwrap_or_else(|| panic!("no claim {claim} in\n{report}"))
        .outcome
        .clone()
}

/// ((1 + 10⁻¹⁶) − 1)·10¹⁶ is exactly 1 (it is 0 in f64), so f = 2·a·x and L = |x| is false.
#[test]
fn exact_folding_refutes_what_f64_folding_would_prove() {
    let r = prove(&spec("a * x * (1 + ((1 + 1e-16) - 1) * 1e16)", "a: abs(x)"));
    match outcome(&r, "nl.a") {
        Outcome::Refuted(c) => assert!(c.lhs > 1.9 * c.rhs, "{c:?}"),
        other => panic!("expected a refutation, got {other:?}\n{r}"),
    }
}

/// The same constant in the bound: L = 1·|x| is true, though its f64 folding is 0.
#[test]
fn exact_folding_proves_what_f64_folding_would_refute() {
    let r = prove(&spec("a * x", "a: ((1 + 1e-16) - 1) * 1e16 * abs(x)"));
    assert!(matches!(outcome(&r, "nl.a"), Outcome::Proved { .. }), "{r}");
}

/// π lies strictly between 3.14159265358979 and 3.1415926535898: a bound just above it is
/// proved, one just below is never proved.
#[test]
fn pi_is_known_by_an_enclosure() {
    let above = prove(&spec("a * pi", "a: 3.1415926535898"));
    assert!(
        matches!(outcome(&above, "nl.a"), Outcome::Proved { .. }),
        "{above}"
    );
    let below = prove(&spec("a * pi", "a: 3.14159265358979"));
    assert!(
        !matches!(outcome(&below, "nl.a"), Outcome::Proved { .. }),
        "{below}"
    );
}

fn compile_error(f: &str, bounds: &str) -> String {
    match lac_generator::compile_str("t.lac", &spec(f, bounds)) {
        Ok(_) => panic!("`{f}` with `{bounds}` should not compile"),
        Err(d) => d.to_string(),
    }
}

/// Literals and constant expressions outside f64 are errors at their token.
#[test]
fn non_finite_constants_are_errors_at_their_token() {
    let e = compile_error("a * x", "a: 1e400 * abs(x)");
    assert!(e.contains("`1e400` is too large"), "{e}");
    assert!(e.contains("t.lac:2:44"), "{e}");
    let e = compile_error("a * x", "a: 1e200 * 1e200 * abs(x)");
    assert!(e.contains("constant expression is inf"), "{e}");
    let e = compile_error("a * x", "a: 0 * 1e309 * abs(x)");
    assert!(e.contains("`1e309` is too large"), "{e}");
    let e = compile_error("a * x * exp(800)", "a: abs(x)");
    assert!(e.contains("constant expression is inf"), "{e}");
    let e = compile_error("a * x", "a: 1e-400 * abs(x)");
    assert!(e.contains("`1e-400` is too small"), "{e}");
    let e = compile_error("a * x", "a: 1f32 * abs(x)");
    assert!(e.contains("no suffix"), "{e}");
}

/// A domain end is the real number written, not its f64: on x ∈ [0, 0.3] the bound |x| ≤ f64(0.3)
/// (0.2999999999999999889…, just below 0.3) fails at x = 0.3 and must not be proved; one just
/// above 0.3 holds.
#[test]
fn domain_ends_are_enclosed_not_rounded() {
    let spec = |l: &str| {
        format!(
            "pub controller C {{ signals x in [0, 0.3]; error e: rate 1; params a;
                lipschitz nl: a * x bounds {{a: {l}}};
                law sign; }}"
        )
    };
    let below = prove(&spec(
        "0.299999999999999988897769753748434595763683319091796875",
    ));
    assert!(
        !matches!(outcome(&below, "nl.a"), Outcome::Proved { .. }),
        "{below}"
    );
    let above = prove(&spec("0.30000000000000001"));
    assert!(
        matches!(outcome(&above, "nl.a"), Outcome::Proved { .. }),
        "{above}"
    );
}
