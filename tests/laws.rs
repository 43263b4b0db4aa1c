//! Every controller in `generated/` against an independent evaluation of its law
//! (`lac_verify::reference`, DESIGN.md's table applied pointwise to the spec's terms) at 1000
//! random points each: signals, error (often inside the boundary layer), estimates and gains;
//! and an inline controller with a parameter in several linear terms (one estimate).
//! Tolerance: |emitted − reference| ≤ 1e-12·max(1, |reference|) for f64, 1e-4 for f32.

use lac_generated::*;
use lac_runtime::{Controller, Zeroed};
use proptest::collection::vec;
use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * b.abs().max(1.0)
}

/// Compares `control` and `rates` of `C` with the reference law of `C::SPEC`.
fn compare<C>(tol: f64, to_f64: fn(C::Real) -> f64, from_f64: fn(f64) -> C::Real)
where
    C: Controller + Default,
{
    let compiled = lac_generator::compile_str("SPEC", C::SPEC).unwrap_or_else(|d| panic!("{d}"));
    let ns = C::Signals::zeroed().as_ref().len();
    let n = C::Estimates::zeroed().as_ref().len();
    assert_eq!(n, compiled.law.estimates.len());
    let error = prop_oneof![-0.2..0.2f64, -5.0..5.0f64];
    let strategy = (
        vec(-4.0..4.0f64, ns),
        error,
        vec(-3.0..3.0f64, n),
        vec(0.1..10.0f64, n),
    );
    let mut runner = TestRunner::new(Config {
        cases: 1000,
        failure_persistence: None,
        ..Config::default()
    });
    runner
        .run(&strategy, |(x, e, est, gains)| {
            let mut c = C::default();
            let mut xs = C::Signals::zeroed();
            let mut es = C::Estimates::zeroed();
            let mut gs = C::Estimates::zeroed();
            for (d, s) in xs.as_mut().iter_mut().zip(&x) {
                *d = from_f64(*s);
            }
            for (d, s) in es.as_mut().iter_mut().zip(&est) {
                *d = from_f64(*s);
            }
            for (d, s) in gs.as_mut().iter_mut().zip(&gains) {
                *d = from_f64(*s);
            }
            c.set_estimates(&es);
            c.set_gains(&gs);
            let eps = c.eps().map_or(f64::NAN, to_f64);
            // The reference sees exactly the values the controller sees.
            let xr: Vec<f64> = xs.as_ref().iter().map(|&v| to_f64(v)).collect();
            let er: Vec<f64> = es.as_ref().iter().map(|&v| to_f64(v)).collect();
            let gr: Vec<f64> = gs.as_ref().iter().map(|&v| to_f64(v)).collect();
            let er_e = to_f64(from_f64(e));
            let want = lac_verify::reference::law(&compiled.model, &xr, er_e, &er, &gr, eps);
            let u = to_f64(c.control(&xs, from_f64(e)));
            prop_assert!(
                close(u, want.control, tol),
                "u = {u}, reference {} at x = {xr:?}, e = {er_e}",
                want.control
            );
            let rates = c.rates(&xs, from_f64(e));
            for (k, (&got, &w)) in rates.as_ref().iter().zip(&want.rates).enumerate() {
                let got = to_f64(got);
                prop_assert!(
                    close(got, w, tol),
                    "rate {k} = {got}, reference {w} at x = {xr:?}, e = {er_e}"
                );
            }
            // step = control now, then forward Euler on the rates, projected into each
            // estimate's box (the boxes themselves are checked against the targets in
            // generator/tests/ranges.rs).
            let dt = 1e-3;
            let u_step = to_f64(c.step(&xs, from_f64(e), from_f64(dt)));
            prop_assert!(close(u_step, u, tol));
            for (k, (&after, (&before, &r))) in c
                .estimates()
                .as_ref()
                .iter()
                .zip(er.iter().zip(&want.rates))
                .enumerate()
            {
                let (lo, hi) = compiled.law.projection[k];
                let want_after = (before + dt * r)
                    .max(lo.unwrap_or(f64::NEG_INFINITY))
                    .min(hi.unwrap_or(f64::INFINITY));
                prop_assert!(
                    close(to_f64(after), want_after, tol),
                    "estimate {k} after step: {} vs {want_after}",
                    to_f64(after)
                );
            }
            Ok(())
        })
        .unwrap();
}

