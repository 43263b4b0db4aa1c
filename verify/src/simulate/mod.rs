//! Closed-loop simulation of a spec with its plant block, through the law's IR (the very
//! expressions the emitted code is printed from): the controller samples every `dt` and holds
//! u (zero-order hold), the plant integrates with RK4 in sub-steps, the estimates move by
//! forward Euler, as the emitted `step` does.

pub mod arm;
pub mod chain;
pub mod fastest_mode;
pub mod joint_limits;
pub mod linearised;
pub mod plant;
pub mod robot;
pub mod sampled;

use std::cell::RefCell;

use lac_generator::Compiled;
use lac_generator::ir::eval::{Env, Tape};
use lac_generator::model::LawKind;

/// The most samples a run may take (10⁸): beyond it a run takes minutes to hours; choose a
/// larger `dt` or a shorter time.
pub const MAX_STEPS: usize = 100_000_000;

/// The most samples a run stores for its figure; longer runs keep every k-th sample (and the
/// last), while the summary is computed over every sample.
pub const MAX_STORED: usize = 20_000;

/// A simulated run: the stored samples (every [`Run::stride`]-th, at most [`MAX_STORED`]) and
/// the summary over all of them.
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
    /// The plant's states, the true signals and each `track`'s reference at each sample.
    pub plant: PlantRun,
    /// ε of the smooth law.
    pub eps: Option<f64>,
    /// One stored sample per `stride` simulated ones.
    pub stride: usize,
    /// The summary over every simulated sample with finite values.
    pub summary: Summary,
    /// Where the loop left the reals, if it did; the run stops there.
    pub diverged: Option<Divergence>,
}

/// What the plant did at each stored sample: its states, its signals (true values, before the
/// sensor) and each `track s = r(t);` line's reference r, each with its spec name.
#[derive(Clone, Debug, Default)]
pub struct PlantRun {
    /// The states' names, in the plant's `states` order.
    pub state_names: Vec<String>,
    /// Each state's trajectory, by state.
    pub states: Vec<Vec<f64>>,
    /// The signals' names, in the spec's `signals` order.
    pub signal_names: Vec<String>,
    /// Each signal's trajectory, by signal.
    pub signals: Vec<Vec<f64>>,
    /// Per `track` line, the index of the state it tracks.
    pub tracked: Vec<usize>,
    /// Per `track` line, the reference r(t).
    pub references: Vec<Vec<f64>>,
}

impl PlantRun {
    /// The tracking error s − r of `track` line `k` at each stored sample.
    pub fn tracking_error(&self, k: usize) -> Vec<f64> {
        let state = &self.states[self.tracked[k]];
        state
            .iter()
            .zip(&self.references[k])
            .map(|(s, r)| s - r)
            .collect()
    }

    /// Stores one sample: the states, the true signals, the references.
    fn push(&mut self, states: &[f64], signals: &[f64], references: &[f64]) {
        for (rows, v) in [
            (&mut self.states, states),
            (&mut self.signals, signals),
            (&mut self.references, references),
        ] {
            for (traj, x) in rows.iter_mut().zip(v) {
                traj.push(*x);
            }
        }
    }
}

/// Statistics over every sample of a run up to its end or its divergence.
#[derive(Clone, Debug, Default)]
pub struct Summary {
    /// Samples with finite values.
    pub samples: usize,
    /// e at t = 0, if that sample was finite.
    pub e0: Option<f64>,
    /// V at t = 0, if that sample was finite.
    pub v_first: Option<f64>,
    /// V at the last finite sample.
    pub v_last: Option<f64>,
    /// The largest rise of V between consecutive samples (none with fewer than two).
    pub max_rise: Option<f64>,
    /// max |e| over the last quarter of the samples (when the run did not diverge).
    pub tail_error: Option<f64>,
    /// The first time |e| ≤ ε (smooth law).
    pub entered: Option<f64>,
    /// The smallest |e| over the run and when it was first reached (how near a band e that did
    /// not enter it came).
    pub closest: Option<(f64, f64)>,
    /// The estimates at the last finite sample.
    pub estimates: Vec<f64>,
}

