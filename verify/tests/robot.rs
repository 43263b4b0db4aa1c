//! Robot laws against their model (§4): pointwise V' ≤ −s̄ᵀK_D s̄ with the true H and C, the
//! corrected sign +f_N(x, 0) against the paper's −f_N(x, 0), Theorem 6's ultimate bound in
//! closed loop, the friction bounds proved, and what Y_ε's ċ ≈ 0 costs inside the band on the
//! 2-DOF arm and on a 3-link arm with gravity.

use lac_generated::{arm2_89::Arm2Scalar, arm2_95::Arm2Smooth, arm2_97::Arm2Lp};
use lac_runtime::Manipulator;
use lac_verify::simulate::robot::{Hardware, pointwise, simulate};

/// The arm's true parameters without the Stribeck part (d_i = 0, so f_N = 0).
fn without_stribeck() -> [f64; 11] {
    let mut t = Arm2Lp::TRUTH;
    t[7] = 0.0;
    t[9] = 0.0;
    t
}

#[test]
fn lp_baseline_decreases_v_when_friction_is_linear_and_not_otherwise() {
    let r = pointwise(&Arm2Lp::new(), &without_stribeck(), 4000, 5.0, 3);
    assert!(
        r.violation.is_none(),
        "(97) with f_N = 0: {:?}",
        r.violation
    );
    // With the Stribeck friction, which (97) does not model, the inequality fails somewhere.
    let r = pointwise(&Arm2Lp::new(), &Arm2Lp::TRUTH, 4000, 5.0, 3);
    assert!(r.violation.is_some(), "(97) cannot dominate f_N");
}

#[test]
fn continuous_laws_decrease_v_outside_the_transition_band() {
    let r = pointwise(&Arm2Smooth::new(), &Arm2Smooth::TRUTH, 4000, 5.0, 4);
    assert!(r.violation.is_none(), "(95): {:?}", r.violation);
    assert!(r.band_points > 100, "the samples reach the transition band");
    let r89 = pointwise(&Arm2Scalar::new(), &Arm2Scalar::TRUTH, 4000, 5.0, 5);
    assert!(r89.violation.is_none(), "(89): {:?}", r89.violation);
    // What ċ ≈ 0 costs inside the band, measured (docs/robots.md reports it).
    println!(
        "2-DOF: ċ ≈ 0 costs at most {:.3e} (95) and {:.3e} (89) in V' + s̄ᵀK_D s̄ inside the band",
        r.band_cost, r89.band_cost
    );
}

macro_rules! arm3 {
    ($name:ident [$($law:tt)*] $($extra:tt)*) => {
        lac_macros::controller! {
            pub robot $name {
    joints 3;
    params a1, a2, a3, a4, a5, a6, a7, a8, a9;
    inertia [[a1 + 2*a4*cos(q2) + 2*a5*cos(q2 + q3) + 2*a6*cos(q3), a2 + a4*cos(q2) + a5*cos(q2 + q3) + 2*a6*cos(q3), a3 + a5*cos(q2 + q3) + a6*cos(q3)],
             [a2 + a4*cos(q2) + a5*cos(q2 + q3) + 2*a6*cos(q3), a2 + 2*a6*cos(q3), a3 + a6*cos(q3)],
             [a3 + a5*cos(q2 + q3) + a6*cos(q3), a3 + a6*cos(q3), a3]];
    coriolis [[-a4*dq2*sin(q2) - a5*dq2*sin(q2 + q3) - a5*dq3*sin(q2 + q3) - a6*dq3*sin(q3),
               -a4*dq1*sin(q2) - a4*dq2*sin(q2) - a5*dq1*sin(q2 + q3) - a5*dq2*sin(q2 + q3) - a5*dq3*sin(q2 + q3) - a6*dq3*sin(q3),
               (a5*sin(q2 + q3) + a6*sin(q3))*(-dq1 - dq2 - dq3)],
              [-a6*dq3*sin(q3) + dq1*(a4*sin(q2) + a5*sin(q2 + q3)), -a6*dq3*sin(q3), a6*(-dq1 - dq2 - dq3)*sin(q3)],
              [a6*dq2*sin(q3) + dq1*(a5*sin(q2 + q3) + a6*sin(q3)), a6*(dq1 + dq2)*sin(q3), 0]];
    gravity [a7*cos(q1) + a8*cos(q1 + q2) + a9*cos(q1 + q2 + q3), a8*cos(q1 + q2) + a9*cos(q1 + q2 + q3), a9*cos(q1 + q2 + q3)];
    alpha fc1, fv1, fc2, fv2, fc3, fv3;
    friction [fc1 * sgn(dq1) + fv1 * dq1, fc2 * sgn(dq2) + fv2 * dq2, fc3 * sgn(dq3) + fv3 * dq3];
    theta d1 >= 0, w1 >= 0, d2 >= 0, w2 >= 0, d3 >= 0, w3 >= 0;
    nonlinear 1: [d1] * [sgn(dq1) * exp(-dq1^2 * w1)] bounds g: [{d1: 1}], h: [{w1: dq1^2}], hbar: 1;
    nonlinear 2: [d2] * [sgn(dq2) * exp(-dq2^2 * w2)] bounds g: [{d2: 1}], h: [{w2: dq2^2}], hbar: 1;
    nonlinear 3: [d3] * [sgn(dq3) * exp(-dq3^2 * w3)] bounds g: [{d3: 1}], h: [{w3: dq3^2}], hbar: 1;
    lambda [5, 5, 5];
    kd [10, 10, 10];
    gains a [5, 5, 5, 5, 5, 5, 5, 5, 5], alpha [3, 3, 3, 3, 3, 3], beta [50, 50, 50, 50, 50, 50];
    $($law)*
    truth a1 = 1.061667, a2 = 0.27, a3 = 0.03, a4 = 0.35, a5 = 0.075, a6 = 0.06,
        a7 = 17.1675, a8 = 6.867, a9 = 1.4715,
        fc1 = 0.49, fv1 = 0.15, fc2 = 0.49, fv2 = 0.15, fc3 = 0.49, fv3 = 0.15,
        d1 = 3.01, w1 = 28, d2 = 3.01, w2 = 28, d3 = 3.01, w3 = 28;
    $($extra)*
            }
        }
    };
}

