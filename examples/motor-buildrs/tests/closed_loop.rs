//! The build.rs-generated controller on the paper's motor shaft, ẍ = u − F(ẋ) with the
//! friction of the 2-DOF arm's joints (F_c = 0.49, F_s = 3.5, F_v = 0.15, v_s = 0.189).

use motor_buildrs::Shaft;

/// θ = (F_c, F_v, F_s − F_c, 1/v_s²).
const THETA: [f64; 4] = [0.49, 0.15, 3.5 - 0.49, 1.0 / (0.189 * 0.189)];

#[test]
fn error_enters_the_boundary_layer_and_estimates_move() {
    let mut c = Shaft::new();
    let (mut x, mut v) = (0.5f64, -1.0f64);
    let dt = 1e-3;
    let mut worst_tail = 0.0f64;
    for k in 0..20_000 {
        let e = x + v;
        if k >= 15_000 {
            worst_tail = worst_tail.max(e.abs());
        }
        let u = c.step(v, e, dt);
        // Semi-implicit Euler in 20 sub-steps; the friction is the spec's own model f = −F.
        let h = dt / 20.0;
        for _ in 0..20 {
            v += h * (u + Shaft::model(v, e, &THETA));
            x += h * v;
        }
    }
    assert!(
        worst_tail <= 0.02 * 1.05,
        "max |e| over the last 5 s: {worst_tail}"
    );
    assert!(
        c.fc_hat > 0.0,
        "the Coulomb estimate adapts upwards, got {}",
        c.fc_hat
    );
}
