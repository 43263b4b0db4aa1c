//! Example 3 of docs/backstepping.md: a third-order chain with an NP term at each level,
//! `generated/specs/backstep_third.lac`; from n = 3 on the tuning functions' correction terms
//! appear.

use lac_generator::backstep::design::Mutation;
use lac_verify::checks::backstep::{Allowance, ChainLaw, DesignLaw, closed_loop, pointwise};

use crate::third_order_emitted::ThirdOrder;
use crate::{assert_fresh, compile_spec, spec, with_emitted_law};

const FILE: &str = "backstep_third.lac";

/// The true (a, b).
const THETA: [f64; 2] = [0.4, 0.8];

fn allowance() -> Allowance {
    Allowance::of(&compile_spec(&spec(FILE), Mutation::None))
}

#[test]
fn emitted_controller_is_fresh() {
    assert_fresh(FILE);
}

#[test]
fn every_claim_is_proved() {
    let report = lac_verify::prove(ThirdOrder::SPEC);
    for name in ["x1.a", "x1.b", "x2.a", "x3.b", "input: b(x) > 0"] {
        assert!(report.verdict(name).is_some(), "{name}: {report:?}");
    }
    report.assert_all_proved();
}

#[test]
fn emitted_step_meets_the_pointwise_bound() {
    let a = allowance();
    let checked = with_emitted_law!(ThirdOrder, 3, 2, |law: &ChainLaw| pointwise(
        law, &a, 1500, 1.5, 11
    ));
    assert_eq!(checked.map_err(|v| format!("{v:?}")), Ok(1500));
}

#[test]
fn a_wrong_partial_or_a_dropped_term_at_the_last_level_is_caught() {
    for mutation in [
        Mutation::FlipPartial { level: 2, state: 0 },
        Mutation::FlipPartial { level: 2, state: 1 },
        Mutation::DropTimeTerm { level: 2 },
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
            pointwise(&law, &a, 1500, 1.5, 11).is_err(),
            "{mutation:?} passed the check"
        );
    }
}

#[test]
fn the_closed_loop_stays_within_the_lyapunov_bound() {
    let a = allowance();
    let run = with_emitted_law!(ThirdOrder, 3, 2, |law: &ChainLaw| closed_loop(
        law,
        &a,
        &[0.5, 0.0, 0.0],
        &[0.0; 2],
        &THETA,
        20.0,
        1e-4
    ));
    assert!(run.worst_excess <= 1e-9, "{run:?}");
    assert!(run.final_z1 <= run.ultimate, "{run:?}");
    // Measured: |z₁(20 s)| = 0.110, far inside √(2c/λ) = 3.46.
    assert!(run.final_z1 < 0.15, "{run:?}");
}
