//! The controller's guarantees as tests: every bound proved, Lemmas 1–5 at random states, and
//! the closed loop into its boundary layer.

use lipschitz_ac::verify::{lemma_tests, prove};

use your_crate::StribeckShaft;
use your_crate::closed_loop::run;

/// Every bound of the spec is proved (z3, after the falsifier found no counterexample).
#[test]
fn every_bound_is_proved() {
    prove(StribeckShaft::SPEC).assert_all_proved();
}

lemma_tests!(lemmas_hold_at_random_states, StribeckShaft);

/// In closed loop, e enters |e| ≤ ε and stays within 5% of it over the last quarter.
#[test]
fn the_error_enters_its_boundary_layer() {
    let r = run(20.0, 1e-3);
    assert!(r.entered.is_some(), "e never entered |e| ≤ ε: {r:?}");
    assert!(r.tail <= 1.05 * r.eps, "max |e| over the last 5 s: {r:?}");
}
