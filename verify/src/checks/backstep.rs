//! The Lyapunov checks of a chain's design (docs/backstepping.md) against any implementation of
//! its law — the emitted `step`'s functions, or the design's IR evaluated directly:
//!
//! - pointwise: V̇ ≤ −Σᵢkᵢzᵢ² − σ·Σⱼ(β̂ⱼ − βⱼ)β̂ⱼ + κ·(Σᵢεᵢ)·(Σⱼβⱼ) at random states, times,
//!   estimates and θ, with V̇ the central difference of the implementation's own V along the
//!   true chain and the implementation's update;
//! - closed loop: V(t) ≤ V(0)·e^−λt + c/λ along an RK4 run, λ = min(2·minᵢkᵢ, σ·minⱼγⱼ),
//!   c = κ(Σεᵢ)(Σβⱼ) + (σ/2)Σβⱼ², and |z₁| ≤ √(2c/λ) at its end.

use lac_generator::backstep::CompiledChain;
use lac_generator::backstep::design::KAPPA;
use lac_generator::ir::eval::{Env, eval_many};

use crate::rng::Rng;

/// A function of the state x, the time t and the estimates β̂.
pub type OfState<'a, T> = &'a dyn Fn(&[f64], f64, &[f64]) -> T;

/// The true chain ẋ(x, θ, u).
pub type Dynamics<'a> = &'a dyn Fn(&[f64], &[f64], f64) -> Vec<f64>;

/// A chain's law as the checks call it; every slice is in the spec's order.
pub struct ChainLaw<'a> {
    /// zᵢ(x, t, β̂).
    pub errors: OfState<'a, Vec<f64>>,
    /// u(x, t, β̂).
    pub control: OfState<'a, f64>,
    /// β̂̇(x, t, β̂).
    pub rates: OfState<'a, Vec<f64>>,
    /// ẋ(x, θ, u), the true chain.
    pub dynamics: Dynamics<'a>,
}

/// The design's numbers the bound is stated with, from the spec (not from the emitted code).
#[derive(Clone, Debug)]
pub struct Allowance {
    /// k₁ … kₙ.
    pub rates: Vec<f64>,
    /// γⱼ.
    pub gains: Vec<f64>,
    /// ε of each level.
    pub eps: f64,
    /// σ.
    pub leakage: f64,
    /// θ₀ⱼ.
    pub reference: Vec<f64>,
    /// Θⱼ's ends, where θ is sampled.
    pub theta_box: Vec<(f64, f64)>,
}

impl Allowance {
    /// The numbers of a compiled chain; Θⱼ sampled within [lo, hi] (an unbounded end at ±10).
    pub fn of(c: &CompiledChain) -> Allowance {
        let ch = &c.chain;
        Allowance {
            rates: ch.rates.clone(),
            gains: ch.params.iter().map(|p| p.gain).collect(),
            eps: ch.eps,
            leakage: ch.leakage,
            reference: ch.references.iter().map(|r| r.value).collect(),
            theta_box: ch
                .params
                .iter()
                .map(|p| p.range.inner())
                .map(|(a, b)| (a.max(-10.0), b.min(10.0)))
                .collect(),
        }
    }

    /// βⱼ = |θⱼ − θ₀ⱼ|.
    pub fn beta(&self, theta: &[f64]) -> Vec<f64> {
        theta
            .iter()
            .zip(&self.reference)
            .map(|(t, r)| (t - r).abs())
            .collect()
    }

    /// c = κ(Σεᵢ)(Σβⱼ) + (σ/2)Σβⱼ².
    pub fn c(&self, beta: &[f64]) -> f64 {
        let n = self.rates.len() as f64;
        KAPPA * n * self.eps * beta.iter().sum::<f64>()
            + self.leakage / 2.0 * beta.iter().map(|b| b * b).sum::<f64>()
    }

    /// λ = min(2·minᵢkᵢ, σ·minⱼγⱼ).
    pub fn lambda(&self) -> f64 {
        let k = self.rates.iter().copied().fold(f64::INFINITY, f64::min);
        let g = self.gains.iter().copied().fold(f64::INFINITY, f64::min);
        (2.0 * k).min(self.leakage * g)
    }
}

/// V = Σzᵢ²/2 + Σ(β̂ⱼ − βⱼ)²/(2γⱼ) of a law.
pub fn lyapunov(
    law: &ChainLaw,
    a: &Allowance,
    x: &[f64],
    t: f64,
    hat: &[f64],
    beta: &[f64],
) -> f64 {
    let z = (law.errors)(x, t, hat);
    let zs: f64 = z.iter().map(|z| z * z / 2.0).sum();
    let bs: f64 = hat
        .iter()
        .zip(beta)
        .zip(&a.gains)
        .map(|((h, b), g)| (h - b) * (h - b) / (2.0 * g))
        .sum();
    zs + bs
}

