//! Manipulators (paper §4) against their own model: closed-loop simulation of
//! H(q)q̈ + C(q, q̇)q̇ + g(q) + Zα + f_N = τ with the controller sampled every `dt`, and the
//! pointwise Lyapunov check V' ≤ −s̄ᵀK_D s̄ with the true H and C, for any
//! [`lac_runtime::Manipulator`]; and closed loops on a plant that is not the model
//! ([`simulate_on`], [`crate::simulate::plant`]).
//!
//! s̄ is s for the LP and sign laws and s_ε = s − c(s)/√3 (eq. 78–79, computed here from the
//! piecewise definition, independently of the generator) for the continuous ones. Those take
//! ċ ≈ 0 in Y_ε (eq. 80), which leaves −s_εᵀH(a)Dṡ in V_ε' (D = diag(c′(s)/√3), ṡ = q̈ − q̈_r):
//! where some |s_i| > κ_i = (√3−1)ε_i/2 and some |s_k| < ε_k the inequality can fail — inside a
//! joint's transition band κ < |s_i| < ε, and, through the off-diagonal H_ik, where one joint is
//! outside its inner zone while another is within ε. The check reports that cost separately
//! (on a 3-link arm with gravity it is not small; see the generator's `robot::law`).

// Matrices are indexed by joint, as the paper writes them.
#![allow(clippy::needless_range_loop)]

use std::fmt::Write as _;

use lac_runtime::Manipulator;

use crate::rng::Rng;
pub use crate::simulate::Divergence;
pub use crate::simulate::plant::{Model, Plant, acceleration, solve, solve_rows};

/// c_i(s) of eq. (79), piece by piece.
pub fn c_of_s(s: f64, eps: f64) -> f64 {
    let r3 = 3f64.sqrt();
    let kappa = (r3 - 1.0) * eps / 2.0;
    let (r, b) = ((r3 - 1.0) * eps, (2.0 - r3) * eps);
    let a = s.abs();
    let m = if a <= kappa {
        r3 * a
    } else if a <= eps {
        b + (r * r - (a - eps).powi(2)).max(0.0).sqrt()
    } else {
        eps
    };
    lac_runtime::sgn(s) * m
}

/// Whether ċ enters V_ε' (eq. 80–82): some joint has s_ε,i ≠ 0 (|s_i| > κ_i) while some joint
/// has c′(s_k) ≠ 0 (|s_k| < ε_k) — a joint inside its transition band, or one joint outside its
/// inner zone and another within ε (the off-diagonal s_ε,i H_ik D_k ṡ_k).
fn in_band<const N: usize>(s: &[f64; N], eps: Option<[f64; N]>) -> bool {
    eps.is_some_and(|e| {
        let outside_inner = (0..N).any(|i| s[i].abs() > (3f64.sqrt() - 1.0) * e[i] / 2.0);
        let inside_eps = (0..N).any(|k| s[k].abs() < e[k]);
        outside_inner && inside_eps
    })
}

/// The result of the pointwise check.
#[derive(Clone, Debug, Default)]
pub struct Pointwise {
    /// Points checked.
    pub points: usize,
    /// A state outside the band (where ċ does not enter V_ε'), or anywhere for a layer law
    /// ([`Manipulator::LAYER`]), with V' > −s̄ᵀK_D s̄: (q, q̇, q_d, q̇_d, V', bound).
    pub violation: Option<(Vec<f64>, f64, f64)>,
    /// The largest V' + s̄ᵀK_D s̄ less its tolerance where the law must hold (≤ 0 when it does).
    pub worst: f64,
    /// The largest V' + s̄ᵀK_D s̄ inside the band (where ċ enters V_ε'): what ċ ≈ 0 costs.
    pub band_cost: f64,
    /// How many points fell in the band.
    pub band_points: usize,
}

fn random_state<const N: usize>(rng: &mut Rng) -> [[f64; N]; 5] {
    let q = std::array::from_fn(|_| rng.uniform(-3.0, 3.0));
    let dq = std::array::from_fn(|_| rng.uniform(-2.0, 2.0));
    // Desired states near the actual ones, so s is often small (in and near the band).
    let scale = rng.decades(-3.0, 0.0);
    let qd = std::array::from_fn(|i| q[i] + scale * rng.uniform(-1.0, 1.0));
    let dqd = std::array::from_fn(|i| dq[i] + scale * rng.uniform(-1.0, 1.0));
    let ddqd = std::array::from_fn(|_| rng.uniform(-2.0, 2.0));
    [q, dq, qd, dqd, ddqd]
}

