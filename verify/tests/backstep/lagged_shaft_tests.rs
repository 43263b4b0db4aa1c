//! Example 2 of docs/backstepping.md: the shaft of §2.8 behind an actuator lag (T_a = 10 ms),
//! `generated/specs/backstep_lagged_shaft.lac`. The Stribeck friction enters v̇, one integrator
//! away from u.

use lac_generator::backstep::design::Mutation;
use lac_verify::checks::backstep::{Allowance, ChainLaw, DesignLaw, closed_loop, pointwise};

use crate::lagged_shaft_emitted::LaggedShaft;
use crate::{assert_fresh, compile_spec, spec, with_emitted_law};

const FILE: &str = "backstep_lagged_shaft.lac";

/// The 2-DOF arm's joint friction of §2.8 (F_C, F_S, F_v) and w = 1 (v_s = 0.189).
pub const THETA: [f64; 4] = [0.49, 3.5, 0.15, 1.0];

fn allowance() -> Allowance {
    Allowance::of(&compile_spec(&spec(FILE), Mutation::None))
}

#[test]
fn emitted_controller_is_fresh() {
    assert_fresh(FILE);
}

#[test]
fn every_claim_is_proved() {
    let report = lac_verify::prove(LaggedShaft::SPEC);
    for name in ["v.fc", "v.fs", "v.fv", "v.w"] {
        assert!(report.verdict(name).is_some(), "{name}: {report:?}");
    }
    report.assert_all_proved();
}

#[test]
fn a_bound_of_the_stribeck_weight_too_small_is_refuted() {
    // 28·v²·e^(−14v²)·5 exceeds 100·v²/(1 + 14v²) for small v.
    let wrong = spec(FILE).replace("w: 140 * v^2", "w: 100 * v^2");
    assert_ne!(wrong, spec(FILE));
    let v = lac_verify::prove(&wrong);
    assert!(v.verdict("v.w").expect("w's claim").outcome.is_refuted());
}

#[test]
fn emitted_step_meets_the_pointwise_bound() {
    let a = allowance();
    let checked = with_emitted_law!(LaggedShaft, 3, 4, |law: &ChainLaw| pointwise(
        law, &a, 2000, 1.5, 3
    ));
    assert_eq!(checked.map_err(|v| format!("{v:?}")), Ok(2000));
}

#[test]
fn a_flipped_partial_or_a_dropped_estimate_term_is_caught() {
    for mutation in [
        Mutation::FlipPartial { level: 2, state: 1 },
        Mutation::DropEstimateTerm { level: 2 },
    ] {
        let c = compile_spec(&spec(FILE), mutation);
        let a = Allowance::of(&c);
        let d = DesignLaw(&c);
        let errors = |x: &[f64], t: f64, hat: &[f64]| d.errors(x, t, hat);
        let control = |x: &[f64], t: f64, hat: &[f64]| d.control(x, t, hat);
        let rates = |x: &[f64], t: f64, hat: &[f64]| d.rates(x, t, hat);
        let dynamics = |x: &[f64], th: &[f64], u: f64| d.dynamics(x, th, u);
        let law = ChainLaw {
            errors: &errors,
            control: &control,
            rates: &rates,
            dynamics: &dynamics,
        };
        assert!(
            pointwise(&law, &a, 2000, 1.5, 3).is_err(),
            "{mutation:?} passed the check"
        );
    }
}

#[test]
fn the_closed_loop_stays_within_the_lyapunov_bound() {
    let a = allowance();
    let run = with_emitted_law!(LaggedShaft, 3, 4, |law: &ChainLaw| closed_loop(
        law,
        &a,
        &[1.0, 0.0, 0.0],
        &[0.0; 4],
        &THETA,
        20.0,
        1e-4
    ));
    assert!(run.worst_excess <= 1e-9, "{run:?}");
    assert!(run.final_z1 <= run.ultimate, "{run:?}");
    // Measured: |x(20 s)| = 0.266, far inside the bound √(2c/λ) = 12.95 (σ = 0.1 makes λ small).
    assert!(run.final_z1 < 0.3, "{run:?}");
}