/// The first sample at which the closed loop left the reals.
#[derive(Clone, Debug, PartialEq)]
pub struct Divergence {
    /// Its time.
    pub t: f64,
    /// What became infinite or NaN: `e`, `u`, `V`, an estimate or the plant's state.
    pub what: String,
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
    /// What the controller measures of x and e.
    pub sensor: Sensor,
    /// ε of the smooth law instead of the spec's (a design being tried); `None`: the spec's.
    pub eps: Option<f64>,
    /// The plant's initial state instead of the plant block's; `None`: the block's.
    pub init: Option<Vec<f64>>,
}

/// Sensor realism: the controller sees each signal and e with uniform noise of amplitude
/// `noise`, then rounded to multiples of `quantum` (0: none), then through a first-order
/// low-pass of time constant `filter` (0: none), as a velocity estimated by a filtered
/// difference lags; the plant and the recorded e are the true ones.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Sensor {
    /// Amplitude of uniform noise, ≥ 0.
    pub noise: f64,
    /// Quantisation step, ≥ 0.
    pub quantum: f64,
    /// Time constant of the low-pass, ≥ 0 (0: none).
    pub filter: f64,
}

impl Sensor {
    /// A measurement of `v`.
    pub(crate) fn read(&self, v: f64, rng: &mut crate::rng::Rng) -> f64 {
        let noisy = if self.noise > 0.0 {
            v + self.noise * rng.uniform(-1.0, 1.0)
        } else {
            v
        };
        if self.quantum > 0.0 {
            (noisy / self.quantum).round() * self.quantum
        } else {
            noisy
        }
    }

    /// Every reading of one sample (`truth`: the signals, then e), through [`Sensor::read`]
    /// and the low-pass, whose output `filtered` holds from the first reading on.
    fn read_all(
        &self,
        truth: &[f64],
        dt: f64,
        rng: &mut crate::rng::Rng,
        filtered: &mut Option<Vec<f64>>,
    ) -> Vec<f64> {
        let x: Vec<f64> = truth.iter().map(|&v| self.read(v, rng)).collect();
        if self.filter > 0.0 {
            // y ← y + dt/(τ + dt)·(reading − y), from the first reading on.
            let a = dt / (self.filter + dt);
            let y = filtered.get_or_insert_with(|| x.clone());
            for (y, r) in y.iter_mut().zip(&x) {
                *y += a * (r - *y);
            }
            return y.clone();
        }
        x
    }
}

impl Setup {
    /// A run of `t_end` s at sample time `dt` with the spec's plant's true θ, 4 RK4 sub-steps
    /// and an ideal sensor; `None` when the spec has no plant.
    pub fn of_plant(c: &Compiled, dt: f64, t_end: f64) -> Option<Setup> {
        Some(Setup {
            theta: c.model.plant.as_ref()?.theta.clone(),
            dt,
            t_end,
            substeps: 4,
            sensor: Sensor::default(),
            eps: None,
            init: None,
        })
    }

    /// The number of samples, round(t_end / dt), or why the setup cannot run: dt and t_end must
    /// be finite and > 0, give at least one sample and at most [`MAX_STEPS`]; 1 to 1000
    /// sub-steps.
    pub fn steps(&self) -> Result<usize, String> {
        steps(self.dt, self.t_end, self.substeps)
    }
}

/// The number of samples of a run of `t_end` s at period `dt` with `substeps` RK4 steps per
/// sample, or why it cannot run (see [`Setup::steps`]); manipulator runs use it too.
pub fn steps(dt: f64, t_end: f64, substeps: usize) -> Result<usize, String> {
    for (name, v) in [("the sample time dt", dt), ("the time", t_end)] {
        if !(v.is_finite() && v > 0.0) {
            return Err(format!("{name} must be a finite number > 0, found {v}"));
        }
    }
    if !(1..=1000).contains(&substeps) {
        return Err(format!(
            "sub-steps per sample must be 1 to 1000, found {}",
            substeps
        ));
    }
    let steps = (t_end / dt).round();
    if steps < 1.0 {
        return Err(format!(
            "a time of {} s at dt = {} s gives no sample: the time must be at least dt/2",
            number(t_end),
            number(dt)
        ));
    }
    if steps > MAX_STEPS as f64 {
        return Err(format!(
            "a time of {} s at dt = {} s is {steps:.3e} samples, more than the limit of 10^8: \
             use a larger dt or a shorter time",
            number(t_end),
            number(dt)
        ));
    }
    Ok(steps as usize)
}