/// A sample where V̇ exceeds its bound.
#[derive(Clone, Debug)]
pub struct Violation {
    /// The state.
    pub x: Vec<f64>,
    /// The time.
    pub t: f64,
    /// The estimates.
    pub hat: Vec<f64>,
    /// The true θ.
    pub theta: Vec<f64>,
    /// V̇ there.
    pub vdot: f64,
    /// Its bound there.
    pub bound: f64,
    /// The central difference's error estimate there.
    pub error: f64,
}

/// V̇ at one sample, its bound, and the difference's own error estimate.
#[derive(Clone, Copy, Debug)]
pub struct Sample {
    /// V̇ = ∇V·(ẋ, 1, β̂̇), ∇V by central differences.
    pub vdot: f64,
    /// −Σkᵢzᵢ² − σ·Σⱼ(β̂ⱼ − βⱼ)β̂ⱼ + κ(Σεᵢ)(Σβⱼ).
    pub bound: f64,
    /// |V̇(δ) − V̇(2δ)|: how far the difference itself is from settled.
    pub error: f64,
}

/// V̇ with ∇V by a central difference in each coordinate of (x, t, β̂), the step δ·(1 + |sₖ|)
/// relative to the coordinate: along the flow itself a fast coordinate would shrink the step
/// of the slow ones (t) below their resolution.
fn vdot_with(
    law: &ChainLaw,
    a: &Allowance,
    point: (&[f64], f64, &[f64]),
    flow: &[f64],
    beta: &[f64],
    delta: f64,
) -> f64 {
    let (x, t, hat) = point;
    let (n, p) = (x.len(), hat.len());
    let s: Vec<f64> = x
        .iter()
        .copied()
        .chain([t])
        .chain(hat.iter().copied())
        .collect();
    let v = |s: &[f64]| lyapunov(law, a, &s[..n], s[n], &s[n + 1..n + 1 + p], beta);
    let mut total = 0.0;
    for k in 0..s.len() {
        if flow[k] == 0.0 {
            continue;
        }
        let h = delta * (1.0 + s[k].abs());
        let mut up = s.clone();
        let mut down = s.clone();
        up[k] += h;
        down[k] -= h;
        total += (v(&up) - v(&down)) / (up[k] - down[k]) * flow[k];
    }
    total
}

/// V̇ along (ẋ, 1, β̂̇) of the true chain and the law's update, and its bound, at one sample.
pub fn vdot_and_bound(
    law: &ChainLaw,
    a: &Allowance,
    x: &[f64],
    t: f64,
    hat: &[f64],
    theta: &[f64],
) -> Sample {
    let beta = a.beta(theta);
    let u = (law.control)(x, t, hat);
    let mut flow = (law.dynamics)(x, theta, u);
    flow.push(1.0);
    flow.extend((law.rates)(x, t, hat));
    let vdot = vdot_with(law, a, (x, t, hat), &flow, &beta, 1e-6);
    let coarse = vdot_with(law, a, (x, t, hat), &flow, &beta, 2e-6);
    let z = (law.errors)(x, t, hat);
    let decay: f64 = z.iter().zip(&a.rates).map(|(z, k)| k * z * z).sum();
    let leak: f64 = hat.iter().zip(&beta).map(|(h, b)| (h - b) * h).sum();
    let allow = KAPPA * a.rates.len() as f64 * a.eps * beta.iter().sum::<f64>();
    Sample {
        vdot,
        bound: -decay - a.leakage * leak + allow,
        error: (vdot - coarse).abs(),
    }
}

/// The pointwise check at `samples` random points: x in [−r, r]ⁿ, t in [0, 2π], β̂ in [0, 3]ᵖ,
/// θ in its box. The tolerance covers the central difference: 1e-5·(1 + |terms|) and four
/// times its own error estimate (where the flow is fast, V̇ is a small difference of large
/// terms and the check is only as sharp as that).
pub fn pointwise(
    law: &ChainLaw,
    a: &Allowance,
    samples: usize,
    r: f64,
    seed: u64,
) -> Result<usize, Violation> {
    let mut rng = Rng::new(seed);
    let n = a.rates.len();
    for _ in 0..samples {
        let x: Vec<f64> = (0..n).map(|_| rng.uniform(-r, r)).collect();
        let t = rng.uniform(0.0, std::f64::consts::TAU);
        let hat: Vec<f64> = a.gains.iter().map(|_| rng.uniform(0.0, 3.0)).collect();
        let theta: Vec<f64> = a
            .theta_box
            .iter()
            .map(|&(lo, hi)| rng.uniform(lo, hi))
            .collect();
        let Sample { vdot, bound, error } = vdot_and_bound(law, a, &x, t, &hat, &theta);
        if vdot > bound + 4.0 * error + 1e-5 * (1.0 + vdot.abs() + bound.abs()) {
            return Err(Violation {
                x,
                t,
                hat,
                theta,
                vdot,
                bound,
                error,
            });
        }
    }
    Ok(samples)
}

