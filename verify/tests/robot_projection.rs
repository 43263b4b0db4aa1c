//! Projection of a manipulator's estimates onto the declared parameter ranges: `step` keeps each
//! estimate in the box of its target (a_j and α_j for â_j, α̂_j; S and S² of the joint's θ for
//! β̂), with the true parameters inside their ranges the projected step never ends with a larger
//! V than the unprojected one, and the IR simulation projects as the emitted `step` does.

use lac_runtime::Manipulator;
use lac_verify::rng::Rng;
use lac_verify::simulate::arm::{self, ArmSetup};
use lac_verify::simulate::robot::{self, Hardware};

lac_macros::controller! {
    /// The paper's 2-DOF arm with (95), as `generated/specs/arm2_95.lac`, with a range for every
    /// parameter around its true value, and high gains so the estimates reach the ends.
    pub robot Arm2Ranged {
        joints 2;
        params a1 in [0, 0.01], a2 in [0.2, 0.3], a3 in [0, 0.05];
        inertia [[a2 + a3 + 2 * a1 * cos(q2), a3 + a1 * cos(q2)], [a3 + a1 * cos(q2), a3]];
        coriolis [[-a1 * sin(q2) * dq2, -a1 * sin(q2) * (dq1 + dq2)], [a1 * sin(q2) * dq1, 0]];
        alpha fc1 in [0, 1], fv1 in [0, 1], fc2 in [0, 1], fv2 in [0, 1];
        friction [fc1 * sgn(dq1) + fv1 * dq1, fc2 * sgn(dq2) + fv2 * dq2];
        theta d1 in [0, 4], w1 in [0, 40], d2 in [0, 4], w2 in [0, 40];
        nonlinear 1: [d1] * [sgn(dq1) * exp(-dq1^2 * w1)] bounds g: [{d1: 1}], h: [{w1: dq1^2}], hbar: 1;
        nonlinear 2: [d2] * [sgn(dq2) * exp(-dq2^2 * w2)] bounds g: [{d2: 1}], h: [{w2: dq2^2}], hbar: 1;
        lambda [5, 5];
        kd [10, 10];
        gains a [5, 5, 5], alpha [3, 3, 3, 3], beta [50, 50, 50, 50];
        law smooth(eps = [0.05, 0.05]);
        truth a1 = 0.0043, a2 = 0.2602, a3 = 0.0188, fc1 = 0.49, fv1 = 0.15, fc2 = 0.49, fv2 = 0.15,
            d1 = 3.5 - 0.49, w1 = 1 / 0.189^2, d2 = 3.5 - 0.49, w2 = 1 / 0.189^2;
        desired q1 = pi / 6 * (1 - cos(t)), q2 = pi / 4 * (1 - cos(t));
    }
}

/// Each estimate's box: â_j and α̂_j in their parameter's range (both ends), β̂_i1 ≤ S_i² and
/// β̂_i2 ≤ S_i with S_i = d_i + w_i ≤ 44 (the upper end only: their rates are ≥ 0).
const BOXES: [(f64, f64); 11] = [
    (0.0, 0.01),
    (0.2, 0.3),
    (0.0, 0.05),
    (0.0, 1.0),
    (0.0, 1.0),
    (0.0, 1.0),
    (0.0, 1.0),
    (f64::NEG_INFINITY, 44.0 * 44.0),
    (f64::NEG_INFINITY, 44.0),
    (f64::NEG_INFINITY, 44.0 * 44.0),
    (f64::NEG_INFINITY, 44.0),
];

#[test]
fn the_boxes_are_the_targets_ranges() {
    let c = lac_generator::robot::compile_str("SPEC", Arm2Ranged::SPEC)
        .unwrap_or_else(|d| panic!("{d}"));
    for (k, (&(lo, hi), &(want_lo, want_hi))) in c.law.projection.iter().zip(&BOXES).enumerate() {
        let lo = lo.unwrap_or(f64::NEG_INFINITY);
        let hi = hi.unwrap_or(f64::INFINITY);
        // Outward-rounded ends: at or just beyond the exact ones.
        let near = |x: f64, y: f64| x == y || (x - y).abs() <= 1e-12 * y.abs().max(1.0);
        assert!(
            near(lo, want_lo) && lo <= want_lo && near(hi, want_hi) && hi >= want_hi,
            "estimate {k}: [{lo}, {hi}], expected [{want_lo}, {want_hi}]"
        );
    }
}

