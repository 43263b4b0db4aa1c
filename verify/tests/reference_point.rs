//! The reference point θ₀ (issue 22): a parameter whose range excludes 0 is compared with the
//! end of its range nearest 0 (or its declared `ref`), not with 0. The laws use f(x, θ₀), the
//! estimates track δ = θ − θ₀, and the claims range over Θ_j itself.

use lac_generator::ir::eval::{Env, eval};
use lac_generator::{compile_str, generate_str};
use lac_verify::bounds::rows;
use lac_verify::claim::claims;
use lac_verify::prove::{Budget, prove};
use lac_verify::simulate::{Setup, simulate};

/// Monod uptake −μ·s/(ks + s) with ks ∈ [0.1, 10], in a loop that drives s from 5 to 2:
/// ṡ = −(s − 2) − μ·s/(ks + s) + u, e = s − 2. `{ks}` is ks's truth.
fn monod(ks: &str, ks_range: &str) -> String {
    monod_with(ks, "mu >= 0", ks_range)
}

/// [`monod`] with μ's range given too.
fn monod_with(ks: &str, mu_range: &str, ks_range: &str) -> String {
    format!(
        "pub controller Monod {{
            signals s in [0, 100];
            error e: rate 1;
            params {mu_range}, ks {ks_range};
            product uptake: -[mu] * [s / (ks + s)] bounds auto;
            law smooth(eps = 0.01);
            plant {{
                states s = 5;
                der(s) = -(s - 2) - mu * s / (ks + s) + u;
                signal s = s;
                error = s - 2;
                theta mu = 3, ks = {ks};
            }}
        }}"
    )
}

/// θ₀ = (0, 0.1): the bound for ks is derived over [0.1, 10], s/(0.1 + s)², at most 2.5 (at
/// s = 0.1), and every claim — the bounds, h̄-free (62) with S = μ + (ks − 0.1) — is proved.
#[test]
fn monod_with_ks_away_from_0_derives_and_proves_every_claim() {
    let src = monod("5", "in [0.1, 10]");
    let c = compile_str("monod.lac", &src).unwrap_or_else(|d| panic!("{d}"));
    let refs: Vec<f64> = c.model.references.iter().map(|r| r.value).collect();
    assert_eq!(refs, [0.0, 0.1]);
    assert!(c.model.references[0].zero && !c.model.references[1].zero);
    assert!(
        c.model.references[1].nonneg,
        "δ = ks − 0.1 ≥ 0 on [0.1, 10]"
    );
    let table = rows(&c, Budget::default());
    let got: Vec<(&str, &str)> = table
        .iter()
        .map(|r| (r.name.as_str(), r.bound.as_str()))
        .collect();
    assert_eq!(
        got,
        [("uptake.g[0].mu", "1"), ("uptake.h[0].ks", "s/(0.1 + s)²")]
    );
    for r in &table {
        assert!(r.derived && r.verdict.outcome.is_proved(), "{}", r.verdict);
    }
    // The derived L for ks over s ∈ [0, 100]: at most 2.5, reached at s = 0.1.
    let ks_bound = c.law.bounds.iter().find(|b| b.name == "uptake.h[0].ks");
    let l = ks_bound.expect("the ks bound").expr;
    let at = |s: f64| {
        eval(
            &c.model.graph,
            l,
            &Env {
                signals: &[s],
                ..Env::default()
            },
        )
    };
    let max = (0..=100_000)
        .map(|k| at(f64::from(k) * 1e-3))
        .fold(0.0, f64::max);
    assert!((max - 2.5).abs() < 1e-9, "max L = {max}");
    let report = prove(&src);
    assert!(report.all_proved(), "{report}");
    let names: Vec<&str> = report
        .verdicts
        .iter()
        .map(|v| v.claim.name.as_str())
        .collect();
    assert!(names.contains(&"uptake: (62)"), "{names:?}");
    // The emitted controller says what its estimates track.
    let code = generate_str("monod.lac", &src)
        .unwrap_or_else(|d| panic!("{d}"))
        .code;
    assert!(
        code.contains("(θ*_j = |θ_j − θ₀_j| about the reference point ks₀ = 0.1)"),
        "{code}"
    );
    // The claims range over Θ itself: ks ∈ [0.1, 10], not [0, 10].
    let pb = claims(&c);
    assert_eq!(pb.params[1].range.bounded(), Some((0.1, 10.0)));
}

/// The same Monod term with ks ∈ [0, 10] (θ₀ = 0, the paper's case) has no uniform bound:
/// s/s² has a pole at s = 0 — refused at the term, where it was left unknown before θ₀.
#[test]
fn monod_with_ks_from_0_is_refused_with_the_pole() {
    let err = compile_str("monod.lac", &monod("5", "in [0, 10]"))
        .err()
        .expect("no bound")
        .to_string();
    assert!(
        err.contains("cannot derive a bound for `ks`") && err.contains("which is 0 at s = 0"),
        "{err}"
    );
}

/// The closed loop with ks's truth at 5 (far from θ₀ = 0.1) converges: e enters |e| ≤ ε and
/// stays there, and s stays in its domain.
#[test]
fn monods_closed_loop_converges_with_ks_at_5() {
    let c = compile_str("monod.lac", &monod("5", "in [0.1, 10]")).unwrap_or_else(|d| panic!("{d}"));
    let setup = Setup::of_plant(&c, 1e-3, 10.0).expect("a plant");
    let run = simulate(&c, &setup).unwrap_or_else(|e| panic!("{e}"));
    assert!(run.diverged.is_none(), "{:?}", run.diverged);
    assert!(
        run.entered().is_some_and(|t| t < 5.0),
        "entered at {:?}",
        run.entered()
    );
    assert!(
        run.tail_error() <= 0.01 * 1.02,
        "tail |e| = {}",
        run.tail_error()
    );
    // s = e + 2 stayed in [0, 100].
    assert!(
        run.e.iter().all(|e| (-2.0..=98.0).contains(e)),
        "s left its domain"
    );
    // V did not rise (beyond rounding) between samples.
    assert!(
        run.max_rise().is_some_and(|r| r < 1e-6),
        "V rose by {:?}",
        run.max_rise()
    );
}