mod arm3 {
    arm3!(Arm3Gravity [law smooth(eps = [0.05, 0.05, 0.05]);]);
    arm3!(Arm3GravityScalar [law smooth(eps = [0.05, 0.05, 0.05]);] estimator scalar;);
    arm3!(Arm3Layer [law layer(eps = [0.05, 0.05, 0.05], gamma = [10, 10, 10], gamma_h = [100, 100, 100]);]);
    arm3!(Arm3LayerScalar [law layer(eps = [0.05, 0.05, 0.05], gamma = [10, 10, 10], gamma_h = [100, 100, 100]);] estimator scalar;);
}
use arm3::{Arm3Gravity, Arm3GravityScalar, Arm3Layer, Arm3LayerScalar};

#[test]
fn the_three_link_spec_is_the_file() {
    let norm = |s: &str| {
        s.parse::<proc_macro2::TokenStream>()
            .expect("tokens")
            .to_string()
    };
    assert_eq!(
        norm(Arm3Gravity::SPEC),
        norm(include_str!("specs/arm3_gravity.lac"))
    );
    assert_eq!(
        norm(Arm3Layer::SPEC),
        norm(include_str!("specs/arm3_gravity_layer.lac"))
    );
}

/// The 3-link arm's truth without gravity (a7 = a8 = a9 = 0).
fn without_gravity() -> [f64; 21] {
    let mut t = Arm3Gravity::TRUTH;
    t[6..9].fill(0.0);
    t
}

/// A measurement, not a proof of the law: (95) and (89) keep V' ≤ −s̄ᵀK_D s̄ on the 3-link arm
/// wherever ċ does not enter V_ε', and inside the band the ċ ≈ 0 of Y_ε fails it by a wide
/// margin (docs/robots.md reports the numbers; the generator's `robot::law` says why the static
/// layer has no exact q̈-free law, and `law layer` below is the one that is exact).
#[test]
fn on_a_three_link_arm_with_gravity_c_dot_zero_fails_inside_the_band() {
    for (name, theta) in [
        ("gravity", Arm3Gravity::TRUTH),
        ("no gravity", without_gravity()),
    ] {
        let r = pointwise(&Arm3Gravity::new(), &theta, 4000, 5.0, 7);
        assert!(r.violation.is_none(), "(95), {name}: {:?}", r.violation);
        assert!(r.band_points > 100, "the samples reach the band");
        let r89 = pointwise(&Arm3GravityScalar::new(), &theta, 4000, 5.0, 8);
        assert!(r89.violation.is_none(), "(89), {name}: {:?}", r89.violation);
        println!(
            "3-link, {name}: ċ ≈ 0 costs at most {:.3e} (95) and {:.3e} (89) in V' + s̄ᵀK_D s̄ inside the band ({} and {} of 4000 states there)",
            r.band_cost, r89.band_cost, r.band_points, r89.band_points
        );
        // What is true today: the gap is not covered.
        assert!(
            r.band_cost > 1.0,
            "(95), {name}: ċ ≈ 0 costs {}",
            r.band_cost
        );
    }
}

