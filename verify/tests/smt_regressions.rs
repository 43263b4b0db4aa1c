//! Regressions of the z3 translation: the reversed mean-value axiom of exp "proved" a false
//! bound; powers were n copies of their base, and z3 could hang past its timeout.

use std::time::{Duration, Instant};

use lac_verify::claim::{Problem, claims};
use lac_verify::prove::smt::{Answer, GRACE, Limits, MAX_DEGREE, RLIMIT, refute, refute_within};
use lac_verify::{Budget, Outcome, prove_with};

fn problem(spec: &str) -> Problem {
    let compiled = lac_generator::compile_str("test.lac", spec).unwrap_or_else(|d| panic!("{d}"));
    claims(&compiled)
}

/// z3's answer for every claim of a spec, by claim name.
fn z3_answers(spec: &str, limits: Limits) -> Vec<(String, Answer)> {
    let pb = problem(spec);
    pb.claims
        .iter()
        .map(|c| (c.name.clone(), refute_within(&pb, c.lhs, c.rhs, limits)))
        .collect()
}

fn describe(a: &Answer) -> String {
    match a {
        Answer::Proved => "proved".into(),
        Answer::Candidate(p) => format!("candidate {p:?}"),
        Answer::Unknown(why) => format!("unknown: {why}"),
        Answer::TimedOut(why) => format!("timed out: {why}"),
    }
}

/// Issue 7, item 1: |∂f/∂a| = exp(0.1(v/300)⁴ − 0.1(v/300)² + 0.001v) exceeds exp(0.001v)
/// wherever (v/300)² > 1, e.g. at v = 400 (1.71304 > 1.49182).
const TWO_EXP_FALSE: &str = "pub controller C { signals v; error e: rate 1; params a;
    lipschitz nl: a * exp(0.1 * (v / 300)^4 - 0.1 * (v / 300)^2 + 0.001 * v)
        bounds {a: exp(0.001 * v)};
    law sign; }";

/// The same shape, true: the exponent 0.001v − 0.1(v/300)² is at most 0.001v, so by
/// monotonicity |∂f/∂a| = exp(0.001v − 0.1(v/300)²) ≤ exp(0.001v), and
/// |f(a) − f(0)| = |a|·exp(…) ≤ exp(0.001v)·|a|.
const TWO_EXP_TRUE: &str = "pub controller C { signals v; error e: rate 1; params a;
    lipschitz nl: a * exp(0.001 * v - 0.1 * (v / 300)^2) bounds {a: exp(0.001 * v)};
    law sign; }";

#[test]
fn the_false_two_exp_bound_is_not_proved_by_z3() {
    for (name, a) in z3_answers(TWO_EXP_FALSE, Limits::with_timeout(10_000)) {
        assert!(
            !matches!(a, Answer::Proved),
            "{name}: z3 proved a false bound"
        );
    }
}

#[test]
fn the_false_two_exp_bound_is_not_proved() {
    let report = prove_with(TWO_EXP_FALSE, Budget::default());
    for v in &report.verdicts {
        assert!(
            !matches!(v.outcome, Outcome::Proved { .. }),
            "a false bound is proved:\n{report}"
        );
    }
}

#[test]
fn the_true_two_exp_bound_is_proved_by_z3() {
    let answers = z3_answers(TWO_EXP_TRUE, Limits::with_timeout(10_000));
    assert!(!answers.is_empty());
    for (name, a) in answers {
        assert!(matches!(a, Answer::Proved), "{name}: {}", describe(&a));
    }
}

/// Issue 7, item 7: |x¹⁰⁰⁰| ≤ 1 on [−1, 1] is true; z3 4.8 ran past its timeout on it and hung.
const X_1000: &str = "pub controller C { signals x in [-1, 1]; error e: rate 1; params a;
    lipschitz nl: a * x^1000 bounds {a: 1};
    law sign; }";

