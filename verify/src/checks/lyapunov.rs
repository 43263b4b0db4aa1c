//! Lyapunov checks against the emitted code (or any [`Controller`], hand-written ones too).
//!
//! (a) **Pointwise**: at sampled (x, e, θ, θ̂), with ė = −k·e + φ₀ + f(x, θ) + u from the
//! controller's own `control` and the true f, and θ̂' from its `rates`, the derivative of its V
//! along (ė, θ̂') — a central difference of `lyapunov` in that direction — must satisfy
//! V' ≤ −k·ē² (Theorems 1–5), up to a stated rounding tolerance.
//!
//! (b) **Closed loop**: the error dynamics driven by random bounded smooth signals x(t) with the
//! controller sampled every `dt` (zero-order hold) and e integrated by RK4 sub-steps; V must not
//! rise by more than the sampling explains (the held u against the continuous law, and the
//! Euler jump of the estimates, accounted for per sample), k·∫ē² must not exceed V(0) − V(T),
//! and e must enter |e| ≤ ε (smooth law) or |e| ≤ |e(0)|/100 (sign law).

use lac_generator::model::range::Range;
use lac_runtime::{Controller, Zeroed};

use crate::rng::Rng;

/// The state where a check was worst.
#[derive(Clone, Debug, PartialEq)]
pub struct State {
    /// Signals x.
    pub x: Vec<f64>,
    /// Error e.
    pub e: f64,
    /// True θ.
    pub theta: Vec<f64>,
    /// Estimates θ̂.
    pub estimates: Vec<f64>,
    /// V' there.
    pub v_dot: f64,
    /// −k·ē² there.
    pub bound: f64,
}

/// The result of a pointwise check.
#[derive(Clone, Debug)]
pub struct Pointwise {
    /// Points checked.
    pub points: usize,
    /// The first point where V' > −k·ē² + tolerance, if any.
    pub violation: Option<State>,
    /// The point of largest V' + k·ē² (the closest call), for the report.
    pub worst: Option<State>,
}

/// Domain of the samples.
#[derive(Clone, Copy, Debug)]
pub struct Domain {
    /// |x_i| ≤ this.
    pub x: f64,
    /// |e| ≤ this.
    pub e: f64,
    /// |θ_j| ≤ this (θ_j ≥ 0 where the spec says so).
    pub theta: f64,
    /// |θ̂_k| ≤ this.
    pub estimate: f64,
}

impl Default for Domain {
    fn default() -> Self {
        Domain {
            x: 5.0,
            e: 2.0,
            theta: 5.0,
            estimate: 5.0,
        }
    }
}

fn dead_zone(e: f64, eps: Option<f64>) -> f64 {
    eps.map_or(e, |eps| lac_runtime::dead_zone(e, eps))
}

/// Each parameter's declared range Θ_j, read from the controller's spec (all of ℝ for
/// hand-written controllers without one).
pub fn param_ranges<C: Controller<Real = f64>>() -> Vec<Range> {
    let n = C::Params::zeroed().as_ref().len();
    match lac_generator::compile_str(lac_generator::origin::name(C::SPEC), C::SPEC) {
        Ok(c) => c.model.params.iter().map(|p| p.range).collect(),
        Err(_) => vec![Range::default(); n],
    }
}

/// A true θ_j in Θ_j: magnitude `m` with a random sign, folded into the range.
fn true_theta(rng: &mut Rng, range: Option<&Range>, m: f64) -> f64 {
    let t = rng.sign() * m;
    range.map_or(t, |r| r.fold(t))
}