/// What a closed-loop run found.
#[derive(Clone, Debug)]
pub struct Run {
    /// The largest V(t) − (V(0)·e^−λt + c/λ) along the run (≤ 0 when the bound holds).
    pub worst_excess: f64,
    /// |z₁| at the end.
    pub final_z1: f64,
    /// √(2c/λ), the ultimate bound on |z₁|.
    pub ultimate: f64,
}

/// RK4 of the closed loop (x, β̂) from `x0` and the law's β̂(0) = `hat0`, for `t_end` with
/// step `dt`, the true parameters `theta`.
pub fn closed_loop(
    law: &ChainLaw,
    a: &Allowance,
    x0: &[f64],
    hat0: &[f64],
    theta: &[f64],
    t_end: f64,
    dt: f64,
) -> Run {
    let n = x0.len();
    let beta = a.beta(theta);
    let (c, lambda) = (a.c(&beta), a.lambda());
    let f = |s: &[f64], t: f64| -> Vec<f64> {
        let (x, hat) = s.split_at(n);
        let u = (law.control)(x, t, hat);
        let mut d = (law.dynamics)(x, theta, u);
        d.extend((law.rates)(x, t, hat));
        d
    };
    let mut s: Vec<f64> = x0.iter().chain(hat0).copied().collect();
    let v0 = lyapunov(law, a, x0, 0.0, hat0, &beta);
    let mut worst = f64::NEG_INFINITY;
    let steps = (t_end / dt).round() as usize;
    for k in 0..steps {
        let t = k as f64 * dt;
        s = rk4(&f, &s, t, dt);
        let (x, hat) = s.split_at(n);
        let v = lyapunov(law, a, x, t + dt, hat, &beta);
        if !v.is_finite() {
            // The integration blew up (a step too long for the loop's fastest rate).
            worst = f64::INFINITY;
            break;
        }
        worst = worst.max(v - (v0 * (-lambda * (t + dt)).exp() + c / lambda));
    }
    let (x, hat) = s.split_at(n);
    Run {
        worst_excess: worst,
        final_z1: (law.errors)(x, t_end, hat)[0].abs(),
        ultimate: (2.0 * c / lambda).sqrt(),
    }
}

/// One classical Runge–Kutta step of ṡ = f(s, t) from (s, t) over h.
pub fn rk4(f: &dyn Fn(&[f64], f64) -> Vec<f64>, s: &[f64], t: f64, h: f64) -> Vec<f64> {
    let add = |a: &[f64], b: &[f64], k: f64| -> Vec<f64> {
        a.iter().zip(b).map(|(a, b)| a + k * b).collect()
    };
    let k1 = f(s, t);
    let k2 = f(&add(s, &k1, h / 2.0), t + h / 2.0);
    let k3 = f(&add(s, &k2, h / 2.0), t + h / 2.0);
    let k4 = f(&add(s, &k3, h), t + h);
    (0..s.len())
        .map(|i| s[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
        .collect()
}

/// The design's own law, its IR evaluated directly: what a mutated design is checked as.
pub struct DesignLaw<'c>(pub &'c CompiledChain);

impl DesignLaw<'_> {
    fn eval(
        &self,
        roots: &[lac_generator::ir::Id],
        x: &[f64],
        t: f64,
        hat: &[f64],
        theta: &[f64],
        u: f64,
    ) -> Vec<f64> {
        let env = Env {
            signals: x,
            time: t,
            estimates: hat,
            params: theta,
            input: u,
            ..Default::default()
        };
        eval_many(&self.0.chain.graph, roots, &env)
    }

    /// zᵢ.
    pub fn errors(&self, x: &[f64], t: f64, hat: &[f64]) -> Vec<f64> {
        self.eval(&self.0.design.z, x, t, hat, &[], 0.0)
    }

    /// u.
    pub fn control(&self, x: &[f64], t: f64, hat: &[f64]) -> f64 {
        self.eval(&[self.0.design.u], x, t, hat, &[], 0.0)[0]
    }

    /// β̂̇.
    pub fn rates(&self, x: &[f64], t: f64, hat: &[f64]) -> Vec<f64> {
        self.eval(&self.0.design.rates, x, t, hat, &[], 0.0)
    }

    /// ẋ of the chain as written.
    pub fn dynamics(&self, x: &[f64], theta: &[f64], u: f64) -> Vec<f64> {
        let rhs: Vec<_> = self.0.chain.levels.iter().map(|l| l.rhs).collect();
        self.eval(&rhs, x, 0.0, &[], theta, u)
    }
}
