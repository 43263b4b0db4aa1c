//! Every axiom schema of the SMT translation is sound: instantiated at many random points
//! (10⁴ per schema, 2·10⁵ with `LAC_HEAVY=1`; both argument orders for the pairwise ones;
//! near 0, tiny, large up to where exp overflows, negative), with outward-rounded enclosures
//! of the function values, no instance is *certainly false*. And the checker is not vacuous:
//! false schemas — the reversed mean-value axiom of exp among them — are caught.

use lac_generator::ir::Fun;
use lac_verify::prove::axioms::{Arith, Enclosure, PAIRWISE, Pairwise, Truth, UNARY, Unary};
use lac_verify::rng::Rng;

/// Where exp still has a finite value (e^709.78 ≈ 1.8e308).
const EXP_MAX: f64 = 709.78;

fn count() -> u32 {
    lac_verify::cases(10_000, 200_000)
}

/// An argument of `f`: special values, around 0, tiny and huge magnitudes of either sign
/// (up to [`EXP_MAX`] for exp, 1e300 otherwise).
fn argument(rng: &mut Rng, f: Fun) -> f64 {
    let cap: f64 = if f == Fun::Exp { EXP_MAX } else { 1e300 };
    let special = [
        0.0,
        f64::MIN_POSITIVE,
        5e-324,
        1e-300,
        1e-10,
        0.5,
        1.0,
        std::f64::consts::PI,
        100.0,
        709.0,
        EXP_MAX,
        1e300,
    ];
    let x = match rng.next_u64() % 8 {
        0 => special[(rng.next_u64() % special.len() as u64) as usize],
        1 | 2 => rng.uniform(0.0, 4.0),
        3 => rng.uniform(0.0, 1e-6),
        _ => 10f64.powf(rng.uniform(-300.0, cap.log10())),
    };
    (rng.sign() * x).clamp(-cap, cap)
}

/// An enclosure of f(u); where f is undefined, any value (the translator's fresh constant
/// is unconstrained there), as a point.
fn value(rng: &mut Rng, f: Fun, u: f64) -> Enclosure {
    Enclosure::of(f, u).unwrap_or_else(|| Enclosure::point(argument(rng, Fun::Tanh)))
}

/// A second argument: independent, equal, or close to the first.
fn second(rng: &mut Rng, f: Fun, u1: f64) -> f64 {
    let cap: f64 = if f == Fun::Exp { EXP_MAX } else { 1e300 };
    let u2 = match rng.next_u64() % 5 {
        0 | 1 => argument(rng, f),
        2 => u1,
        3 => u1 + u1 * rng.uniform(-1e-9, 1e-9),
        _ => u1 + rng.uniform(-1.0, 1.0),
    };
    u2.clamp(-cap, cap)
}

/// The first point, among `n`, where a unary schema is certainly false.
fn unary_violation(
    f: Fun,
    holds: impl Fn(&Enclosure, &Enclosure) -> Truth,
    n: u32,
    seed: u64,
) -> Option<(f64, Enclosure)> {
    let mut rng = Rng::new(seed);
    (0..n).find_map(|_| {
        let u = argument(&mut rng, f);
        let y = value(&mut rng, f, u);
        (holds(&Enclosure::point(u), &y) == Truth::Impossible).then_some((u, y))
    })
}

type Pair = ((f64, Enclosure), (f64, Enclosure));

/// The first pair, among `n` (each in both orders), where a pairwise schema is certainly
/// false; `same` pairs equal arguments only.
fn pairwise_violation(
    (f, g): (Fun, Fun),
    same: bool,
    holds: impl Fn((&Enclosure, &Enclosure), (&Enclosure, &Enclosure)) -> Truth,
    n: u32,
    seed: u64,
) -> Option<Pair> {
    let mut rng = Rng::new(seed);
    (0..n).find_map(|_| {
        let u1 = argument(&mut rng, f);
        let u2 = if same { u1 } else { second(&mut rng, g, u1) };
        let a = (u1, value(&mut rng, f, u1));
        let b = (u2, value(&mut rng, g, u2));
        let at = |(u, y): &(f64, Enclosure)| (Enclosure::point(*u), *y);
        let (pa, pb) = (at(&a), at(&b));
        let violated = |x: &(Enclosure, Enclosure), z: &(Enclosure, Enclosure)| {
            holds((&x.0, &x.1), (&z.0, &z.1)) == Truth::Impossible
        };
        if violated(&pa, &pb) {
            Some((a, b))
        } else if f == g && violated(&pb, &pa) {
            Some((b, a))
        } else {
            None
        }
    })
}

