//! The sampled-data check of a chain (paper §3, docs/backstepping.md) at a deployment period T:
//! the design's law — the IR the emitted `step` prints — sampled every T with its u held (zero-
//! order hold), its estimates integrated by forward Euler and a non-finite sample rejected, as
//! `step` does, on the true chain integrated by RK4 sub-steps between samples, over a small
//! campaign of scenarios; and the largest period that passes, by doubling and bisection.
//!
//! A chain spec has no plant block. The scenarios are the examples' start x(0) = (1, 0, …, 0)
//! from the spec's initial estimates with θ at the middle of each range Θⱼ (an unbounded end at
//! ±10, where the pointwise check samples), then θ drawn in Θ and x(0) scaled by a factor in
//! [−2, 2], from a seed. A scenario passes when the loop stays finite, no sample is rejected, and
//! V(t) ≤ V(0)·e^−λt + c/λ + [`V_RISE`]·V(0) at every sample: the continuous-time bound of
//! docs/backstepping.md, with the controllers' allowance for what the hold explains. It is a
//! simulation, not a proof: it samples scenarios, it does not cover them.

use std::cell::RefCell;

use lac_generator::backstep::CompiledChain;
use lac_generator::ir::Id;
use lac_generator::ir::eval::{Env, Tape};

use crate::checks::backstep::{Allowance, ChainLaw, lyapunov, rk4};
use crate::rng::Rng;
use crate::simulate::sampled::V_RISE;

/// The campaign.
#[derive(Clone, Debug)]
pub struct Options {
    /// Simulated time per scenario.
    pub t_end: f64,
    /// Scenarios: the examples' start, then perturbed ones.
    pub scenarios: usize,
    /// Seed of the perturbations.
    pub seed: u64,
    /// RK4 sub-steps per sample.
    pub substeps: usize,
}

impl Default for Options {
    fn default() -> Options {
        Options {
            t_end: 20.0,
            scenarios: 4,
            seed: 0x5A3D1E,
            substeps: 4,
        }
    }
}

/// One run's start.
#[derive(Clone, Debug)]
pub struct Scenario {
    /// What it is, for the report.
    pub label: String,
    /// x(0).
    pub x0: Vec<f64>,
    /// The true θ.
    pub theta: Vec<f64>,
}

/// How one scenario went.
#[derive(Clone, Debug)]
pub struct Outcome {
    /// The scenario's label.
    pub label: String,
    /// Why it failed; `None` when it passed.
    pub failure: Option<String>,
}

/// The check at one period.
#[derive(Clone, Debug)]
pub struct Verdict {
    /// The period.
    pub dt: f64,
    /// Each scenario run, up to the first failure.
    pub outcomes: Vec<Outcome>,
}

impl Verdict {
    /// Whether every scenario passed.
    pub fn passed(&self) -> bool {
        self.outcomes.iter().all(|o| o.failure.is_none())
    }
}

/// The campaign's scenarios, drawn in order from the seed.
pub fn scenarios(c: &CompiledChain, opts: &Options) -> Vec<Scenario> {
    let a = Allowance::of(c);
    let n = c.chain.states.len();
    let start: Vec<f64> = (0..n).map(|i| if i == 0 { 1.0 } else { 0.0 }).collect();
    let list = |v: &[f64]| {
        let s: Vec<String> = v.iter().map(|x| format!("{x:.3}")).collect();
        format!("({})", s.join(", "))
    };
    let mut rng = Rng::new(opts.seed);
    (0..opts.scenarios.max(1))
        .map(|k| {
            let (f, theta): (f64, Vec<f64>) = if k == 0 {
                (
                    1.0,
                    a.theta_box.iter().map(|(lo, hi)| (lo + hi) / 2.0).collect(),
                )
            } else {
                let f = rng.uniform(-2.0, 2.0);
                (
                    f,
                    a.theta_box
                        .iter()
                        .map(|&(lo, hi)| rng.uniform(lo, hi))
                        .collect(),
                )
            };
            let x0: Vec<f64> = start.iter().map(|x| x * f).collect();
            Scenario {
                label: format!("x(0) = {}, θ = {}", list(&x0), list(&theta)),
                x0,
                theta,
            }
        })
        .collect()
}

/// The design's law as tapes of its IR (only the nodes each function needs, evaluated in one
/// pass: what makes a 20 s run at 0.1 µs-scale periods affordable).
struct Tapes<'c> {
    c: &'c CompiledChain,
    /// u, then the update laws.
    step: Tape,
    errors: Tape,
    dynamics: Tape,
    scratch: RefCell<Vec<f64>>,
}

