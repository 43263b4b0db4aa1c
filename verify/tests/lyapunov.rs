//! Lyapunov decrease checked against the emitted code of every f64 controller in `generated/`,
//! pointwise and in closed loop; a hand-written (53) with one sign error is rejected with a
//! concrete state.

use lac_runtime::Controller;
use lac_verify::checks::lyapunov::{Domain, closed_loop, pointwise};

fn pointwise_ok<C: Controller<Real = f64> + Clone + Default>() {
    let r = pointwise::<C>(
        lac_verify::cases(4000, 200_000) as usize,
        Domain::default(),
        7,
    );
    assert!(r.violation.is_none(), "V' > −kē² at {:?}", r.violation);
}

fn closed_loop_ok<C: Controller<Real = f64> + Clone + Default>(seeds: std::ops::Range<u64>) {
    for seed in seeds {
        let run = closed_loop::<C>(1e-3, 30.0, seed);
        assert!(
            run.v_monotone(),
            "seed {seed}: V rose by {} more than the sampling explains, at t = {} in {:?}",
            run.max_excess,
            run.worst.0,
            run.worst.1
        );
        assert!(
            run.dissipation_holds(),
            "seed {seed}: k∫ē² = {} > V(0) − V(T) = {}",
            run.dissipated,
            run.v0 - run.v_end
        );
        assert!(
            run.entered.is_some(),
            "seed {seed}: e never entered its band (max |e| late {})",
            run.tail_error
        );
    }
}

macro_rules! lyapunov_tests {
    ($($name:ident: $ty:ty),* $(,)?) => {$(
        mod $name {
            use super::*;
            #[test]
            fn pointwise_decrease() {
                pointwise_ok::<$ty>();
            }
            #[test]
            fn closed_loop_decrease() {
                closed_loop_ok::<$ty>(0..u64::from(lac_verify::cases(3, 20)));
            }
        }
    )*};
}

lyapunov_tests! {
    stribeck_52: lac_generated::stribeck_52::StribeckShaftSign,
    stribeck_53: lac_generated::stribeck_53::StribeckShaft,
    stribeck_55: lac_generated::stribeck_55::StribeckShaftReparam,
    stribeck_56: lac_generated::stribeck_56::StribeckShaftCoulomb,
    lp_34: lac_generated::lp_34::LpPlantSign,
    lp_35: lac_generated::lp_35::LpPlantSmooth,
    full_lipschitz: lac_generated::full_lipschitz::FullLipschitz,
    stribeck_56_derived: derived::StribeckShaftCoulombDerived,
    presliding_derived: derived::Presliding,
}

/// Controllers whose bounds are all derived (`bounds auto` or none): stribeck_56 with the
/// paper's bounds removed (its Coulomb term then gets Theorem 4's |sgn(v)|), and a presliding
/// tanh term with ranges, L derived as 1 and 2·|v|.
mod derived {
    lac_macros::controller! {
        /// Controller (56) of `generated/specs/stribeck_56.lac` with every bound derived.
        pub controller StribeckShaftCoulombDerived {
            signals v;
            error e: rate 1, known e + v;
            params fc >= 0, fv, d >= 0, w >= 0;
            lipschitz coulomb: -fc * sgn(v);
            linear fv * (-v);
            product stribeck: -[d] * [sgn(v) * exp(-v^2 * w)] bounds auto, hbar: 1;
            law smooth(eps = 0.05);
            estimator scalar;
        }
    }

    lac_macros::controller! {
        /// A presliding term a·tanh(b·v) with a ∈ [0, 2], b ∈ [0, 50], bounds derived.
        pub controller Presliding {
            signals v;
            error e: rate 1, known e + v;
            params a in [0, 2], b in [0, 50];
            lipschitz presliding: a * tanh(b * v);
            law smooth(eps = 0.05);
        }
    }
}

/// Controller (53) written by hand, with the viscous update law's sign flipped
/// (F̂_v' = +v·e_ε instead of −v·e_ε): the kind of slip the generator exists to prevent.
#[derive(Clone, Copy, Default)]
struct SignSlip {
    est: [f64; 3],
}