/// A layer law's states u (its first N estimates) where the check can tell a wrong law: u
/// draws a large −(γ_h/γ)·Σ k_i u_i z_i(u_i) into V' as soon as |u_i| > ε_i, which would hide a
/// missing term, so each u_i is near s_i (s̄_i small) or within its zone (|u_i| ≤ 2ε_i), half
/// and half.
fn layer_states<M: Manipulator<N>, const N: usize>(rng: &mut Rng, s: &[f64; N], u: &mut [f64]) {
    let eps = M::EPS.unwrap_or([1.0; N]);
    for i in 0..N {
        u[i] = if rng.uniform(0.0, 1.0) < 0.5 {
            s[i] + rng.decades(-4.0, -1.0) * rng.uniform(-1.0, 1.0)
        } else {
            rng.uniform(-2.0, 2.0) * eps[i]
        };
    }
}

/// V̇ along the true motion at one state, by central differences of the controller's own V
/// at steps h and h/2 (h scaled to the motion), with the tolerance their disagreement and
/// V's rounding allow: (V̇ at h/2, tolerance).
fn v_dot<M: Manipulator<N> + Clone, const N: usize>(
    c: &M,
    est: M::Estimates,
    r: M::Estimates,
    [q, dq, qd, dqd, ddqd]: [&[f64; N]; 5],
    ddq: &[f64; N],
    theta: &M::Params,
) -> (f64, f64) {
    let at = |h: f64| {
        let mv =
            |x: &[f64; N], d: &[f64; N]| -> [f64; N] { std::array::from_fn(|i| x[i] + h * d[i]) };
        let mut d = c.clone();
        let mut e = est;
        for (v, rk) in e.as_mut().iter_mut().zip(r.as_ref()) {
            *v += h * rk;
        }
        d.set_estimates(&e);
        d.lyapunov(
            &mv(q, dq),
            &mv(dq, ddq),
            &mv(qd, dqd),
            &mv(dqd, ddqd),
            ddqd,
            theta,
        )
    };
    let norm = 1.0
        + dq.iter()
            .chain(ddq)
            .chain(dqd)
            .chain(ddqd)
            .map(|v| v.abs())
            .sum::<f64>()
        + r.as_ref().iter().map(|v| v.abs()).sum::<f64>();
    let h = 1e-7 / norm;
    let d1 = (at(h) - at(-h)) / (2.0 * h);
    let d2 = (at(h / 2.0) - at(-h / 2.0)) / h;
    let v = at(0.0).abs();
    (
        d2,
        2.0 * (d1 - d2).abs() + 128.0 * f64::EPSILON * (1.0 + v) / h,
    )
}