/// `x / a` with a ∈ [1, 2]: the law compares with f(x, 1) = x, so no `x/0` is printed, and its
/// claims hold over [1, 2].
#[test]
fn a_quotient_by_a_parameter_away_from_0_has_no_division_by_0() {
    let src = "pub controller C { signals x in [-1, 1]; error e: rate 1; params a in [1, 2];
        lipschitz nl: x / a; law sign; }";
    let g = generate_str("c.lac", src).unwrap_or_else(|d| panic!("{d}"));
    assert!(!g.law.contains("/0"), "{}", g.law);
    assert!(g.law.starts_with("u = −x − sgn(e)·(|x|·θ̂[a])"), "{}", g.law);
    let report = prove(src);
    assert!(report.all_proved(), "{report}");
    let names: Vec<&str> = report
        .verdicts
        .iter()
        .map(|v| v.claim.name.as_str())
        .collect();
    assert_eq!(names, ["nl.a", "nl: θ = θ₀"], "{report}");
}

/// A declared `ref` inside Θ_j is the reference point: δ = a − 1.5 takes both signs, so the
/// estimate is of |a − 1.5| (Theorem 3), the law compares with f(x, 1.5) = x/1.5, and the claims
/// still hold over [1, 2].
#[test]
fn a_declared_reference_inside_the_range_is_used() {
    let src =
        "pub controller C { signals x in [-1, 1]; error e: rate 1; params a in [1, 2] ref 1.5;
        lipschitz nl: x / a; law sign; }";
    let c = compile_str("c.lac", src).unwrap_or_else(|d| panic!("{d}"));
    let r = c.model.references[0];
    assert_eq!((r.value, r.nonneg, r.zero), (1.5, false, false));
    let g = generate_str("c.lac", src).unwrap_or_else(|d| panic!("{d}"));
    assert!(
        g.law.starts_with("u = −x/1.5 − sgn(e)·(|x|·θ̂[a])"),
        "{}",
        g.law
    );
    assert!(
        g.code
            .contains("|a − a₀| about the reference point a₀ = 1.5"),
        "{}",
        g.code
    );
    let report = prove(src);
    assert!(report.all_proved(), "{report}");
    let pb = claims(&c);
    assert_eq!(pb.params[0].range.bounded(), Some((1.0, 2.0)));
}

/// A `ref` outside the range is an error at it; `ref 0` in a range holding 0 is the paper's case.
#[test]
fn a_reference_outside_the_range_is_an_error() {
    let err = compile_str("monod.lac", &monod("5", "in [0.1, 10] ref 20"))
        .err()
        .expect("an error")
        .to_string();
    assert!(
        err.contains("the reference point 20 must lie in the range 0.1 ≤ ks ≤ 10"),
        "{err}"
    );
    let c = compile_str(
        "monod.lac",
        &monod("5", "in [0, 10] ref 0").replace("ks + s", "ks + s + 1"),
    )
    .unwrap_or_else(|d| panic!("{d}"));
    assert!(c.model.references[1].zero);
}

/// The estimate tracks δ = a − a₀, not a: for x/a with a ∈ [1, 2] (a₀ = 1, Theorem 1) its
/// target is a − 1 and `step` projects it into [·, 1]; with a ∈ [−2, −1] (a₀ = −1, the end
/// nearest 0) the law compares with f(x, −1) = x/(−1), the target is |a + 1| (Theorem 3), also at
/// most 1; both prove every claim and emit Rust and C.
#[test]
fn the_estimates_track_the_offset_from_the_reference_point() {
    for (range, a0, nonneg, law, cite) in [
        (
            "a in [1, 2]",
            1.0,
            true,
            "u = −x − sgn(e)·(|x|·θ̂[a])",
            "Theorem 1",
        ),
        (
            "a in [-2, -1]",
            -1.0,
            false,
            "u = −x/(−1) − sgn(e)·(|x|·θ̂[a])",
            "Theorem 3",
        ),
    ] {
        let src = format!(
            "pub controller C {{ signals x in [-1, 1]; error e: rate 1; params {range};
                lipschitz nl: x / a; law sign; }}"
        );
        let c = compile_str("c.lac", &src).unwrap_or_else(|d| panic!("{d}"));
        let r = c.model.references[0];
        assert_eq!((r.value, r.nonneg), (a0, nonneg), "{range}");
        assert_eq!(c.law.projection, [(None, Some(1.0))], "{range}");
        let theta = |a: f64| {
            eval(
                &c.model.graph,
                c.law.targets[0],
                &Env {
                    params: &[a],
                    ..Env::default()
                },
            )
        };
        assert_eq!((theta(a0), theta(a0 + a0.signum())), (0.0, 1.0), "{range}");
        let g = generate_str("c.lac", &src).unwrap_or_else(|d| panic!("{d}"));
        assert!(g.law.starts_with(law), "{range}: {}", g.law);
        assert!(
            c.law.cites.iter().any(|t| t.starts_with(cite)),
            "{range}: {:?}",
            c.law.cites
        );
        let cs = lac_generator::generate_c("c.lac", &src, Default::default(), "")
            .unwrap_or_else(|d| panic!("{d}"));
        assert!(!cs.header.is_empty(), "{range}");
        let report = prove(&src);
        assert!(report.all_proved(), "{range}:\n{report}");
    }
}
