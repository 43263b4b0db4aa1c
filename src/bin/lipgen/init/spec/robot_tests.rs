//! The controller's guarantees as tests: every bound proved, and the closed loop on the arm's
//! own model tracking its trajectory.

use lipschitz_ac::runtime::Manipulator;
use lipschitz_ac::verify::prove;

use your_crate::YourType;
use your_crate::closed_loop::run;

/// Every claim of the spec is proved (z3, after the falsifier found no counterexample).
#[test]
fn every_bound_is_proved() {
    prove(YourType::SPEC).assert_all_proved();
}

/// In closed loop the arm tracks q_d: finite, and over the second half of 10 s every joint's
/// |q̃| within twice its boundary layer's ε_i/λ_i (the smooth laws), else within 0.05 rad.
#[test]
fn the_arm_tracks_its_trajectory() {
    let r = run(10.0, YOUR_DT);
    assert!(r.diverged.is_none(), "the loop diverged: {r:?}");
    for (i, e) in r.tail.iter().enumerate() {
        let bound = match <YourType as Manipulator<YOUR_JOINTS>>::EPS {
            Some(eps) => 2.0 * eps[i] / <YourType as Manipulator<YOUR_JOINTS>>::LAMBDA[i],
            None => 0.05,
        };
        assert!(
            *e <= bound,
            "joint {}: max |q̃| = {e} > {bound}: {r:?}",
            i + 1
        );
    }
}
