//! Strict claims, lhs < rhs: every decider honours them (z3 refutes lhs ≥ rhs, intervals
//! need lhs.hi < rhs.lo, a counterexample needs lhs ≥ rhs for the exact reals), so that
//! "refuted" is as true as "proved"; and H ≻ 0 as 0 < Δ_k(q), refuted only where H really is
//! not positive definite.

use lac_generator::ir::{Id, Var};
use lac_verify::claim::{Claim, Location, Problem, claims, plain, plain_strict, robot_claims};
use lac_verify::interval::Interval;
use lac_verify::prove::branch::{self, discharged_strict};
use lac_verify::prove::falsify::{Point, recheck, sides, violates_strict};
use lac_verify::prove::smt::{Answer, refute_claim};
use lac_verify::prove::{Verdict, check};
use lac_verify::rng::Rng;
use lac_verify::{Budget, Outcome};

/// A controller with one signal x over ℝ, whose claims the tests replace.
const SCALAR: &str = "pub controller Scalar {
    signals x; error e: rate 1; params a;
    lipschitz nl: a * x bounds {a: abs(x)};
    law sign;
}";

/// The problem of [`SCALAR`] without its claims, and the node of x.
fn scalar() -> (Problem, Id) {
    let c = lac_generator::compile_str("spec.lac", SCALAR).unwrap_or_else(|d| panic!("{d}"));
    let mut pb = claims(&c);
    pb.claims.clear();
    let x = pb.graph.var(Var::Signal(0));
    (pb, x)
}

/// `lhs < rhs` (or `lhs ≤ rhs` when not `strict`) as a claim of `pb`.
fn claim(lhs: Id, rhs: Id, strict: bool) -> Claim {
    let (name, what) = ("t".to_string(), "test".to_string());
    if strict {
        plain_strict(name, what, Location::default(), lhs, rhs)
    } else {
        plain(name, what, Location::default(), lhs, rhs)
    }
}

/// 0 < x² (strict) or 0 ≤ x², in `pb`.
fn zero_below_square(pb: &mut Problem, x: Id, strict: bool) -> Claim {
    let zero = pb.graph.constant(0.0);
    let sq = pb.graph.powi(x, 2);
    claim(zero, sq, strict)
}

fn at_x(x: f64) -> Point {
    Point {
        signals: vec![x],
        error: 0.0,
        params: vec![0.0, 0.0],
    }
}

#[test]
fn a_strict_violation_is_lhs_at_or_above_rhs_never_below() {
    assert!(violates_strict(0.0, 0.0), "a touch violates lhs < rhs");
    assert!(violates_strict(2.0, 1.0));
    assert!(
        !violates_strict(0.0, 1e-300),
        "lhs below rhs is no violation"
    );
    assert!(!violates_strict(-1e-300, 0.0));
    assert!(!violates_strict(f64::NAN, 0.0));
    assert!(!violates_strict(f64::INFINITY, f64::INFINITY));
    // Enclosures: only lhs.hi < rhs.lo, finite, discharges a box of a strict claim.
    let (zero, unit) = (Interval::point(0.0), Interval::new(0.0, 1.0));
    assert!(!discharged_strict(zero, unit), "0 < [0, 1] is not shown");
    assert!(branch::discharged(zero, unit), "0 ≤ [0, 1] is");
    assert!(discharged_strict(zero, Interval::new(1e-300, 1.0)));
    let ovf = Interval::new(f64::MAX, f64::INFINITY);
    assert!(!discharged_strict(ovf, ovf), "∞ < ∞ is no proof");
    assert!(!discharged_strict(Interval::point(1.0), Interval::entire()));
}

#[test]
fn zero_below_x_squared_is_refuted_at_x_0_and_its_non_strict_twin_is_proved() {
    let (mut pb, x) = scalar();
    let strict = zero_below_square(&mut pb, x, true);
    let v = check(&pb, &strict, Budget::default());
    let Outcome::Refuted(cx) = &v.outcome else {
        panic!("0 < x² should be refuted: {v}");
    };
    assert_eq!(cx.x, vec![("x".to_string(), 0.0)], "{v}");
    assert_eq!((cx.lhs, cx.rhs), (0.0, 0.0), "{v}");
    assert!(v.to_string().contains("lhs 0 ≥ rhs 0"), "{v}");
    let twin = zero_below_square(&mut pb, x, false);
    let v = check(&pb, &twin, Budget::default());
    assert!(v.outcome.is_proved(), "0 ≤ x² should be proved: {v}");
}

#[test]
fn z3_refutes_lhs_at_or_above_rhs_for_a_strict_claim() {
    let (mut pb, x) = scalar();
    let strict = zero_below_square(&mut pb, x, true);
    match refute_claim(&pb, &strict, 10_000) {
        Answer::Candidate(pt) => assert_eq!(pt.signals[0], 0.0, "x² ≤ 0 only at x = 0"),
        Answer::Proved => panic!("z3 proved 0 < x², false at x = 0"),
        Answer::Unknown(why) | Answer::TimedOut(why) => panic!("z3: {why}"),
    }
    let twin = zero_below_square(&mut pb, x, false);
    assert!(matches!(refute_claim(&pb, &twin, 10_000), Answer::Proved));
}

