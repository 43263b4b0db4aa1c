//! The generated controllers agree with the formulas printed in the paper (with Remark 2's
//! h̄ = 1 where the paper uses it, all gains 1): (52), (53), (55) of §2.8, Theorem 4's (34)
//! and (35), and (56) with its erratum corrected (−sat(e/ε)·F̂_c, as Theorem 2 gives).

use lac_generated::*;
use proptest::prelude::*;

fn sgn(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

fn sat(x: f64) -> f64 {
    x.clamp(-1.0, 1.0)
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * b.abs().max(1.0)
}

const EPS: f64 = 0.05;

proptest! {
    #![proptest_config(ProptestConfig { cases: 1000, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn eq_52(v in -3.0..3.0f64, e in prop_oneof![-0.2..0.2f64, -4.0..4.0f64], fv in -2.0..2.0f64, a in 0.0..5.0f64, t in 0.0..5.0f64) {
        let c = stribeck_52::StribeckShaftSign { fv_hat: fv, stribeck_alpha_hat: a, stribeck_theta_hat: t, ..Default::default() };
        let u = -v - e + fv * v - sgn(e) * (v * v * a + t);
        prop_assert!(close(c.control(v, e), u));
        let [r_fv, r_a, r_t] = c.rates(v, e);
        prop_assert!(close(r_fv, -e * v) && close(r_a, e.abs() * v * v) && close(r_t, e.abs()));
    }

    #[test]
    fn eq_53(v in -3.0..3.0f64, e in prop_oneof![-0.2..0.2f64, -4.0..4.0f64], fv in -2.0..2.0f64, a in 0.0..5.0f64, t in 0.0..5.0f64) {
        let c = stribeck_53::StribeckShaft { fv_hat: fv, stribeck_alpha_hat: a, stribeck_theta_hat: t, ..Default::default() };
        let s = sat(e / EPS);
        let e_eps = e - EPS * s;
        let u = -v - e + fv * v - s * (v * v * a + t);
        prop_assert!(close(c.control(v, e), u));
        let [r_fv, r_a, r_t] = c.rates(v, e);
        prop_assert!(close(r_fv, -v * e_eps) && close(r_a, e_eps.abs() * v * v) && close(r_t, e_eps.abs()));
    }

    #[test]
    fn eq_55(v in -3.0..3.0f64, e in prop_oneof![-0.2..0.2f64, -4.0..4.0f64], fc in 0.0..2.0f64, fv in -2.0..2.0f64, a in 0.0..5.0f64, t in 0.0..5.0f64) {
        let c = stribeck_55::StribeckShaftReparam { fc_hat: fc, fv_hat: fv, stribeck_alpha_hat: a, stribeck_theta_hat: t, ..Default::default() };
        let s = sat(e / EPS);
        let e_eps = e - EPS * s;
        let u = -v - e + sgn(v) * fc + v * fv - s * (v * v * a + t);
        prop_assert!(close(c.control(v, e), u));
        let [r_fc, r_fv, r_a, r_t] = c.rates(v, e);
        prop_assert!(close(r_fc, -sgn(v) * e_eps) && close(r_fv, -v * e_eps));
        prop_assert!(close(r_a, e_eps.abs() * v * v) && close(r_t, e_eps.abs()));
    }

    #[test]
    fn eq_56_corrected(v in -3.0..3.0f64, e in prop_oneof![-0.2..0.2f64, -4.0..4.0f64], fc in 0.0..2.0f64, fv in -2.0..2.0f64, a in 0.0..5.0f64, t in 0.0..5.0f64) {
        let c = stribeck_56::StribeckShaftCoulomb { coulomb_hat: fc, fv_hat: fv, stribeck_alpha_hat: a, stribeck_theta_hat: t, ..Default::default() };
        let s = sat(e / EPS);
        let e_eps = e - EPS * s;
        let u = -v - e - s * fc + v * fv - s * (v * v * a + t);
        prop_assert!(close(c.control(v, e), u));
        let [r_fc, r_fv, r_a, r_t] = c.rates(v, e);
        prop_assert!(close(r_fc, e_eps.abs()) && close(r_fv, -v * e_eps));
        prop_assert!(close(r_a, e_eps.abs() * v * v) && close(r_t, e_eps.abs()));
    }

    #[test]
    fn eq_34_and_35(x in proptest::array::uniform3(-4.0..4.0f64), r in -2.0..2.0f64, e in prop_oneof![-0.2..0.2f64, -4.0..4.0f64], a in 0.0..5.0f64) {
        let m = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let c34 = lp_34::LpPlantSign { alpha_hat: a, ..Default::default() };
        prop_assert!(close(c34.control(x[0], x[1], x[2], r, e), r - sgn(e) * m * a));
        prop_assert!(close(c34.rates(x[0], x[1], x[2], r, e)[0], e.abs() * m));
        let c35 = lp_35::LpPlantSmooth { alpha_hat: a, ..Default::default() };
        let s = sat(e / EPS);
        prop_assert!(close(c35.control(x[0], x[1], x[2], r, e), r - s * m * a));
        prop_assert!(close(c35.rates(x[0], x[1], x[2], r, e)[0], (e - EPS * s).abs() * m));
    }
}
