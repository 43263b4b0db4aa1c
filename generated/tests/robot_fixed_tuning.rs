//! A robot's fixed tuning folds Λ, K_D and ε into the law's code; without it the law reads them
//! from the fields `lambda`, `kd` and `eps` and computes κ and the arc's constants (eq. 79, 84)
//! from ε at every call. At the spec's values the two are the same controller: `arm2_95_fixed`
//! (the spec of `arm2_95` generated with fixed tuning) and `arm2_95` give the same τ, rates,
//! estimates, s, s̄, V and rejected count, bit for bit, sample after sample — bad samples among
//! them, and q near q_d so that s is often inside the transition band.

use common::bad_value;
use lac_generated::arm2_95::Arm2Smooth;
use lac_generated::arm2_95_fixed::Arm2Smooth as Fixed;
use lac_runtime::Manipulator;
use proptest::prelude::*;

mod common;

/// The same number, NaN included.
fn same(a: f64, b: f64) -> bool {
    a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
}

fn all_same(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| same(*x, *y))
}

/// One sample: q, q̇ and q̈_d mostly moderate, sometimes bad; q_d and q̇_d within ±0.03 of q and
/// q̇ (s inside the band ε = 0.05 often), or far; and dt.
fn sample() -> impl Strategy<Value = ([f64; 10], f64)> {
    let value = prop_oneof![8 => -3.0..3.0f64, 1 => bad_value()];
    let offset = prop_oneof![3 => -0.03..0.03f64, 1 => -2.0..2.0f64];
    (
        proptest::array::uniform4(value.clone()),
        proptest::array::uniform4(offset),
        proptest::array::uniform2(value),
        1e-4..0.02f64,
    )
        .prop_map(|(x, d, a, dt)| {
            let mut v = [0.0; 10];
            v[..4].copy_from_slice(&x);
            for i in 0..4 {
                v[4 + i] = x[i] + d[i];
            }
            v[8..].copy_from_slice(&a);
            (v, dt)
        })
}

proptest! {
    #[test]
    fn fields_at_the_specs_values_compute_what_the_folded_law_does(
        samples in proptest::collection::vec(sample(), 1..150),
        theta in proptest::array::uniform11(0.0..2.0f64),
    ) {
        let (mut fields, mut fixed) = (Arm2Smooth::new(), Fixed::new());
        for (x, dt) in &samples {
            let j = |k: usize| [x[2 * k], x[2 * k + 1]];
            let [q, dq, qd, dqd, ddqd] = [j(0), j(1), j(2), j(3), j(4)];
            let args = (&q, &dq, &qd, &dqd, &ddqd);
            prop_assert!(all_same(
                &Manipulator::torque(&fixed, args.0, args.1, args.2, args.3, args.4),
                &Manipulator::torque(&fields, args.0, args.1, args.2, args.3, args.4),
            ));
            prop_assert!(all_same(
                &Manipulator::rates(&fixed, &q, &dq, &qd, &dqd, &ddqd),
                &Manipulator::rates(&fields, &q, &dq, &qd, &dqd, &ddqd),
            ));
            let [s1, sb1] = Manipulator::sliding(&fixed, &q, &dq, &qd, &dqd, &ddqd);
            let [s2, sb2] = Manipulator::sliding(&fields, &q, &dq, &qd, &dqd, &ddqd);
            prop_assert!(all_same(&s1, &s2) && all_same(&sb1, &sb2));
            prop_assert!(same(
                Manipulator::lyapunov(&fixed, &q, &dq, &qd, &dqd, &ddqd, &theta),
                Manipulator::lyapunov(&fields, &q, &dq, &qd, &dqd, &ddqd, &theta),
            ));
            prop_assert!(all_same(
                &Manipulator::step(&mut fixed, &q, &dq, &qd, &dqd, &ddqd, *dt),
                &Manipulator::step(&mut fields, &q, &dq, &qd, &dqd, &ddqd, *dt),
            ));
            prop_assert!(all_same(
                &Manipulator::estimates(&fixed),
                &Manipulator::estimates(&fields),
            ));
            prop_assert_eq!(fixed.rejected, fields.rejected);
        }
    }
}

/// `new` sets the fields to what the fixed law folds (the trait's constants, the spec's).
#[test]
fn the_fields_start_at_the_specs_values() {
    let c = Arm2Smooth::new();
    assert_eq!(c.lambda, <Fixed as Manipulator<2>>::LAMBDA);
    assert_eq!(c.kd, <Fixed as Manipulator<2>>::KD);
    assert_eq!(Some(c.eps), <Fixed as Manipulator<2>>::EPS);
    assert_eq!(c.lambda, [5.0, 5.0]);
    assert_eq!(c.kd, [10.0, 10.0]);
    assert_eq!(c.eps, [0.05, 0.05]);
}

/// The fields are read: ε doubled on joint 1 moves τ₁ at a state inside its band (with
/// estimates away from 0), and Λ, K_D doubled on joint 2 move s₂ and τ₂, while the other joint's s is the spec's.
#[test]
fn the_fields_are_read() {
    let (q, dq) = ([0.3, -0.2], [0.1, 0.4]);
    let (qd, dqd, ddqd) = ([0.302, -0.25], [0.11, 0.3], [0.5, -0.5]);
    // Estimates away from 0, so that Y_ε·â and σ·(W·β̂) (the terms ε enters) are not 0.
    let mut spec = Arm2Smooth::new();
    spec.set_estimates(&[0.3; 11]);
    let [s, _] = Manipulator::sliding(&spec, &q, &dq, &qd, &dqd, &ddqd);
    assert!(s[0].abs() < 0.05, "s₁ = {} inside the band", s[0]);
    let tau = Manipulator::torque(&spec, &q, &dq, &qd, &dqd, &ddqd);
    let mut wide = spec;
    wide.eps[0] = 0.1;
    let tau_wide = Manipulator::torque(&wide, &q, &dq, &qd, &dqd, &ddqd);
    assert!(
        (tau_wide[0] - tau[0]).abs() > 1e-6,
        "ε₁ moves τ₁: {tau:?} → {tau_wide:?}"
    );
    let mut stiff = spec;
    stiff.lambda[1] = 10.0;
    stiff.kd[1] = 20.0;
    let [s_stiff, _] = Manipulator::sliding(&stiff, &q, &dq, &qd, &dqd, &ddqd);
    assert_eq!(s_stiff[0], s[0]);
    let want = (dq[1] - dqd[1]) + 10.0 * (q[1] - qd[1]);
    assert!(
        (s_stiff[1] - want).abs() < 1e-15,
        "s₂ = {} ≠ {want}",
        s_stiff[1]
    );
    let tau_stiff = Manipulator::torque(&stiff, &q, &dq, &qd, &dqd, &ddqd);
    assert!(
        (tau_stiff[1] - tau[1]).abs() > 1e-6,
        "{tau:?} → {tau_stiff:?}"
    );
}
