//! The closed loop of `specs/your_spec.lac` on the arm's own model, H(q)·q̈ + C(q, q̇)·q̇ +
//! g(q) plus friction equal to τ, at the spec's `truth` (`YourType::TRUTH`), as the generator
//! emitted them with the controller, along the spec's `desired` trajectory from rest at q_d(0).
//! The controller runs every `dt` seconds with τ held; the arm is integrated by RK4 in 4
//! sub-steps.

// Matrices are indexed by joint, as the formulas write them.
#![allow(clippy::needless_range_loop)]

use lipschitz_ac::runtime::Manipulator;

use crate::YourType;

/// The number of joints.
const N: usize = YOUR_JOINTS;

/// q and q̇.
type State = ([f64; N], [f64; N]);

/// How a run went.
#[derive(Clone, Debug)]
pub struct Report {
    /// max |q̃_i| over the second half of the run, per joint.
    pub tail: [f64; N],
    /// max |τ_i| over the run, per joint.
    pub peak_torque: [f64; N],
    /// The estimates at the end, in the order of `YourType::ESTIMATE_NAMES`.
    pub estimates: Vec<f64>,
    /// When the loop left the reals, if it did.
    pub diverged: Option<f64>,
}

/// x solving A·x = b (Gaussian elimination with partial pivoting; A is H, positive definite).
fn solve(mut a: [[f64; N]; N], mut b: [f64; N]) -> [f64; N] {
    for col in 0..N {
        let pivot = (col..N)
            .max_by(|&i, &j| a[i][col].abs().total_cmp(&a[j][col].abs()))
            .unwrap_or(col);
        a.swap(col, pivot);
        b.swap(col, pivot);
        for row in col + 1..N {
            let f = a[row][col] / a[col][col];
            for k in col..N {
                a[row][k] -= f * a[col][k];
            }
            b[row] -= f * b[col];
        }
    }
    let mut x = [0.0; N];
    for row in (0..N).rev() {
        let s: f64 = (row + 1..N).map(|k| a[row][k] * x[k]).sum();
        x[row] = (b[row] - s) / a[row][row];
    }
    x
}

/// q̈ = H⁻¹·(τ − C q̇ − g − friction) at the truth.
fn acceleration(q: &[f64; N], dq: &[f64; N], tau: &[f64; N]) -> [f64; N] {
    let theta = YourType::TRUTH;
    let h = <YourType as Manipulator<N>>::inertia(q, &theta);
    let c = <YourType as Manipulator<N>>::coriolis(q, dq, &theta);
    let g = <YourType as Manipulator<N>>::gravity(q, &theta);
    let f = <YourType as Manipulator<N>>::friction(q, dq, &theta);
    let rhs = core::array::from_fn(|i| {
        let cq: f64 = (0..N).map(|j| c[i][j] * dq[j]).sum();
        tau[i] - cq - g[i] - f[i]
    });
    solve(h, rhs)
}

/// One RK4 step of length `h` with τ held.
fn rk4((q, dq): State, tau: &[f64; N], h: f64) -> State {
    let f = |(q, dq): &State| (*dq, acceleration(q, dq, tau));
    let at = |(q, dq): &State, (a, b): &State, c: f64| -> State {
        (
            core::array::from_fn(|i| q[i] + c * a[i]),
            core::array::from_fn(|i| dq[i] + c * b[i]),
        )
    };
    let s = (q, dq);
    let k1 = f(&s);
    let k2 = f(&at(&s, &k1, h / 2.0));
    let k3 = f(&at(&s, &k2, h / 2.0));
    let k4 = f(&at(&s, &k3, h));
    let step = |x: f64, k: [f64; 4]| x + h / 6.0 * (k[0] + 2.0 * k[1] + 2.0 * k[2] + k[3]);
    (
        core::array::from_fn(|i| step(q[i], [k1.0[i], k2.0[i], k3.0[i], k4.0[i]])),
        core::array::from_fn(|i| step(dq[i], [k1.1[i], k2.1[i], k3.1[i], k4.1[i]])),
    )
}

/// q_d, q̇_d, q̈_d at t.
fn desired(t: f64) -> [[f64; N]; 3] {
    YourType::desired(t).map(Into::into)
}

/// Runs the loop for `t_end` seconds with controller period `dt`, from rest at q_d(0).
pub fn run(t_end: f64, dt: f64) -> Report {
    let mut c = YourType::new();
    let steps = (t_end / dt).round() as usize;
    let [q0, _, _] = desired(0.0);
    let mut s: State = (q0, [0.0; N]);
    let (mut tail, mut peak_torque, mut diverged) = ([0.0f64; N], [0.0f64; N], None);
    for k in 0..steps {
        let t = k as f64 * dt;
        let [qd, dqd, ddqd] = desired(t);
        if 2 * k >= steps {
            for i in 0..N {
                tail[i] = tail[i].max((s.0[i] - qd[i]).abs());
            }
        }
        let tau = Manipulator::step(&mut c, &s.0, &s.1, &qd, &dqd, &ddqd, dt);
        for i in 0..N {
            peak_torque[i] = peak_torque[i].max(tau[i].abs());
        }
        for _ in 0..4 {
            s = rk4(s, &tau, dt / 4.0);
        }
        if s.0.iter().chain(&s.1).any(|v| !v.is_finite()) {
            diverged = Some(t + dt);
            break;
        }
    }
    Report {
        tail,
        peak_torque,
        estimates: c.estimates().to_vec(),
        diverged,
    }
}
