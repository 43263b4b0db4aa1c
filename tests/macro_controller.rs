//! The proc-macro path: a controller declared inline with `controller! { … }`, run in closed
//! loop on the paper's motor shaft (eq. 46–47), ẍ = u − F(ẋ), with e = x + ẋ (eq. 48).

lipschitz_ac::controller! {
    /// Motor shaft with Stribeck friction, paper §2.8, controller (53).
    pub controller InlineShaft {
        signals v;
        error e: rate 1, known e + v;
        params fc >= 0, fs >= 0, fv, w >= 0;
        linear fv * (-v);
        product stribeck: -[fc, fs] * [sgn(v) * (1 - exp(-v^2 * w)), sgn(v) * exp(-v^2 * w)]
            bounds g: [{fc: 1}, {fs: 1}], h: [{w: v^2}, {w: v^2}], hbar: 1;
        law smooth(eps = 0.05);
    }
}

/// Friction of the paper's 2-DOF arm (F_c = 0.49, F_s = 3.5, F_v = 0.15, v_s = 0.189).
const THETA: [f64; 4] = [0.49, 3.5, 0.15, 1.0 / (0.189 * 0.189)];

/// Simulates `t_end` seconds: the controller samples every `dt` (zero-order hold), the plant
/// integrates with RK4 in 10 sub-steps. Returns the error over time.
fn simulate(c: &mut InlineShaft, dt: f64, t_end: f64) -> Vec<f64> {
    let (mut x, mut v) = (1.0f64, 0.0f64);
    let mut errors = Vec::new();
    let steps = (t_end / dt).round() as usize;
    for _ in 0..steps {
        let e = x + v;
        errors.push(e);
        let u = c.step(v, e, dt);
        let h = dt / 10.0;
        let accel = |v: f64| u + InlineShaft::model(v, 0.0, &THETA);
        for _ in 0..10 {
            let (k1x, k1v) = (v, accel(v));
            let (k2x, k2v) = (v + 0.5 * h * k1v, accel(v + 0.5 * h * k1v));
            let (k3x, k3v) = (v + 0.5 * h * k2v, accel(v + 0.5 * h * k2v));
            let (k4x, k4v) = (v + h * k3v, accel(v + h * k3v));
            x += h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
            v += h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
        }
    }
    errors
}

#[test]
fn inline_controller_drives_the_error_into_its_boundary_layer() {
    let mut c = InlineShaft::new();
    let errors = simulate(&mut c, 1e-3, 20.0);
    let tail = &errors[errors.len() - 5000..];
    let worst = tail.iter().fold(0.0f64, |m, e| m.max(e.abs()));
    // Theorem 5 with the smooth law: e enters |e| ≤ ε = 0.05 (up to the sampling).
    assert!(worst <= 0.05 * 1.02, "max |e| over the last 5 s is {worst}");
    assert!(c.stribeck_theta_hat > 0.0 && c.stribeck_alpha_hat > 0.0);
}

#[test]
fn macro_keeps_the_spec_text_for_re_derivation() {
    let compiled = lac_generator::compile_str("InlineShaft::SPEC", InlineShaft::SPEC)
        .unwrap_or_else(|d| panic!("{d}"));
    assert_eq!(compiled.model.name, "InlineShaft");
    assert_eq!(compiled.law.estimates.len(), 3);
}