/// A sample time as a person reads it: [`number`] of t rounded to nanoseconds, so that
/// 1892 samples of 1 ms read 1.892, not 1.8920000000000001.
pub fn time(t: f64) -> String {
    number((t * 1e9).round() / 1e9)
}

/// A number as a person writes it: plain when moderate, with an exponent when very large or
/// small.
pub fn number(v: f64) -> String {
    if v == 0.0 || !v.is_finite() || (1e-4..1e6).contains(&v.abs()) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// One sample of the closed loop: what the controller sees and does, and the plant's
/// signals (true values) and references at that time.
struct Sample {
    t: f64,
    e: f64,
    u: f64,
    v: f64,
    rates: Vec<f64>,
    signals: Vec<f64>,
    references: Vec<f64>,
}

/// Simulates the spec's closed loop; `Err` when the spec has no plant, θ is incomplete or the
/// setup cannot run ([`Setup::steps`]). A loop that leaves the reals stops there, reported in
/// [`Run::diverged`].
pub fn simulate(c: &Compiled, setup: &Setup) -> Result<Run, String> {
    simulate_with(c, setup, |_| {})
}

/// How far a run has got, as [`simulate_with`] reports it after each sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Progress {
    /// Samples simulated so far (1 after the first).
    pub done: usize,
    /// Samples of the whole run.
    pub steps: usize,
    /// The simulated time reached, `done · dt`.
    pub t: f64,
}

/// [`simulate`], calling `progress` after every sample the loop completes (not after the one
/// where it diverges).
pub fn simulate_with(
    c: &Compiled,
    setup: &Setup,
    progress: impl FnMut(Progress),
) -> Result<Run, String> {
    simulate_observed(c, setup, progress, |_| {})
}

/// [`simulate_with`], calling `observe(env)` at every sample with what the law is evaluated
/// at: the signals and e the controller sees, the estimates, the gains, ε and the true θ.
pub fn simulate_observed(
    c: &Compiled,
    setup: &Setup,
    progress: impl FnMut(Progress),
    observe: impl FnMut(&Env),
) -> Result<Run, String> {
    Loop::new(c)?.run(setup, progress, observe)
}

/// A controller spec's closed loop made ready to run: the plant's derivatives, its measured
/// signals and e, and the law's u, V and rates each on a [`Tape`] of the nodes they need (the
/// arena also holds every claim and derivation), with what a run reads of the spec copied out
/// of it, so that one loop serves many threads.
pub struct Loop<'g> {
    graph: &'g lac_generator::ir::Graph,
    /// The plant's state derivatives.
    derivs: Tape,
    /// The plant's signals, then e.
    measure: Tape,
    /// Each `track` line's reference r(t).
    references: Tape,
    /// The states', signals' names and each `track` line's state.
    plant_names: PlantRun,
    /// u, V, then the estimates' rates.
    control: Tape,
    /// The plant's initial state.
    init: Vec<f64>,
    /// The parameters' names.
    params: Vec<String>,
    /// The estimates' gains, initial values, symbols and boxes.
    gains: Vec<f64>,
    est0: Vec<f64>,
    names: Vec<String>,
    projection: Vec<(Option<f64>, Option<f64>)>,
    /// ε of the smooth law (the spec's).
    eps: Option<f64>,
    /// `limit u in [lo, hi]`.
    limit: Option<(f64, f64)>,
}

