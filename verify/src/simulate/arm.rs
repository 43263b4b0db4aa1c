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

use lac_generator::ir::Graph;
use lac_generator::ir::eval::{Env, Slots, Tape};
use lac_generator::robot::{CompiledRobot, from_urdf};

use crate::rng::Rng;
use crate::simulate::robot::{Divergence, Hardware, Run};

/// The evaluable parts of a compiled manipulator spec.
/// It holds what a run needs and nothing of the spec's syntax, so one arm serves many threads.
pub struct Arm {
    /// The spec's arena, with C(q, q̇)q̇ + g(q) added for a chain ([`from_urdf::bias`]).
    graph: Graph,
    /// Joints.
    pub n: usize,
    /// τ, then the estimate rates.
    law: Tape,
    /// τ alone (the law's Jacobian in q̇ reads no rate).
    torque: Tape,
    /// V.
    lyapunov: Tape,
    /// τ, the estimate rates and V in one pass over their shared nodes.
    law_and_v: Tape,
    /// H row-major, then C row-major and g (a written model) or C q̇ + g (a chain), then Zα and
    /// f_N per joint.
    model: Tape,
    /// Whether the model tape gives C q̇ + g in one (a chain's recursion).
    biased: bool,
    /// q_d, q̇_d, q̈_d.
    desired: Tape,
    gains: Vec<f64>,
    /// The estimates' initial values, readable symbols and projection boxes.
    init: Vec<f64>,
    names: Vec<String>,
    projection: Vec<(Option<f64>, Option<f64>)>,
    /// The parameters' names (for a missing true value).
    params: Vec<String>,
    /// `limit tau in […]` per joint.
    limits: Option<Vec<(f64, f64)>>,
    /// `startup T;`: the start-up blend's duration.
    startup: Option<f64>,
}

impl Arm {
    /// The arm of a compiled spec.
    pub fn new(c: &CompiledRobot) -> Arm {
        let (r, l) = (&c.robot, &c.law);
        let mut graph = r.graph.clone();
        let law: Vec<_> = l.torque.iter().chain(&l.rates).copied().collect();
        let mut model: Vec<_> = r.inertia.iter().flatten().copied().collect();
        match &r.chain {
            Some(chain) => model.extend(from_urdf::bias(chain, r.base.as_ref(), &mut graph)),
            None => {
                model.extend(r.coriolis.iter().flatten());
                model.extend(&r.gravity);
            }
        }
        let g = &graph;
        // Zα and f_N per joint (f_N is 0 without nonlinear friction), summed after evaluation.
        for i in 0..r.n {
            model.push(r.friction[i]);
            model.push(l.f_n[i]);
        }
        let desired: Vec<_> = r.desired.iter().flatten().copied().collect();
        Arm {
            n: r.n,
            law: Tape::new(g, &law),
            torque: Tape::new(g, &l.torque),
            lyapunov: Tape::new(g, &[l.lyapunov]),
            law_and_v: Tape::new(g, &[law.as_slice(), &[l.lyapunov]].concat()),
            model: Tape::new(g, &model),
            biased: r.chain.is_some(),
            desired: Tape::new(g, &desired),
            gains: l.estimates.iter().map(|e| e.gain).collect(),
            init: l.estimates.iter().map(|e| e.init).collect(),
            names: l.estimates.iter().map(|e| e.symbol.clone()).collect(),
            projection: l.projection.clone(),
            params: r.params.iter().map(|p| p.name.to_string()).collect(),
            limits: r.limits.clone(),
            startup: r.startup,
            graph,
        }
    }

    /// The initial estimates.
    pub fn initial_estimates(&self) -> Vec<f64> {
        self.init.clone()
    }

    /// The estimates' readable symbols.
    pub fn estimate_names(&self) -> Vec<String> {
        self.names.clone()
    }

    /// [q_d, q̇_d, q̈_d] at time t.
    pub fn desired(&self, t: f64, scratch: &mut Vec<f64>) -> [Vec<f64>; 3] {
        let env = Env {
            time: t,
            ..Env::default()
        };
        let v = self.desired.eval(&self.graph, &env, scratch);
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
        let mut v = self.law.eval(&self.graph, &env, scratch);
        let rates = v.split_off(self.n);
        (v, rates)
    }

