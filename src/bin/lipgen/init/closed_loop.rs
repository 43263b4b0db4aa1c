//! The closed loop on the plant of `specs/shaft.lac`: the motor shaft ẍ = u − F(ẋ) with
//! Stribeck friction F (paper eq. 46–47), e = x + ẋ. The controller runs every `dt` seconds
//! and its u is held between samples; the plant is integrated by RK4 in 10 sub-steps.
//!
//! For a plant of your own, edit `THETA`, `friction`, `derivative` and `measure` along with
//! the spec's `plant { … }` block.

use crate::StribeckShaft;

/// The plant's true parameters, unknown to the controller: F_C, F_S, F_v and w = 1/v_s², as
/// in the spec's `theta` item.
pub const THETA: [f64; 4] = [0.49, 3.5, 0.15, 1.0 / (0.189 * 0.189)];

/// The initial state (x, ẋ), as in the spec's `states` item.
pub const X0: [f64; 2] = [1.0, 0.0];

/// Stribeck friction at velocity `v`, eq. (47).
pub fn friction(theta: &[f64; 4], v: f64) -> f64 {
    let [fc, fs, fv, w] = *theta;
    let s = lipschitz_ac::runtime::sgn(v);
    let stribeck = (-v * v * w).exp();
    fc * s * (1.0 - stribeck) + fs * s * stribeck + fv * v
}

/// The state's derivative under input `u`: ẋ, ẍ = u − F(ẋ).
fn derivative(theta: &[f64; 4], [_, v]: [f64; 2], u: f64) -> [f64; 2] {
    [v, u - friction(theta, v)]
}

/// What the controller measures: its signal v = ẋ and the error e = x + ẋ.
fn measure([x, v]: [f64; 2]) -> (f64, f64) {
    (v, x + v)
}

/// One RK4 step of length `h` with `u` held.
fn rk4(theta: &[f64; 4], s: [f64; 2], u: f64, h: f64) -> [f64; 2] {
    let at = |s: [f64; 2], k: [f64; 2], c: f64| [s[0] + c * k[0], s[1] + c * k[1]];
    let k1 = derivative(theta, s, u);
    let k2 = derivative(theta, at(s, k1, h / 2.0), u);
    let k3 = derivative(theta, at(s, k2, h / 2.0), u);
    let k4 = derivative(theta, at(s, k3, h), u);
    [
        s[0] + h / 6.0 * (k1[0] + 2.0 * k2[0] + 2.0 * k3[0] + k4[0]),
        s[1] + h / 6.0 * (k1[1] + 2.0 * k2[1] + 2.0 * k3[1] + k4[1]),
    ]
}

/// How a run went.
#[derive(Clone, Debug)]
pub struct Report {
    /// e at t = 0.
    pub e0: f64,
    /// The largest |e| over the last quarter of the run.
    pub tail: f64,
    /// The first time |e| ≤ ε, if it came.
    pub entered: Option<f64>,
    /// The boundary layer's width ε.
    pub eps: f64,
    /// The estimates at the end, in the order of `StribeckShaft::ESTIMATES`.
    pub estimates: [f64; 3],
}

/// Runs the loop for `t_end` seconds with controller period `dt`.
pub fn run(t_end: f64, dt: f64) -> Report {
    let mut c = StribeckShaft::new();
    let eps = c.eps;
    let steps = (t_end / dt).round() as usize;
    let mut s = X0;
    let (e0, mut tail, mut entered) = (measure(s).1, 0.0f64, None);
    for k in 0..steps {
        let (v, e) = measure(s);
        if 4 * k >= 3 * steps {
            tail = tail.max(e.abs());
        }
        if entered.is_none() && e.abs() <= eps {
            entered = Some(k as f64 * dt);
        }
        let u = c.step(v, e, dt);
        for _ in 0..10 {
            s = rk4(&THETA, s, u, dt / 10.0);
        }
    }
    Report {
        e0,
        tail,
        entered,
        eps,
        estimates: c.estimates(),
    }
}