impl<'g> Loop<'g> {
    /// The loop of a spec; `Err` when it has no plant block.
    pub fn new(c: &'g Compiled) -> Result<Loop<'g>, String> {
        let (model, law) = (&c.model, &c.law);
        let plant = model
            .plant
            .as_ref()
            .ok_or("the spec has no `plant { … }` block to simulate")?;
        let g = &model.graph;
        let mut measured = plant.signals.clone();
        measured.push(plant.error);
        let mut roots = vec![law.control, law.lyapunov];
        roots.extend(&law.rates);
        Ok(Loop {
            graph: g,
            derivs: Tape::new(g, &plant.derivs),
            measure: Tape::new(g, &measured),
            references: Tape::new(
                g,
                &plant.tracks.iter().map(|t| t.reference).collect::<Vec<_>>(),
            ),
            plant_names: PlantRun {
                state_names: plant.states.iter().map(|s| s.to_string()).collect(),
                states: vec![Vec::new(); plant.states.len()],
                signal_names: model.signals.iter().map(|s| s.to_string()).collect(),
                signals: vec![Vec::new(); plant.signals.len()],
                tracked: plant.tracks.iter().map(|t| t.state).collect(),
                references: vec![Vec::new(); plant.tracks.len()],
            },
            control: Tape::new(g, &roots),
            init: plant.init.clone(),
            params: model.params.iter().map(|p| p.name.to_string()).collect(),
            gains: law.estimates.iter().map(|e| e.gain).collect(),
            est0: law.estimates.iter().map(|e| e.init).collect(),
            names: law.estimates.iter().map(|e| e.symbol.clone()).collect(),
            projection: law.projection.clone(),
            eps: match model.law {
                LawKind::Smooth { eps } => Some(eps),
                LawKind::Sign => None,
            },
            limit: model.limit,
        })
    }

    /// [`simulate_observed`] on this loop.
    pub fn run(
        &self,
        setup: &Setup,
        mut progress: impl FnMut(Progress),
        mut observe: impl FnMut(&Env),
    ) -> Result<Run, String> {
        let (steps, mut s, mut run) = self.start(setup)?;
        let (theta, g) = (&setup.theta, self.graph);
        let mut est: Vec<f64> = self.est0.clone();
        let mut rng = crate::rng::Rng::new(0x5E45);
        let scratch = RefCell::new(Vec::new());
        // The low-pass's output for the signals, then e.
        let mut filtered: Option<Vec<f64>> = None;
        for k in 0..steps {
            let t = k as f64 * setup.dt;
            let at_t = Env {
                states: &s,
                params: theta,
                time: t,
                ..Env::default()
            };
            let mut truth = self.measure.eval(g, &at_t, &mut scratch.borrow_mut());
            let references = self.references.eval(g, &at_t, &mut scratch.borrow_mut());
            let mut x = setup
                .sensor
                .read_all(&truth, setup.dt, &mut rng, &mut filtered);
            let e_read = x.pop().expect("e was pushed");
            let env = Env {
                signals: &x,
                error: e_read,
                params: theta,
                estimates: &est,
                gains: &self.gains,
                eps: run.eps.unwrap_or(f64::NAN),
                // The plant's state and time, for observers (the law reads neither).
                states: &s,
                time: t,
                ..Env::default()
            };
            observe(&env);
            let mut acts = self.control.eval(g, &env, &mut scratch.borrow_mut());
            let e = truth.pop().expect("e was measured");
            let mut sample = Sample {
                t,
                e,
                u: acts[0],
                v: acts[1],
                rates: acts.split_off(2),
                signals: truth,
                references,
            };
            self.clip(&mut sample);
            if let Some(what) = non_finite(&sample, &est, &run.names) {
                run.diverged = Some(Divergence { t, what });
                break;
            }
            run.record(k, steps, &sample, &est, &s);
            self.adapt(&mut est, &sample.rates, setup.dt);
            s = self.integrate(s, sample.u, t, setup, &scratch);
            if s.iter().any(|v| !v.is_finite()) {
                run.diverged = Some(Divergence {
                    t: t + setup.dt,
                    what: "the plant's state".into(),
                });
                break;
            }
            progress(Progress {
                done: k + 1,
                steps,
                t: (k + 1) as f64 * setup.dt,
            });
        }
        if run.diverged.is_some() {
            run.summary.tail_error = None;
        }
        Ok(run)
    }

    /// What a run starts from: its number of samples, the plant's initial state and an empty
    /// [`Run`]; `Err` when a true parameter is missing, the times give no sample or the initial
    /// state has the wrong length.
    fn start(&self, setup: &Setup) -> Result<(usize, Vec<f64>, Run), String> {
        if let Some(j) = setup.theta.iter().position(|v| !v.is_finite()) {
            return Err(format!(
                "no true value for `{}`: give it in the plant's `theta` or with --theta",
                self.params[j]
            ));
        }
        let steps = setup.steps()?;
        let s = setup.init.clone().unwrap_or_else(|| self.init.clone());
        if s.len() != self.init.len() {
            return Err(format!(
                "the plant has {} states, the initial state gives {}",
                self.init.len(),
                s.len()
            ));
        }
        let run = Run {
            names: self.names.clone(),
            plant: self.plant_names.clone(),
            eps: self.eps.map(|eps| setup.eps.unwrap_or(eps)),
            estimates: vec![Vec::new(); self.est0.len()],
            stride: steps.div_ceil(MAX_STORED),
            ..Run::default()
        };
        Ok((steps, s, run))
    }

    /// `limit u in [lo, hi]`: u clipped, adaptation held on that sample, as `step` does.
    fn clip(&self, sample: &mut Sample) {
        if let Some((lo, hi)) = self.limit
            && (sample.u < lo || sample.u > hi)
        {
            sample.u = lac_runtime::project(sample.u, lo, hi);
            sample.rates.iter_mut().for_each(|r| *r = 0.0);
        }
    }

    /// Forward Euler of the estimates over `dt`, then the emitted step's projection into each
    /// estimate's box.
    fn adapt(&self, est: &mut [f64], rates: &[f64], dt: f64) {
        for ((v, r), &(lo, hi)) in est.iter_mut().zip(rates).zip(&self.projection) {
            *v = lac_runtime::project(
                *v + dt * r,
                lo.unwrap_or(f64::NEG_INFINITY),
                hi.unwrap_or(f64::INFINITY),
            );
        }
    }

    /// The plant from `s` at time `t` over one sample with u held: `substeps` RK4 steps.
    fn integrate(
        &self,
        s: Vec<f64>,
        u: f64,
        t: f64,
        setup: &Setup,
        scratch: &RefCell<Vec<f64>>,
    ) -> Vec<f64> {
        let deriv = |s: &[f64], u: f64, t: f64| -> Vec<f64> {
            let env = Env {
                states: s,
                params: &setup.theta,
                input: u,
                time: t,
                ..Env::default()
            };
            self.derivs
                .eval(self.graph, &env, &mut scratch.borrow_mut())
        };
        let h = setup.dt / setup.substeps as f64;
        (0..setup.substeps).fold(s, |s, i| rk4(&deriv, &s, u, t + i as f64 * h, h))
    }
}

impl Loop<'_> {
    /// The sampled map of the loop over one period `dt` from the plant's state `s` at time `t`
    /// with the estimates `est` held and an ideal sensor: u of the law at the sample (clipped
    /// to `limit u`) held over the period, the state after `substeps` RK4 steps.
    #[allow(clippy::too_many_arguments)]
    pub fn sampled_map(
        &self,
        s: &[f64],
        t: f64,
        est: &[f64],
        theta: &[f64],
        eps: f64,
        dt: f64,
        substeps: usize,
        scratch: &mut Vec<f64>,
    ) -> Vec<f64> {
        let g = self.graph;
        let at_t = Env {
            states: s,
            params: theta,
            time: t,
            ..Env::default()
        };
        let mut x = self.measure.eval(g, &at_t, scratch);
        let e = x.pop().expect("e is measured");
        let env = Env {
            signals: &x,
            error: e,
            params: theta,
            estimates: est,
            gains: &self.gains,
            eps,
            ..Env::default()
        };
        let mut u = self.control.eval(g, &env, scratch)[0];
        if let Some((lo, hi)) = self.limit {
            u = lac_runtime::project(u, lo, hi);
        }
        let scratch = std::cell::RefCell::new(std::mem::take(scratch));
        let deriv = |s: &[f64], u: f64, t: f64| -> Vec<f64> {
            let env = Env {
                states: s,
                params: theta,
                input: u,
                time: t,
                ..Env::default()
            };
            self.derivs.eval(g, &env, &mut scratch.borrow_mut())
        };
        let h = dt / substeps as f64;
        let mut s = s.to_vec();
        for i in 0..substeps {
            s = rk4(&deriv, &s, u, t + i as f64 * h, h);
        }
        s
    }
}