/// The dynamic boundary layer closes the gap: on the same 3-link arm, at the same states,
/// V' ≤ −s̄ᵀK_D s̄ holds everywhere, inside the band included, with and without gravity, for the
/// full and the scalar estimator (the layer states u are drawn at random like the estimates).
#[test]
fn on_a_three_link_arm_with_gravity_the_layer_holds_inside_the_band() {
    // Without the Stribeck part (θ = 0) the friction estimates' slack |s̄_i|·w_i·β*_i is 0 too,
    // so V' + s̄ᵀK_D s̄ is the layer's own −(γ_h/γ)·Σ k_i u_i z_i(u_i) and nothing hides a wrong term.
    let mut no_stribeck = Arm3Layer::TRUTH;
    no_stribeck[15..].fill(0.0);
    for (name, theta) in [
        ("gravity", Arm3Layer::TRUTH),
        ("no gravity", without_gravity()),
        ("gravity, no Stribeck", no_stribeck),
    ] {
        let r = pointwise(&Arm3Layer::new(), &theta, 4000, 5.0, 7);
        assert!(r.violation.is_none(), "layer, {name}: {:?}", r.violation);
        assert!(r.band_points > 100, "the samples reach the band");
        assert!(r.worst <= 0.0, "layer, {name}: worst {}", r.worst);
        let rs = pointwise(&Arm3LayerScalar::new(), &theta, 4000, 5.0, 8);
        assert!(
            rs.violation.is_none(),
            "layer scalar, {name}: {:?}",
            rs.violation
        );
        assert!(rs.band_points > 100, "the samples reach the band");
        println!(
            "3-link layer, {name}: largest V' + s̄ᵀK_D s̄ inside the band {:.3e} (full) and {:.3e} (scalar), {} and {} of 4000 states there",
            r.band_cost, rs.band_cost, r.band_points, rs.band_points
        );
    }
}

lac_macros::controller! {
    /// One joint with f_N(x, 0) = 5·sgn(q̇) ≠ 0 (g(x, 0) = 5), the sign law (72)/(76).
    pub robot OneJoint {
        joints 1;
        params a1;
        inertia [[a1]];
        theta d1 >= 0, w1 >= 0;
        nonlinear 1: [5 + d1] * [sgn(dq1) * exp(-dq1^2 * w1)] bounds g: [{d1: 1}], h: [{w1: dq1^2}], hbar: 1;
        lambda [2];
        kd [3];
        law sign;
        truth a1 = 0.5, d1 = 0.3, w1 = 0.5;
    }
}

/// The same controller with the sign of f_N(x, 0) printed in the paper's (72): −f_N(x, 0).
#[derive(Clone, Copy, Default)]
struct PaperSign(OneJoint);