impl Controller for SignSlip {
    type Real = f64;
    type Signals = [f64; 1];
    type Params = [f64; 4];
    type Estimates = [f64; 3];
    type Bounds = [f64; 0];
    const SPEC: &'static str = "";
    const RATE: f64 = 1.0;
    fn control(&self, x: &[f64; 1], e: f64) -> f64 {
        let (v, s) = (x[0], (e / 0.05).clamp(-1.0, 1.0));
        -v - e + self.est[0] * v - s * (v * v * self.est[1] + self.est[2])
    }
    fn rates(&self, x: &[f64; 1], e: f64) -> [f64; 3] {
        let (v, ee) = (x[0], lac_runtime::dead_zone(e, 0.05));
        [v * ee, v * v * ee.abs(), ee.abs()]
    }
    fn step(&mut self, x: &[f64; 1], e: f64, dt: f64) -> f64 {
        let u = self.control(x, e);
        let r = self.rates(x, e);
        for (a, b) in self.est.iter_mut().zip(r) {
            *a += dt * b;
        }
        u
    }
    fn lyapunov(&self, e: f64, th: &[f64; 4]) -> f64 {
        let ee = lac_runtime::dead_zone(e, 0.05);
        let s = th[0] + th[1] + th[3];
        0.5 * ee * ee
            + 0.5 * (th[2] - self.est[0]).powi(2)
            + 0.5 * (s * s - self.est[1]).powi(2)
            + 0.5 * (s - self.est[2]).powi(2)
    }
    fn model(x: &[f64; 1], e: f64, th: &[f64; 4]) -> f64 {
        lac_generated::stribeck_53::StribeckShaft::model(x[0], e, th)
    }
    fn known(x: &[f64; 1], e: f64) -> f64 {
        e + x[0]
    }
    fn bounds(_: &[f64; 1], _: f64) -> [f64; 0] {
        []
    }
    fn estimates(&self) -> [f64; 3] {
        self.est
    }
    fn set_estimates(&mut self, v: &[f64; 3]) {
        self.est = *v;
    }
    fn gains(&self) -> [f64; 3] {
        [1.0; 3]
    }
    fn set_gains(&mut self, _: &[f64; 3]) {}
    fn eps(&self) -> Option<f64> {
        Some(0.05)
    }
}

#[test]
fn a_hand_written_sign_error_is_rejected_with_a_state() {
    let r = pointwise::<SignSlip>(4000, Domain::default(), 7);
    let s = r.violation.expect("the sign error must be caught");
    // The state really violates V' ≤ −kē²: recompute V' by hand there.
    let (v, e) = (s.x[0], s.e);
    let ee = lac_runtime::dead_zone(e, 0.05);
    let c = SignSlip {
        est: [s.estimates[0], s.estimates[1], s.estimates[2]],
    };
    let th = [s.theta[0], s.theta[1], s.theta[2], s.theta[3]];
    let e_dot = -e + (e + v) + SignSlip::model(&[v], e, &th) + c.control(&[v], e);
    let r = c.rates(&[v], e);
    let total = th[0] + th[1] + th[3];
    let v_dot = ee * e_dot
        - (th[2] - c.est[0]) * r[0]
        - (total * total - c.est[1]) * r[1]
        - (total - c.est[2]) * r[2];
    assert!(v_dot > -ee * ee, "V' = {v_dot} at {s:?}");
    assert!(
        (v_dot - s.v_dot).abs() <= 1e-6 * (1.0 + v_dot.abs()),
        "reported V' {} vs {v_dot}",
        s.v_dot
    );
}

#[test]
fn the_sign_error_also_shows_in_closed_loop() {
    let caught = (0..3).any(|seed| {
        let run = closed_loop::<SignSlip>(1e-3, 30.0, seed);
        !run.v_monotone() || !run.dissipation_holds()
    });
    assert!(
        caught,
        "V rose or the dissipation inequality failed for the sign error"
    );
}
