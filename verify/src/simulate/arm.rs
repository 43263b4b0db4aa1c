//! A manipulator spec's closed loop through its IR — the very expressions its controller is
//! emitted from — for any number of joints, with no generated code compiled: the law's τ and
//! update rates sampled every `dt` (zero-order hold, estimates by forward Euler, as the emitted
//! `step`), the model H(q)q̈ + C(q, q̇)q̇ + g(q) + Zα + f_N = τ at the spec's `truth` integrated
//! with RK4 in sub-steps, q_d(t) from the spec's `desired`, τ clipped to the spec's `limit tau`
//! with the estimates held where it clips, and the estimates projected into their boxes.
//! [`crate::simulate::robot`] does the same for a compiled [`lac_runtime::Manipulator`]; the tests check
//! that the two agree.

// Matrices are indexed by joint, as the paper writes them.
#![allow(clippy::needless_range_loop)]

use lac_generator::ir::eval::{Env, Tape};
use lac_generator::robot::CompiledRobot;

use crate::rng::Rng;
use crate::simulate::robot::{Divergence, Hardware, Run};

/// The evaluable parts of a compiled manipulator spec.
pub struct Arm<'a> {
    c: &'a CompiledRobot,
    /// Joints.
    pub n: usize,
    /// τ, then the estimate rates.
    law: Tape,
    /// V.
    lyapunov: Tape,
    /// H row-major, C row-major, g, Zα + f_N.
    model: Tape,
    /// q_d, q̇_d, q̈_d.
    desired: Tape,
    gains: Vec<f64>,
}