#[test]
fn intervals_prove_a_strict_claim_only_with_a_gap() {
    let (mut pb, x) = scalar();
    let strict = zero_below_square(&mut pb, x, true);
    assert!(
        !branch::prove_claim(&pb, &strict, 20_000),
        "0 < x² is false"
    );
    let twin = zero_below_square(&mut pb, x, false);
    assert!(branch::prove_claim(&pb, &twin, 20_000));
    // `prove` of the same sides is the non-strict claim.
    assert!(branch::prove(&pb, strict.lhs, strict.rhs, 20_000));
}

#[test]
fn a_true_strict_claim_with_a_tight_margin_is_proved_by_each_prover() {
    // 0 < (x − 1)² + 10⁻³⁰⁰: true, with infimum 10⁻³⁰⁰ at x = 1.
    let (mut pb, x) = scalar();
    let g = &mut pb.graph;
    let (zero, one, tiny) = (g.constant(0.0), g.constant(1.0), g.constant(1e-300));
    let d = g.sub(x, one);
    let sq = g.powi(d, 2);
    let rhs = g.add(sq, tiny);
    let c = claim(zero, rhs, true);
    assert!(matches!(refute_claim(&pb, &c, 10_000), Answer::Proved));
    assert!(branch::prove_claim(&pb, &c, 20_000));
    let v = check(&pb, &c, Budget::default());
    assert!(v.outcome.is_proved(), "{v}");
    // And 0 < x² + 1 over all of ℝ.
    let (mut pb, x) = scalar();
    let g = &mut pb.graph;
    let (zero, one) = (g.constant(0.0), g.constant(1.0));
    let sq = g.powi(x, 2);
    let rhs = g.add(sq, one);
    let c = claim(zero, rhs, true);
    let v = check(&pb, &c, Budget::default());
    assert!(v.outcome.is_proved(), "{v}");
}

#[test]
fn rounding_cannot_make_a_strict_refutation() {
    let (mut pb, x) = scalar();
    let strict = zero_below_square(&mut pb, x, true);
    // At x = 10⁻²⁰⁰, x² underflows to 0 in f64, a touch there; the reals say 0 < 10⁻⁴⁰⁰.
    let tiny = at_x(1e-200);
    let (l, r) = sides(&pb, strict.falsify, &tiny);
    assert!(violates_strict(l, r), "f64 shows {l} ≥ {r}");
    assert!(
        recheck(&pb, &strict, tiny).is_none(),
        "the enclosure is above 0"
    );
    // At x = 0 the touch is exact, and certain.
    assert!(recheck(&pb, &strict, at_x(0.0)).is_some());
    // The non-strict twin is violated nowhere, not even at the touch.
    let twin = zero_below_square(&mut pb, x, false);
    assert!(recheck(&pb, &twin, at_x(0.0)).is_none());
}

/// A one-joint arm whose H = [1 − 0.99·exp(−10¹²·(1 − cos(q1 − 3.2)))] is positive definite,
/// with minimum 0.01 at q1 ≡ 3.2 (mod 2π), but dips there in a window of width ~10⁻⁶ that
/// uniform sampling of the period box all but never sees (the falsifier, which also tries the
/// box's ends, does).
const DIP: &str = "pub robot Dip {
    joints 1;
    params a1, a2;
    inertia [[a1 - a2 * exp(-1000000000000 * (1 - cos(q1 - 3.2)))]];
    coriolis [[0]];
    lambda [5];
    kd [10];
    gains a [5, 5];
    law smooth(eps = [0.05]);
    truth a1 = 1, a2 = 0.99;
    desired q1 = 1 - cos(t);
}";

/// Δ₁ = H₁₁ of [`DIP`] at the true a, by hand.
fn dip_delta(q1: f64) -> f64 {
    1.0 - 0.99 * (-1e12 * (1.0 - (q1 - 3.2).cos())).exp()
}

/// The old margin of the claim δ₁ ≤ Δ₁: half the least Δ₁ of 4096 uniform points of the
/// period box, refined locally around the best 1024 times, the way the margin was once taken.
fn sampled_margin(pb: &Problem, delta: Id, reduced: usize) -> f64 {
    let mut rng = Rng::new(0x5D_0001);
    let mut pt = Point {
        signals: vec![0.0; pb.signals.len()],
        error: 0.0,
        params: vec![0.0; 2 * pb.params.len()],
    };
    let mut at = |q: f64| {
        pt.signals[reduced] = q;
        sides(pb, (delta, delta), &pt).0
    };
    let (mut best, mut low) = (0.0, f64::INFINITY);
    for _ in 0..4096 {
        let q = rng.uniform(-3.2, 3.2);
        let v = at(q);
        if v < low {
            (best, low) = (q, v);
        }
    }
    for k in 0..1024 {
        let scale = 0.1 * 0.5f64.powi(k / 128);
        let q =
            (best + scale * rng.uniform(-1.0, 1.0) * f64::max(best.abs(), 1.0)).clamp(-3.2, 3.2);
        let v = at(q);
        if v < low {
            (best, low) = (q, v);
        }
    }
    low / 2.0
}