fn unary(s: Unary) -> Option<(f64, Enclosure)> {
    unary_violation(s.fun(), |u, y| s.holds(u, y), count(), 0xA710 + s as u64)
}

fn pairwise(s: Pairwise, same: bool) -> Option<Pair> {
    pairwise_violation(s.funs(), same, |a, b| s.holds(a, b), count(), 0xB0A7)
}

#[test]
fn every_unary_schema_holds_at_random_points() {
    let bad: Vec<String> = UNARY
        .iter()
        .filter_map(|s| unary(*s).map(|(u, y)| format!("{}: u = {u:e}, y ∈ {y:?}", s.name())))
        .collect();
    assert!(bad.is_empty(), "unsound unary axioms:\n{}", bad.join("\n"));
}

#[test]
fn every_pairwise_schema_holds_at_random_pairs() {
    let mut bad = Vec::new();
    for s in PAIRWISE {
        for same in [false, true] {
            if let Some((a, b)) = pairwise(s, same) {
                bad.push(format!("{}: (u₁, y₁) = {a:?}, (u₂, y₂) = {b:?}", s.name()));
            }
        }
    }
    assert!(
        bad.is_empty(),
        "unsound pairwise axioms:\n{}",
        bad.join("\n")
    );
}

#[test]
fn every_function_with_axioms_is_tested() {
    for f in [Fun::Exp, Fun::Ln, Fun::Sqrt, Fun::Sin, Fun::Cos, Fun::Tanh] {
        assert!(
            UNARY.iter().any(|s| s.fun() == f),
            "no unary axiom for {f:?}"
        );
        assert!(Enclosure::of(f, 0.5).is_some(), "no enclosure for {f:?}");
    }
    assert!(PAIRWISE.contains(&Pairwise::ExpMeanValue));
    assert!(PAIRWISE.contains(&Pairwise::LnMeanValue));
}

/// The ln mean-value schema with its bounds swapped, u₂(ln u₂ − ln u₁) ≤ u₂ − u₁ ≤
/// u₁(ln u₂ − ln u₁), is false wherever u₁ < u₂: the checker finds it.
#[test]
fn a_swapped_ln_mean_value_schema_is_caught() {
    fn swapped<T: Arith>((u1, y1): (&T, &T), (u2, y2): (&T, &T)) -> T::Bool {
        let (du, dy) = (u2.minus(u1), y2.minus(y1));
        T::imply(
            T::all(vec![T::ratio(0, 1).below(u1), u1.at_most(u2)]),
            T::all(vec![u2.times(&dy).at_most(&du), du.at_most(&u1.times(&dy))]),
        )
    }
    let hit = pairwise_violation(
        (Fun::Ln, Fun::Ln),
        false,
        swapped::<Enclosure>,
        count(),
        0x1A,
    );
    assert!(
        hit.is_some(),
        "the swapped ln mean-value schema was not caught"
    );
}

#[test]
fn the_arguments_reach_tiny_huge_and_negative_magnitudes() {
    let mut rng = Rng::new(7);
    let us: Vec<f64> = (0..10_000).map(|_| argument(&mut rng, Fun::Exp)).collect();
    let has = |p: &dyn Fn(f64) -> bool| us.iter().any(|&u| p(u));
    assert!(has(&|u| u != 0.0 && u.abs() <= 1e-300));
    assert!(has(&|u| u > 700.0));
    assert!(has(&|u| u < -700.0));
    assert!(has(&|u| u == 0.0));
    assert!(us.iter().all(|u| u.abs() <= EXP_MAX));
    let sines: Vec<f64> = (0..10_000).map(|_| argument(&mut rng, Fun::Sin)).collect();
    assert!(sines.iter().any(|u| u.abs() > 1e100));
}

