//! Parameter ranges as written and as lowered: each syntax form gives its ends and their
//! openness, membership honours open ends, the claims' hull with 0 is right, and malformed
//! ranges are located errors.

use lac_generator::compile_str;
use lac_generator::model::range::Range;

/// A controller whose parameters `names` (declared by `params`) each enter one linear term.
fn spec(params: &str, names: &[&str]) -> String {
    let terms: Vec<String> = names.iter().map(|n| format!("{n} * x")).collect();
    format!(
        "pub controller C {{ signals x; error e: rate 1; params {params};
            linear {}; law sign; }}",
        terms.join(" + ")
    )
}

/// The range of parameter `b` (the spec also has `a`).
fn range_of(params: &str) -> Range {
    let c = compile_str("SPEC", &spec(&format!("a, {params}"), &["a", "b"]))
        .unwrap_or_else(|d| panic!("{params}: {d}"));
    let b = c.model.params.iter().find(|p| p.name == "b").expect("b");
    b.range
}

/// (lo, lo open, hi, hi open), NaN for a missing end.
fn ends(r: &Range) -> (f64, bool, f64, bool) {
    (
        r.lo.map_or(f64::NAN, |e| e.below),
        r.lo.is_some_and(|e| e.open),
        r.hi.map_or(f64::NAN, |e| e.above),
        r.hi.is_some_and(|e| e.open),
    )
}

fn same(a: (f64, bool, f64, bool), b: (f64, bool, f64, bool)) -> bool {
    let eq = |x: f64, y: f64| x == y || (x.is_nan() && y.is_nan());
    eq(a.0, b.0) && a.1 == b.1 && eq(a.2, b.2) && a.3 == b.3
}

#[test]
fn every_form_gives_its_ends() {
    let nan = f64::NAN;
    for (written, want) in [
        ("b", (nan, false, nan, false)),
        ("b >= 0", (0.0, false, nan, false)),
        ("b > 0", (0.0, true, nan, false)),
        ("b <= 5", (nan, false, 5.0, false)),
        ("b < 5", (nan, false, 5.0, true)),
        ("b in [-1, 5]", (-1.0, false, 5.0, false)),
        ("0 < b <= 5", (0.0, true, 5.0, false)),
        ("-1 <= b < 2", (-1.0, false, 2.0, true)),
        ("2 * 3 <= b", (6.0, false, nan, false)),
        ("b in [2, 2]", (2.0, false, 2.0, false)),
    ] {
        let got = ends(&range_of(written));
        assert!(same(got, want), "{written}: {got:?}, want {want:?}");
    }
}

/// `pi < b <= 4` starts with a constant's name: the second relation makes it a chain.
/// `b < pi` names the parameter first.
#[test]
fn a_chain_may_start_with_a_named_constant() {
    let r = range_of("pi < b <= 4");
    let lo = r.lo.expect("a lower end");
    assert!(lo.open && lo.below <= std::f64::consts::PI && std::f64::consts::PI <= lo.above);
    assert_eq!(r.hi.map(|e| e.above), Some(4.0));
    let r = range_of("b < pi");
    assert!(
        r.lo.is_none()
            && r.hi
                .is_some_and(|e| e.open && e.above >= std::f64::consts::PI)
    );
}

#[test]
fn membership_honours_open_and_closed_ends() {
    let closed = range_of("b in [0, 5]");
    assert!(closed.admits(0.0) && closed.admits(5.0) && closed.admits(2.5));
    assert!(!closed.admits(-1e-300) && !closed.admits(5.000000000000001));
    let open = range_of("0 < b < 5");
    assert!(!open.admits(0.0) && !open.admits(5.0));
    assert!(open.admits(1e-300) && open.admits(4.999999999999999));
    assert!(!open.admits(f64::NAN) && !range_of("b").admits(f64::INFINITY));
    assert!(range_of("b").admits(-1e300));
    // An inexact end (0.1 is no f64): the f64 nearest 0.1 is too close to tell, so it is refused
    // for the open end and the next one inward taken.
    let tenth = range_of("b > 0.1");
    assert!(tenth.admits(0.1f64.next_up()) && !tenth.admits(0.1f64.next_down()));
    let (lo, _) = tenth.inner();
    assert!(tenth.admits(lo) && lo > 0.1 - 1e-16);
}

#[test]
fn nonneg_means_the_whole_range_is_at_or_above_zero() {
    for (written, want) in [
        ("b >= 0", true),
        ("b > 0", true),
        ("b in [1, 2]", true),
        ("b in [-1, 2]", false),
        ("b <= 5", false),
        ("b", false),
        ("0 <= b < 1", true),
    ] {
        assert_eq!(range_of(written).nonneg(), want, "{written}");
    }
}