fn id(x: f64) -> f64 {
    x
}

macro_rules! law_tests {
    ($($name:ident: $ty:ty),* $(,)?) => {$(
        #[test]
        fn $name() {
            compare::<$ty>(1e-12, id, id);
        }
    )*};
}

law_tests! {
    stribeck_52_matches_reference: stribeck_52::StribeckShaftSign,
    stribeck_53_matches_reference: stribeck_53::StribeckShaft,
    stribeck_55_matches_reference: stribeck_55::StribeckShaftReparam,
    stribeck_56_matches_reference: stribeck_56::StribeckShaftCoulomb,
    lp_34_matches_reference: lp_34::LpPlantSign,
    lp_35_matches_reference: lp_35::LpPlantSmooth,
    full_lipschitz_matches_reference: full_lipschitz::FullLipschitz,
}

lipschitz_ac::controller! {
    /// One parameter in several linear terms: `a` in two unlabeled ones (one estimate, its
    /// regressor v − w²), `b` in two unlabeled ones and a Lipschitz term, and `a` again in a
    /// labeled term (an estimate of its own).
    pub controller RepeatedLinear {
        signals v, w;
        error e: rate 2, known v * w;
        params a, b >= 0, c;
        linear a * v + b * w;
        linear c * v - a * w^2;
        lipschitz fr: b * tanh(v) bounds {b: 1};
        linear drag: a * sin(v);
        linear b * v * w;
        law smooth(eps = 0.1);
    }
}

/// The reference merges repeated linear parameters as the generator does: the same five
/// estimates in the same order, and the same law.
#[test]
fn repeated_linear_parameters_match_reference() {
    assert_eq!(
        RepeatedLinear::ESTIMATES,
        ["a_hat", "b_hat", "c_hat", "fr_b_hat", "drag_a_hat"],
        "one estimate per parameter of the unlabeled linear terms"
    );
    let compiled = lac_generator::compile_str("SPEC", RepeatedLinear::SPEC).unwrap();
    // At v = 1, w = 2, e = 1 (outside the layer: e_ε = 0.9), estimates 1…5, gains 1:
    // â' = (v − w²)·e_ε, b̂' = (w + v·w)·e_ε, ĉ' = v·e_ε, θ̂[b]' = |e_ε|, â_drag' = sin(v)·e_ε.
    let want = lac_verify::reference::law(
        &compiled.model,
        &[1.0, 2.0],
        1.0,
        &[1.0, 2.0, 3.0, 4.0, 5.0],
        &[1.0; 5],
        0.1,
    );
    let ee = 0.9;
    let rates = [-3.0 * ee, 4.0 * ee, ee, ee, 1f64.sin() * ee];
    for (k, (got, w)) in want.rates.iter().zip(rates).enumerate() {
        assert!((got - w).abs() < 1e-12, "rate {k}: {got} vs {w}");
    }
    assert_eq!(want.rates.len(), 5);
    // u = −v·w − â·(v − w²) − b̂·(w + v·w) − ĉ·v − â_drag·sin(v) − sat(e/ε)·θ̂[b].
    let u = -2.0 + 3.0 - 2.0 * 4.0 - 3.0 - 5.0 * 1f64.sin() - 4.0;
    assert!((want.control - u).abs() < 1e-12, "{} vs {u}", want.control);
    compare::<RepeatedLinear>(1e-12, id, id);
}

#[test]
fn stribeck_53_f32_matches_reference() {
    compare::<stribeck_53_f32::StribeckShaftF32>(1e-4, f64::from, |x| x as f32);
}
