//! Wrong bounds are refuted, each with a counterexample that violates the bound when the
//! spec's own expressions are evaluated again in f64 at that point.

use lac_generator::ir::Id;
use lac_generator::ir::eval::{Env, eval};
use lac_generator::model::TermModel;
use lac_verify::claim::{Norm, Problem, at_zero, claims, vector};
use lac_verify::prove::{Budget, Counterexample, Outcome, check};

fn compile(spec: &str) -> lac_generator::Compiled {
    lac_generator::compile_str("test.lac", spec).unwrap_or_else(|d| panic!("{d}"))
}

fn refuted(pb: &Problem, name: &str) -> Counterexample {
    let claim = pb
        .claims
        .iter()
        .find(|c| c.name == name)
        .unwrap_or_else(|| panic!("no claim {name}"));
    match check(pb, claim, Budget::default()).outcome {
        Outcome::Refuted(c) => *c,
        other => panic!("{name} should be refuted, got {other:?}"),
    }
}

/// f(x, θ) of `id` at the counterexample's signals and e with parameters `theta`.
fn at(compiled: &lac_generator::Compiled, id: Id, c: &Counterexample, theta: &[f64]) -> f64 {
    let env = Env {
        signals: &c.point.signals,
        error: c.point.error,
        params: theta,
        ..Env::default()
    };
    eval(&compiled.model.graph, id, &env)
}

fn theta_and_bar(c: &Counterexample, p: usize) -> (Vec<f64>, Vec<f64>) {
    (c.point.params[..p].to_vec(), c.point.params[p..].to_vec())
}

const STRIBECK_HALF: &str = "pub controller Half {
    signals v;
    error e: rate 1, known e + v;
    params fc >= 0, fs >= 0, w >= 0;
    product stribeck: -[fc, fs] * [sgn(v) * (1 - exp(-v^2 * w)), sgn(v) * exp(-v^2 * w)]
        bounds g: [{fc: 1}, {fs: 1}], h: [{w: v^2 / 2}, {w: v^2 / 2}], hbar: 1;
    law smooth(eps = 0.05);
}";

#[test]
fn half_the_stribeck_bound_is_refuted() {
    let compiled = compile(STRIBECK_HALF);
    let pb = claims(&compiled);
    let TermModel::Product { h, .. } = &compiled.model.terms[0].kind else {
        panic!()
    };
    for (k, name) in ["stribeck.h[0].w", "stribeck.h[1].w"]
        .into_iter()
        .enumerate()
    {
        let c = refuted(&pb, name);
        let (th, bar) = theta_and_bar(&c, 3);
        let mut moved = th.clone();
        moved[2] = bar[2];
        let lhs = (at(&compiled, h[k], &c, &moved) - at(&compiled, h[k], &c, &th)).abs();
        let v = c.point.signals[0];
        let rhs = v * v / 2.0 * (bar[2] - th[2]).abs();
        assert!(
            lhs > rhs,
            "{name}: re-evaluated |Δh| = {lhs} is not above ℓ|Δw| = {rhs}"
        );
    }
}

const STRIBECK: &str = "pub controller Stribeck {
    signals v;
    error e: rate 1, known e + v;
    params fc >= 0, fs >= 0, w >= 0;
    product stribeck: -[fc, fs] * [sgn(v) * (1 - exp(-v^2 * w)), sgn(v) * exp(-v^2 * w)]
        bounds g: [{fc: 1}, {fs: 1}], h: [{w: v^2}, {w: v^2}], hbar: 1;
    law smooth(eps = 0.05);
}";