/// The claims' Θ⁰ is the closed hull of Θ and 0.
#[test]
fn the_hull_with_zero_reaches_zero_and_closes_the_ends() {
    let c = compile_str(
        "SPEC",
        &spec(
            "a, b in [4, 5], c in [-3, -1], d in [-1, 2], 0 < f < 1",
            &["a", "b", "c", "d", "f"],
        ),
    )
    .unwrap_or_else(|d| panic!("{d}"));
    let mut g = c.model.graph.clone();
    let hull: Vec<(f64, bool, f64, bool)> = c.model.params[1..]
        .iter()
        .map(|p| ends(&p.range.with_zero(&mut g)))
        .collect();
    let want = [
        (0.0, false, 5.0, false),
        (-3.0, false, 0.0, false),
        (-1.0, false, 2.0, false),
        (0.0, false, 1.0, false),
    ];
    for (got, want) in hull.iter().zip(want) {
        assert!(same(*got, want), "{got:?}, want {want:?}");
    }
}

#[test]
fn fold_and_sample_stay_inside() {
    let r = range_of("1 <= b <= 2");
    for t in [-5.0, 0.0, 0.5, 1.5, 2.5, 1e300, -1e300] {
        let v = r.fold(t);
        assert!(r.admits(v), "fold({t}) = {v}");
    }
    assert_eq!(r.fold(0.5), 1.5, "reflected at the lower end");
    let half = range_of("b >= 0");
    assert_eq!(half.fold(-3.0), 3.0, "|t| for [0, ∞)");
    for u in [0.0, 0.25, 0.999] {
        assert!(r.admits(r.sample(u)) && half.admits(half.sample(u)));
    }
}

#[test]
fn malformed_ranges_are_located_errors() {
    for (written, message, col) in [
        ("b in [5, 1]", "an empty range 5 ≤ b ≤ 1", 63),
        ("2 < b < 2", "an empty range 2 < b < 2", 60),
        ("b in [0, 1e400]", "1e400", 67),
        ("b in [0, y]", "unknown name `y`", 67),
        ("b >", "expected", 61),
    ] {
        let src = spec(&format!("a, {written}"), &["a", "b"]);
        let err = compile_str("SPEC", &src)
            .err()
            .unwrap_or_else(|| panic!("{written} compiles"))
            .to_string();
        assert!(
            err.contains(message) && err.contains(&format!("SPEC:1:{col}")),
            "{written}: {err}"
        );
    }
}

/// The law's targets follow the range: a range within [0, ∞) is Theorem 1's θ_j ≥ 0 (target
/// θ_j), one reaching below 0 is Theorem 3's unknown sign (target |θ_j|).
#[test]
fn the_law_follows_the_sign_of_the_range() {
    let law = |params: &str| {
        let src = format!(
            "pub controller C {{ signals x; error e: rate 1; params {params};
                lipschitz nl: sin(b * x); law sign; }}"
        );
        let c = compile_str("SPEC", &src).unwrap_or_else(|d| panic!("{params}: {d}"));
        (c.law.cites.join(", "), c.model.params[0].nonneg())
    };
    for (params, theorem, nonneg) in [
        ("b >= 0", "Theorem 1", true),
        ("b in [1, 2]", "Theorem 1", true),
        ("0 < b <= 3", "Theorem 1", true),
        ("b in [-1, 2]", "Theorem 3", false),
        ("b <= 4", "Theorem 3", false),
    ] {
        let (cites, nn) = law(params);
        assert!(cites.contains(theorem), "{params}: {cites}");
        assert_eq!(nn, nonneg, "{params}");
    }
}

