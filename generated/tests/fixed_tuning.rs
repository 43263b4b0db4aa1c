//! Fixed tuning changes where the gains, ε and the limit live (associated constants the
//! compiler folds into `step`), not what the controller computes: `stribeck_53_fixed` (the
//! spec of `stribeck_53` generated with fixed tuning) and `stribeck_53` give the same u, the
//! same estimates, rates, V and rejected count, bit for bit, sample after sample — bad samples
//! (NaN, ±∞, spikes up to f64::MAX) among them. Its gains cannot be changed at run time.

use common::bad_value;
use lac_generated::stribeck_53::StribeckShaft;
use lac_generated::stribeck_53_fixed::StribeckShaft as Fixed;
use lac_runtime::Controller;
use proptest::prelude::*;

mod common;

/// The same number, NaN included.
fn same(a: f64, b: f64) -> bool {
    a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
}

/// A sample: mostly moderate (e often inside the boundary layer), sometimes a bad value.
fn sample() -> impl Strategy<Value = (f64, f64, f64)> {
    let value = prop_oneof![8 => -4.0..4.0f64, 1 => -0.1..0.1f64, 1 => bad_value()];
    (value.clone(), value, 1e-4..0.05f64)
}

proptest! {
    #[test]
    fn fixed_tuning_computes_what_the_fields_do(
        samples in proptest::collection::vec(sample(), 1..200),
        theta in proptest::array::uniform4(0.0..4.0f64),
    ) {
        let (mut tunable, mut fixed) = (StribeckShaft::new(), Fixed::new());
        for &(v, e, dt) in &samples {
            prop_assert!(same(fixed.control(v, e), tunable.control(v, e)));
            for (a, b) in fixed.rates(v, e).iter().zip(tunable.rates(v, e)) {
                prop_assert!(same(*a, b));
            }
            prop_assert!(same(fixed.step(v, e, dt), tunable.step(v, e, dt)));
            let (a, b) = (Controller::estimates(&fixed), Controller::estimates(&tunable));
            for (x, y) in a.iter().zip(b) {
                prop_assert!(same(*x, y));
            }
            prop_assert!(same(fixed.lyapunov(e, &theta), tunable.lyapunov(e, &theta)));
            prop_assert_eq!(fixed.rejected, tunable.rejected);
        }
    }
}

#[test]
fn the_fixed_tuning_is_the_specs() {
    let (tunable, fixed) = (StribeckShaft::new(), Fixed::new());
    assert_eq!(fixed.gains(), tunable.gains());
    assert_eq!(Controller::eps(&fixed), Controller::eps(&tunable));
    assert_eq!(Fixed::GUARD, tunable.guard);
    assert_eq!(Fixed::EPS, tunable.eps);
}

#[test]
fn setting_the_fixed_gains_is_allowed() {
    let mut fixed = Fixed::new();
    let gains = fixed.gains();
    fixed.set_gains(&gains);
}

#[test]
#[should_panic(expected = "fixed at generation")]
fn other_gains_are_refused() {
    let mut fixed = Fixed::new();
    fixed.set_gains(&[2.0, 1.0, 1.0]);
}
