//! The derivative form stands for the two-point bound only where f is continuous in θ: its side
//! conditions are proved first, else the two-point form is decided. f(x, 0), which the law
//! evaluates, must be defined.

use lac_verify::claim::Form;
use lac_verify::prove::{Outcome, Report, Verdict, prove};

fn spec(params: &str, f: &str, bounds: &str) -> String {
    format!(
        "pub controller C {{ signals x; error e: rate 1; params {params};
            lipschitz nl: {f} bounds {{{bounds}}};
            law sign; }}"
    )
}

fn verdict<'r>(report: &'r Report, claim: &str) -> &'r Verdict {
    let found = report.verdict(claim);
    found.unwrap_or_else(|| panic!("no claim {claim} in\n{report}"))
}

/// f = x·sgn(a − 10⁸) written through a 0/0: its derivative is 0 wherever it exists, but f
/// jumps by 2|x| at a = 10⁸, so L = 10⁻⁷·|x| is false and must not be proved.
#[test]
fn a_jump_through_zero_over_zero_is_not_proved() {
    let r = prove(&spec(
        "a >= 0",
        "x * (a - 100000000)^3 / ((a - 100000000)^2 * sqrt((a - 100000000)^2))",
        "a: 0.0000001 * abs(x)",
    ));
    let v = verdict(&r, "nl.a");
    assert!(!matches!(v.outcome, Outcome::Proved { .. }), "{r}");
    assert_eq!(v.claim.form, Form::TwoPoint, "{r}");
}

/// A θ-dependent denominator that cannot vanish on Θ keeps the derivative form:
/// |∂/∂a (x / (1 + a))| = |x| / (1 + a)² ≤ |x| for a ≥ 0.
#[test]
fn a_denominator_free_of_zeros_keeps_the_derivative_form() {
    let r = prove(&spec("a >= 0", "x / (1 + a)", "a: abs(x)"));
    let v = verdict(&r, "nl.a");
    assert!(matches!(v.outcome, Outcome::Proved { .. }), "{r}");
    assert_eq!(v.claim.form, Form::Derivative, "{r}");
}

/// With a of unknown sign, 1 + a vanishes at a = −1 (f has a pole): the derivative form may
/// not stand, and the bound, false near the pole, is not proved.
#[test]
fn a_denominator_with_a_zero_in_theta_loses_the_derivative_form() {
    let r = prove(&spec("a", "x / (1 + a)", "a: abs(x)"));
    let v = verdict(&r, "nl.a");
    assert!(!matches!(v.outcome, Outcome::Proved { .. }), "{r}");
    assert_eq!(v.claim.form, Form::TwoPoint, "{r}");
}

/// f(x, 0) = ln(x²) is undefined at x = 0, where the law would evaluate −f(x, 0).
#[test]
fn f_at_theta_zero_must_be_defined() {
    let r = prove(&spec("a", "a * x + ln(x^2)", "a: abs(x)"));
    match &verdict(&r, "nl: f(x,0) defined [0]").outcome {
        Outcome::Refuted(c) => assert_eq!(c.point.signals[0], 0.0, "{r}"),
        other => panic!("expected a refutation at x = 0, got {other:?}\n{r}"),
    }
    let ok = prove(&spec("a", "a * x + ln(1 + x^2)", "a: abs(x)"));
    assert!(
        matches!(
            verdict(&ok, "nl: f(x,0) defined [0]").outcome,
            Outcome::Proved { .. }
        ),
        "{ok}"
    );
}