/// V' along (ė, θ̂') at one state, and its rounding tolerance.
fn v_dot<C: Controller<Real = f64> + Clone>(
    c: &C,
    x: &C::Signals,
    e: f64,
    theta: &C::Params,
) -> (f64, f64) {
    let u = c.control(x, e);
    let e_dot = -C::RATE * e + C::known(x, e) + C::model(x, e, theta) + C::input(x) * u;
    let r = c.rates(x, e);
    let est = c.estimates();
    let norm = e_dot.abs() + r.as_ref().iter().map(|v| v.abs()).sum::<f64>();
    if norm == 0.0 {
        return (0.0, 0.0);
    }
    let scale = 1.0 + e.abs() + est.as_ref().iter().map(|v| v.abs()).sum::<f64>();
    let at = |step: f64| {
        let mut d = c.clone();
        let mut moved = est;
        for (m, rk) in moved.as_mut().iter_mut().zip(r.as_ref()) {
            *m += step * rk;
        }
        d.set_estimates(&moved);
        d.lyapunov(e + step * e_dot, theta)
    };
    let v = c.lyapunov(e, theta).abs();
    // Central differences at h and h/2: their gap bounds the truncation error (V is only C¹
    // at the edge of the dead zone), 64 ulps of V over 2h the rounding.
    let diff = |h: f64| {
        (
            (at(h) - at(-h)) / (2.0 * h),
            64.0 * f64::EPSILON * (1.0 + v) / h,
        )
    };
    let h = 1e-6 * scale / norm;
    let (d1, r1) = diff(h);
    let (d2, r2) = diff(h / 2.0);
    (d2, 2.0 * (d1 - d2).abs() + r1 + r2)
}

/// Pointwise check (a) at `points` random states.
pub fn pointwise<C: Controller<Real = f64> + Clone + Default>(
    points: usize,
    domain: Domain,
    seed: u64,
) -> Pointwise {
    let ranges = param_ranges::<C>();
    let mut rng = Rng::new(seed);
    let base = C::default();
    let eps = base.eps();
    let mut worst: Option<(f64, State)> = None;
    for _ in 0..points {
        let mut x = C::Signals::zeroed();
        for v in x.as_mut() {
            *v = rng.uniform(-domain.x, domain.x);
        }
        let e = match (rng.chance(0.3), eps) {
            (true, Some(eps)) => rng.uniform(-2.0 * eps, 2.0 * eps),
            _ => rng.uniform(-domain.e, domain.e),
        };
        let mut theta = C::Params::zeroed();
        for (j, t) in theta.as_mut().iter_mut().enumerate() {
            let m = rng.uniform(0.0, domain.theta);
            *t = true_theta(&mut rng, ranges.get(j), m);
        }
        let mut c = base.clone();
        let mut est = C::Estimates::zeroed();
        for v in est.as_mut() {
            *v = rng.uniform(-domain.estimate, domain.estimate);
        }
        c.set_estimates(&est);
        let (vd, tol) = v_dot(&c, &x, e, &theta);
        let eb = dead_zone(e, eps);
        let bound = -C::RATE * eb * eb;
        let state = State {
            x: x.as_ref().to_vec(),
            e,
            theta: theta.as_ref().to_vec(),
            estimates: est.as_ref().to_vec(),
            v_dot: vd,
            bound,
        };
        let excess = vd - bound;
        if excess > tol {
            return Pointwise {
                points,
                violation: Some(state.clone()),
                worst: Some(state),
            };
        }
        if worst.as_ref().is_none_or(|(w, _)| excess > *w) {
            worst = Some((excess, state));
        }
    }
    Pointwise {
        points,
        violation: None,
        worst: worst.map(|(_, s)| s),
    }
}

/// A closed-loop run's summary.
#[derive(Clone, Debug)]
pub struct ClosedLoop {
    /// Controller sample time.
    pub dt: f64,
    /// V at t = 0.
    pub v0: f64,
    /// The largest rise of V over one sample.
    pub max_rise: f64,
    /// The largest excess of a sample's rise of V over what the sampling explains (see
    /// [`closed_loop`]); ≤ 0 when V' ≤ −kē² holds.
    pub max_excess: f64,
    /// Where that excess was largest: the time and the state (x, e, θ̂) at the start of that
    /// sample.
    pub worst: (f64, State),
    /// max |e| over the last quarter of the run.
    pub tail_error: f64,
    /// The first time e entered its target band: |e| ≤ ε (smooth law) or |e| ≤ |e(0)|/100
    /// (sign law); `None` if it never did.
    pub entered: Option<f64>,
    /// k·∫ē² dt over the run (trapezoids on the samples).
    pub dissipated: f64,
    /// V at the end.
    pub v_end: f64,
    /// |e(0)|.
    pub e0: f64,
    /// θ of the run.
    pub theta: Vec<f64>,
    /// The time series (t, e, u, V) every sample.
    pub trace: Vec<[f64; 4]>,
}

/// Random bounded smooth signals: each x_i(t) = Σ of three sinusoids with random amplitude,
/// frequency (0.1–2 Hz) and phase, |x_i| ≤ `amplitude`.
#[derive(Clone, Debug)]
pub struct Signals {
    waves: Vec<[(f64, f64, f64); 3]>,
}