impl<'a> Arm<'a> {
    /// The arm of a compiled spec.
    pub fn new(c: &'a CompiledRobot) -> Arm<'a> {
        let (r, l) = (&c.robot, &c.law);
        let g = &r.graph;
        let law: Vec<_> = l.torque.iter().chain(&l.rates).copied().collect();
        let mut model: Vec<_> = r.inertia.iter().flatten().copied().collect();
        model.extend(r.coriolis.iter().flatten());
        model.extend(&r.gravity);
        // Zα and f_N per joint (f_N is 0 without nonlinear friction), summed after evaluation.
        for i in 0..r.n {
            model.push(r.friction[i]);
            model.push(l.f_n[i]);
        }
        let desired: Vec<_> = r.desired.iter().flatten().copied().collect();
        Arm {
            c,
            n: r.n,
            law: Tape::new(g, &law),
            lyapunov: Tape::new(g, &[l.lyapunov]),
            model: Tape::new(g, &model),
            desired: Tape::new(g, &desired),
            gains: l.estimates.iter().map(|e| e.gain).collect(),
        }
    }

    /// The initial estimates.
    pub fn initial_estimates(&self) -> Vec<f64> {
        self.c.law.estimates.iter().map(|e| e.init).collect()
    }

    /// The estimates' readable symbols.
    pub fn estimate_names(&self) -> Vec<String> {
        self.c
            .law
            .estimates
            .iter()
            .map(|e| e.symbol.clone())
            .collect()
    }

    /// [q_d, q̇_d, q̈_d] at time t.
    pub fn desired(&self, t: f64, scratch: &mut Vec<f64>) -> [Vec<f64>; 3] {
        let env = Env {
            time: t,
            ..Env::default()
        };
        let v = self.desired.eval(&self.c.robot.graph, &env, scratch);
        let n = self.n;
        [0, 1, 2].map(|k| v[k * n..(k + 1) * n].to_vec())
    }

    /// τ and the estimate rates for the controller's inputs (q, q̇, q_d, q̇_d, q̈_d in one
    /// slice of 5n) and estimates.
    pub fn law(&self, inputs: &[f64], est: &[f64], scratch: &mut Vec<f64>) -> (Vec<f64>, Vec<f64>) {
        let env = Env {
            signals: inputs,
            estimates: est,
            gains: &self.gains,
            ..Env::default()
        };
        let mut v = self.law.eval(&self.c.robot.graph, &env, scratch);
        let rates = v.split_off(self.n);
        (v, rates)
    }

    /// V of the law at the true parameters `theta`.
    pub fn lyapunov(
        &self,
        inputs: &[f64],
        est: &[f64],
        theta: &[f64],
        scratch: &mut Vec<f64>,
    ) -> f64 {
        let env = Env {
            signals: inputs,
            estimates: est,
            gains: &self.gains,
            params: theta,
            ..Env::default()
        };
        self.lyapunov.eval(&self.c.robot.graph, &env, scratch)[0]
    }

    /// H(q) and the rest of the model, C(q, q̇)q̇ + g(q) + Zα + f_N, at `theta`.
    pub fn model(
        &self,
        q: &[f64],
        dq: &[f64],
        theta: &[f64],
        scratch: &mut Vec<f64>,
    ) -> (Vec<Vec<f64>>, Vec<f64>) {
        let n = self.n;
        let mut signals = q.to_vec();
        signals.extend_from_slice(dq);
        let env = Env {
            signals: &signals,
            params: theta,
            ..Env::default()
        };
        let v = self.model.eval(&self.c.robot.graph, &env, scratch);
        let h: Vec<Vec<f64>> = (0..n).map(|i| v[i * n..(i + 1) * n].to_vec()).collect();
        let c = &v[n * n..2 * n * n];
        let g = &v[2 * n * n..2 * n * n + n];
        let f = &v[2 * n * n + n..];
        let rest = (0..n)
            .map(|i| {
                let cq: f64 = (0..n).map(|k| c[i * n + k] * dq[k]).sum();
                cq + g[i] + f[2 * i] + f[2 * i + 1]
            })
            .collect();
        (h, rest)
    }

    /// q̈ = H⁻¹(τ − C q̇ − g − Zα − f_N) at `theta` (NaN where H is singular).
    pub fn acceleration(
        &self,
        q: &[f64],
        dq: &[f64],
        tau: &[f64],
        theta: &[f64],
        scratch: &mut Vec<f64>,
    ) -> Vec<f64> {
        let (h, rest) = self.model(q, dq, theta, scratch);
        let b: Vec<f64> = tau.iter().zip(&rest).map(|(t, r)| t - r).collect();
        solve(h, b).unwrap_or_else(|| vec![f64::NAN; self.n])
    }
}

/// Solves H x = b ([`crate::simulate::plant::solve_rows`]); `None` if H is singular.
pub fn solve(mut h: Vec<Vec<f64>>, mut b: Vec<f64>) -> Option<Vec<f64>> {
    crate::simulate::plant::solve_rows(&mut h, &mut b).then_some(b)
}

/// How to run an arm.
#[derive(Clone, Debug)]
pub struct ArmSetup {
    /// True a, α, θ (defaults to the spec's `truth`).
    pub theta: Vec<f64>,
    /// Controller sample period.
    pub dt: f64,
    /// Duration.
    pub t_end: f64,
    /// RK4 sub-steps per sample.
    pub substeps: usize,
    /// Initial q and q̇ (zeros by default).
    pub q0: Vec<f64>,
    /// Initial q̇.
    pub dq0: Vec<f64>,
    /// q_d(t) scaled by this factor (1: the spec's trajectory).
    pub desired_scale: f64,
    /// Sensors and actuators.
    pub hardware: Hardware,
    /// Seed of the sensor noise.
    pub seed: u64,
}

impl ArmSetup {
    /// `t_end` s at period `dt` from rest at q = 0, with the spec's truth, 4 sub-steps and ideal
    /// sensors.
    pub fn of_spec(c: &CompiledRobot, dt: f64, t_end: f64) -> ArmSetup {
        let n = c.robot.n;
        ArmSetup {
            theta: c.robot.truth.clone(),
            dt,
            t_end,
            substeps: 4,
            q0: vec![0.0; n],
            dq0: vec![0.0; n],
            desired_scale: 1.0,
            hardware: Hardware::default(),
            seed: 0x5A3D,
        }
    }
}

/// Simulates the arm's closed loop; `Err` when a true value is missing or the setup cannot run
/// (see [`crate::simulate::Setup::steps`] for the limits on dt, the time and sub-steps). A
/// run that leaves the reals stops there, reported in [`Run::diverged`].
pub fn simulate(c: &CompiledRobot, setup: &ArmSetup) -> Result<Run, String> {
    simulate_with(c, setup, |_, _| {})
}

/// [`simulate`], calling `observe(arm, sample)` at every sample with what the controller acts
/// on: the sample index, q, q̇, q_d, q̇_d, q̈_d as the controller sees them (5n values), and
/// the estimates.
pub fn simulate_with(
    c: &CompiledRobot,
    setup: &ArmSetup,
    mut observe: impl FnMut(&Arm, ArmSample),
) -> Result<Run, String> {
    let arm = Arm::new(c);
    let n = arm.n;
    if let Some(j) = setup.theta.iter().position(|v| !v.is_finite()) {
        return Err(format!(
            "no true value for `{}`: give it in the spec's `truth`",
            c.robot.params[j].name
        ));
    }
    let steps = crate::simulate::steps(setup.dt, setup.t_end, setup.substeps)?;
    let theta = &setup.theta;
    let hw = setup.hardware;
    let mut rng = Rng::new(setup.seed);
    let (mut q, mut dq) = (setup.q0.clone(), setup.dq0.clone());
    let mut est = arm.initial_estimates();
    let mut run = Run {
        estimates: vec![Vec::new(); est.len()],
        ..Run::default()
    };
    let mut scratch = Vec::new();
    let mut prev_meas = q.clone();
    let mut dq_filt = vec![0.0; n];
    let h = setup.dt / setup.substeps as f64;
    for k in 0..steps {
        let t = k as f64 * setup.dt;
        let [mut qd, mut dqd, mut ddqd] = arm.desired(t, &mut scratch);
        for x in qd.iter_mut().chain(&mut dqd).chain(&mut ddqd) {
            *x *= setup.desired_scale;
        }
        if let Some(what) = non_finite_state(&q, &dq) {
            run.diverged = Some(Divergence { t, what });
            break;
        }
        let meas: Vec<f64> = q.iter().map(|&x| hw.read(x, &mut rng)).collect();
        let vel: Vec<f64> = (0..n)
            .map(|i| hw.velocity(k, meas[i], prev_meas[i], dq[i], &mut dq_filt[i], setup.dt))
            .collect();
        prev_meas.clone_from(&meas);
        let inputs = |q: &[f64], dq: &[f64]| -> Vec<f64> { [q, dq, &qd, &dqd, &ddqd].concat() };
        let v = arm.lyapunov(&inputs(&q, &dq), &est, theta, &mut scratch);
        let seen = inputs(&meas, &vel);
        observe(
            &arm,
            ArmSample {
                k,
                inputs: &seen,
                estimates: &est,
            },
        );
        let (mut tau, mut rates) = arm.law(&seen, &est, &mut scratch);
        // `limit tau in […]`: τ clipped per joint, the estimates held on that sample, as `step`.
        if let Some(limits) = &c.robot.limits {
            let mut clipped = false;
            for (x, &(lo, hi)) in tau.iter_mut().zip(limits) {
                clipped |= lac_runtime::clip(x, lo, hi);
            }
            if clipped {
                rates.iter_mut().for_each(|r| *r = 0.0);
            }
        }
        if hw.torque_limit > 0.0 {
            for x in &mut tau {
                *x = lac_runtime::project(*x, -hw.torque_limit, hw.torque_limit);
            }
        }
        if let Some(i) = tau.iter().position(|v| !v.is_finite()) {
            run.diverged = Some(Divergence {
                t,
                what: format!("τ{}", i + 1),
            });
            break;
        }
        if let Some(j) = rates.iter().position(|v| !v.is_finite()) {
            run.diverged = Some(Divergence {
                t,
                what: format!("the rate of {}", arm.estimate_names()[j]),
            });
            break;
        }
        run.v.push(v);
        run.t.push(t);
        run.error.push((0..n).map(|i| q[i] - qd[i]).collect());
        run.torque.push(tau.clone());
        for (tr, v) in run.estimates.iter_mut().zip(&est) {
            tr.push(*v);
        }
        // The update, then the projection into each estimate's box, as `step`.
        for ((e, r), &(lo, hi)) in est.iter_mut().zip(&rates).zip(&c.law.projection) {
            *e = lac_runtime::project(
                *e + setup.dt * r,
                lo.unwrap_or(f64::NEG_INFINITY),
                hi.unwrap_or(f64::INFINITY),
            );
        }
        for _ in 0..setup.substeps {
            let mut f = |q: &[f64], dq: &[f64]| arm.acceleration(q, dq, &tau, theta, &mut scratch);
            let add = |x: &[f64], d: &[f64], w: f64| -> Vec<f64> {
                x.iter().zip(d).map(|(a, b)| a + w * b).collect()
            };
            let k1v = f(&q, &dq);
            let k1q = dq.clone();
            let (q2, v2) = (add(&q, &k1q, h / 2.0), add(&dq, &k1v, h / 2.0));
            let k2v = f(&q2, &v2);
            let (q3, v3) = (add(&q, &v2, h / 2.0), add(&dq, &k2v, h / 2.0));
            let k3v = f(&q3, &v3);
            let (q4, v4) = (add(&q, &v3, h), add(&dq, &k3v, h));
            let k4v = f(&q4, &v4);
            for i in 0..n {
                q[i] += h / 6.0 * (k1q[i] + 2.0 * v2[i] + 2.0 * v3[i] + v4[i]);
                dq[i] += h / 6.0 * (k1v[i] + 2.0 * k2v[i] + 2.0 * k3v[i] + k4v[i]);
            }
        }
        if let Some(what) = non_finite_state(&q, &dq) {
            run.diverged = Some(Divergence {
                t: t + setup.dt,
                what: format!(
                    "{what} (during the sample from t = {})",
                    crate::simulate::time(t)
                ),
            });
            break;
        }
    }
    Ok(run)
}

/// One sample of an arm's run, as [`simulate_with`] shows it.
#[derive(Clone, Copy, Debug)]
pub struct ArmSample<'s> {
    /// Its index.
    pub k: usize,
    /// q, q̇, q_d, q̇_d, q̈_d as the controller sees them.
    pub inputs: &'s [f64],
    /// The estimates.
    pub estimates: &'s [f64],
}

/// Which of q, q̇ is not finite, if one is: `q2`, `q̇1`, ….
fn non_finite_state(q: &[f64], dq: &[f64]) -> Option<String> {
    if let Some(i) = q.iter().position(|v| !v.is_finite()) {
        return Some(format!("q{}", i + 1));
    }
    dq.iter()
        .position(|v| !v.is_finite())
        .map(|i| format!("q̇{}", i + 1))
}