/// Pointwise check at `points` random states, with the true parameters `theta` and random
/// estimates of magnitude ≤ `estimate`.
pub fn pointwise<M: Manipulator<N> + Clone, const N: usize>(
    ctl: &M,
    theta: &M::Params,
    points: usize,
    estimate: f64,
    seed: u64,
) -> Pointwise {
    let mut rng = Rng::new(seed);
    let mut out = Pointwise {
        points,
        worst: f64::NEG_INFINITY,
        band_cost: f64::NEG_INFINITY,
        ..Pointwise::default()
    };
    for _ in 0..points {
        let [q, dq, qd, dqd, ddqd] = random_state::<N>(&mut rng);
        let mut c = ctl.clone();
        let mut est = <M::Estimates as lac_runtime::Zeroed>::zeroed();
        for v in est.as_mut() {
            *v = rng.uniform(-estimate, estimate);
        }
        if M::LAYER {
            // s does not depend on the estimates: the controller's own, at any of them.
            let [s, _] = c.sliding(&q, &dq, &qd, &dqd, &ddqd);
            layer_states::<M, N>(&mut rng, &s, est.as_mut());
        }
        c.set_estimates(&est);
        let tau = c.torque(&q, &dq, &qd, &dqd, &ddqd);
        let ddq = acceleration::<M, N>(&q, &dq, &tau, theta);
        let r = c.rates(&q, &dq, &qd, &dqd, &ddqd);
        let (d2, tol) = v_dot::<M, N>(&c, est, r, [&q, &dq, &qd, &dqd, &ddqd], &ddq, theta);
        let [s, bar] = c.sliding(&q, &dq, &qd, &dqd, &ddqd);
        let bound = -(0..N).map(|i| M::KD[i] * bar[i] * bar[i]).sum::<f64>();
        let excess = d2 - bound;
        let band = in_band(&s, M::EPS);
        if band {
            out.band_points += 1;
            out.band_cost = out.band_cost.max(excess);
        }
        // The paper's smooth laws neglect ċ in the band; a layer law must hold there too.
        if !band || M::LAYER {
            out.worst = out.worst.max(excess - tol);
            if excess > tol && out.violation.is_none() {
                let state: Vec<f64> = q
                    .iter()
                    .chain(&dq)
                    .chain(&qd)
                    .chain(&dqd)
                    .copied()
                    .collect();
                out.violation = Some((state, d2, bound));
            }
        }
    }
    out
}

/// A simulated run of a manipulator.
#[derive(Clone, Debug, Default)]
pub struct Run {
    /// Sample times.
    pub t: Vec<f64>,
    /// q̃ = q − q_d per joint, per sample.
    pub error: Vec<Vec<f64>>,
    /// τ per joint, per sample.
    pub torque: Vec<Vec<f64>>,
    /// Each estimate's trajectory.
    pub estimates: Vec<Vec<f64>>,
    /// V per sample at the plant's true parameters; empty for a plant outside the model's
    /// family ([`simulate_on`] without them), where V is not defined.
    pub v: Vec<f64>,
    /// The first sample at which q, q̇, τ or an estimate was not finite; the run stops there
    /// and holds only the samples before it.
    pub diverged: Option<Divergence>,
}

/// How a run senses and acts, beyond the ideal simulation.
#[derive(Clone, Copy, Debug, Default)]
pub struct Hardware {
    /// Position quantisation step (e.g. 350°/4096 for a 12-bit A/D over 350°), 0 for none.
    pub quantum: f64,
    /// Velocity from a filtered difference of the measured position: the filter's time constant
    /// (0: use the true velocity).
    pub velocity_filter: f64,
    /// Torque limit |τ_i| ≤ this (0: none).
    pub torque_limit: f64,
    /// Standard deviation-like amplitude of uniform position noise (0: none).
    pub noise: f64,
}

impl Hardware {
    /// What the controller reads of a joint at `x`: with uniform noise of amplitude `noise`,
    /// then rounded to multiples of `quantum`.
    pub fn read(&self, x: f64, rng: &mut Rng) -> f64 {
        let sensor = crate::simulate::Sensor {
            noise: self.noise,
            quantum: self.quantum,
            filter: 0.0,
        };
        sensor.read(x, rng)
    }

    /// The velocity the controller sees at sample `k`: the true `dq`, or, with a velocity
    /// filter, the first-order filtered difference of the readings `meas` and `prev` (0 at the
    /// first sample), `state` holding the filter's output.
    pub fn velocity(
        &self,
        k: usize,
        meas: f64,
        prev: f64,
        dq: f64,
        state: &mut f64,
        dt: f64,
    ) -> f64 {
        if self.velocity_filter > 0.0 {
            let raw = if k == 0 { 0.0 } else { (meas - prev) / dt };
            *state += dt / (self.velocity_filter + dt) * (raw - *state);
            *state
        } else {
            dq
        }
    }
}