    /// τ of [`Arm::law`] alone, the same values without the rates' nodes.
    pub fn torque(&self, inputs: &[f64], est: &[f64], scratch: &mut Vec<f64>) -> Vec<f64> {
        let env = Env {
            signals: inputs,
            estimates: est,
            gains: &self.gains,
            ..Env::default()
        };
        self.torque.eval(&self.graph, &env, scratch)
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
        self.lyapunov.eval(&self.graph, &env, scratch)[0]
    }

    /// [`Arm::law`] and [`Arm::lyapunov`] at the same inputs, in one pass: τ, the rates and V,
    /// each the value the two give (a node's value does not depend on which roots share it).
    pub fn law_and_lyapunov(
        &self,
        inputs: &[f64],
        est: &[f64],
        theta: &[f64],
        scratch: &mut Vec<f64>,
    ) -> (Vec<f64>, Vec<f64>, f64) {
        let env = Env {
            signals: inputs,
            estimates: est,
            gains: &self.gains,
            params: theta,
            ..Env::default()
        };
        let mut v = self.law_and_v.eval(&self.graph, &env, scratch);
        let lyapunov = v.pop().unwrap_or(f64::NAN);
        let rates = v.split_off(self.n);
        (v, rates, lyapunov)
    }

    /// H(q) and the rest of the model, C(q, q̇)q̇ + g(q) + Zα + f_N, at `theta`.
    pub fn model(&self, q: &[f64], dq: &[f64], theta: &[f64]) -> (Vec<Vec<f64>>, Vec<f64>) {
        let mut work = Work::new(self.n);
        self.model_into(q, dq, theta, &mut work);
        (work.h, work.b)
    }

    /// [`Arm::model`] into `work`: H by rows in `work.h`, the rest in `work.b`.
    fn model_into(&self, q: &[f64], dq: &[f64], theta: &[f64], work: &mut Work) {
        let n = self.n;
        work.signals.clear();
        work.signals.extend_from_slice(q);
        work.signals.extend_from_slice(dq);
        let env = Env {
            signals: &work.signals,
            params: theta,
            ..Env::default()
        };
        work.out.resize(self.model.len(), 0.0);
        self.model.eval_slots(&env, &mut work.slots, &mut work.out);
        let v = &work.out;
        for (i, row) in work.h.iter_mut().enumerate() {
            row.copy_from_slice(&v[i * n..(i + 1) * n]);
        }
        let f = if self.biased {
            &v[n * n + n..]
        } else {
            &v[2 * n * n + n..]
        };
        for i in 0..n {
            let bias = if self.biased {
                v[n * n + i]
            } else {
                let c = &v[n * n..2 * n * n];
                (0..n).map(|k| c[i * n + k] * dq[k]).sum::<f64>() + v[2 * n * n + i]
            };
            work.b[i] = bias + f[2 * i] + f[2 * i + 1];
        }
    }

    /// q̈ = H⁻¹(τ − C q̇ − g − Zα − f_N) at `theta` (NaN where H is singular).
    pub fn acceleration(&self, q: &[f64], dq: &[f64], tau: &[f64], theta: &[f64]) -> Vec<f64> {
        let mut work = Work::new(self.n);
        let mut ddq = vec![0.0; self.n];
        self.acceleration_into(q, dq, tau, theta, &mut work, &mut ddq);
        ddq
    }

    /// [`Arm::acceleration`] into `ddq`, with `work`'s storage.
    fn acceleration_into(
        &self,
        q: &[f64],
        dq: &[f64],
        tau: &[f64],
        theta: &[f64],
        work: &mut Work,
        ddq: &mut [f64],
    ) {
        self.model_into(q, dq, theta, work);
        for (r, t) in work.b.iter_mut().zip(tau) {
            *r = t - *r;
        }
        if crate::simulate::plant::solve_rows(&mut work.h, &mut work.b) {
            ddq.copy_from_slice(&work.b);
        } else {
            ddq.fill(f64::NAN);
        }
    }
}