#[test]
fn a_power_beyond_the_degree_limit_is_refused_at_once() {
    let start = Instant::now();
    for (name, a) in z3_answers(X_1000, Limits::with_timeout(10_000)) {
        let Answer::Unknown(why) = &a else {
            panic!("{name}: {}", describe(&a))
        };
        assert!(
            why.starts_with("exponent too large for z3"),
            "{name}: {why}"
        );
    }
    assert!(start.elapsed() < Duration::from_secs(2));
}

#[test]
fn z3_past_its_deadline_is_abandoned_with_unknown() {
    // With the degree limit lifted, z3 gets x¹⁰⁰⁰ itself, and does not stop when
    // interrupted: the answer must come by the deadline and the grace anyway.
    let limits = Limits {
        timeout_ms: 1_000,
        rlimit: RLIMIT,
        max_degree: 1_000,
    };
    let pb = problem(X_1000);
    for c in &pb.claims {
        let start = Instant::now();
        let a = refute_within(&pb, c.lhs, c.rhs, limits);
        let took = start.elapsed();
        assert!(
            took < Duration::from_millis(1_000) + GRACE + Duration::from_secs(1),
            "{}: {} after {took:?}",
            c.name,
            describe(&a)
        );
        // True bound: proved or unknown, never a candidate.
        assert!(
            !matches!(a, Answer::Candidate(_)),
            "{}: {}",
            c.name,
            describe(&a)
        );
    }
}

#[test]
fn the_whole_check_of_x_1000_finishes_soundly() {
    let budget = Budget {
        samples: 2_000,
        z3_timeout_ms: 1_000,
        boxes: 500,
        ..Budget::default()
    };
    let start = Instant::now();
    let report = prove_with(X_1000, budget);
    assert!(!report.any_refuted(), "a true bound is refuted:\n{report}");
    assert!(start.elapsed() < Duration::from_secs(30), "{report}");
}

/// Trust, round three: `a * x^255` ran into z3's 10 s timeout; it is refused at once now.
#[test]
fn a_power_above_128_is_refused_not_timed_out() {
    let spec = "pub controller C { signals x in [-1, 1]; error e: rate 1; params a;
        lipschitz nl: a * x^255 bounds {a: 1};
        law sign; }";
    for (name, a) in z3_answers(spec, Limits::with_timeout(10_000)) {
        let Answer::Unknown(why) = &a else {
            panic!("{name}: {}", describe(&a))
        };
        assert!(
            why.starts_with("exponent too large for z3"),
            "{name}: {why}"
        );
    }
}

#[test]
fn exponents_of_billions_give_unknown_not_an_abort() {
    let spec = "pub controller C { signals x in [-1, 1]; error e: rate 1; params a;
        lipschitz nl: a * (x^65536)^65536 bounds {a: 1};
        law sign; }";
    for (name, a) in z3_answers(spec, Limits::with_timeout(10_000)) {
        let Answer::Unknown(why) = &a else {
            panic!("{name}: {}", describe(&a))
        };
        assert!(
            why.starts_with("exponent too large for z3"),
            "{name}: {why}"
        );
    }
}

#[test]
fn powers_within_the_limit_are_still_proved() {
    // Square-and-multiply terms for odd, nested and negative exponents; |f| ≤ 1 on [−1, 1].
    const { assert!(MAX_DEGREE >= 16) };
    for f in ["x^7", "(x^2)^8", "(1 + x^2)^-3"] {
        let spec = format!(
            "pub controller C {{ signals x in [-1, 1]; error e: rate 1; params a;
                lipschitz nl: a * {f} bounds {{a: 1}}; law sign; }}"
        );
        for (name, a) in z3_answers(&spec, Limits::with_timeout(10_000)) {
            assert!(matches!(a, Answer::Proved), "{f}: {name}: {}", describe(&a));
        }
    }
}

#[test]
fn a_timeout_of_zero_is_not_no_timeout() {
    let pb = problem(TWO_EXP_TRUE);
    let c = &pb.claims[0];
    let Answer::TimedOut(why) = refute(&pb, c.lhs, c.rhs, 0) else {
        panic!("a timeout of 0 ms must give a time-out")
    };
    assert!(why.contains("0 ms"), "{why}");
}