impl Signals {
    /// Draws the signals.
    pub fn random(n: usize, amplitude: f64, rng: &mut Rng) -> Self {
        let wave = |rng: &mut Rng| {
            (
                amplitude / 3.0 * rng.unit(),
                std::f64::consts::TAU * rng.uniform(0.1, 2.0),
                rng.uniform(0.0, 6.3),
            )
        };
        Signals {
            waves: (0..n).map(|_| [wave(rng), wave(rng), wave(rng)]).collect(),
        }
    }

    /// x(t).
    pub fn at(&self, t: f64, out: &mut [f64]) {
        for (o, w) in out.iter_mut().zip(&self.waves) {
            *o = w.iter().map(|(a, f, p)| a * (f * t + p).sin()).sum();
        }
    }
}

/// A controller with estimates drawn in [0, 1] and a true θ_j = ±m, m drawn in [0, 3], folded
/// into the parameter's range where it has one; θ first, then the estimates, from `rng`.
fn random_start<C: Controller<Real = f64> + Clone + Default>(rng: &mut Rng) -> (C, C::Params) {
    let ranges = param_ranges::<C>();
    let mut c = C::default();
    let mut theta = C::Params::zeroed();
    for (j, t) in theta.as_mut().iter_mut().enumerate() {
        let m = rng.uniform(0.0, 3.0);
        *t = true_theta(rng, ranges.get(j), m);
    }
    let mut est = C::Estimates::zeroed();
    for v in est.as_mut() {
        *v = rng.uniform(0.0, 1.0);
    }
    c.set_estimates(&est);
    (c, theta)
}

/// One sample of [`closed_loop`] from t: `step` at (x, e), then e by RK4 in [`SUBSTEPS`] with u
/// held and x moving; returns u and what the sampling costs V over the sample.
fn sample<C: Controller<Real = f64> + Clone>(
    c: &mut C,
    sig: &Signals,
    theta: &C::Params,
    x: &C::Signals,
    e: &mut f64,
    t: f64,
    dt: f64,
) -> (f64, f64) {
    let eps = c.eps();
    let h = dt / SUBSTEPS as f64;
    // What the sampling costs, against the continuous law at the same estimates θ̂_k:
    // ∫ |ē|·|u_held − u(x(s), e(s))| + |Σ_k ∂V/∂θ̂_k·(θ̂'(s) − θ̂'_k)| ds over the sample,
    // plus the forward-Euler jump of the estimates, Σ_k (dt·θ̂'_k)²/(2γ_k).
    let before = c.clone();
    let r0 = before.rates(x, *e);
    let grad = estimate_gradient(&before, *e, theta);
    let gains = before.gains();
    let euler: f64 = r0
        .as_ref()
        .iter()
        .zip(gains.as_ref())
        .map(|(r, g)| (dt * r).powi(2) / (2.0 * g))
        .sum();
    let u = c.step(x, *e, dt);
    let defect = |s: f64, e: f64| {
        let mut xs = C::Signals::zeroed();
        sig.at(s, xs.as_mut());
        let du = (u - before.control(&xs, e)).abs();
        let r = before.rates(&xs, e);
        let dr: f64 = grad
            .iter()
            .zip(r.as_ref().iter().zip(r0.as_ref()))
            .map(|(g, (a, b))| g * (a - b))
            .sum();
        dead_zone(e, eps).abs() * du + dr.abs()
    };
    // ė = −k·e + φ₀(x, e) + f(x, θ) + u, u held over the sample, x(t) moving.
    let rhs = |t: f64, e: f64| {
        let mut xs = C::Signals::zeroed();
        sig.at(t, xs.as_mut());
        -C::RATE * e + C::known(&xs, e) + C::model(&xs, e, theta) + C::input(&xs) * u
    };
    let mut cost = euler;
    for i in 0..SUBSTEPS {
        let s = t + i as f64 * h;
        let d0 = defect(s, *e);
        let k1 = rhs(s, *e);
        let k2 = rhs(s + h / 2.0, *e + h / 2.0 * k1);
        let k3 = rhs(s + h / 2.0, *e + h / 2.0 * k2);
        let k4 = rhs(s + h, *e + h * k3);
        *e += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
        cost += h * d0.max(defect(s + h, *e));
    }
    (u, cost)
}