#[test]
fn a_positive_definite_h_dipping_below_the_old_sampled_margin_is_no_longer_refuted() {
    let mut pb = robot(DIP);
    let pd = pb
        .claims
        .iter()
        .find(|c| c.name == "H ≻ 0: Δ1")
        .unwrap()
        .clone();
    assert!(
        pd.strict && pd.what == "0 < Δ1(q) (true a, one period)",
        "{}",
        pd.what
    );
    let v = check(&pb, &pd, Budget::default());
    assert!(
        v.outcome.is_proved(),
        "H = [Δ₁] ≥ 0.01 is positive definite: {v}"
    );
    // The old claim δ₁ ≤ Δ₁: sampling misses the dip, so δ₁ lies above the true minimum 0.01
    // and the claim is false, refuted at a state where H is positive definite all the same.
    let reduced = pb.signals.iter().position(|s| s == "q1 mod 2π").unwrap();
    let margin = sampled_margin(&pb, pd.rhs, reduced);
    assert!(
        margin > 10.0 * dip_delta(3.2),
        "δ₁ = {margin}, min Δ₁ = {}",
        dip_delta(3.2)
    );
    let lhs = pb.graph.constant(margin);
    let old = plain(
        "old".into(),
        "δ₁ ≤ Δ₁".into(),
        Location::default(),
        lhs,
        pd.rhs,
    );
    let v = check(&pb, &old, Budget::default());
    let Outcome::Refuted(cx) = &v.outcome else {
        panic!("the old margin claim should be (falsely) refuted: {v}");
    };
    let q1 = cx.point.signals[reduced];
    let by_hand = dip_delta(q1);
    assert!(
        by_hand > 0.0 && (by_hand - cx.rhs).abs() <= 1e-12,
        "Δ₁({q1}) = {by_hand}: {v}"
    );
}

fn robot(spec: &str) -> Problem {
    let c = lac_generator::robot::compile_str("spec.lac", spec).unwrap_or_else(|d| panic!("{d}"));
    robot_claims(&c)
}

/// The verdicts of a robot's H ≻ 0 claims, each strict.
fn pd_verdicts(spec: &str) -> Vec<Verdict> {
    let pb = robot(spec);
    let pd: Vec<&Claim> = pb
        .claims
        .iter()
        .filter(|c| c.name.starts_with("H ≻ 0"))
        .collect();
    assert!(!pd.is_empty());
    pd.iter()
        .map(|c| {
            assert!(
                c.strict && c.what.starts_with("0 < Δ"),
                "{}: {}",
                c.name,
                c.what
            );
            check(&pb, c, Budget::default())
        })
        .collect()
}

#[test]
fn the_pd_claims_of_correct_arms_are_strict_and_proved() {
    for spec in [
        include_str!("specs/arm3_christoffel.lac"),
        include_str!("../../generated/specs/arm2_95.lac"),
    ] {
        for v in pd_verdicts(spec) {
            assert!(v.outcome.is_proved(), "{v}");
            assert!(v.claim.what.ends_with("(true a, one period)"), "{v}");
        }
    }
}

#[test]
fn a_pd_claim_over_an_unbounded_joint_says_it_is_pointwise() {
    // H = [1 + q1²] is not periodic in q1: the claim ranges over all of ℝ, where 0 < Δ₁ alone
    // would not bound λ_min(H) away from 0, and its text says so.
    let spec = "pub robot Slide {
        joints 1;
        params a1, a2;
        inertia [[a1 + a2 * q1^2]];
        coriolis [[a2 * q1 * dq1]];
        lambda [5];
        kd [10];
        gains a [5, 5];
        law smooth(eps = [0.05]);
        truth a1 = 1, a2 = 1;
        desired q1 = 1 - cos(t);
    }";
    let v = pd_verdicts(spec);
    assert_eq!(v.len(), 1);
    assert_eq!(
        v[0].claim.what,
        "0 < Δ1(q) (true a; pointwise, not reduced: q1 enters other than through sin and cos)"
    );
    assert!(v[0].outcome.is_proved(), "{}", v[0]);
    // Uniformly: 1 + q1² ≥ 1 has an m > 0, and no M (it is unbounded above).
    let pb = robot(spec);
    let check_named = |name: &str| {
        let c = pb.claims.iter().find(|c| c.name == name).unwrap();
        check(&pb, c, Budget::default())
    };
    let low = check_named("H ⪰ m·I: Δ1");
    assert!(low.outcome.is_proved(), "{low}");
    let high = check_named("H ⪯ M·I: Δ1");
    assert!(matches!(high.outcome, Outcome::Refuted(_)), "{high}");
}