/// Storage reused by an arm's plant between evaluations: the tape's values and outputs, the
/// model's signals, H by rows and the right-hand side.
pub struct Work {
    slots: Slots,
    out: Vec<f64>,
    signals: Vec<f64>,
    h: Vec<Vec<f64>>,
    b: Vec<f64>,
    /// RK4's stages: q̇ and q̈ at each, and the states they are taken at.
    stages: [Vec<f64>; 8],
}

impl Work {
    /// Storage for `n` joints.
    pub fn new(n: usize) -> Work {
        Work {
            slots: Slots::default(),
            out: Vec::new(),
            signals: Vec::with_capacity(2 * n),
            h: vec![vec![0.0; n]; n],
            b: vec![0.0; n],
            stages: std::array::from_fn(|_| vec![0.0; n]),
        }
    }
}

impl Arm {
    /// τ clipped per joint to `limit tau in […]`; whether any joint clipped.
    pub fn clip(&self, tau: &mut [f64]) -> bool {
        let mut clipped = false;
        if let Some(limits) = &self.limits {
            for (x, &(lo, hi)) in tau.iter_mut().zip(limits) {
                clipped |= lac_runtime::clip(x, lo, hi);
            }
        }
        clipped
    }

    /// The plant over one sample with τ held: `substeps` RK4 steps of `h` from (q, q̇) at
    /// `theta`, in place.
    pub fn hold(
        &self,
        q: &mut [f64],
        dq: &mut [f64],
        tau: &[f64],
        theta: &[f64],
        h: f64,
        substeps: usize,
    ) {
        let mut work = Work::new(self.n);
        self.hold_with(q, dq, tau, theta, h, substeps, &mut work);
    }

    /// [`Arm::hold`] with `work`'s storage: no allocation once it has grown.
    #[allow(clippy::too_many_arguments)]
    pub fn hold_with(
        &self,
        q: &mut [f64],
        dq: &mut [f64],
        tau: &[f64],
        theta: &[f64],
        h: f64,
        substeps: usize,
        work: &mut Work,
    ) {
        let n = self.n;
        let mut st = std::mem::take(&mut work.stages);
        for _ in 0..substeps {
            let [k1v, k2v, k3v, k4v, qs, vs, v2, v3] = &mut st;
            // x + w·d, as RK4 takes its stages.
            let add = |out: &mut [f64], x: &[f64], d: &[f64], w: f64| {
                for ((o, a), b) in out.iter_mut().zip(x).zip(d) {
                    *o = a + w * b;
                }
            };
            self.acceleration_into(q, dq, tau, theta, work, k1v);
            add(qs, q, dq, h / 2.0);
            add(v2, dq, k1v, h / 2.0);
            self.acceleration_into(qs, v2, tau, theta, work, k2v);
            add(qs, q, v2, h / 2.0);
            add(v3, dq, k2v, h / 2.0);
            self.acceleration_into(qs, v3, tau, theta, work, k3v);
            add(qs, q, v3, h);
            add(vs, dq, k3v, h);
            self.acceleration_into(qs, vs, tau, theta, work, k4v);
            for i in 0..n {
                q[i] += h / 6.0 * (dq[i] + 2.0 * v2[i] + 2.0 * v3[i] + vs[i]);
                dq[i] += h / 6.0 * (k1v[i] + 2.0 * k2v[i] + 2.0 * k3v[i] + k4v[i]);
            }
        }
        work.stages = st;
    }