#[test]
fn enclosures_contain_exact_values() {
    assert!(Enclosure::of(Fun::Exp, 0.0).unwrap().contains(1.0));
    assert!(Enclosure::of(Fun::Sqrt, 4.0).unwrap().contains(2.0));
    assert!(Enclosure::of(Fun::Ln, 1.0).unwrap().contains(0.0));
    assert!(Enclosure::of(Fun::Ln, 0.0).is_none());
    assert!(Enclosure::of(Fun::Sqrt, -1.0).is_none());
    let third = Enclosure::ratio(1, 3);
    assert!(third.lo < 1.0 / 3.0 && 1.0 / 3.0 < third.hi);
    // 0.1 + 0.2 is 0.30000000000000004 in f64; the real sum 0.3000000000000000166… of the
    // two doubles is below it and must stay inside.
    let s = Enclosure::point(0.1).plus(&Enclosure::point(0.2));
    assert!(s.lo < 0.1 + 0.2 && s.hi >= 0.1 + 0.2);
    let big = Enclosure::point(f64::MAX).times(&Enclosure::point(2.0));
    assert_eq!(big.hi, f64::INFINITY);
    assert!(big.lo >= f64::MAX);
}

/// The mean-value axiom of exp as it was before this table, with the second branch reversed:
/// for u₂ ≤ u₁ it asserted e^{u₂}(u₂ − u₁) ≤ e^{u₂} − e^{u₁} ≤ e^{u₁}(u₂ − u₁), which with
/// monotonicity is unsatisfiable (so z3 only looked at increasing arguments).
fn reversed_exp_mean_value<T: Arith>((u1, y1): (&T, &T), (u2, y2): (&T, &T)) -> T::Bool {
    let du = u2.minus(u1);
    let dy = y2.minus(y1);
    let lo = y1.times(&du);
    let hi = y2.times(&du);
    T::all(vec![
        T::imply(
            u1.at_most(u2),
            T::all(vec![lo.at_most(&dy), dy.at_most(&hi)]),
        ),
        T::imply(
            u2.at_most(u1),
            T::all(vec![hi.at_most(&dy), dy.at_most(&lo)]),
        ),
    ])
}

#[test]
fn the_reversed_exp_mean_value_axiom_is_caught() {
    let hit = pairwise_violation(
        (Fun::Exp, Fun::Exp),
        false,
        reversed_exp_mean_value::<Enclosure>,
        count(),
        0xB0A7,
    );
    let ((u1, _), (u2, _)) = hit.expect("the reversed mean-value axiom of exp is unsound");
    assert_ne!(u1, u2);
    // The correct schema holds at the same pair, in both orders.
    let at = |u: f64| (Enclosure::point(u), Enclosure::of(Fun::Exp, u).unwrap());
    let (a, b) = (at(u1), at(u2));
    for (x, z) in [(&a, &b), (&b, &a)] {
        let t = Pairwise::ExpMeanValue.holds((&x.0, &x.1), (&z.0, &z.1));
        assert_ne!(t, Truth::Impossible);
    }
}

/// Small perturbations of true schemas, each false somewhere: the checker must find them.
fn exp_above_double_tangent<T: Arith>(u: &T, y: &T) -> T::Bool {
    T::ratio(1, 1).plus(&T::ratio(2, 1).times(u)).at_most(y)
}

fn sin_below_half_identity<T: Arith>(u: &T, y: &T) -> T::Bool {
    y.times(y).at_most(&T::ratio(1, 2).times(&u.times(u)))
}

fn ln_below_tangent_everywhere<T: Arith>(u: &T, y: &T) -> T::Bool {
    y.at_most(&u.minus(&T::ratio(1, 1)))
}

fn tanh_lipschitz_half<T: Arith>((u1, y1): (&T, &T), (u2, y2): (&T, &T)) -> T::Bool {
    T::imply(
        u1.at_most(u2),
        y2.minus(y1).at_most(&T::ratio(1, 2).times(&u2.minus(u1))),
    )
}

#[test]
fn false_schemas_are_caught() {
    let n = count();
    assert!(unary_violation(Fun::Exp, exp_above_double_tangent::<Enclosure>, n, 1).is_some());
    assert!(unary_violation(Fun::Sin, sin_below_half_identity::<Enclosure>, n, 2).is_some());
    // ln's tangent bound without its domain premise: false for u ≤ 0, where y is arbitrary.
    assert!(unary_violation(Fun::Ln, ln_below_tangent_everywhere::<Enclosure>, n, 3).is_some());
    let hit = pairwise_violation(
        (Fun::Tanh, Fun::Tanh),
        false,
        tanh_lipschitz_half::<Enclosure>,
        n,
        4,
    );
    assert!(hit.is_some());
}

