//! Every controller in `generated/` against an independent evaluation of its law
//! (`lac_verify::reference`, DESIGN.md's table applied pointwise to the spec's terms) at 1000
//! random points each: signals, error (often inside the boundary layer), estimates and gains.
//! Tolerance: |emitted − reference| ≤ 1e-12·max(1, |reference|) for f64, 1e-4 for f32.

use lac_generated::*;
use lac_runtime::Controller;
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
    let ns = C::Signals::default().as_ref().len();
    let n = C::Estimates::default().as_ref().len();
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
            let mut xs = C::Signals::default();
            let mut es = C::Estimates::default();
            let mut gs = C::Estimates::default();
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
            // step = control now, then forward Euler on the rates.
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
                let want_after = before + dt * r;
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

#[test]
fn stribeck_53_f32_matches_reference() {
    compare::<stribeck_53_f32::StribeckShaftF32>(1e-4, f64::from, |x| x as f32);
}