/// The projection box of every estimate contains its target (θ_j, |θ_j|, S, S²) for every θ
/// in the declared ranges: projecting can then only bring an estimate closer to it. Sampled
/// at the ranges' ends and inside, for each estimator.
#[test]
fn projection_boxes_contain_the_targets() {
    use lac_generator::ir::eval::{Env, eval};
    for estimator in ["full", "scalar"] {
        let src = format!(
            "pub controller C {{ signals x; error e: rate 1;
                params a in [0.5, 2], b in [-3, 1], c in [1, 4], d >= 0, f;
                linear a * x + f * x;
                lipschitz nl: b * sin(x) + sin(c * x) + d * tanh(x);
                product p: [c, b] * [tanh(x), cos(x)];
                law sign; estimator {estimator}; }}"
        );
        let comp = compile_str("SPEC", &src).unwrap_or_else(|d| panic!("{d}"));
        let law = &comp.law;
        let ranges: Vec<Range> = comp.model.params.iter().map(|p| p.range).collect();
        let mut next = lac_generator::ir::eval::unit_samples(5);
        let mut bounded = 0;
        for _ in 0..4000 {
            let theta: Vec<f64> = ranges
                .iter()
                .map(|r| match r.bounded() {
                    Some((lo, hi)) if next() < 0.2 => {
                        if next() < 0.5 {
                            lo
                        } else {
                            hi
                        }
                    }
                    _ => r.sample(next()),
                })
                .collect();
            let env = Env {
                params: &theta,
                ..Env::default()
            };
            for (k, (&t, &(lo, hi))) in law.targets.iter().zip(&law.projection).enumerate() {
                let v = eval(&comp.model.graph, t, &env);
                let est = &law.estimates[k].field;
                assert!(
                    lo.is_none_or(|l| l <= v),
                    "{estimator}: {est} = {v} below {lo:?}"
                );
                assert!(
                    hi.is_none_or(|h| v <= h),
                    "{estimator}: {est} = {v} above {hi:?}"
                );
                bounded += usize::from(lo.is_some() || hi.is_some());
            }
        }
        assert!(
            bounded > 4000,
            "{estimator}: the ranges give boxes ({bounded})"
        );
    }
    // The gradient estimate of a ∈ [0.5, 2] is projected onto exactly that box.
    let c = compile_str(
        "SPEC",
        "pub controller C { signals x; error e: rate 1; params a in [0.5, 2]; linear a * x; law sign; }",
    )
    .unwrap();
    assert_eq!(c.law.projection, [(Some(0.5), Some(2.0))]);
}

/// The reference point θ₀ of b per range: 0 where 0 lies in the range's closure (open ends
/// included), the end nearest 0 otherwise, or the declared `ref`; with whether δ = b − θ₀ ≥ 0
/// throughout. The claims' ranges are the hull with 0 in the paper's case and the closure
/// otherwise.
#[test]
fn each_range_gets_its_reference_point() {
    for (params, value, nonneg, zero, claims) in [
        ("b in [0, 1]", 0.0, true, true, (0.0, 1.0)),
        ("b > 0", 0.0, true, true, (0.0, f64::INFINITY)),
        ("-1 <= b < 2", 0.0, false, true, (-1.0, 2.0)),
        ("b in [2, 3]", 2.0, true, false, (2.0, 3.0)),
        ("2 < b < 3", 2.0, true, false, (2.0, 3.0)),
        ("b >= 1", 1.0, true, false, (1.0, f64::INFINITY)),
        ("b <= -1", -1.0, false, false, (f64::NEG_INFINITY, -1.0)),
        ("b in [-3, -1] ref -2", -2.0, false, false, (-3.0, -1.0)),
        ("b in [2, 3] ref 2", 2.0, true, false, (2.0, 3.0)),
        ("b in [-1, 1] ref 0.5", 0.5, false, false, (-1.0, 1.0)),
        ("b in [0, 1] ref 0", 0.0, true, true, (0.0, 1.0)),
    ] {
        let src = spec(&format!("a, {params}"), &["a", "b"]);
        let mut c = compile_str("SPEC", &src).unwrap_or_else(|d| panic!("{params}: {d}"));
        let r = c.model.references[1];
        assert_eq!(
            (r.value, r.nonneg, r.zero),
            (value, nonneg, zero),
            "{params}"
        );
        let m = &mut c.model;
        let ranges = lac_generator::model::claim_ranges(&m.params, &m.references, &mut m.graph);
        let (lo, hi) = ranges[1].outer();
        assert_eq!((lo, hi), claims, "{params}");
        assert!(ranges[1].lo.is_none_or(|e| !e.open), "{params}: closed");
    }
}

/// A `ref` outside the range, or not a number, is an error at it.
#[test]
fn a_reference_point_outside_the_range_is_located() {
    for (params, message) in [
        (
            "b in [2, 3] ref 1",
            "the reference point 1 must lie in the range 2 ≤ b ≤ 3",
        ),
        (
            "b > 2 ref -5",
            "the reference point -5 must lie in the range b > 2",
        ),
        ("b in [2, 3] ref x", "a reference point"),
    ] {
        let src = spec(&format!("a, {params}"), &["a", "b"]);
        let err = compile_str("SPEC", &src)
            .err()
            .unwrap_or_else(|| panic!("{params} compiles"))
            .to_string();
        assert!(
            err.contains(message) && err.contains("SPEC:1:"),
            "{params}: {err}"
        );
    }
}