#[test]
fn euclidean_aggregation_of_the_stribeck_h_is_refuted_and_the_dual_norm_is_not() {
    let compiled = compile(STRIBECK);
    let mut pb = claims(&compiled);
    let TermModel::Product { h, h_bounds, .. } = &compiled.model.terms[0].kind else {
        panic!()
    };
    let ell = h_bounds[0][0].expr; // v², the per-component bound, as the paper aggregates it
    let two = vector(&mut pb, h, 2, ell, Norm::Two, "h: euclidean");
    let inf = vector(&mut pb, h, 2, ell, Norm::Inf, "h: max-norm");
    pb.claims = vec![two, inf];
    let c = refuted(&pb, "h: euclidean");
    let (th, bar) = theta_and_bar(&c, 3);
    let mut moved = th.clone();
    moved[2] = bar[2];
    let d: Vec<f64> = h
        .iter()
        .map(|&hk| at(&compiled, hk, &c, &moved) - at(&compiled, hk, &c, &th))
        .collect();
    let lhs = (d[0] * d[0] + d[1] * d[1]).sqrt();
    let v = c.point.signals[0];
    assert!(
        lhs > v * v * (bar[2] - th[2]).abs(),
        "re-evaluated ‖Δh‖₂ = {lhs}"
    );
    let inf = pb.claims.iter().find(|c| c.name == "h: max-norm").unwrap();
    assert!(matches!(
        check(&pb, inf, Budget::default()).outcome,
        Outcome::Proved { .. }
    ));
}

const SIN: &str = "pub controller Sin {
    signals x;
    error e: rate 1, known 0;
    params t;
    lipschitz s: x * sin(t * x) bounds {t: abs(x)};
    law sign;
}";

#[test]
fn abs_x_for_x_sin_theta_x_is_refuted() {
    let compiled = compile(SIN);
    let pb = claims(&compiled);
    let c = refuted(&pb, "s.t");
    let TermModel::Lipschitz { f, .. } = &compiled.model.terms[0].kind else {
        panic!()
    };
    let (th, bar) = theta_and_bar(&c, 1);
    let lhs = (at(&compiled, *f, &c, &bar) - at(&compiled, *f, &c, &th)).abs();
    let x = c.point.signals[0];
    assert!(
        lhs > x.abs() * (bar[0] - th[0]).abs(),
        "re-evaluated |Δf| = {lhs}"
    );
}

const TWO: &str = "pub controller Two {
    signals x;
    error e: rate 1, known 0;
    params a, b >= 0;
    lipschitz nl: sin(a * x) + tanh(b * x) bounds {a: abs(x), b: abs(x)};
    law sign;
}";

#[test]
fn a_bound_that_omits_a_parameter_is_refuted() {
    let compiled = compile(TWO);
    let mut pb = claims(&compiled);
    let TermModel::Lipschitz { f, bounds, .. } = &compiled.model.terms[0].kind else {
        panic!()
    };
    // Drop b's bound: what the Lyapunov proof uses, |f(θ) − f(0)| ≤ Σ L_j|θ_j|, now omits b.
    let only_a: Vec<_> = bounds.iter().copied().filter(|b| b.param == 0).collect();
    let claim = at_zero(&mut pb, *f, &only_a, "nl without b", Default::default());
    pb.claims = vec![claim];
    let c = refuted(&pb, "nl without b: θ = 0");
    let th = &c.point.params[..2];
    let lhs = (at(&compiled, *f, &c, th) - at(&compiled, *f, &c, &[0.0, 0.0])).abs();
    let x = c.point.signals[0];
    assert!(
        lhs > x.abs() * th[0].abs(),
        "re-evaluated |f(θ) − f(0)| = {lhs}"
    );
}

const SQUARE: &str = "pub controller Square {
    signals v;
    error e: rate 1, known 0;
    params t;
    lipschitz q: t * v^2 bounds {t: 10 * abs(v)};
    law sign;
}";

#[test]
fn a_bound_that_holds_only_on_a_declared_domain() {
    // |∂(t·v²)/∂t| = v² ≤ 10·|v| exactly when |v| ≤ 10.
    let open = claims(&compile(SQUARE));
    let c = refuted(&open, "q.t");
    assert!(
        c.point.signals[0].abs() > 10.0,
        "a counterexample must lie outside |v| ≤ 10: {:?}",
        c.point
    );
    let bounded = claims(&compile(
        &SQUARE.replace("signals v;", "signals v in [-10, 10];"),
    ));
    for claim in &bounded.claims {
        let v = check(&bounded, claim, Budget::default());
        assert!(matches!(v.outcome, Outcome::Proved { .. }), "{v}");
    }
}
