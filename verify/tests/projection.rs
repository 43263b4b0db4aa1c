//! Projection onto the declared parameter ranges: `step` keeps each estimate in the box of its
//! target (θ_j for a gradient estimate, θ*_j for a Lipschitz one), and with the true θ inside
//! its range the projected step never ends with a larger V than the unprojected one.

use lac_runtime::Controller;
use lac_verify::rng::Rng;

lac_macros::controller! {
    /// A gradient estimate of a ∈ [0.5, 2] and a Lipschitz estimate of b ∈ [0, 3].
    pub controller Ranged {
        signals v;
        error e: rate 1;
        params a in [0.5, 2] init 1 gain 50, b in [0, 3] gain 50;
        linear a * v;
        lipschitz nl: b * sin(v);
        law sign;
    }
}

/// Random samples drive the estimates hard against both ends of their boxes.
#[test]
fn estimates_stay_in_their_boxes_and_v_does_not_grow_by_projecting() {
    let mut rng = Rng::new(11);
    let mut c = Ranged::new();
    let theta = [1.3, 2.0];
    let (mut clamped_low, mut clamped_high) = (0, 0);
    for _ in 0..20_000 {
        let v = rng.uniform(-5.0, 5.0);
        let e = rng.uniform(-5.0, 5.0);
        let dt = rng.uniform(1e-3, 0.05);
        // The unprojected step: forward Euler on the rates.
        let before = Controller::estimates(&c);
        let rates = Controller::rates(&c, &[v], e);
        let free: Vec<f64> = before.iter().zip(rates).map(|(x, r)| x + dt * r).collect();
        let mut unprojected = c;
        Controller::set_estimates(&mut unprojected, &[free[0], free[1]]);
        Controller::step(&mut c, &[v], e, dt);
        let [a, b] = Controller::estimates(&c);
        assert!(
            (0.5..=2.0).contains(&a) && (0.0..=3.0).contains(&b),
            "â = {a}, b̂ = {b}"
        );
        clamped_low += usize::from(free[0] < 0.5);
        clamped_high += usize::from(free[0] > 2.0 || free[1] > 3.0);
        let (vp, vu) = (
            Controller::lyapunov(&c, e, &theta),
            Controller::lyapunov(&unprojected, e, &theta),
        );
        assert!(
            vp <= vu + 1e-12 * vu.abs(),
            "V {vp} > {vu} without projection"
        );
    }
    assert!(
        clamped_low > 100 && clamped_high > 100,
        "{clamped_low} / {clamped_high}: the ends were reached"
    );
}