/// Simulates `t_end` s of the controller on its own model at the true parameters `theta`: the
/// controller samples every `dt` (zero-order hold), the arm integrates with RK4 in `substeps`;
/// `desired(t)` gives q_d, q̇_d, q̈_d. The run stops at the first sample whose q, q̇, τ or
/// estimates are not finite, or when the arm's state leaves the reals during a sample, and
/// records when and what in [`Run::diverged`]. [`simulate_on`] with the plant
/// [`Model`]`::new(*theta)` and V at `theta`.
#[allow(clippy::too_many_arguments)]
pub fn simulate<M: Manipulator<N>, const N: usize>(
    ctl: &mut M,
    theta: &M::Params,
    desired: impl Fn(f64) -> [[f64; N]; 3],
    dt: f64,
    t_end: f64,
    substeps: usize,
    hw: Hardware,
    seed: u64,
) -> Run {
    let plant = Model::<M, N>::new(*theta);
    simulate_on(
        ctl,
        &plant,
        Some(theta),
        desired,
        dt,
        t_end,
        substeps,
        hw,
        seed,
    )
}

/// As [`simulate`], on any [`Plant`] — the model at other parameters (a payload:
/// [`crate::simulate::plant::add_point_mass`]), another arm, or one with friction the model lacks. `v_at`
/// is the θ at which [`Run::v`] records the controller's V: the plant's true parameters when
/// it is in the model's family; `None` when it is not (V is not defined there) and `Run::v`
/// stays empty.
#[allow(clippy::too_many_arguments)]
pub fn simulate_on<M: Manipulator<N>, P: Plant<N>, const N: usize>(
    ctl: &mut M,
    plant: &P,
    v_at: Option<&M::Params>,
    desired: impl Fn(f64) -> [[f64; N]; 3],
    dt: f64,
    t_end: f64,
    substeps: usize,
    hw: Hardware,
    seed: u64,
) -> Run {
    let mut rng = Rng::new(seed);
    let (mut q, mut dq) = ([0.0; N], [0.0; N]);
    let steps = (t_end / dt).round() as usize;
    let mut run = Run {
        estimates: vec![Vec::new(); ctl.estimates().as_ref().len()],
        ..Run::default()
    };
    let mut prev_meas = q;
    let mut dq_filt = [0.0; N];
    for k in 0..steps {
        let t = k as f64 * dt;
        let [qd, dqd, ddqd] = desired(t);
        // What the controller sees.
        let meas: [f64; N] = std::array::from_fn(|i| hw.read(q[i], &mut rng));
        let vel: [f64; N] = std::array::from_fn(|i| {
            hw.velocity(k, meas[i], prev_meas[i], dq[i], &mut dq_filt[i], dt)
        });
        prev_meas = meas;
        if let Some(what) = non_finite_state(&q, &dq) {
            run.diverged = Some(Divergence { t, what });
            break;
        }
        let v = v_at.map(|theta| ctl.lyapunov(&q, &dq, &qd, &dqd, &ddqd, theta));
        let mut tau = ctl.step(&meas, &vel, &qd, &dqd, &ddqd, dt);
        if hw.torque_limit > 0.0 {
            for x in &mut tau {
                *x = x.clamp(-hw.torque_limit, hw.torque_limit);
            }
        }
        if let Some(what) = non_finite_output(&tau, ctl.estimates().as_ref()) {
            run.diverged = Some(Divergence { t, what });
            break;
        }
        run.v.extend(v);
        run.t.push(t);
        run.error.push((0..N).map(|i| q[i] - qd[i]).collect());
        run.torque.push(tau.to_vec());
        for (tr, v) in run.estimates.iter_mut().zip(ctl.estimates().as_ref()) {
            tr.push(*v);
        }
        integrate_sample(plant, &mut q, &mut dq, &tau, dt, substeps);
        if let Some(what) = non_finite_state(&q, &dq) {
            run.diverged = Some(Divergence {
                t: t + dt,
                what: format!("{what} (during the sample from t = {t})"),
            });
            break;
        }
    }
    run
}