impl Manipulator<1> for PaperSign {
    type Params = [f64; 3];
    type Estimates = [f64; 3];
    const SPEC: &'static str = OneJoint::SPEC;
    const LAMBDA: [f64; 1] = <OneJoint as Manipulator<1>>::LAMBDA;
    const KD: [f64; 1] = <OneJoint as Manipulator<1>>::KD;
    const EPS: Option<[f64; 1]> = None;
    fn torque(
        &self,
        q: &[f64; 1],
        dq: &[f64; 1],
        qd: &[f64; 1],
        dqd: &[f64; 1],
        ddqd: &[f64; 1],
    ) -> [f64; 1] {
        // f_N(x, 0) = g(x, 0)·h(x, 0) = 5·sgn(q̇): the generated law adds it, the paper subtracts it.
        let tau = Manipulator::torque(&self.0, q, dq, qd, dqd, ddqd);
        [tau[0] - 2.0 * 5.0 * lac_runtime::sgn(dq[0])]
    }
    fn rates(
        &self,
        q: &[f64; 1],
        dq: &[f64; 1],
        qd: &[f64; 1],
        dqd: &[f64; 1],
        ddqd: &[f64; 1],
    ) -> [f64; 3] {
        Manipulator::rates(&self.0, q, dq, qd, dqd, ddqd)
    }
    fn step(
        &mut self,
        q: &[f64; 1],
        dq: &[f64; 1],
        qd: &[f64; 1],
        dqd: &[f64; 1],
        ddqd: &[f64; 1],
        dt: f64,
    ) -> [f64; 1] {
        let tau = self.torque(q, dq, qd, dqd, ddqd);
        let r = self.rates(q, dq, qd, dqd, ddqd);
        let mut e = self.estimates();
        for (v, rk) in e.iter_mut().zip(r) {
            *v += dt * rk;
        }
        self.set_estimates(&e);
        tau
    }
    fn lyapunov(
        &self,
        q: &[f64; 1],
        dq: &[f64; 1],
        qd: &[f64; 1],
        dqd: &[f64; 1],
        ddqd: &[f64; 1],
        theta: &[f64; 3],
    ) -> f64 {
        Manipulator::lyapunov(&self.0, q, dq, qd, dqd, ddqd, theta)
    }
    fn sliding(
        &self,
        q: &[f64; 1],
        dq: &[f64; 1],
        qd: &[f64; 1],
        dqd: &[f64; 1],
        ddqd: &[f64; 1],
    ) -> [[f64; 1]; 2] {
        Manipulator::sliding(&self.0, q, dq, qd, dqd, ddqd)
    }
    fn inertia(q: &[f64; 1], theta: &[f64; 3]) -> [[f64; 1]; 1] {
        <OneJoint as Manipulator<1>>::inertia(q, theta)
    }
    fn coriolis(q: &[f64; 1], dq: &[f64; 1], theta: &[f64; 3]) -> [[f64; 1]; 1] {
        <OneJoint as Manipulator<1>>::coriolis(q, dq, theta)
    }
    fn gravity(q: &[f64; 1], theta: &[f64; 3]) -> [f64; 1] {
        <OneJoint as Manipulator<1>>::gravity(q, theta)
    }
    fn friction(q: &[f64; 1], dq: &[f64; 1], theta: &[f64; 3]) -> [f64; 1] {
        <OneJoint as Manipulator<1>>::friction(q, dq, theta)
    }
    fn estimates(&self) -> [f64; 3] {
        Manipulator::estimates(&self.0)
    }
    fn set_estimates(&mut self, v: &[f64; 3]) {
        Manipulator::set_estimates(&mut self.0, v)
    }
}

#[test]
fn the_papers_sign_of_f_n_fails_and_the_corrected_one_passes() {
    let corrected = pointwise(&OneJoint::new(), &OneJoint::TRUTH, 4000, 3.0, 6);
    assert!(
        corrected.violation.is_none(),
        "+f_N(x, 0): {:?}",
        corrected.violation
    );
    let paper = pointwise(&PaperSign(OneJoint::new()), &OneJoint::TRUTH, 4000, 3.0, 6);
    let (state, v_dot, bound) = paper
        .violation
        .expect("−f_N(x, 0) must violate V' ≤ −sᵀK_D s somewhere");
    assert!(v_dot > bound, "V' = {v_dot} at {state:?}");
}

#[test]
fn controller_95_reaches_theorem_6s_bound() {
    let desired = |t: f64| {
        let [q, dq, ddq] = Arm2Smooth::desired(t);
        [q.data.0[0], dq.data.0[0], ddq.data.0[0]]
    };
    let mut c = Arm2Smooth::new();
    let run = simulate(
        &mut c,
        &Arm2Smooth::TRUTH,
        desired,
        1e-5,
        40.0,
        1,
        Hardware::default(),
        1,
    );
    let bound = (3f64.sqrt() - 1.0) * 0.05 / (2.0 * 5.0);
    for joint in 0..2 {
        let late = run
            .max_error(joint, 35.0)
            .unwrap_or_else(|| panic!("{}", run.summary(35.0)));
        // Within Theorem 6's ultimate bound, up to 5% for the sampling and ċ ≈ 0.
        assert!(
            late <= 1.05 * bound,
            "joint {}: max |q̃| over the last 5 s = {late}, bound {bound}",
            joint + 1
        );
    }
}

