//! The controller's guarantees as tests: every bound proved, Lemmas 1–5 at random states, and
//! the closed loop on the spec's own plant.

use lipschitz_ac::verify::{lemma_tests, prove};

use your_crate::YourType;
use your_crate::closed_loop::run;

/// Every bound of the spec is proved (z3, after the falsifier found no counterexample).
#[test]
fn every_bound_is_proved() {
    prove(YourType::SPEC).assert_all_proved();
}

lemma_tests!(lemmas_hold_at_random_states, YourType);

/// In closed loop on the plant block, the loop stays finite and (smooth law) e enters its
/// boundary layer and stays within 5% of it over the last quarter of 20 s.
#[test]
fn the_closed_loop_settles() {
    let r = run(20.0, 1e-3);
    assert!(r.diverged.is_none(), "the loop diverged: {r:?}");
    if let Some(eps) = r.eps {
        assert!(r.entered.is_some(), "e never entered |e| ≤ ε: {r:?}");
        assert!(r.tail <= 1.05 * eps, "max |e| over the last 5 s: {r:?}");
    }
}