/// Random states and periods drive every estimate against its ends; the projected step stays
/// in the boxes and never ends with a larger V than forward Euler without projection.
#[test]
fn estimates_stay_in_their_boxes_and_v_does_not_grow_by_projecting() {
    let mut rng = Rng::new(5);
    let mut c = Arm2Ranged::new();
    let theta = Arm2Ranged::TRUTH;
    let mut at_end = [[0usize; 2]; 11];
    for _ in 0..20_000 {
        let x: [[f64; 2]; 5] =
            std::array::from_fn(|_| std::array::from_fn(|_| rng.uniform(-2.0, 2.0)));
        let [q, dq, qd, dqd, ddqd] = x;
        let dt = rng.uniform(1e-3, 0.05);
        let before = Manipulator::estimates(&c);
        let rates = Manipulator::rates(&c, &q, &dq, &qd, &dqd, &ddqd);
        let mut unprojected = c;
        let free: [f64; 11] = std::array::from_fn(|k| before[k] + dt * rates[k]);
        Manipulator::set_estimates(&mut unprojected, &free);
        Manipulator::step(&mut c, &q, &dq, &qd, &dqd, &ddqd, dt);
        let after = Manipulator::estimates(&c);
        for (k, (&v, &(lo, hi))) in after.iter().zip(&BOXES).enumerate() {
            // The emitted ends are rounded outward, by at most an ulp or two.
            let slack = |x: f64| 1e-15 * x.abs().max(1.0);
            assert!(
                lo - slack(lo) <= v && v <= hi + slack(hi),
                "estimate {k} = {v} outside [{lo}, {hi}]"
            );
            at_end[k][0] += usize::from(free[k] < lo);
            at_end[k][1] += usize::from(free[k] > hi);
        }
        let v = |m: &Arm2Ranged| Manipulator::lyapunov(m, &q, &dq, &qd, &dqd, &ddqd, &theta);
        let (vp, vu) = (v(&c), v(&unprojected));
        assert!(
            vp <= vu + 1e-12 * vu.abs(),
            "V {vp} > {vu} without projection"
        );
    }
    // Both ends of â and α̂ were hit, and the upper end of every β̂.
    for (k, [low, high]) in at_end.iter().enumerate() {
        assert!(*high > 10, "estimate {k}: upper end reached {high} times");
        if k < 7 {
            assert!(*low > 10, "estimate {k}: lower end reached {low} times");
        }
    }
}

#[test]
fn the_ir_simulation_projects_as_the_emitted_step_does() {
    let c = lac_generator::robot::compile_str("SPEC", Arm2Ranged::SPEC)
        .unwrap_or_else(|d| panic!("{d}"));
    let (dt, t_end) = (1e-4, 2.0);
    let ir = arm::simulate(&c, &ArmSetup::of_spec(&c, dt, t_end)).unwrap();
    let desired = |t: f64| {
        let [q, dq, ddq] = Arm2Ranged::desired(t);
        [q.data.0[0], dq.data.0[0], ddq.data.0[0]]
    };
    let mut ctl = Arm2Ranged::new();
    let run = robot::simulate(
        &mut ctl,
        &Arm2Ranged::TRUTH,
        desired,
        dt,
        t_end,
        4,
        Hardware::default(),
        1,
    );
    assert!(ir.diverged.is_none() && run.diverged.is_none());
    assert_eq!(ir.t.len(), run.t.len());
    let mut projected = 0;
    // The IR run records the estimates a sample acts on, the compiled one those its `step`
    // leaves: sample k + 1 of the first against sample k of the second.
    for k in 0..ir.t.len() - 1 {
        for (j, (a, b)) in ir.estimates.iter().zip(&run.estimates).enumerate() {
            let (a, b) = (a[k + 1], b[k]);
            assert!(
                (a - b).abs() <= 1e-9 * (1.0 + b.abs()),
                "estimate {j} at {}: {a} vs {b}",
                ir.t[k]
            );
            let end = |x: f64| (b - x).abs() <= 1e-15 * x.abs().max(1.0);
            projected += usize::from(j < 7 && (end(BOXES[j].0) || end(BOXES[j].1)));
        }
    }
    assert!(projected > 100, "the boxes bind ({projected} samples)");
}

#[test]
fn a_true_value_outside_its_range_is_an_error_at_the_value() {
    let spec = Arm2Ranged::SPEC.replace("a2 = 0.2602", "a2 = 0.4");
    let d = match lac_generator::robot::compile_str("r.lac", &spec) {
        Ok(_) => panic!("compiled"),
        Err(d) => d,
    };
    assert!(
        d.items
            .iter()
            .any(|(_, _, m)| m
                .contains("the true `a2` = 0.4 is outside its declared range [0.2, 0.3]")),
        "{d}"
    );
}