/// RK4 steps per sample in [`closed_loop`].
const SUBSTEPS: usize = 8;

/// Closed-loop check (b): one run of `t_end` seconds at sample time `dt`.
pub fn closed_loop<C: Controller<Real = f64> + Clone + Default>(
    dt: f64,
    t_end: f64,
    seed: u64,
) -> ClosedLoop {
    let mut rng = Rng::new(seed);
    let (mut c, theta) = random_start::<C>(&mut rng);
    let n = C::Signals::zeroed().as_ref().len();
    let sig = Signals::random(n, 2.0, &mut rng);
    let mut e = rng.sign() * rng.uniform(0.5, 2.0);
    let e0 = e.abs();
    let mut x = C::Signals::zeroed();
    let steps = (t_end / dt).round() as usize;
    let mut trace = Vec::with_capacity(steps);
    let mut max_rise = f64::NEG_INFINITY;
    let mut max_excess = f64::NEG_INFINITY;
    let mut worst = (
        0.0,
        State {
            x: Vec::new(),
            e,
            theta: Vec::new(),
            estimates: Vec::new(),
            v_dot: 0.0,
            bound: 0.0,
        },
    );
    let mut v_prev = c.lyapunov(e, &theta);
    let v0 = v_prev;
    let eps = c.eps();
    for k in 0..steps {
        let t = k as f64 * dt;
        sig.at(t, x.as_mut());
        let before = c.clone();
        let e_start = e;
        let (u, cost) = sample(&mut c, &sig, &theta, &x, &mut e, t, dt);
        let v = c.lyapunov(e, &theta);
        max_rise = max_rise.max(v - v_prev);
        let excess = v - v_prev - cost - 1e-9 * (1.0 + v.abs());
        if excess > max_excess {
            max_excess = excess;
            let state = State {
                x: x.as_ref().to_vec(),
                e: e_start,
                theta: theta.as_ref().to_vec(),
                estimates: before.estimates().as_ref().to_vec(),
                v_dot: (v - v_prev) / dt,
                bound: -C::RATE * dead_zone(e_start, eps).powi(2),
            };
            worst = (t, state);
        }
        v_prev = v;
        trace.push([t + dt, e, u, v]);
    }
    let tail_error = trace[steps - steps / 4..]
        .iter()
        .fold(0.0f64, |m, r| m.max(r[1].abs()));
    let band = eps.unwrap_or(e0 / 100.0);
    let entered = trace.iter().find(|r| r[1].abs() <= band).map(|r| r[0]);
    let eb2 = |e: f64| dead_zone(e, eps).powi(2);
    let dissipated = C::RATE
        * trace
            .windows(2)
            .map(|w| 0.5 * dt * (eb2(w[0][1]) + eb2(w[1][1])))
            .sum::<f64>();
    ClosedLoop {
        dt,
        v0,
        max_rise,
        max_excess,
        worst,
        tail_error,
        entered,
        dissipated,
        v_end: v_prev,
        e0,
        theta: theta.as_ref().to_vec(),
        trace,
    }
}

/// ∂V/∂θ̂_k at the controller's estimates (V is quadratic in θ̂, so central differences are
/// exact up to rounding).
fn estimate_gradient<C: Controller<Real = f64> + Clone>(
    c: &C,
    e: f64,
    theta: &C::Params,
) -> Vec<f64> {
    let est = c.estimates();
    (0..est.as_ref().len())
        .map(|k| {
            let h = 1e-4 * (1.0 + est.as_ref()[k].abs());
            let at = |s: f64| {
                let mut d = c.clone();
                let mut m = est;
                m.as_mut()[k] += s * h;
                d.set_estimates(&m);
                d.lyapunov(e, theta)
            };
            (at(1.0) - at(-1.0)) / (2.0 * h)
        })
        .collect()
}

impl ClosedLoop {
    /// Whether V never rose by more than the sampling explains.
    pub fn v_monotone(&self) -> bool {
        self.max_excess <= 0.0
    }

    /// The integrated V' ≤ −kē²: k·∫ē² dt ≤ V(0) − V(T), up to 1% of V(0) for the sampling
    /// and the quadrature.
    pub fn dissipation_holds(&self) -> bool {
        self.dissipated <= self.v0 - self.v_end + 0.01 * self.v0
    }
}