/// One sample of the arm under the torque `tau` held for `dt` (zero-order hold): `substeps`
/// classical RK4 steps of (q, q̇) through the plant's acceleration.
fn integrate_sample<P: Plant<N>, const N: usize>(
    plant: &P,
    q: &mut [f64; N],
    dq: &mut [f64; N],
    tau: &[f64; N],
    dt: f64,
    substeps: usize,
) {
    let h = dt / substeps as f64;
    let f = |q: &[f64; N], dq: &[f64; N]| plant.acceleration(q, dq, tau);
    for _ in 0..substeps {
        let add = |x: &[f64; N], d: &[f64; N], w: f64| -> [f64; N] {
            std::array::from_fn(|i| x[i] + w * d[i])
        };
        let k1v = f(q, dq);
        let k1q = *dq;
        let (q2, v2) = (add(q, &k1q, h / 2.0), add(dq, &k1v, h / 2.0));
        let k2v = f(&q2, &v2);
        let k2q = v2;
        let (q3, v3) = (add(q, &k2q, h / 2.0), add(dq, &k2v, h / 2.0));
        let k3v = f(&q3, &v3);
        let k3q = v3;
        let (q4, v4) = (add(q, &k3q, h), add(dq, &k3v, h));
        let k4v = f(&q4, &v4);
        let k4q = v4;
        for i in 0..N {
            q[i] += h / 6.0 * (k1q[i] + 2.0 * k2q[i] + 2.0 * k3q[i] + k4q[i]);
            dq[i] += h / 6.0 * (k1v[i] + 2.0 * k2v[i] + 2.0 * k3v[i] + k4v[i]);
        }
    }
}

/// A manipulator controller with adaptation off: the same law's τ at estimates held where
/// they are when it is wrapped (or set with `set_estimates`) — the fixed-model controller the
/// adaptive one is compared with. Its `rates` are 0 and `step` returns the law's τ and puts the
/// estimates back.
#[derive(Clone, Debug)]
pub struct Held<M>(pub M);

impl<M: Manipulator<N>, const N: usize> Manipulator<N> for Held<M> {
    type Params = M::Params;
    type Estimates = M::Estimates;
    const SPEC: &'static str = M::SPEC;
    const LAMBDA: [f64; N] = M::LAMBDA;
    const KD: [f64; N] = M::KD;
    const EPS: Option<[f64; N]> = M::EPS;
    const LAYER: bool = M::LAYER;
    fn torque(
        &self,
        q: &[f64; N],
        dq: &[f64; N],
        qd: &[f64; N],
        dqd: &[f64; N],
        ddqd: &[f64; N],
    ) -> [f64; N] {
        self.0.torque(q, dq, qd, dqd, ddqd)
    }
    fn rates(
        &self,
        _: &[f64; N],
        _: &[f64; N],
        _: &[f64; N],
        _: &[f64; N],
        _: &[f64; N],
    ) -> M::Estimates {
        <M::Estimates as lac_runtime::Zeroed>::zeroed()
    }
    fn step(
        &mut self,
        q: &[f64; N],
        dq: &[f64; N],
        qd: &[f64; N],
        dqd: &[f64; N],
        ddqd: &[f64; N],
        dt: f64,
    ) -> [f64; N] {
        let held = self.0.estimates();
        let tau = self.0.step(q, dq, qd, dqd, ddqd, dt);
        self.0.set_estimates(&held);
        tau
    }
    fn lyapunov(
        &self,
        q: &[f64; N],
        dq: &[f64; N],
        qd: &[f64; N],
        dqd: &[f64; N],
        ddqd: &[f64; N],
        theta: &M::Params,
    ) -> f64 {
        self.0.lyapunov(q, dq, qd, dqd, ddqd, theta)
    }
    fn sliding(
        &self,
        q: &[f64; N],
        dq: &[f64; N],
        qd: &[f64; N],
        dqd: &[f64; N],
        ddqd: &[f64; N],
    ) -> [[f64; N]; 2] {
        self.0.sliding(q, dq, qd, dqd, ddqd)
    }
    fn inertia(q: &[f64; N], theta: &M::Params) -> [[f64; N]; N] {
        M::inertia(q, theta)
    }
    fn coriolis(q: &[f64; N], dq: &[f64; N], theta: &M::Params) -> [[f64; N]; N] {
        M::coriolis(q, dq, theta)
    }
    fn gravity(q: &[f64; N], theta: &M::Params) -> [f64; N] {
        M::gravity(q, theta)
    }
    fn friction(q: &[f64; N], dq: &[f64; N], theta: &M::Params) -> [f64; N] {
        M::friction(q, dq, theta)
    }
    fn estimates(&self) -> M::Estimates {
        self.0.estimates()
    }
    fn set_estimates(&mut self, v: &M::Estimates) {
        self.0.set_estimates(v);
    }
    fn rejected(&self) -> u32 {
        self.0.rejected()
    }
}