    /// The sampled map of the loop over one period `dt`: from x = (q, q̇) (2n values) with the
    /// reference `desired` (q_d, q̇_d, q̈_d, 3n values) and the estimates held, τ of the law
    /// (clipped) held over the period, the state after it.
    #[allow(clippy::too_many_arguments)]
    pub fn sampled_map(
        &self,
        x: &[f64],
        desired: &[f64],
        est: &[f64],
        theta: &[f64],
        dt: f64,
        substeps: usize,
        scratch: &mut Vec<f64>,
    ) -> Vec<f64> {
        let n = self.n;
        let inputs = [x, desired].concat();
        let mut tau = self.torque(&inputs, est, scratch);
        self.clip(&mut tau);
        let (mut q, mut dq) = (x[..n].to_vec(), x[n..2 * n].to_vec());
        let h = dt / substeps as f64;
        self.hold(&mut q, &mut dq, &tau, theta, h, substeps);
        q.extend(dq);
        q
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
    /// Initial q (q_d(0) by default: the arm at rest on its trajectory's start).
    pub q0: Vec<f64>,
    /// Initial q̇.
    pub dq0: Vec<f64>,
    /// The trajectory's motion scaled by this factor about its start: q_d(0) + k·(q_d(t) − q_d(0))
    /// (1: the spec's trajectory).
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
        // q_d(0) straight from the graph: building the arm's tapes only for this would cost
        // more than the run of a small arm.
        let at_zero = Env {
            time: 0.0,
            ..Env::default()
        };
        let q0 = c.robot.desired[0]
            .iter()
            .map(|&id| lac_generator::ir::eval::eval(&c.robot.graph, id, &at_zero))
            .collect();
        ArmSetup {
            theta: c.robot.truth.clone(),
            dt,
            t_end,
            substeps: 4,
            q0,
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
    observe: impl FnMut(&Arm, ArmSample),
) -> Result<Run, String> {
    Arm::new(c).run(setup, observe)
}

impl Arm {
    /// `startup T;`: q_d, q̇_d, q̈_d blended from where the arm was measured at the first sample
    /// (`blend` holds those offsets once taken), as the emitted controller does.
    fn blend(
        &self,
        blend: &mut Option<[Vec<f64>; 2]>,
        meas: &[f64],
        vel: &[f64],
        t: f64,
        [qd, dqd, ddqd]: [&mut [f64]; 3],
    ) {
        let Some(duration) = self.startup else {
            return;
        };
        let n = self.n;
        let [offset, rate] = blend.get_or_insert_with(|| {
            [
                (0..n).map(|i| meas[i] - qd[i]).collect(),
                (0..n).map(|i| vel[i] - dqd[i]).collect(),
            ]
        });
        lac_runtime::startup::apply(duration, offset, rate, t, qd, dqd, ddqd);
    }

    /// V at the true state, and, with ideal sensors (the controller sees the true state), τ and
    /// the rates from the same pass over their shared nodes.
    #[allow(clippy::type_complexity)]
    fn lyapunov_first(
        &self,
        truth: &[f64],
        seen: &[f64],
        est: &[f64],
        theta: &[f64],
        slots: &mut Slots,
    ) -> (f64, Option<(Vec<f64>, Vec<f64>)>) {
        let same = truth
            .iter()
            .zip(seen)
            .all(|(a, b)| a.to_bits() == b.to_bits());
        let env = |signals| Env {
            signals,
            estimates: est,
            gains: &self.gains,
            params: theta,
            ..Env::default()
        };
        if same {
            let mut v = vec![0.0; self.law_and_v.len()];
            self.law_and_v.eval_slots(&env(seen), slots, &mut v);
            let lyapunov = v.pop().unwrap_or(f64::NAN);
            let rates = v.split_off(self.n);
            (lyapunov, Some((v, rates)))
        } else {
            let mut v = [f64::NAN];
            self.lyapunov.eval_slots(&env(truth), slots, &mut v);
            (v[0], None)
        }
    }

    /// q_d, q̇_d, q̈_d at t (into `buf.desired`, one after the other), scaled about
    /// q_d(0) = `start` by the setup's `desired_scale`.
    fn scaled_desired_into(&self, setup: &ArmSetup, start: &[f64], t: f64, buf: &mut Buffers) {
        let env = Env {
            time: t,
            ..Env::default()
        };
        self.desired
            .eval_slots(&env, &mut buf.desired_slots, &mut buf.desired);
        let (qd, rates) = buf.desired.split_at_mut(self.n);
        for (x, x0) in qd.iter_mut().zip(start) {
            *x = x0 + setup.desired_scale * (*x - x0);
        }
        for x in rates {
            *x *= setup.desired_scale;
        }
    }

    /// `limit tau in […]`: τ clipped per joint and the estimates held on that sample, as `step`
    /// does; then the hardware's own symmetric limit (0: none).
    fn limit(&self, torque_limit: f64, tau: &mut [f64], rates: &mut [f64]) {
        if self.clip(tau) {
            rates.iter_mut().for_each(|r| *r = 0.0);
        }
        if torque_limit > 0.0 {
            for x in tau {
                *x = lac_runtime::project(*x, -torque_limit, torque_limit);
            }
        }
    }

    /// The first τ_i or estimate rate that is not finite, named.
    fn non_finite_output(&self, tau: &[f64], rates: &[f64]) -> Option<String> {
        if let Some(i) = tau.iter().position(|v| !v.is_finite()) {
            return Some(format!("τ{}", i + 1));
        }
        let j = rates.iter().position(|v| !v.is_finite())?;
        Some(format!("the rate of {}", self.estimate_names()[j]))
    }

    /// The update over one period, then the projection into each estimate's box, as `step`.
    fn adapt(&self, est: &mut [f64], rates: &[f64], dt: f64) {
        for ((e, r), &(lo, hi)) in est.iter_mut().zip(rates).zip(&self.projection) {
            *e = lac_runtime::project(
                *e + dt * r,
                lo.unwrap_or(f64::NEG_INFINITY),
                hi.unwrap_or(f64::INFINITY),
            );
        }
    }

    /// [`simulate_with`] on this arm.
    pub fn run(
        &self,
        setup: &ArmSetup,
        mut observe: impl FnMut(&Arm, ArmSample),
    ) -> Result<Run, String> {
        let run = self.run_while(setup, |a, s| {
            observe(a, s);
            true
        })?;
        Ok(run.unwrap_or_default())
    }

    /// [`Arm::run`], stopped (`None`) at the first sample where `observe` says `false`: for a
    /// run whose result is no longer wanted.
    pub fn run_while(
        &self,
        setup: &ArmSetup,
        mut observe: impl FnMut(&Arm, ArmSample) -> bool,
    ) -> Result<Option<Run>, String> {
        let arm = self;
        let n = arm.n;
        if let Some(j) = setup.theta.iter().position(|v| !v.is_finite()) {
            return Err(format!(
                "no true value for `{}`: give it in the spec's `truth`",
                self.params[j]
            ));
        }
        let steps = crate::simulate::steps(setup.dt, setup.t_end, setup.substeps)?;
        let theta = &setup.theta;
        let (mut q, mut dq) = (setup.q0.clone(), setup.dq0.clone());
        let mut sensors = Sensors::new(setup);
        let mut est = arm.initial_estimates();
        let mut run = Run {
            estimates: vec![Vec::new(); est.len()],
            ..Run::default()
        };
        let (mut scratch, mut work) = (Vec::new(), Work::new(n));
        let mut buf = Buffers::new(n);
        let h = setup.dt / setup.substeps as f64;
        let [start, _, _] = arm.desired(0.0, &mut scratch);
        // `startup T;`: the blend's offsets, measured at the first sample.
        let mut blend: Option<[Vec<f64>; 2]> = None;
        for k in 0..steps {
            let t = k as f64 * setup.dt;
            arm.scaled_desired_into(setup, &start, t, &mut buf);
            if let Some(what) = non_finite_state(&q, &dq) {
                run.diverged = Some(Divergence { t, what });
                break;
            }
            let (meas, vel) = sensors.read(k, &q, &dq);
            {
                let (qd, rest) = buf.desired.split_at_mut(n);
                let (dqd, ddqd) = rest.split_at_mut(n);
                arm.blend(&mut blend, &meas, &vel, t, [qd, dqd, ddqd]);
            }
            buf.inputs(&q, &dq, &meas, &vel);
            let (v, law) = arm.lyapunov_first(&buf.truth, &buf.seen, &est, theta, &mut buf.law);
            let wanted = observe(
                arm,
                ArmSample {
                    k,
                    inputs: &buf.seen,
                    estimates: &est,
                    v,
                },
            );
            if !wanted {
                return Ok(None);
            }
            let (mut tau, mut rates) =
                law.unwrap_or_else(|| arm.law(&buf.seen, &est, &mut scratch));
            arm.limit(setup.hardware.torque_limit, &mut tau, &mut rates);
            if let Some(what) = arm.non_finite_output(&tau, &rates) {
                run.diverged = Some(Divergence { t, what });
                break;
            }
            record(&mut run, t, v, &q, &buf.desired[..n], &tau, &est);
            arm.adapt(&mut est, &rates, setup.dt);
            arm.hold_with(&mut q, &mut dq, &tau, theta, h, setup.substeps, &mut work);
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
        Ok(Some(run))
    }
}

/// One sample of a run: V, t, q − q_d, τ and the estimates.
fn record(run: &mut Run, t: f64, v: f64, q: &[f64], qd: &[f64], tau: &[f64], est: &[f64]) {
    run.v.push(v);
    run.t.push(t);
    run.error
        .push(q.iter().zip(qd).map(|(q, qd)| q - qd).collect());
    run.torque.push(tau.to_vec());
    for (tr, v) in run.estimates.iter_mut().zip(est) {
        tr.push(*v);
    }
}

/// Storage a run reuses at every sample: the reference, the controller's inputs as the
/// controller sees them and as they are, and the slots of the tapes evaluated each sample.
struct Buffers {
    /// q_d, q̇_d, q̈_d, one after the other.
    desired: Vec<f64>,
    desired_slots: Slots,
    /// q, q̇, q_d, q̇_d, q̈_d at the true state.
    truth: Vec<f64>,
    /// The same with q, q̇ as the sensors read them.
    seen: Vec<f64>,
    /// The slots of the law's and V's tapes.
    law: Slots,
}

impl Buffers {
    fn new(n: usize) -> Buffers {
        Buffers {
            desired: vec![0.0; 3 * n],
            desired_slots: Slots::default(),
            truth: Vec::with_capacity(5 * n),
            seen: Vec::with_capacity(5 * n),
            law: Slots::default(),
        }
    }

    /// The controller's inputs from the true and the read q, q̇, with `desired`.
    fn inputs(&mut self, q: &[f64], dq: &[f64], meas: &[f64], vel: &[f64]) {
        for (out, (q, dq)) in [(&mut self.truth, (q, dq)), (&mut self.seen, (meas, vel))] {
            out.clear();
            out.extend_from_slice(q);
            out.extend_from_slice(dq);
            out.extend_from_slice(&self.desired);
        }
    }
}

/// What the controller reads of the arm: q quantised and with noise, q̇ from the hardware's
/// velocity estimate (a filtered difference of the readings, or the true q̇).
struct Sensors {
    hw: Hardware,
    rng: Rng,
    /// The last sample's readings of q.
    previous: Vec<f64>,
    /// The velocity filter's states.
    filtered: Vec<f64>,
    dt: f64,
}

impl Sensors {
    /// The sensors of `setup`'s hardware, the arm at its start.
    fn new(setup: &ArmSetup) -> Sensors {
        Sensors {
            hw: setup.hardware,
            rng: Rng::new(setup.seed),
            previous: setup.q0.clone(),
            filtered: vec![0.0; setup.q0.len()],
            dt: setup.dt,
        }
    }

    /// The readings of q and q̇ at sample k.
    fn read(&mut self, k: usize, q: &[f64], dq: &[f64]) -> (Vec<f64>, Vec<f64>) {
        let meas: Vec<f64> = q.iter().map(|&x| self.hw.read(x, &mut self.rng)).collect();
        let vel: Vec<f64> = (0..q.len())
            .map(|i| {
                let (prev, filt) = (self.previous[i], &mut self.filtered[i]);
                self.hw.velocity(k, meas[i], prev, dq[i], filt, self.dt)
            })
            .collect();
        self.previous.clone_from(&meas);
        (meas, vel)
    }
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
    /// V at the true parameters and the true state.
    pub v: f64,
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
