//! Parameter ranges Θ_j (`params b in [lo, hi]`, `b > 0`, `lo <= b < hi`) through every
//! decider: z3, intervals and the falsifier prove and refute over Θ⁰_j, the hull of the declared
//! range and its reference point θ₀_j (the law compares f(x, θ) with f(x, θ₀); θ₀_j = 0 where
//! the range holds 0), never beyond it and never less.

use lac_verify::claim::Problem;
use lac_verify::prove::branch;
use lac_verify::prove::falsify;
use lac_verify::prove::smt::{self, Answer};
use lac_verify::prove::{Outcome, Report, Verdict, problem, prove};

/// f = b²·x on x ∈ [1, 2]: |∂f/∂b| = 2|b|x, at most 20 for |b| ≤ 5.
fn square(range: &str) -> String {
    spec(range, "b^2 * x", "21")
}

fn spec(range: &str, f: &str, bound: &str) -> String {
    format!(
        "pub controller C {{ signals x in [1, 2]; error e: rate 1; params {range};
            lipschitz nl: {f} bounds {{b: {bound}}};
            law sign; }}"
    )
}

fn verdict<'r>(report: &'r Report, claim: &str) -> &'r Verdict {
    let found = report.verdict(claim);
    found.unwrap_or_else(|| panic!("no claim {claim} in\n{report}"))
}

/// b of a refuted claim's counterexample, θ and θ̄.
fn refuted_at(report: &Report, claim: &str) -> Vec<f64> {
    match &verdict(report, claim).outcome {
        Outcome::Refuted(cx) => cx
            .theta
            .iter()
            .chain(&cx.theta_bar)
            .filter(|(n, _)| n == "b")
            .map(|&(_, v)| v)
            .collect(),
        other => panic!("{claim} is not refuted: {other:?}\n{report}"),
    }
}

fn claims(src: &str) -> Problem {
    problem("SPEC", src).unwrap_or_else(|d| panic!("{d}")).1
}

fn claim_index(pb: &Problem, name: &str) -> usize {
    pb.claims
        .iter()
        .position(|c| c.name == name)
        .unwrap_or_else(|| panic!("no claim {name}"))
}

#[test]
fn a_bound_true_on_the_range_is_proved_by_each_decider() {
    for range in ["b in [0, 5]", "-5 <= b <= 5", "0 < b < 5", "-2 < b <= 5"] {
        let src = square(range);
        let r = prove(&src);
        assert!(verdict(&r, "nl.b").outcome.is_proved(), "{range}:\n{r}");
        let pb = claims(&src);
        let c = &pb.claims[claim_index(&pb, "nl.b")];
        assert!(branch::prove_claim(&pb, c, 20_000), "intervals, {range}");
        assert!(
            matches!(smt::refute_claim(&pb, c, 5_000), Answer::Proved),
            "z3, {range}"
        );
        assert!(
            falsify::search(&pb, c, 20_000, 1).is_none(),
            "falsifier, {range}"
        );
    }
}

/// The same bound over a wider range, or over a free parameter, is false: refuted at a b in
/// Θ⁰ (|b| > 5.25 there), by the falsifier and by z3 alike, and never proved by intervals.
#[test]
fn a_bound_false_on_the_range_is_refuted_inside_it() {
    for (range, lo, hi) in [
        ("b in [0, 6]", 0.0, 6.0),
        ("b in [-6, 1]", -6.0, 1.0),
        ("b >= 0", 0.0, f64::INFINITY),
        ("b < 5", f64::NEG_INFINITY, 5.0),
        ("b", f64::NEG_INFINITY, f64::INFINITY),
    ] {
        let src = square(range);
        let r = prove(&src);
        let at = refuted_at(&r, "nl.b");
        assert!(
            at.iter().all(|&b| lo <= b && b <= hi) && at.iter().any(|b| b.abs() > 5.25),
            "{range}: refuted at b = {at:?}\n{r}"
        );
        let pb = claims(&src);
        let c = &pb.claims[claim_index(&pb, "nl.b")];
        assert!(!branch::prove_claim(&pb, c, 20_000), "intervals, {range}");
        let (pt, l, rhs) = falsify::search(&pb, c, 20_000, 1)
            .unwrap_or_else(|| panic!("the falsifier misses {range}"));
        assert!(l > rhs && falsify::in_domain(&pb, &pt), "{range}: {pt:?}");
        assert!(
            pt.params.iter().all(|&b| lo <= b && b <= hi),
            "{range}: {pt:?}"
        );
        match smt::refute_claim(&pb, c, 5_000) {
            Answer::Candidate(pt) => assert!(
                pt.params.iter().all(|&b| lo <= b && b <= hi),
                "z3, {range}: {pt:?}"
            ),
            other => panic!("z3 does not refute {range}: {other:?}"),
        }
    }
}

/// Θ_j = [4, 5] does not contain 0, so its reference point is θ₀ = 4 and the claims cover
/// [4, 5] itself, not [0, 5]: f = x·(b − 4)² has |∂f/∂b| = 2x|b − 4| ≤ 4 on [4, 5] (16 at
/// b = 0, x = 2, outside). A bound of 5 is proved; 3.9 is refuted at a b in [4, 5].
#[test]
fn claims_cover_the_range_from_its_reference_point() {
    let src = spec("b in [4, 5]", "x * (b - 4)^2", "5");
    let r = prove(&src);
    assert!(verdict(&r, "nl.b").outcome.is_proved(), "{r}");
    let tight = prove(&spec("b in [4, 5]", "x * (b - 4)^2", "3.9"));
    let at = refuted_at(&tight, "nl.b");
    assert!(
        at.iter().all(|&b| (4.0..=5.0).contains(&b)) && at.iter().any(|&b| b > 4.9),
        "refuted at b = {at:?}\n{tight}"
    );
}

/// exp(θ·x) has no uniform bound over θ ≥ 0 but one over θ ∈ [0, 5] on x ∈ [1, 2]:
/// x·exp(θx) ≤ 2·e¹⁰ < 44 053.
#[test]
fn exp_theta_x_is_bounded_over_a_range_only() {
    let bounded = prove(&spec("b in [0, 5]", "exp(b * x)", "44053"));
    assert!(verdict(&bounded, "nl.b").outcome.is_proved(), "{bounded}");
    let tight = prove(&spec("b in [0, 5]", "exp(b * x)", "44052"));
    let at = refuted_at(&tight, "nl.b");
    assert!(
        at.iter().all(|&b| (0.0..=5.0).contains(&b)),
        "{at:?}\n{tight}"
    );
    let half_line = prove(&spec("b >= 0", "exp(b * x)", "44053"));
    let at = refuted_at(&half_line, "nl.b");
    assert!(at.iter().any(|&b| b > 5.0), "{at:?}\n{half_line}");
}