impl<'c> Tapes<'c> {
    fn new(c: &'c CompiledChain) -> Tapes<'c> {
        let (g, d) = (&c.chain.graph, &c.design);
        let mut step = vec![d.u];
        step.extend(&d.rates);
        let rhs: Vec<Id> = c.chain.levels.iter().map(|l| l.rhs).collect();
        Tapes {
            c,
            step: Tape::new(g, &step),
            errors: Tape::new(g, &d.z),
            dynamics: Tape::new(g, &rhs),
            scratch: RefCell::new(Vec::new()),
        }
    }

    fn eval(&self, tape: &Tape, x: &[f64], t: f64, hat: &[f64], theta: &[f64], u: f64) -> Vec<f64> {
        let env = Env {
            signals: x,
            time: t,
            estimates: hat,
            params: theta,
            input: u,
            ..Default::default()
        };
        tape.eval(&self.c.chain.graph, &env, &mut self.scratch.borrow_mut())
    }
}

/// One scenario sampled at `dt`.
pub fn run(c: &CompiledChain, s: &Scenario, dt: f64, opts: &Options) -> Outcome {
    let a = Allowance::of(c);
    let tapes = Tapes::new(c);
    let step = |x: &[f64], t: f64, h: &[f64]| tapes.eval(&tapes.step, x, t, h, &[], 0.0);
    let (errors, control, rates, dynamics) = (
        |x: &[f64], t: f64, h: &[f64]| tapes.eval(&tapes.errors, x, t, h, &[], 0.0),
        |x: &[f64], t: f64, h: &[f64]| step(x, t, h)[0],
        |x: &[f64], t: f64, h: &[f64]| step(x, t, h)[1..].to_vec(),
        |x: &[f64], th: &[f64], u: f64| tapes.eval(&tapes.dynamics, x, 0.0, &[], th, u),
    );
    let law = ChainLaw {
        errors: &errors,
        control: &control,
        rates: &rates,
        dynamics: &dynamics,
    };
    let beta = a.beta(&s.theta);
    let (allowance, lambda) = (a.c(&beta), a.lambda());
    let mut hat: Vec<f64> = c.chain.params.iter().map(|p| p.init).collect();
    let mut x = s.x0.clone();
    let v0 = lyapunov(&law, &a, &x, 0.0, &hat, &beta);
    let samples = (opts.t_end / dt).ceil() as usize;
    let h = dt / opts.substeps.max(1) as f64;
    let failure = |why: String| Outcome {
        label: s.label.clone(),
        failure: Some(why),
    };
    for k in 0..samples {
        let t = k as f64 * dt;
        let both = step(&x, t, &hat);
        let u = both[0];
        let next: Vec<f64> = hat
            .iter()
            .zip(&both[1..])
            .map(|(b, r)| b + dt * r)
            .collect();
        if !u.is_finite() || next.iter().any(|b| !b.is_finite()) {
            return failure(format!(
                "the law is not finite at t = {t:.4} s (a rejected sample)"
            ));
        }
        hat = next;
        let f = |x: &[f64], _: f64| dynamics(x, &s.theta, u);
        for j in 0..opts.substeps.max(1) {
            x = rk4(&f, &x, t + j as f64 * h, h);
        }
        let t = t + dt;
        let v = lyapunov(&law, &a, &x, t, &hat, &beta);
        if !v.is_finite() {
            return failure(format!("the loop left the reals at t = {t:.4} s"));
        }
        let bound = v0 * (-lambda * t).exp() + allowance / lambda + V_RISE * v0;
        if v > bound {
            return failure(format!(
                "V = {v:.4e} exceeds V(0)·e^−λt + c/λ = {bound:.4e} at t = {t:.4} s"
            ));
        }
    }
    Outcome {
        label: s.label.clone(),
        failure: None,
    }
}

/// The campaign at `dt`, in order, up to the first failing scenario.
pub fn check(c: &CompiledChain, dt: f64, opts: &Options) -> Verdict {
    let mut outcomes = Vec::new();
    for s in scenarios(c, opts) {
        let o = run(c, &s, dt, opts);
        let failed = o.failure.is_some();
        outcomes.push(o);
        if failed {
            break;
        }
    }
    Verdict { dt, outcomes }
}

/// The largest period that passes, bracketed from `dt`: `(Some(lo), Some(hi))` with lo passing
/// and hi failing within 1 % of each other; `(Some(lo), None)` when every period up to 1024·dt
/// passes; `(None, Some(hi))` when none down to dt/1024 does.
pub fn max_dt(c: &CompiledChain, dt: f64, opts: &Options) -> (Option<f64>, Option<f64>) {
    let passes = |t: f64| check(c, t, opts).passed();
    let (mut lo, mut hi) = if passes(dt) {
        let mut lo = dt;
        loop {
            if lo >= 1024.0 * dt {
                return (Some(lo), None);
            }
            if !passes(2.0 * lo) {
                break (lo, 2.0 * lo);
            }
            lo *= 2.0;
        }
    } else {
        let mut hi = dt;
        loop {
            if hi <= dt / 1024.0 {
                return (None, Some(hi));
            }
            if passes(hi / 2.0) {
                break (hi / 2.0, hi);
            }
            hi /= 2.0;
        }
    };
    while hi / lo > 1.01 {
        let mid = (lo * hi).sqrt();
        if passes(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    (Some(lo), Some(hi))
}