/// What of a sample (or of the estimates it starts from) is not a real number, if any.
fn non_finite(sample: &Sample, est: &[f64], names: &[String]) -> Option<String> {
    if !sample.e.is_finite() {
        return Some("e".into());
    }
    if let Some(k) = est.iter().position(|v| !v.is_finite()) {
        return Some(format!("the estimate {}", names[k]));
    }
    if !sample.u.is_finite() {
        return Some("u".into());
    }
    if !sample.v.is_finite() {
        return Some("V".into());
    }
    if sample.rates.iter().any(|r| !r.is_finite()) {
        return Some("an update rate".into());
    }
    None
}

/// One RK4 step of length `h` from `s` at time `t` with u held.
fn rk4(
    deriv: &impl Fn(&[f64], f64, f64) -> Vec<f64>,
    s: &[f64],
    u: f64,
    t: f64,
    h: f64,
) -> Vec<f64> {
    let add = |a: &[f64], b: &[f64], w: f64| -> Vec<f64> {
        a.iter().zip(b).map(|(x, y)| x + w * y).collect()
    };
    let k1 = deriv(s, u, t);
    let k2 = deriv(&add(s, &k1, h / 2.0), u, t + h / 2.0);
    let k3 = deriv(&add(s, &k2, h / 2.0), u, t + h / 2.0);
    let k4 = deriv(&add(s, &k3, h), u, t + h);
    s.iter()
        .enumerate()
        .map(|(j, sj)| sj + h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]))
        .collect()
}

