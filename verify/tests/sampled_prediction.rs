//! The predicted largest period of the sampled-data check — the discrete-time linearisation of
//! the zero-order-hold loop along the runs (`sampled::predict`), made as `lipgen verify --dt`
//! makes it, from the runs of a period that passes — against the simulated largest period that
//! passes, on the Stribeck shaft (53) and the 2-DOF arm (95): never above the simulated limit,
//! and within a factor of [`FACTOR`] below it. Measured: the shaft 5× below, the arm 2.3× below
//! with this test's 2 scenarios of 4 s (16× with the command line's 4 of 10 s, 17.8 µs).
//! Inside the boundary layer the law's slope is steep and the linearised loop is unstable at
//! such periods, but the layer bounds the ringing, which the check's criteria accept and a
//! linearisation cannot see (the design notes' T ≲ 20 µs for (95) is the same figure).

use lac_verify::simulate::sampled::{self, Options, Spec};

/// How far below the simulated limit the prediction may be.
const FACTOR: f64 = 20.0;

const ARM: &str = include_str!("../../generated/specs/arm2_95.lac");
const SHAFT: &str = include_str!("../../generated/specs/stribeck_53.lac");

/// The prediction (from the largest passing period's runs) and the simulated bracket,
/// searched from `dt` as the command line does.
fn both(spec: Spec, dt: f64, opts: &Options) -> (f64, f64, f64) {
    let at = sampled::check(spec, dt, None, opts).unwrap();
    let known = [(dt, at.passed())];
    let (lo, hi) = sampled::max_dt_from(spec, None, dt, 2.0, &known, opts, |_| {}).unwrap();
    let (lo, hi) = (
        lo.expect("some period passes"),
        hi.expect("some period fails"),
    );
    let healthy = sampled::check(spec, lo, None, opts).unwrap();
    assert!(healthy.passed());
    let predicted = sampled::predict(spec, &healthy, opts)
        .unwrap()
        .expect("a period the linearisation holds");
    (predicted, lo, hi)
}

fn within(what: &str, predicted: f64, lo: f64, hi: f64) {
    println!("{what}: predicted {predicted:.4e} s, simulated between {lo:.4e} and {hi:.4e} s");
    assert!(
        predicted <= hi && predicted >= lo / FACTOR,
        "{what}: predicted {predicted:e}, simulated [{lo:e}, {hi:e}]"
    );
}

#[test]
fn the_shafts_predicted_period_is_within_the_factor_of_the_simulated_one() {
    let c = lac_generator::compile_str("stribeck_53.lac", SHAFT).unwrap_or_else(|d| panic!("{d}"));
    let (p, lo, hi) = both(Spec::Controller(&c), 1e-3, &Options::default());
    within("stribeck_53", p, lo, hi);
}

#[test]
fn the_arms_predicted_period_is_within_the_factor_of_the_simulated_one() {
    let c = lac_generator::robot::compile_str("arm2_95.lac", ARM).unwrap_or_else(|d| panic!("{d}"));
    let opts = Options {
        t_end: Some(4.0),
        scenarios: 2,
        ..Options::default()
    };
    let (p, lo, hi) = both(Spec::Robot(&c), 1e-3, &opts);
    within("arm2_95", p, lo, hi);
}