#[test]
fn the_arms_friction_bounds_are_proved() {
    for spec in [Arm2Smooth::SPEC, Arm2Scalar::SPEC] {
        let c =
            lac_generator::robot::compile_str("arm2.lac", spec).unwrap_or_else(|d| panic!("{d}"));
        let pb = lac_verify::claim::robot_claims(&c);
        let friction = pb.claims.iter().filter(|c| c.name.contains("].")).count();
        assert_eq!(friction, 4, "two bounds per joint's friction");
        for claim in &pb.claims {
            let v = lac_verify::prove::check(&pb, claim, lac_verify::Budget::default());
            assert!(
                matches!(v.outcome, lac_verify::Outcome::Proved { .. }),
                "{v}"
            );
        }
    }
}

#[test]
fn v_does_not_rise_in_closed_loop_beyond_the_sampling() {
    let desired = |t: f64| {
        let [q, dq, ddq] = Arm2Lp::desired(t);
        [q.data.0[0], dq.data.0[0], ddq.data.0[0]]
    };
    // (97) on the arm without Stribeck friction, and (95) with it: V = ½s̄ᵀHs̄ + Σ(θ − θ̂)²/2γ
    // may rise between samples only by what holding τ for dt = 10 µs costs.
    let lp = simulate(
        &mut Arm2Lp::new(),
        &without_stribeck(),
        desired,
        1e-5,
        10.0,
        1,
        Hardware::default(),
        1,
    );
    let sm = simulate(
        &mut Arm2Smooth::new(),
        &Arm2Smooth::TRUTH,
        desired,
        1e-5,
        10.0,
        1,
        Hardware::default(),
        1,
    );
    for (name, run) in [("(97)", &lp), ("(95)", &sm)] {
        let rise = run
            .v
            .windows(2)
            .map(|w| w[1] - w[0])
            .fold(f64::NEG_INFINITY, f64::max);
        let scale = run.v[0].max(1.0);
        println!(
            "{name}: V {:.4e} → {:.4e}, largest rise in one sample {rise:.3e}",
            run.v[0],
            run.v[run.v.len() - 1]
        );
        assert!(
            rise <= 1e-6 * scale,
            "{name}: V rose by {rise} in one 10 µs sample"
        );
        assert!(
            run.v[run.v.len() - 1] <= run.v[0],
            "{name}: V grew over the run"
        );
    }
}

/// q_d(t) of the 3-link runs: the 2-DOF arm's trajectory with a third joint.
fn arm3_desired(t: f64) -> [[f64; 3]; 3] {
    let amp = [
        std::f64::consts::PI / 6.0,
        std::f64::consts::PI / 4.0,
        std::f64::consts::PI / 8.0,
    ];
    let (c, s) = (t.cos(), t.sin());
    [
        amp.map(|a| a * (1.0 - c)),
        amp.map(|a| a * s),
        amp.map(|a| a * c),
    ]
}

/// In closed loop from zero estimates, sampled at 20 µs (at 0.1 ms both (95) and the layer
/// diverge within 20 s): the layer keeps V from rising beyond what the sampling explains and
/// tracks within 1 cm·rad of (95)'s error.
#[test]
fn the_layer_tracks_the_three_link_arm_with_gravity() {
    let hw = Hardware::default();
    let theta = Arm3Layer::TRUTH;
    let layer = simulate(
        &mut Arm3Layer::new(),
        &theta,
        arm3_desired,
        2e-5,
        20.0,
        1,
        hw,
        1,
    );
    let smooth = simulate(
        &mut Arm3Gravity::new(),
        &theta,
        arm3_desired,
        2e-5,
        20.0,
        1,
        hw,
        1,
    );
    for (name, run) in [("layer", &layer), ("(95)", &smooth)] {
        println!("{name}: {}", run.summary(15.0));
    }
    let rise = layer
        .v
        .windows(2)
        .map(|w| w[1] - w[0])
        .fold(f64::NEG_INFINITY, f64::max);
    let (v0, v_end) = (layer.v[0], layer.v[layer.v.len() - 1]);
    println!("layer: V {v0:.4e} → {v_end:.4e}, largest rise in one sample {rise:.3e}");
    assert!(rise <= 1e-6 * v0, "V rose by {rise} in one 20 µs sample");
    assert!(v_end < v0, "V {v0} → {v_end}");
    for joint in 0..3 {
        let late = |r: &lac_verify::simulate::robot::Run| {
            r.max_error(joint, 15.0)
                .unwrap_or_else(|| panic!("{}", r.summary(15.0)))
        };
        let (l, s) = (late(&layer), late(&smooth));
        assert!(
            l <= s + 0.01,
            "joint {}: the layer's max |q̃| over the last 5 s is {l}, (95)'s {s}",
            joint + 1
        );
    }
}