impl Run {
    /// Takes sample `k` of `steps` (finite) into the summary, and stores it (with the plant's
    /// `states` then) when it falls on the stride or is the last.
    fn record(&mut self, k: usize, steps: usize, x: &Sample, est: &[f64], states: &[f64]) {
        let sm = &mut self.summary;
        if k == 0 {
            sm.e0 = Some(x.e);
            sm.v_first = Some(x.v);
        }
        if let Some(prev) = sm.v_last {
            let rise = x.v - prev;
            sm.max_rise = Some(sm.max_rise.map_or(rise, |m| m.max(rise)));
        }
        sm.v_last = Some(x.v);
        if k >= steps - (steps / 4).max(1) {
            let tail = sm.tail_error.unwrap_or(0.0);
            sm.tail_error = Some(tail.max(x.e.abs()));
        }
        if sm.entered.is_none() && self.eps.is_some_and(|band| x.e.abs() <= band) {
            sm.entered = Some(x.t);
        }
        if sm.closest.is_none_or(|(m, _)| x.e.abs() < m) {
            sm.closest = Some((x.e.abs(), x.t));
        }
        sm.samples += 1;
        sm.estimates = est.to_vec();
        if k.is_multiple_of(self.stride.max(1)) || k + 1 == steps {
            self.t.push(x.t);
            self.e.push(x.e);
            self.u.push(x.u);
            self.v.push(x.v);
            for (traj, v) in self.estimates.iter_mut().zip(est) {
                traj.push(*v);
            }
            self.plant.push(states, &x.signals, &x.references);
        }
    }