/// Which of q, q̇ is not finite, if one is: `q2`, `q̇1`, ….
fn non_finite_state<const N: usize>(q: &[f64; N], dq: &[f64; N]) -> Option<String> {
    if let Some(i) = q.iter().position(|v| !v.is_finite()) {
        return Some(format!("q{}", i + 1));
    }
    dq.iter()
        .position(|v| !v.is_finite())
        .map(|i| format!("q̇{}", i + 1))
}

/// Which τ_i or estimate (by index in `rates` order) is not finite, if one is.
fn non_finite_output(tau: &[f64], est: &[f64]) -> Option<String> {
    if let Some(i) = tau.iter().position(|v| !v.is_finite()) {
        return Some(format!("τ{}", i + 1));
    }
    est.iter()
        .position(|v| !v.is_finite())
        .map(|k| format!("estimate {k}"))
}

impl Run {
    /// The samples at t ≥ `after`, and whether the run reached its end: summaries of a run
    /// that diverged are `None`, never a number computed from the part before.
    fn tail(&self, after: f64) -> Option<impl Iterator<Item = &Vec<f64>> + Clone> {
        if self.diverged.is_some() {
            return None;
        }
        Some(
            self.t
                .iter()
                .zip(&self.error)
                .filter(move |(t, _)| **t >= after)
                .map(|(_, e)| e),
        )
    }

    /// max |q̃_i| for t ≥ `after`; `None` if the run diverged or has no sample there.
    pub fn max_error(&self, joint: usize, after: f64) -> Option<f64> {
        max_finite(self.tail(after)?.map(|e| e[joint].abs()))
    }

    /// RMS of q̃_i for t ≥ `after`; `None` if the run diverged or has no sample there.
    pub fn rms_error(&self, joint: usize, after: f64) -> Option<f64> {
        let tail = self.tail(after)?;
        let n = tail.clone().count();
        if n == 0 {
            return None;
        }
        let sum: f64 = tail.map(|e| e[joint] * e[joint]).sum();
        Some((sum / n as f64).sqrt()).filter(|r| r.is_finite())
    }

    /// max |τ_i| over the run; `None` if the run diverged or is empty.
    pub fn max_torque(&self, joint: usize) -> Option<f64> {
        if self.diverged.is_some() {
            return None;
        }
        max_finite(self.torque.iter().map(|t| t[joint].abs()))
    }

    /// The run in words: per joint max |q̃_i| and RMS q̃_i for t ≥ `after` and max |τ_i| — or,
    /// for a run that diverged, when and what left the reals and after how many finite
    /// samples, with no number computed from the part before. Never prints inf or NaN.
    pub fn summary(&self, after: f64) -> String {
        let n = self.t.len();
        let samples = format!("{n} finite sample{}", if n == 1 { "" } else { "s" });
        if let Some(d) = &self.diverged {
            return format!(
                "the loop diverged at t = {} s: {} became infinite or not a number after \
                 {samples}; nothing past that point is summarised",
                crate::simulate::time(d.t),
                d.what
            );
        }
        let joints = self.error.first().map_or(0, Vec::len);
        let mut out = match self.t.last() {
            Some(last) => format!("{samples}, t = 0 to {} s", crate::simulate::time(*last)),
            None => samples,
        };
        let after_text = crate::simulate::number(after);
        for i in 0..joints {
            let j = i + 1;
            let _ = write!(out, "\n  joint {j}: ");
            let _ = match (self.max_error(i, after), self.rms_error(i, after)) {
                (Some(max), Some(rms)) => write!(
                    out,
                    "max |q̃{j}| = {max:.4e}, RMS q̃{j} = {rms:.4e} for t ≥ {after_text} s"
                ),
                _ => write!(out, "no sample at t ≥ {after_text} s"),
            };
            if let Some(tau) = self.max_torque(i) {
                let _ = write!(out, "; max |τ{j}| = {tau:.4e}");
            }
        }
        out
    }
}

