//! A derivative bound missed by a hair at a range's end is refuted by the mean value theorem
//! (trust, round three: the falsifier tries the ends first).

use lac_verify::prove::falsify::sides;
use lac_verify::prove::{Outcome, prove};

fn spec(range: &str, bound: &str) -> String {
    format!(
        "pub controller Ends {{ signals x; error e: rate 1; params a in {range};
            lipschitz nl: x * a^2 bounds {{a: {bound} * abs(x)}}; law sign; }}"
    )
}

/// |∂(x·a²)/∂a| = 2|a||x| reaches 4|x| at a = −2 only: 3.9999999999·|x| is refuted there, with
/// the derivative form as what was checked, and the exact 4·|x| is proved.
#[test]
fn a_bound_short_by_a_hair_at_the_end_is_refuted() {
    let r = prove(&spec("[-2, -1]", "3.9999999999"));
    let v = r.verdict("nl.a").unwrap();
    let Outcome::Refuted(c) = &v.outcome else {
        panic!("{v}")
    };
    assert_eq!(c.checked, "|∂f/∂a| ≤ L", "{v}");
    let a = c.point.params[0];
    assert!((a + 2.0).abs() < 1e-3, "a = {a}: {v}");
    assert!(c.lhs > c.rhs, "{v}");
    let x = c.point.signals[0];
    assert_eq!(c.lhs, 2.0 * a.abs() * x.abs(), "{v}");
    assert!(
        c.note.as_deref().unwrap().contains("mean value theorem"),
        "{v}"
    );
    // θ̄ lies in the range and on the side the certificate covers.
    let bar = c.point.params[1];
    assert!((-2.0..=0.0).contains(&bar) && bar != a, "ā = {bar}");
    let exact = prove(&spec("[-2, -1]", "4"));
    assert!(
        exact.verdict("nl.a").unwrap().outcome.is_proved(),
        "{exact}"
    );
}

/// The certificate is no shortcut past the two-point search: a bound wrong by a lot is still
/// refuted by an f64 two-point counterexample that shows the violation in its own numbers.
#[test]
fn a_bound_wrong_by_a_lot_keeps_its_two_point_counterexample() {
    let spec = spec("[-2, -1]", "1");
    let r = prove(&spec);
    let v = r.verdict("nl.a").unwrap();
    let Outcome::Refuted(c) = &v.outcome else {
        panic!("{v}")
    };
    assert_eq!(c.checked, "|Δf| ≤ L·|Δa|");
    let (_, pb) = lac_verify::prove::problem("e.lac", &spec).unwrap();
    let (l, rhs) = sides(&pb, v.claim.falsify, &c.point);
    assert!(l > rhs, "{l} {rhs}");
}

/// The campaign's audit re-runs the certificate: it accepts the refutation as found and rejects
/// it when θ̄ is moved to where the segment no longer lies above the bound.
#[test]
fn the_audit_re_runs_the_certificate() {
    let spec = spec("[-2, -1]", "3.9999999999");
    let r = prove(&spec);
    let v = r.verdict("nl.a").unwrap();
    let Outcome::Refuted(c) = &v.outcome else {
        panic!("{v}")
    };
    let (_, pb) = lac_verify::prove::problem("e.lac", &spec).unwrap();
    assert_eq!(lac_verify::campaign::audit(&pb, &v.claim, c), Ok(true));
    let mut far = (**c).clone();
    far.point.params[1] = -1.0;
    assert!(lac_verify::campaign::audit(&pb, &v.claim, &far).is_err());
}