    /// max |e| over the last quarter of the samples; NaN when the loop diverged.
    pub fn tail_error(&self) -> f64 {
        self.summary.tail_error.unwrap_or(f64::NAN)
    }

    /// The first time |e| ≤ ε (smooth law), if e got there.
    pub fn entered(&self) -> Option<f64> {
        self.summary.entered
    }

    /// The smallest |e| of the run and the first time it was reached.
    pub fn closest(&self) -> Option<(f64, f64)> {
        self.summary.closest
    }

    /// The largest rise of V between two samples, if there were two.
    pub fn max_rise(&self) -> Option<f64> {
        self.summary.max_rise
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn shaft() -> Compiled {
        let spec = include_str!("../../../generated/specs/stribeck_53.lac");
        lac_generator::compile_str("stribeck_53.lac", spec).unwrap_or_else(|d| panic!("{d}"))
    }

    fn setup(c: &Compiled, dt: f64, t_end: f64) -> Setup {
        Setup::of_plant(c, dt, t_end).unwrap()
    }

    #[test]
    fn long_runs_store_a_bounded_trajectory_and_summarise_every_sample() {
        let c = shaft();
        let run = simulate(&c, &setup(&c, 1e-3, 50.0)).unwrap();
        assert_eq!(run.summary.samples, 50_000);
        assert_eq!(run.stride, 3);
        assert!(run.t.len() <= MAX_STORED + 1, "{} stored", run.t.len());
        assert_eq!(run.t.len(), run.e.len());
        assert!((run.t.last().unwrap() - 49.999).abs() < 1e-9);
        assert!(run.diverged.is_none());
        assert!(run.tail_error() <= 0.05 * 1.02, "{}", run.tail_error());
        assert!(run.max_rise().is_some_and(f64::is_finite));
    }

    #[test]
    fn progress_is_reported_after_every_completed_sample() {
        let c = shaft();
        let mut seen = Vec::new();
        let run = simulate_with(&c, &setup(&c, 0.25, 1.0), |p| seen.push(p)).unwrap();
        assert_eq!(run.summary.samples, 4);
        let done: Vec<(usize, usize, f64)> = seen.iter().map(|p| (p.done, p.steps, p.t)).collect();
        assert_eq!(done, [(1, 4, 0.25), (2, 4, 0.5), (3, 4, 0.75), (4, 4, 1.0)]);
        // A loop that diverges reports only the samples it completed: 16 of 40 at dt = 0.5 s.
        let mut last = None;
        let run = simulate_with(&c, &setup(&c, 0.5, 20.0), |p| last = Some(p)).unwrap();
        assert!(run.diverged.is_some());
        assert_eq!(last.map(|p| (p.done, p.steps)), Some((15, 40)));
    }

    #[test]
    fn setups_that_cannot_run_are_errors() {
        let c = shaft();
        for (dt, t_end, why) in [
            (1e-3, 1e-9, "gives no sample"),
            (1e9, 20.0, "gives no sample"),
            (1e-300, 20.0, "more than the limit"),
            (1e-3, 1e12, "more than the limit"),
            (0.0, 1.0, "finite number > 0"),
            (1e-3, f64::INFINITY, "finite number > 0"),
            (f64::NAN, 1.0, "finite number > 0"),
        ] {
            let err = simulate(&c, &setup(&c, dt, t_end)).unwrap_err();
            assert!(err.contains(why), "dt {dt}, time {t_end}: {err}");
        }
    }

    #[test]
    fn a_diverging_loop_stops_where_it_leaves_the_reals() {
        let c = shaft();
        let run = simulate(&c, &setup(&c, 0.5, 20.0)).unwrap();
        let d = run.diverged.clone().expect("dt = 0.5 s diverges");
        assert_eq!(d.t, 8.0);
        assert_eq!(run.summary.samples, 16);
        assert!(
            run.v
                .iter()
                .chain(&run.e)
                .chain(&run.u)
                .all(|x| x.is_finite())
        );
        assert!(
            run.tail_error().is_nan(),
            "no tail statistic past a divergence"
        );
    }
}
