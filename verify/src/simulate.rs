//! Closed-loop simulation of a spec with its plant block, through the law's IR (the very
//! expressions the emitted code is printed from): the controller samples every `dt` and holds
//! u (zero-order hold), the plant integrates with RK4 in sub-steps, the estimates move by
//! forward Euler, as the emitted `step` does.

use lac_generator::Compiled;
use lac_generator::eval::{Env, eval, eval_many};
use lac_generator::model::LawKind;

/// A simulated run, one row per sample.
#[derive(Clone, Debug, Default)]
pub struct Run {
    /// Sample times.
    pub t: Vec<f64>,
    /// e at each sample.
    pub e: Vec<f64>,
    /// u over each sample.
    pub u: Vec<f64>,
    /// V(e, θ̂; θ) at each sample.
    pub v: Vec<f64>,
    /// Each estimate's trajectory, by estimate.
    pub estimates: Vec<Vec<f64>>,
    /// The estimates' readable symbols.
    pub names: Vec<String>,
    /// ε of the smooth law.
    pub eps: Option<f64>,
}

/// How to simulate.
#[derive(Clone, Debug)]
pub struct Setup {
    /// True θ (defaults to the plant's `theta`).
    pub theta: Vec<f64>,
    /// Controller sample time.
    pub dt: f64,
    /// Duration.
    pub t_end: f64,
    /// RK4 sub-steps per sample.
    pub substeps: usize,
}

/// Simulates the spec's closed loop; `Err` when the spec has no plant or θ is incomplete.
pub fn simulate(c: &Compiled, setup: &Setup) -> Result<Run, String> {
    let model = &c.model;
    let law = &c.law;
    let plant = model
        .plant
        .as_ref()
        .ok_or("the spec has no `plant { … }` block to simulate")?;
    let theta = &setup.theta;
    if let Some(j) = theta.iter().position(|v| !v.is_finite()) {
        return Err(format!(
            "no true value for `{}`: give it in the plant's `theta` or with --theta",
            model.params[j].name
        ));
    }
    let gains: Vec<f64> = law.estimates.iter().map(|e| e.gain).collect();
    let eps = match model.law {
        LawKind::Smooth { eps } => Some(eps),
        LawKind::Sign => None,
    };
    let g = &model.graph;
    let mut est: Vec<f64> = law.estimates.iter().map(|e| e.init).collect();
    let mut s = plant.init.clone();
    let steps = (setup.t_end / setup.dt).round() as usize;
    let h = setup.dt / setup.substeps as f64;
    let mut run = Run {
        names: law.estimates.iter().map(|e| e.symbol.clone()).collect(),
        eps,
        estimates: vec![Vec::new(); est.len()],
        ..Run::default()
    };
    let deriv = |s: &[f64], u: f64, t: f64| -> Vec<f64> {
        let env = Env {
            states: s,
            params: theta,
            input: u,
            time: t,
            ..Env::default()
        };
        eval_many(g, &plant.derivs, &env)
    };
    for k in 0..steps {
        let t = k as f64 * setup.dt;
        let at_t = Env {
            states: &s,
            params: theta,
            time: t,
            ..Env::default()
        };
        let x = eval_many(g, &plant.signals, &at_t);
        let e = eval(g, plant.error, &at_t);
        let env = Env {
            signals: &x,
            error: e,
            params: theta,
            estimates: &est,
            gains: &gains,
            eps: eps.unwrap_or(f64::NAN),
            ..Env::default()
        };
        let u = eval(g, law.control, &env);
        let rates = eval_many(g, &law.rates, &env);
        run.t.push(t);
        run.e.push(e);
        run.u.push(u);
        run.v.push(eval(g, law.lyapunov, &env));
        for (traj, v) in run.estimates.iter_mut().zip(&est) {
            traj.push(*v);
        }
        for (v, r) in est.iter_mut().zip(&rates) {
            *v += setup.dt * r;
        }
        for i in 0..setup.substeps {
            let ti = t + i as f64 * h;
            let add = |a: &[f64], b: &[f64], w: f64| {
                a.iter()
                    .zip(b)
                    .map(|(x, y)| x + w * y)
                    .collect::<Vec<f64>>()
            };
            let k1 = deriv(&s, u, ti);
            let k2 = deriv(&add(&s, &k1, h / 2.0), u, ti + h / 2.0);
            let k3 = deriv(&add(&s, &k2, h / 2.0), u, ti + h / 2.0);
            let k4 = deriv(&add(&s, &k3, h), u, ti + h);
            for (j, sj) in s.iter_mut().enumerate() {
                *sj += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
            }
        }
        if s.iter().any(|v| !v.is_finite()) {
            return Err(format!("the plant's state left the reals at t = {t}"));
        }
    }
    Ok(run)
}

impl Run {
    /// max |e| over the last quarter.
    pub fn tail_error(&self) -> f64 {
        let n = self.e.len();
        self.e[n - n / 4..].iter().fold(0.0, |m, e| m.max(e.abs()))
    }

    /// The first time |e| ≤ ε (smooth law), if e got there.
    pub fn entered(&self) -> Option<f64> {
        let band = self.eps?;
        self.t
            .iter()
            .zip(&self.e)
            .find(|(_, e)| e.abs() <= band)
            .map(|(t, _)| *t)
    }

    /// The largest rise of V between two samples.
    pub fn max_rise(&self) -> f64 {
        self.v
            .windows(2)
            .map(|w| w[1] - w[0])
            .fold(f64::NEG_INFINITY, f64::max)
    }
}