/// The largest of `xs`; `None` if there is none or one is not finite (NaN would otherwise be
/// dropped by `f64::max`).
fn max_finite(xs: impl Iterator<Item = f64>) -> Option<f64> {
    let mut out = None;
    for x in xs {
        if !x.is_finite() {
            return None;
        }
        out = Some(out.map_or(x, |m: f64| m.max(x)));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// What the toy controller does wrong, from which sample on.
    #[derive(Clone, Copy, Debug)]
    enum Fault {
        None,
        InfiniteTorque(usize),
        NanEstimate(usize),
        /// τ = 10⁶·q̃: the loop runs away until the numbers overflow.
        PositiveFeedback,
    }

    /// A unit mass (H = 1, no C, g or friction) under a controller that does nothing or one
    /// thing wrong.
    #[derive(Clone, Copy, Debug)]
    struct Toy {
        fault: Fault,
        samples: usize,
        est: [f64; 1],
    }

    impl Toy {
        fn new(fault: Fault) -> Self {
            Toy {
                fault,
                samples: 0,
                est: [0.0],
            }
        }
    }

    impl Manipulator<1> for Toy {
        type Params = [f64; 1];
        type Estimates = [f64; 1];
        const SPEC: &'static str = "";
        const LAMBDA: [f64; 1] = [1.0];
        const KD: [f64; 1] = [1.0];
        const EPS: Option<[f64; 1]> = None;
        fn torque(
            &self,
            q: &[f64; 1],
            _: &[f64; 1],
            qd: &[f64; 1],
            _: &[f64; 1],
            _: &[f64; 1],
        ) -> [f64; 1] {
            match self.fault {
                Fault::InfiniteTorque(k) if self.samples >= k => [f64::INFINITY],
                Fault::PositiveFeedback => [1e6 * (q[0] - qd[0])],
                _ => [0.0],
            }
        }
        fn rates(
            &self,
            _: &[f64; 1],
            _: &[f64; 1],
            _: &[f64; 1],
            _: &[f64; 1],
            _: &[f64; 1],
        ) -> [f64; 1] {
            [0.0]
        }
        fn step(
            &mut self,
            q: &[f64; 1],
            dq: &[f64; 1],
            qd: &[f64; 1],
            dqd: &[f64; 1],
            ddqd: &[f64; 1],
            _: f64,
        ) -> [f64; 1] {
            let tau = self.torque(q, dq, qd, dqd, ddqd);
            if matches!(self.fault, Fault::NanEstimate(k) if self.samples >= k) {
                self.est = [f64::NAN];
            }
            self.samples += 1;
            tau
        }
        fn lyapunov(
            &self,
            _: &[f64; 1],
            _: &[f64; 1],
            _: &[f64; 1],
            _: &[f64; 1],
            _: &[f64; 1],
            _: &[f64; 1],
        ) -> f64 {
            0.0
        }
        fn sliding(
            &self,
            q: &[f64; 1],
            dq: &[f64; 1],
            qd: &[f64; 1],
            dqd: &[f64; 1],
            _: &[f64; 1],
        ) -> [[f64; 1]; 2] {
            let s = [dq[0] - dqd[0] + (q[0] - qd[0])];
            [s, s]
        }
        fn inertia(_: &[f64; 1], _: &[f64; 1]) -> [[f64; 1]; 1] {
            [[1.0]]
        }
        fn coriolis(_: &[f64; 1], _: &[f64; 1], _: &[f64; 1]) -> [[f64; 1]; 1] {
            [[0.0]]
        }
        fn gravity(_: &[f64; 1], _: &[f64; 1]) -> [f64; 1] {
            [0.0]
        }
        fn friction(_: &[f64; 1], _: &[f64; 1], _: &[f64; 1]) -> [f64; 1] {
            [0.0]
        }
        fn estimates(&self) -> [f64; 1] {
            self.est
        }
        fn set_estimates(&mut self, v: &[f64; 1]) {
            self.est = *v;
        }
    }

    /// q_d = t: with τ = 0 the mass stays at 0 and q̃ = −t.
    fn ramp(t: f64) -> [[f64; 1]; 3] {
        [[t], [1.0], [0.0]]
    }

    fn run(fault: Fault, dt: f64, t_end: f64) -> Run {
        let mut c = Toy::new(fault);
        simulate(&mut c, &[0.0], ramp, dt, t_end, 1, Hardware::default(), 1)
    }

    fn assert_no_number_past_divergence(r: &Run) {
        assert!(r.diverged.is_some());
        assert_eq!(r.max_error(0, 0.0), None);
        assert_eq!(r.rms_error(0, 0.0), None);
        assert_eq!(r.max_torque(0), None);
        let text = r.summary(0.0);
        // As Rust prints them: `inf`, `-inf`, `NaN`.
        let words: Vec<&str> = text.split(|c: char| !c.is_alphanumeric()).collect();
        assert!(!words.contains(&"inf") && !words.contains(&"NaN"), "{text}");
    }

    #[test]
    fn a_run_that_ends_is_summarised_with_its_numbers() {
        // Samples at t = 0, 0.5, 1, 1.5: q̃ = −t.
        let r = run(Fault::None, 0.5, 2.0);
        assert_eq!(r.t, [0.0, 0.5, 1.0, 1.5]);
        assert_eq!(r.diverged, None);
        assert_eq!(r.max_error(0, 1.0), Some(1.5));
        assert_eq!(r.rms_error(0, 1.0), Some(1.625f64.sqrt()));
        assert_eq!(r.max_torque(0), Some(0.0));
        assert_eq!(r.max_error(0, 5.0), None);
        assert_eq!(r.rms_error(0, 5.0), None);
        assert_eq!(
            r.summary(1.0),
            "4 finite samples, t = 0 to 1.5 s\n  joint 1: max |q̃1| = 1.5000e0, RMS q̃1 = \
             1.2748e0 for t ≥ 1 s; max |τ1| = 0.0000e0"
        );
        assert_eq!(
            r.summary(5.0),
            "4 finite samples, t = 0 to 1.5 s\n  joint 1: no sample at t ≥ 5 s; max |τ1| = 0.0000e0"
        );
    }

    #[test]
    fn an_infinite_torque_is_reported_when_and_where() {
        let r = run(Fault::InfiniteTorque(3), 0.5, 10.0);
        assert_eq!(
            r.diverged,
            Some(Divergence {
                t: 1.5,
                what: "τ1".into()
            })
        );
        assert_eq!(r.t.len(), 3);
        assert_no_number_past_divergence(&r);
        assert_eq!(
            r.summary(0.0),
            "the loop diverged at t = 1.5 s: τ1 became infinite or not a number after 3 finite \
             samples; nothing past that point is summarised"
        );
    }

    #[test]
    fn a_nan_estimate_is_reported_when_and_where() {
        let r = run(Fault::NanEstimate(2), 0.5, 10.0);
        assert_eq!(
            r.diverged,
            Some(Divergence {
                t: 1.0,
                what: "estimate 0".into()
            })
        );
        assert_eq!(r.t.len(), 2);
        assert_no_number_past_divergence(&r);
    }

    /// The failure of the issue: a loop that blows up to 1e300 and then to inf or NaN; the
    /// finite samples before are huge, and no summary is computed from them.
    #[test]
    fn a_loop_that_runs_away_reports_its_divergence_not_a_maximum() {
        let dt = 1e-3;
        let r = run(Fault::PositiveFeedback, dt, 5.0);
        let d = r.diverged.clone().expect("the loop runs away");
        // q̃ grows like e^(1000 t) from 1e-3: it overflows f64 between t = 0.5 and 1 s.
        assert!(d.t > 0.5 && d.t < 1.0, "{d:?}");
        assert!(
            ["τ1", "q1", "q̇1"].iter().any(|w| d.what.starts_with(w)),
            "{d:?}"
        );
        // The run holds exactly the samples before the divergence.
        assert!(
            (r.t.len() as f64 * dt - d.t).abs() <= dt * 1.000_001,
            "{} samples, diverged at {}",
            r.t.len(),
            d.t
        );
        let largest = r.error.iter().map(|e| e[0].abs()).fold(0.0, f64::max);
        assert!(largest > 1e100, "{largest}");
        assert_no_number_past_divergence(&r);
        let text = r.summary(0.0);
        assert!(
            text.starts_with(&format!(
                "the loop diverged at t = {} s: {}",
                crate::simulate::time(d.t),
                d.what
            )),
            "{text}"
        );
    }
}