/// The first argument, among `n`, where f(2u) and the identity's expansion in sin u, cos u
/// certainly differ: 2u is exact in f64 (up to overflow, avoided by halving the argument).
fn double_angle_violation(
    expand: impl Fn(&Enclosure, &Enclosure) -> Enclosure,
    f: Fun,
    n: u32,
    seed: u64,
) -> Option<f64> {
    let mut rng = Rng::new(seed);
    (0..n).find_map(|_| {
        let u = argument(&mut rng, Fun::Sin) / 2.0;
        let y = Enclosure::of(f, 2.0 * u)?;
        let (s, c) = (Enclosure::of(Fun::Sin, u)?, Enclosure::of(Fun::Cos, u)?);
        (y.same(&expand(&s, &c)) == Truth::Impossible).then_some(u)
    })
}

#[test]
fn every_double_angle_identity_holds_at_random_points() {
    use lac_verify::prove::axioms::DOUBLE_ANGLE;
    for (k, rule) in DOUBLE_ANGLE.into_iter().enumerate() {
        let bad = double_angle_violation(|s, c| rule.expand(s, c), rule.fun(), count(), k as u64);
        assert_eq!(bad, None, "{} fails at u = {bad:?}", rule.name());
    }
}

/// The check is not vacuous: the identities with a sign or a factor wrong are caught.
#[test]
fn wrong_double_angle_identities_are_caught() {
    let half_sin = |s: &Enclosure, c: &Enclosure| s.times(c);
    assert!(double_angle_violation(half_sin, Fun::Sin, 10_000, 7).is_some());
    let swapped_cos = |s: &Enclosure, c: &Enclosure| s.times(s).minus(&c.times(c));
    assert!(double_angle_violation(swapped_cos, Fun::Cos, 10_000, 8).is_some());
}

/// The first pair (a, b), among `n`, where f(a + b) and the angle-sum expansion certainly
/// differ (a + b computed in f64 and enclosed as a point only where it is exact).
fn angle_sum_violation(
    expand: impl Fn((&Enclosure, &Enclosure), (&Enclosure, &Enclosure)) -> Enclosure,
    f: Fun,
    n: u32,
    seed: u64,
) -> Option<(f64, f64)> {
    let mut rng = Rng::new(seed);
    (0..n).find_map(|_| {
        let a = argument(&mut rng, Fun::Sin) / 2.0;
        let b = second(&mut rng, Fun::Sin, a) / 2.0;
        let sum = a + b;
        // Only sums f64 adds exactly: then sum is the real a + b.
        if sum - a != b || sum - b != a {
            return None;
        }
        let y = Enclosure::of(f, sum)?;
        let at = |u: f64| Some((Enclosure::of(Fun::Sin, u)?, Enclosure::of(Fun::Cos, u)?));
        let ((sa, ca), (sb, cb)) = (at(a)?, at(b)?);
        (y.same(&expand((&sa, &ca), (&sb, &cb))) == Truth::Impossible).then_some((a, b))
    })
}

#[test]
fn every_angle_sum_identity_holds_at_random_points() {
    use lac_verify::prove::axioms::ANGLE_SUM;
    for (k, rule) in ANGLE_SUM.into_iter().enumerate() {
        let bad = angle_sum_violation(|a, b| rule.expand(a, b), rule.fun(), count(), 40 + k as u64);
        assert_eq!(bad, None, "{} fails at {bad:?}", rule.name());
    }
}

/// The check is not vacuous: the identities with a sign flipped are caught.
#[test]
fn wrong_angle_sum_identities_are_caught() {
    let sin_minus = |(sa, ca): (&Enclosure, &Enclosure), (sb, cb): (&Enclosure, &Enclosure)| {
        sa.times(cb).minus(&ca.times(sb))
    };
    assert!(angle_sum_violation(sin_minus, Fun::Sin, 10_000, 9).is_some());
    let cos_plus = |(sa, ca): (&Enclosure, &Enclosure), (sb, cb): (&Enclosure, &Enclosure)| {
        ca.times(cb).plus(&sa.times(sb))
    };
    assert!(angle_sum_violation(cos_plus, Fun::Cos, 10_000, 10).is_some());
}
