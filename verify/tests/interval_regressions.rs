//! The interval parts of issue 7's specs as regressions: a bound that holds only because an
//! enclosure overflowed to ∞ is never proved, the true powi bound that one-ulp powers refuted
//! is not refuted, and sine of a huge argument finishes. Each spec goes through the interval
//! prover directly (`branch::prove`, since z3 runs first in `prove::check`) and through the
//! whole pipeline (`prove_with`).

use std::time::{Duration, Instant};

use lac_verify::claim::{Problem, claims};
use lac_verify::prove::Budget;
use lac_verify::prove::falsify::{Point, recheck};
use lac_verify::{Outcome, prove::branch, prove_with};

const BOXES: usize = 20_000;

fn budget() -> Budget {
    Budget {
        samples: 5_000,
        z3_timeout_ms: 3_000,
        boxes: BOXES,
        seed: 7,
    }
}

/// The controller around one `lipschitz` term, with its signal and parameter declarations.
fn spec(signals: &str, params: &str, term: &str) -> String {
    format!(
        "pub controller R {{
            signals {signals};
            error e: rate 1;
            params {params};
            lipschitz nl: {term};
            law sign;
        }}"
    )
}

/// The claims of a spec, or `None` when it is rejected (an overflowing constant may be an
/// error at its token, which is sound too).
fn problem(spec: &str) -> Option<Problem> {
    lac_generator::compile_str("r.lac", spec)
        .ok()
        .map(|c| claims(&c))
}

/// Neither the interval prover nor the pipeline proves any claim of a false spec.
fn never_proved(spec: &str) {
    let Some(pb) = problem(spec) else { return };
    assert!(!pb.claims.is_empty());
    for c in &pb.claims {
        assert!(
            !branch::prove(&pb, c.lhs, c.rhs, BOXES),
            "intervals proved the false claim {} of\n{spec}",
            c.name
        );
    }
    let report = prove_with(spec, budget());
    for v in &report.verdicts {
        assert!(
            !matches!(v.outcome, Outcome::Proved { .. }),
            "{} is false but {v}",
            v.claim.name
        );
    }
}

#[test]
fn exp_overflow_is_not_a_proof() {
    // |∂f/∂a| = exp(v) ≤ 0.5·exp(v) is false (at v = 715 both sides overflow f64).
    never_proved(&spec(
        "v in [710, 720]",
        "a",
        "a * exp(v) bounds {a: 0.5 * exp(v)}",
    ));
}

#[test]
fn an_overflowed_constant_bound_is_not_a_proof() {
    // |∂f/∂a| = 1/(2√a) is unbounded near a = 0, so no constant bound holds, 1e400 included.
    never_proved(&spec(
        "v",
        "a >= 0",
        "sqrt(a) + v bounds {a: 1e200 * 1e200}",
    ));
}

const POWI: &str = "x in [1.370093569446757, 1.370093569446759]";

#[test]
fn the_true_powi_bound_is_not_refuted() {
    // f = a·(x^255 − x^242·x^13) ≡ 0, so the bound 0 holds; f64 powers differ by many ulps.
    let spec = spec(POWI, "a", "a * (x^255 - x^242 * x^13) bounds {a: 0}");
    let pb = problem(&spec).expect("the spec compiles");
    let report = prove_with(&spec, budget());
    for v in &report.verdicts {
        assert!(!matches!(v.outcome, Outcome::Refuted(_)), "{v}");
    }
    // No point of the domain is a certain violation, for any a, ā.
    let mut rng = lac_verify::rng::Rng::new(8);
    let p = pb.params.len();
    for c in &pb.claims {
        for _ in 0..2_000 {
            let x = rng.uniform(1.370093569446757, 1.370093569446759);
            let pt = Point {
                signals: vec![x],
                error: rng.uniform(-2.0, 2.0),
                params: (0..2 * p).map(|_| rng.uniform(-10.0, 10.0)).collect(),
            };
            assert!(
                recheck(&pb, c, pt).is_none(),
                "{} refuted at x = {x}",
                c.name
            );
        }
    }
}

#[test]
fn sine_of_a_huge_argument_finishes() {
    // |sin v| ≤ 0.9 is false on a domain 4 wide; the range reduction must not loop.
    let spec = spec(
        "v in [30000000000000000, 30000000000000004]",
        "a",
        "a * sin(v) bounds {a: 0.9}",
    );
    let start = Instant::now();
    let pb = problem(&spec).expect("the spec compiles");
    for c in &pb.claims {
        assert!(!branch::prove(&pb, c.lhs, c.rhs, BOXES));
    }
    assert!(start.elapsed() < Duration::from_secs(20));
    never_proved(&spec);
}

#[test]
fn a_huge_power_is_bounded_work_for_intervals() {
    // x^1000 on [−1, 1]: |∂f/∂a| = x^1000 ≤ 1 is true and intervals show it; every claim
    // (the θ = 0 one is beyond intervals over an unbounded a) is decided or given up quickly.
    let pb = problem(&spec("x in [-1, 1]", "a", "a * x^1000 bounds {a: 1}")).unwrap();
    for c in &pb.claims {
        let start = Instant::now();
        let shown = branch::prove(&pb, c.lhs, c.rhs, BOXES);
        assert!(shown || c.name != "nl.a", "{}", c.name);
        assert!(start.elapsed() < Duration::from_secs(10), "{}", c.name);
    }
    assert!(pb.claims.iter().any(|c| c.name == "nl.a"));
}

#[test]
fn a_zero_denominator_does_not_become_a_proof() {
    // f = x·sgn(a − 1e8) through a 0/0 (issue 7, item 3): no Lipschitz bound holds across
    // a = 1e8. The reciprocal of an interval touching 0 is [1/b, ∞), never a finite bound, so
    // intervals must not show either claim (the derivative form's side conditions are z3's
    // and the claim builder's concern).
    let c = "(a - 100000000)";
    let term = format!("x * {c}^3 / ({c}^2 * sqrt({c}^2)) bounds {{a: 0.0000001 * abs(x)}}");
    let pb = problem(&spec("x", "a >= 0", &term)).expect("the spec compiles");
    // f(x, 0) = −x is defined: its denominator (−1e8)²·1e8 ≠ 0 is true and may be shown.
    let bounds = pb.claims.iter().filter(|c| !c.name.contains("defined"));
    for c in bounds {
        assert!(!branch::prove(&pb, c.lhs, c.rhs, BOXES), "{}", c.name);
    }
}
