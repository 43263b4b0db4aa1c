//! Sampled-data check at a deployment period T: the closed loop run as a board runs it — the
//! plant integrated accurately between samples (RK4 sub-steps), the law sampled every T with
//! its output held (zero-order hold) — over a small campaign of scenarios, with the largest
//! period that passes found by bisection and, for the smooth laws, the smallest ε that makes a
//! failing period pass.
//!
//! **What "passes" means.** The continuous-time laws guarantee V' ≤ 0 (Theorems 1–6); sampled,
//! V may rise by what the hold explains, which for a period the loop tolerates is tiny, while a
//! period it does not tolerate makes the loop ring and V grow until it leaves the reals. A
//! scenario passes when (1) the loop stays finite to the end, (2) V never exceeds V(0) by more
//! than [`V_RISE`] of V(0), and (3) for the smooth laws, the tracking variable reaches its band
//! (|e| ≤ ε, or every |s_i| ≤ ε_i at one sample). The check is a
//! simulation, not a proof: it samples scenarios, it does not cover them.
//!
//! **The predicted limit.** Linearised about the trajectory, the fast mode of the loop has the
//! rate k_eff = −∂ė/∂e (controllers: ė = −k·e + φ₀ + f + b·u with u the law, so inside the band
//! k_eff = k + b·σ′(e)·Σβ̂w, the sat slope times the robust gain) or, for manipulators, the
//! spectral radius of H⁻¹·(−∂τ/∂q̇) at the true H. Forward Euler of ẏ = −k_eff·y is stable for
//! T < 2/k_eff; the prediction is 2 / max k_eff over every scenario's samples. It is what a
//! designer computes by hand; the simulated limit is reported beside it.

// Matrices are indexed by joint, as the paper writes them.
#![allow(clippy::needless_range_loop)]

use lac_generator::Compiled;
use lac_generator::ir::eval::{Env, Tape};
use lac_generator::model::LawKind;
use lac_generator::robot::CompiledRobot;
use lac_generator::robot::arc::Arc;
use lac_generator::robot::lower::RobotLawKind;

use crate::rng::Rng;
use crate::simulate::arm::{self, ArmSetup};
use crate::simulate::fastest_mode::{self, Mode};
use crate::simulate::{self, Setup, linearised};

/// How much V may exceed V(0) in a passing run, relative to V(0).
pub const V_RISE: f64 = 1e-3;

/// A spec whose loop is checked.
#[derive(Clone, Copy)]
pub enum Spec<'a> {
    /// ė = −k·e + φ₀ + f + b·u with its plant block.
    Controller(&'a Compiled),
    /// A manipulator with its truth and desired trajectory.
    Robot(&'a CompiledRobot),
}

impl Spec<'_> {
    /// ε per joint (one entry for a controller) of the smooth law; `None` for the others.
    pub fn eps(&self) -> Option<Vec<f64>> {
        match self {
            Spec::Controller(c) => match c.model.law {
                LawKind::Smooth { eps } => Some(vec![eps]),
                LawKind::Sign => None,
            },
            Spec::Robot(r) => r.robot.law.eps().map(<[f64]>::to_vec),
        }
    }

    /// The spec's law line with ε replaced, as the user would write it.
    pub fn law_line(&self, eps: &[f64]) -> String {
        let list = |v: &[f64]| v.iter().map(|x| format!("{x}")).collect::<Vec<_>>();
        match self {
            Spec::Controller(_) => format!("law smooth(eps = {});", list(eps)[0]),
            Spec::Robot(r) => match &r.robot.law {
                RobotLawKind::Layer(l) => format!(
                    "law layer(eps = [{}], gamma = [{}], gamma_h = [{}]);",
                    list(eps).join(", "),
                    list(&l.gamma).join(", "),
                    list(&l.gamma_h).join(", ")
                ),
                _ => format!("law smooth(eps = [{}]);", list(eps).join(", ")),
            },
        }
    }
}

/// The campaign.
#[derive(Clone, Debug)]
pub struct Options {
    /// Simulated time per scenario (`None`: 40 s for controllers, 10 s for manipulators).
    pub t_end: Option<f64>,
    /// Scenarios: the spec's own, then perturbed ones.
    pub scenarios: usize,
    /// Seed of the perturbations.
    pub seed: u64,
    /// RK4 sub-steps per sample.
    pub substeps: usize,
    /// Worker threads for the scenarios (0: every core); the verdict is the same on any.
    pub threads: usize,
    /// Stop a manipulator's scenario at the first sample where V exceeds its allowance
    /// ([`V_RISE`]), which fails it whatever follows, and every scenario once one fails: the
    /// same pass or fail sooner, for the period and ε searches, which read only whether a
    /// period passes. A failing verdict then holds one failing scenario, which on several
    /// threads need not be the first (its failure names the rise, where the whole run might
    /// later have left the reals).
    pub stop_at_failure: bool,
}

impl Default for Options {
    fn default() -> Options {
        Options {
            t_end: None,
            scenarios: 4,
            seed: 0x5A3D1E,
            substeps: 4,
            threads: 0,
            stop_at_failure: false,
        }
    }
}

/// How one scenario went.
#[derive(Clone, Debug)]
pub struct Outcome {
    /// What the scenario is (initial state, θ, trajectory).
    pub label: String,
    /// Why it failed; `None` when it passed.
    pub failure: Option<String>,
    /// The largest k_eff along it.
    pub k_eff: f64,
    /// States recorded along it for the linearisation of the sampled map: the [`POINTS`] / 2
    /// of the largest k_eff, then about [`POINTS`] spread over the run.
    pub points: Vec<Point>,
    /// A manipulator's fastest mode, at the sample of the largest k_eff.
    pub mode: Option<Mode>,
}

/// How many states a scenario records for the linearisation.
pub const POINTS: usize = 16;

/// A state of a run where the sampled map is linearised, with what it holds over the period.
#[derive(Clone, Debug)]
pub enum Point {
    /// A controller's plant state at time t, the estimates, the true θ and ε.
    Controller {
        /// The plant's state.
        s: Vec<f64>,
        /// The time.
        t: f64,
        /// The estimates.
        est: Vec<f64>,
        /// The true θ.
        theta: Vec<f64>,
        /// ε (NaN for the sign law).
        eps: f64,
    },
    /// A manipulator's (q, q̇), (q_d, q̇_d, q̈_d), the estimates and the true parameters.
    Robot {
        /// q then q̇.
        x: Vec<f64>,
        /// q_d, q̇_d, q̈_d.
        desired: Vec<f64>,
        /// The estimates.
        est: Vec<f64>,
        /// The true a, α, θ.
        theta: Vec<f64>,
    },
}

/// The states of a run with the largest k_eff (at most [`POINTS`] / 2): where the fast mode a
/// period destabilises is fastest, which states spread evenly over the run can miss.
#[derive(Default)]
struct Fastest(Vec<(f64, Point)>);

impl Fastest {
    /// Keeps the state `point()` if its rate `k` is among the largest seen.
    fn offer(&mut self, k: f64, point: impl FnOnce() -> Point) {
        let keep = POINTS / 2;
        if !k.is_finite() || (self.0.len() >= keep && self.0.iter().all(|(m, _)| *m >= k)) {
            return;
        }
        self.0.push((k, point()));
        self.0.sort_by(|a, b| b.0.total_cmp(&a.0));
        self.0.truncate(keep);
    }

    fn into_points(self) -> impl Iterator<Item = Point> {
        self.0.into_iter().map(|(_, p)| p)
    }
}

impl Point {
    /// Whether every value is finite and moderate (a ringing run's last states are neither).
    fn usable(&self) -> bool {
        let ok = |v: &[f64]| v.iter().all(|x| x.is_finite() && x.abs() < 1e6);
        match self {
            Point::Controller { s, est, .. } => ok(s) && ok(est),
            Point::Robot { x, est, .. } => ok(x) && ok(est),
        }
    }
}

/// The check at one period.
#[derive(Clone, Debug)]
pub struct Verdict {
    /// The period.
    pub dt: f64,
    /// ε per joint used (the spec's, or a design being tried).
    pub eps: Option<Vec<f64>>,
    /// Each scenario run (the check stops at the first failure).
    pub outcomes: Vec<Outcome>,
}

impl Verdict {
    /// Whether every scenario passed.
    pub fn passed(&self) -> bool {
        self.outcomes.iter().all(|o| o.failure.is_none())
    }

    /// The first failure, if any.
    pub fn failure(&self) -> Option<&Outcome> {
        self.outcomes.iter().find(|o| o.failure.is_some())
    }

    /// A manipulator's fastest mode over the scenarios run (the one of the largest k_eff), with
    /// the knob that sets it: what to change when the period fails.
    pub fn fastest_mode(&self) -> Option<&Mode> {
        self.outcomes
            .iter()
            .filter_map(|o| o.mode.as_ref())
            .max_by(|a, b| a.k_eff.total_cmp(&b.k_eff))
    }

    /// The continuous-time estimate of the largest period, 2 / max k_eff (∞ when no fast mode
    /// was seen): what a designer computes by hand; [`predict`] is the sampled map's.
    pub fn continuous_limit(&self) -> f64 {
        let k = self.outcomes.iter().map(|o| o.k_eff).fold(0.0, f64::max);
        if k > 0.0 { 2.0 / k } else { f64::INFINITY }
    }
}

/// Runs the campaign at period `dt` with ε `eps` (`None`: the spec's), the scenarios in
/// parallel ([`Options::threads`]) a wave of one per thread at a time, reported in their order
/// and up to the first that fails (the scenarios after it in its wave are dropped unseen, so
/// the verdict does not depend on the number of threads). `Err` when the spec cannot be
/// simulated (no plant or truth, a period the simulator refuses, an ε the law's constants
/// cannot hold).
pub fn check(spec: Spec, dt: f64, eps: Option<&[f64]>, opts: &Options) -> Result<Verdict, String> {
    check_with(spec, dt, eps, opts, &mut |_, _| {})
}

/// [`check`], calling `done(scenarios run, scenarios)` after each wave.
pub fn check_with(
    spec: Spec,
    dt: f64,
    eps: Option<&[f64]>,
    opts: &Options,
    done: &mut dyn FnMut(usize, usize),
) -> Result<Verdict, String> {
    let outcomes = match spec {
        Spec::Controller(c) => {
            let runs = controller_scenarios(c, dt, eps, opts)?;
            let parts = ControllerParts {
                closed: simulate::Loop::new(c)?,
                rate: ErrorRate::new(c),
            };
            in_order(&runs, opts, done, |(setup, label), _| {
                Some(controller_run(&parts, setup, label.clone()))
            })?
        }
        Spec::Robot(r) => {
            let redesigned;
            let r = match eps {
                Some(e) => {
                    redesigned = with_eps(r, e)?;
                    &redesigned
                }
                None => r,
            };
            let runs = robot_scenarios(r, dt, opts);
            let parts = RobotParts {
                stop_at_failure: opts.stop_at_failure,
                ..RobotParts::new(r)
            };
            in_order(&runs, opts, done, |(setup, label), cancelled| {
                robot_scenario_until(&parts, setup, label.clone(), cancelled)
                    .map(|r| r.map(|(outcome, _)| outcome))
            })?
        }
    };
    Ok(Verdict {
        dt,
        eps: eps.map(<[f64]>::to_vec).or_else(|| spec.eps()),
        outcomes,
    })
}

/// `run` over `jobs` on [`Options::threads`] workers (0: every core), in order, up to the first
/// failure or error ([`crate::parallel::until_first`]: the jobs after it are cancelled, the
/// verdict is what one thread gives); `done(run so far, jobs)` as each outcome is known, but
/// the last. With [`Options::stop_at_failure`], any failure cancels every other job
/// ([`crate::parallel::until_any`]) and is the verdict's one outcome.
fn in_order<T: Sync>(
    jobs: &[T],
    opts: &Options,
    done: &mut dyn FnMut(usize, usize),
    run: impl Fn(&T, &dyn Fn() -> bool) -> Option<Result<Outcome, String>> + Sync,
) -> Result<Vec<Outcome>, String> {
    let stops = |r: &Result<Outcome, String>| r.as_ref().map_or(true, |o| o.failure.is_some());
    let all = jobs.len();
    let results = if opts.stop_at_failure {
        crate::parallel::until_any(jobs, opts.threads, |_, job, c| run(job, c), stops)
    } else {
        crate::parallel::until_first(
            jobs,
            opts.threads,
            |_, job, cancelled| run(job, cancelled),
            stops,
            |k| {
                if k < all {
                    done(k, all)
                }
            },
        )
    };
    results.into_iter().collect()
}

/// A controller's scenarios at `dt`: the plant block's own, then perturbed θ and initial
/// states (drawn in order from the seed, so the same whatever runs them).
fn controller_scenarios(
    c: &Compiled,
    dt: f64,
    eps: Option<&[f64]>,
    opts: &Options,
) -> Result<Vec<(Setup, String)>, String> {
    let t_end = opts.t_end.unwrap_or(40.0);
    let base =
        Setup::of_plant(c, dt, t_end).ok_or("the spec has no `plant { … }` block to simulate")?;
    let plant = c.model.plant.as_ref().expect("a setup implies a plant");
    let mut rng = Rng::new(opts.seed);
    let mut out = Vec::new();
    for k in 0..opts.scenarios.max(1) {
        let (setup, init, label) = if k == 0 {
            (
                base.clone(),
                plant.init.clone(),
                "the plant block's own".to_string(),
            )
        } else {
            let f = rng.uniform(-2.0, 2.0);
            let theta: Vec<f64> = c
                .model
                .params
                .iter()
                .zip(&base.theta)
                .map(|(p, &t)| perturb(&p.range, t, &mut rng))
                .collect();
            let init: Vec<f64> = plant.init.iter().map(|x| x * f).collect();
            let label = format!("initial state ×{f:.2}, θ = {}", list(&theta));
            (
                Setup {
                    theta,
                    ..base.clone()
                },
                init,
                label,
            )
        };
        let setup = Setup {
            eps: eps.map(|e| e[0]),
            init: Some(init),
            substeps: opts.substeps,
            ..setup
        };
        out.push((setup, label));
    }
    Ok(out)
}

/// A manipulator's scenarios at `dt`: the spec's truth and trajectory from rest, then scaled
/// masses and friction, a displaced start and a scaled trajectory.
pub fn robot_scenarios(r: &CompiledRobot, dt: f64, opts: &Options) -> Vec<(ArmSetup, String)> {
    let t_end = opts.t_end.unwrap_or(10.0);
    let base = ArmSetup {
        substeps: opts.substeps,
        ..ArmSetup::of_spec(r, dt, t_end)
    };
    let mut rng = Rng::new(opts.seed);
    let mut out = Vec::new();
    for k in 0..opts.scenarios.max(1) {
        if k == 0 {
            out.push((
                base.clone(),
                "the spec's truth and trajectory, from rest".to_string(),
            ));
            continue;
        }
        let n_a = r.robot.n_a;
        let mass = rng.uniform(0.8, 1.25);
        let theta: Vec<f64> = base
            .theta
            .iter()
            .enumerate()
            .map(|(j, &t)| {
                if j < n_a {
                    t * mass
                } else {
                    t * rng.uniform(0.8, 1.25)
                }
            })
            .collect();
        // Within 0.2 rad of the trajectory's start, inside each joint's range.
        let q0: Vec<f64> = (0..r.robot.n)
            .map(|i| {
                let q = base.q0[i] + rng.uniform(-0.2, 0.2);
                match r.robot.ranges[i] {
                    Some((lo, hi)) => q.clamp(lo, hi),
                    None => q,
                }
            })
            .collect();
        let scale = rng.uniform(0.5, 1.5);
        let label = format!(
            "q(0) = {}, a ×{mass:.2}, friction ×0.8–1.25, trajectory ×{scale:.2}",
            list(&q0)
        );
        out.push((
            ArmSetup {
                theta,
                q0,
                desired_scale: scale,
                ..base.clone()
            },
            label,
        ));
    }
    out
}

/// θ_j moved by a factor in [0.5, 1.5] (a free parameter at 0 by ±0.5), kept inside Θ_j.
fn perturb(range: &lac_generator::model::range::Range, t: f64, rng: &mut Rng) -> f64 {
    let v = if t == 0.0 {
        rng.uniform(-0.5, 0.5)
    } else {
        t * rng.uniform(0.5, 1.5)
    };
    let (lo, hi) = range.inner();
    let inside = lac_runtime::project(v, lo, hi);
    if range.admits(inside) { inside } else { t }
}

fn list(v: &[f64]) -> String {
    let items: Vec<String> = v.iter().map(|x| format!("{x:.4}")).collect();
    format!("({})", items.join(", "))
}

/// The continuous robot law (smooth or layer) re-derived with ε per joint.
pub fn with_eps(r: &CompiledRobot, eps: &[f64]) -> Result<CompiledRobot, String> {
    if r.robot.law.eps().is_none() || eps.len() != r.robot.n {
        return Err("only the smooth and layer laws have an ε, one per joint".into());
    }
    if let Some(e) = eps.iter().find(|&&e| !(e > 0.0 && Arc::new(e).fits())) {
        let (lo, hi) = Arc::eps_range();
        return Err(format!(
            "ε = {e} is outside what the law's constants hold, [{lo:e}, {hi:e}]"
        ));
    }
    let mut robot = r.robot.clone();
    robot.law = robot.law.with_eps(eps);
    let law = lac_generator::robot::law::derive(&mut robot);
    Ok(CompiledRobot { robot, law })
}

/// The slope from the forward and backward differences `up` and `down` over `h`: the one of
/// smaller magnitude, so that a jump (sgn) or a kink (sat, min, max) just beside the point is
/// not taken for a gain — the smooth side's slope is what a sampled loop amplifies.
fn one_sided(up: f64, down: f64, h: f64) -> f64 {
    let s = if up.abs() <= down.abs() { up } else { down } / h;
    if s.is_finite() { s } else { 0.0 }
}

/// ė = −k·e + φ₀(x, e) + f(x, e, θ) + b(x)·u(x, e, θ̂) of a controller, by its parts.
struct ErrorRate<'g> {
    graph: &'g lac_generator::ir::Graph,
    /// k.
    rate: f64,
    /// φ₀, f, u and b (when the spec gives one).
    parts: Tape,
}

impl<'g> ErrorRate<'g> {
    fn new(c: &'g Compiled) -> ErrorRate<'g> {
        let (m, l) = (&c.model, &c.law);
        let mut roots = vec![l.known, l.model, l.control];
        roots.extend(m.input.map(|(b, _)| b));
        ErrorRate {
            graph: &m.graph,
            rate: m.rate,
            parts: Tape::new(&m.graph, &roots),
        }
    }

    /// ė at `env` with e replaced by `e`.
    fn at(&self, env: &Env, e: f64, scratch: &mut Vec<f64>) -> f64 {
        let v = self
            .parts
            .eval(self.graph, &Env { error: e, ..*env }, scratch);
        let b = v.get(3).copied().unwrap_or(1.0);
        -self.rate * e + v[0] + v[1] + b * v[2]
    }

    /// k_eff = −∂ė/∂e at a sample.
    fn k_eff(&self, env: &Env, scratch: &mut Vec<f64>) -> f64 {
        let (e, h) = (env.error, 1e-6 * (1.0 + env.error.abs()));
        let e0 = self.at(env, e, scratch);
        let (up, down) = (self.at(env, e + h, scratch), self.at(env, e - h, scratch));
        -one_sided(up - e0, e0 - down, h)
    }
}

/// A controller spec made ready for the campaign's threads: its loop and its error rate.
struct ControllerParts<'g> {
    closed: simulate::Loop<'g>,
    rate: ErrorRate<'g>,
}

fn controller_run(
    parts: &ControllerParts,
    setup: &Setup,
    label: String,
) -> Result<Outcome, String> {
    let rate = &parts.rate;
    let (mut k_eff, mut scratch) = (0.0f64, Vec::new());
    let stride = (setup.steps()? / POINTS).max(1);
    let (mut seen, mut points, mut fastest) = (0, Vec::new(), Fastest::default());
    let run = parts.closed.run(
        setup,
        |_| {},
        |env| {
            let k = rate.k_eff(env, &mut scratch);
            k_eff = k_eff.max(k);
            let point = || Point::Controller {
                s: env.states.to_vec(),
                t: env.time,
                est: env.estimates.to_vec(),
                theta: env.params.to_vec(),
                eps: env.eps,
            };
            if seen % stride == 0 {
                points.push(point());
            }
            fastest.offer(k, point);
            seen += 1;
        },
    )?;
    let points: Vec<Point> = fastest.into_points().chain(points).collect();
    let failure = if let Some(d) = &run.diverged {
        Some(left_the_reals(d))
    } else {
        let v0 = run.summary.v_first.unwrap_or(f64::NAN);
        let vmax = run.v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let rise = v_rise(v0, vmax);
        match (rise, run.eps) {
            (Some(why), _) => Some(why),
            (None, Some(eps)) => run.entered().is_none().then(|| {
                format!(
                    "e never entered its band |e| ≤ ε = {} (closest: {})",
                    simulate::number(eps),
                    simulate::number(run.e.iter().fold(f64::INFINITY, |m, e| m.min(e.abs())))
                )
            }),
            (None, None) => None,
        }
    };
    Ok(Outcome {
        label,
        failure,
        k_eff,
        points,
        mode: None,
    })
}

/// What a diverged run's failure says.
fn left_the_reals(d: &simulate::Divergence) -> String {
    format!("{} left the reals at t = {} s", d.what, simulate::time(d.t))
}

/// Why V's rise fails the check, if it does.
fn v_rise(v0: f64, vmax: f64) -> Option<String> {
    (vmax > v0 + V_RISE * v0.abs()).then(|| {
        format!(
            "V rose from {} to {} (more than {V_RISE} of V(0))",
            simulate::number(v0),
            simulate::number(vmax)
        )
    })
}

/// A manipulator spec made ready for the campaign's threads: its arm, Λ and ε per joint (none
/// for the laws without a layer).
/// What a manipulator's scenarios read: its arm, Λ and ε (empty for laws without one).
pub struct RobotParts {
    arm: arm::Arm,
    lambda: Vec<f64>,
    eps: Vec<f64>,
    /// K_D per joint, which [`Mode`] weighs against the rest of the damping.
    kd: Vec<f64>,
    /// [`Options::stop_at_failure`].
    stop_at_failure: bool,
}

impl RobotParts {
    /// The parts of a compiled robot.
    pub fn new(r: &CompiledRobot) -> RobotParts {
        RobotParts {
            arm: arm::Arm::new(r),
            lambda: r.robot.lambda.clone(),
            eps: r.robot.law.eps().map(<[f64]>::to_vec).unwrap_or_default(),
            kd: r.robot.kd.clone(),
            stop_at_failure: false,
        }
    }
}

/// One scenario of the check as [`check`] judges it, with its run: what `lipgen tune` scores a
/// design on, so that a design it accepts passes the check.
pub fn robot_scenario(
    parts: &RobotParts,
    setup: &ArmSetup,
    label: String,
) -> Result<(Outcome, crate::simulate::robot::Run), String> {
    robot_scenario_until(parts, setup, label, &|| false)
        .unwrap_or_else(|| Err("the scenario was cancelled".into()))
}

/// [`robot_scenario`], given up (`None`) at the first sample where `cancelled()` holds.
fn robot_scenario_until(
    parts: &RobotParts,
    setup: &ArmSetup,
    label: String,
    cancelled: &dyn Fn() -> bool,
) -> Option<Result<(Outcome, crate::simulate::robot::Run), String>> {
    scenario_run(parts, setup, label, cancelled).transpose()
}

/// The sample's state, reference and estimates as a point of the check's campaign.
fn robot_point(s: &crate::simulate::arm::ArmSample, n: usize, theta: &[f64]) -> Point {
    Point::Robot {
        x: s.inputs[..2 * n].to_vec(),
        desired: s.inputs[2 * n..].to_vec(),
        est: s.estimates.to_vec(),
        theta: theta.to_vec(),
    }
}

/// max_i |s_i|/ε_i at the inputs (q, q̇, q_d, q̇_d, …), s = q̃' + Λq̃: at most 1 inside the band.
fn band_ratio(parts: &RobotParts, x: &[f64]) -> f64 {
    let n = parts.arm.n;
    (0..n)
        .map(|i| {
            let si = x[n + i] - x[3 * n + i] + parts.lambda[i] * (x[i] - x[2 * n + i]);
            si.abs() / parts.eps[i]
        })
        .fold(0.0, f64::max)
}

/// Why a whole run fails the check, if it does: it left the reals, V rose beyond its
/// allowance, or (`band`: the closest it came) s never entered its band.
fn robot_failure(run: &crate::simulate::robot::Run, band: Option<f64>) -> Option<String> {
    if let Some(d) = &run.diverged {
        return Some(left_the_reals(d));
    }
    let v0 = run.v.first().copied().unwrap_or(f64::NAN);
    let top = run.v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if let Some(why) = v_rise(v0, top) {
        return Some(why);
    }
    band.map(|closest| {
        format!(
            "s never entered its band, every |s_i| ≤ ε_i at once (closest: max_i |s_i|/ε_i = {closest:.3})"
        )
    })
}

fn scenario_run(
    parts: &RobotParts,
    setup: &ArmSetup,
    label: String,
    cancelled: &dyn Fn() -> bool,
) -> Result<Option<(Outcome, crate::simulate::robot::Run)>, String> {
    let (mut k_eff, mut mode) = (0.0f64, None);
    let mut scratch = Vec::new();
    let theta = setup.theta.clone();
    let n = parts.arm.n;
    let eps = &parts.eps;
    let (mut entered, mut closest) = (None, f64::INFINITY);
    let stride = (crate::simulate::steps(setup.dt, setup.t_end, setup.substeps)? / POINTS).max(1);
    let (mut points, mut fastest) = (Vec::new(), Fastest::default());
    let (mut v0, mut rose) = (None, None);
    let run = parts.arm.run_while(setup, |a, s| {
        if cancelled() {
            return false;
        }
        let v0 = *v0.get_or_insert(s.v);
        if parts.stop_at_failure && v_rise(v0, s.v).is_some() {
            rose = v_rise(v0, s.v);
            return false;
        }
        if s.k % stride == 0 {
            points.push(robot_point(&s, n, &theta));
        }
        if s.k % 8 == 0 {
            let rate =
                fastest_mode::rate(a, s.inputs, s.estimates, &theta, one_sided, &mut scratch);
            let k = rate.k_eff;
            if k > k_eff {
                mode = Some(rate.mode(&parts.kd));
            }
            k_eff = k_eff.max(k);
            fastest.offer(k, || robot_point(&s, n, &theta));
        }
        if !eps.is_empty() && entered.is_none() {
            let worst = band_ratio(parts, s.inputs);
            closest = closest.min(worst);
            if worst <= 1.0 {
                entered = Some(s.k);
            }
        }
        true
    })?;
    let Some(run) = run else {
        let Some(why) = rose else {
            return Ok(None);
        };
        let failure = Some(format!("{why}, where the run was stopped"));
        let points = Vec::new();
        let outcome = Outcome {
            label,
            failure,
            k_eff,
            points,
            mode,
        };
        return Ok(Some((outcome, crate::simulate::robot::Run::default())));
    };
    let points: Vec<Point> = fastest.into_points().chain(points).collect();
    let band = (!eps.is_empty() && entered.is_none()).then_some(closest);
    let failure = robot_failure(&run, band);
    Ok(Some((
        Outcome {
            label,
            failure,
            k_eff,
            points,
            mode,
        },
        run,
    )))
}

/// The predicted largest period of the verdict's loop (module doc of
/// [`crate::simulate::linearised`]): the largest T at which the sampled map's Jacobian has no
/// eigenvalue in the left half-plane beyond 1 + [`linearised::MARGIN`] at up to [`POINTS`] states recorded
/// along the verdict's scenarios (spread over them; states that left the reals, and states
/// where the map has no derivative, are skipped),
/// found from the verdict's period by doubling or halving, then bisection to 3%. `None` when no
/// state was usable or even T / 2¹⁶ is unstable.
pub fn predict(spec: Spec, verdict: &Verdict, opts: &Options) -> Result<Option<f64>, String> {
    // Of each scenario, its fastest states and every fourth of the spread ones.
    let points: Vec<&Point> = verdict
        .outcomes
        .iter()
        .flat_map(|o| {
            let (fast, spread) = o.points.split_at((POINTS / 2).min(o.points.len()));
            fast.iter().chain(spread.iter().step_by(4))
        })
        .filter(|p| p.usable())
        .collect();
    if points.is_empty() {
        return Ok(None);
    }
    let substeps = opts.substeps;
    let radius = |rho: &(dyn Fn(&Point, f64, &mut Vec<f64>) -> f64 + Sync), t: f64| -> f64 {
        crate::parallel::map(&points, opts.threads, |_, p| rho(p, t, &mut Vec::new()))
            .into_iter()
            .fold(0.0, f64::max)
    };
    let stable = |rho: &(dyn Fn(&Point, f64, &mut Vec<f64>) -> f64 + Sync)| {
        linearised::largest_stable(verdict.dt, |t| radius(rho, t) <= 1.0 + linearised::MARGIN)
    };
    Ok(match spec {
        Spec::Controller(c) => {
            let closed = simulate::Loop::new(c)?;
            stable(&|p, t, scratch| match p {
                Point::Controller {
                    s,
                    t: at,
                    est,
                    theta,
                    eps,
                } => linearised::jacobian(
                    |x| closed.sampled_map(x, *at, est, theta, *eps, t, substeps, scratch),
                    s,
                )
                .map_or(0.0, |j| linearised::sampling_radius(&j)),
                Point::Robot { .. } => 0.0,
            })
        }
        Spec::Robot(r) => {
            let redesigned;
            let r = match &verdict.eps {
                Some(e) if Some(e) != spec.eps().as_ref() => {
                    redesigned = with_eps(r, e)?;
                    &redesigned
                }
                _ => r,
            };
            let arm = arm::Arm::new(r);
            stable(&|p, t, scratch| match p {
                Point::Robot {
                    x,
                    desired,
                    est,
                    theta,
                } => linearised::jacobian(
                    |x| arm.sampled_map(x, desired, est, theta, t, substeps, scratch),
                    x,
                )
                .map_or(0.0, |j| linearised::sampling_radius(&j)),
                Point::Controller { .. } => 0.0,
            })
        }
    })
}

/// The largest period that passes, bracketed: `(pass, fail)` with `fail / pass` ≤ 1.03, found
/// from `start` by doubling or halving, then geometric bisection. `pass` is `None` when even
/// `start / 2¹⁶` fails; `fail` is `None` when `start · 2¹⁰` still passes.
pub fn max_dt(
    spec: Spec,
    eps: Option<&[f64]>,
    start: f64,
    opts: &Options,
    progress: impl FnMut(&Verdict),
) -> Result<(Option<f64>, Option<f64>), String> {
    max_dt_from(spec, eps, start, 2.0, &[], opts, progress)
}

/// [`max_dt`] warm-started: from `start` (the prediction, say) by steps of the factor `step`
/// (> 1) up to the same reach (2¹⁰ up, 2⁻¹⁶ down), with the periods already checked in `known`
/// (period, passed) taken as they are and used to narrow the bracket.
pub fn max_dt_from(
    spec: Spec,
    eps: Option<&[f64]>,
    start: f64,
    step: f64,
    known: &[(f64, bool)],
    opts: &Options,
    mut progress: impl FnMut(&Verdict),
) -> Result<(Option<f64>, Option<f64>), String> {
    let opts = &searching(opts);
    let mut probe = |dt: f64| -> Result<bool, String> {
        if let Some(&(_, passed)) = known.iter().find(|(t, _)| *t == dt) {
            return Ok(passed);
        }
        let v = check(spec, dt, eps, opts)?;
        progress(&v);
        Ok(v.passed())
    };
    let (up, down) = (
        // Less a hair, so that a step of 2 takes exactly 10 and 16.
        (10.0 * 2f64.ln() / step.ln() - 1e-9).ceil() as usize,
        (16.0 * 2f64.ln() / step.ln() - 1e-9).ceil() as usize,
    );
    // A bracket: `lo` passes, `hi` fails.
    let (mut lo, mut hi) = if probe(start)? {
        let (mut lo, mut hi) = (start, None);
        for _ in 0..up {
            if probe(step * lo)? {
                lo *= step;
            } else {
                hi = Some(step * lo);
                break;
            }
        }
        match hi {
            Some(hi) => (lo, hi),
            None => return Ok((Some(lo), None)),
        }
    } else {
        let (mut lo, mut hi) = (None, start);
        for _ in 0..down {
            if probe(hi / step)? {
                lo = Some(hi / step);
                break;
            }
            hi /= step;
        }
        match lo {
            Some(lo) => (lo, hi),
            None => return Ok((None, Some(hi))),
        }
    };
    for &(t, passed) in known {
        if t > lo && t < hi {
            if passed {
                lo = t;
            } else {
                hi = t;
            }
        }
    }
    while hi / lo > 1.03 {
        let mid = (lo * hi).sqrt();
        if probe(mid)? {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok((Some(lo), Some(hi)))
}

/// The options of a search's probes: `opts` with [`Options::stop_at_failure`].
fn searching(opts: &Options) -> Options {
    Options {
        stop_at_failure: true,
        ..opts.clone()
    }
}

/// For a period at which the smooth law fails, the smallest common factor c ≥ 1 on every ε
/// (to within 3%, then rounded up to two significant digits per ε) with which the check
/// passes, re-checked as rounded; `None` when even 1000·ε fails or ε cannot grow that far.
pub fn suggest_eps(
    spec: Spec,
    dt: f64,
    opts: &Options,
    progress: impl FnMut(&Verdict),
) -> Result<Option<Vec<f64>>, String> {
    suggest_eps_from(spec, dt, 2.0, opts, progress)
}

/// [`suggest_eps`] with `first` (> 1) the first factor tried, then doubled while it fails: a
/// guess close above the answer saves the probes of a wide bracket (see
/// [`eps_factor_guess`]).
pub fn suggest_eps_from(
    spec: Spec,
    dt: f64,
    first: f64,
    opts: &Options,
    mut progress: impl FnMut(&Verdict),
) -> Result<Option<Vec<f64>>, String> {
    let Some(eps) = spec.eps() else {
        return Ok(None);
    };
    let scaled = |c: f64| -> Vec<f64> { eps.iter().map(|e| e * c).collect() };
    let opts = &searching(opts);
    let mut probe = |e: &[f64]| -> Result<bool, String> {
        let v = check(spec, dt, Some(e), opts)?;
        progress(&v);
        Ok(v.passed())
    };
    let (mut lo, mut hi) = (1.0, first.max(1.03));
    loop {
        if hi > 1000.0 || scaled(hi).iter().any(|e| !Arc::new(*e).fits()) {
            return Ok(None);
        }
        if probe(&scaled(hi))? {
            break;
        }
        lo = hi;
        hi *= 2.0;
    }
    while hi / lo > 1.03 {
        let mid = (lo * hi).sqrt();
        if probe(&scaled(mid))? {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    let mut out: Vec<f64> = scaled(hi).into_iter().map(round_up_2).collect();
    for _ in 0..8 {
        if probe(&out)? {
            return Ok(Some(out));
        }
        out = out.into_iter().map(|e| round_up_2(e * 1.05)).collect();
    }
    Ok(None)
}

/// The first factor on ε for [`suggest_eps_from`] at a period `dt` the law fails at, when
/// `passes` is the largest period found to pass with the spec's ε: widening ε slows the law's
/// fastest mode about in proportion, so the ratio `dt / passes` is about the factor needed,
/// and a little short of it (on `joint1_95` and `arm2_95` at 1 ms the factors needed were 1.22
/// and 1.6 times the ratio): the first try is the ratio and a quarter, at most 8; 2, as
/// [`suggest_eps`] starts, without a passing period.
pub fn eps_factor_guess(dt: f64, passes: Option<f64>) -> f64 {
    match passes {
        Some(p) if p > 0.0 && dt > p => (1.25 * dt / p).min(8.0),
        _ => 2.0,
    }
}

/// `x > 0` rounded up to two significant digits (0.0312 → 0.032).
fn round_up_2(x: f64) -> f64 {
    let p = 10f64.powi(x.log10().floor() as i32 - 1);
    let k = x / p;
    let r = if (k - k.round()).abs() < 1e-9 {
        k.round()
    } else {
        k.ceil()
    } * p;
    // Print-friendly: the decimal with two digits, parsed back.
    format!("{r:.12}")
        .parse::<f64>()
        .map_or(r, |v: f64| if v >= x { v } else { r })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_first_eps_factor_is_the_period_ratio_and_a_quarter() {
        assert_eq!(eps_factor_guess(1e-3, Some(0.5e-3)), 2.5);
        assert!((eps_factor_guess(1e-3, Some(0.8e-3)) - 1.5625).abs() < 1e-12);
        assert_eq!(eps_factor_guess(1e-3, Some(1e-5)), 8.0, "at most 8");
        assert_eq!(eps_factor_guess(1e-3, None), 2.0);
        assert_eq!(
            eps_factor_guess(1e-3, Some(2e-3)),
            2.0,
            "a period above dt says nothing"
        );
    }

    #[test]
    fn v_may_rise_by_the_allowance_and_no_more() {
        assert_eq!(v_rise(10.0, 10.0), None);
        assert_eq!(v_rise(10.0, 10.0 * (1.0 + 0.9 * V_RISE)), None);
        assert!(v_rise(10.0, 10.0 * (1.0 + 1.1 * V_RISE)).is_some());
        assert!(v_rise(10.0, f64::NAN).is_none() || v_rise(10.0, f64::INFINITY).is_some());
        assert!(v_rise(10.0, f64::INFINITY).is_some());
    }

    #[test]
    fn the_slope_beside_a_jump_is_the_smooth_sides() {
        // sgn(x) + 2x just right of 0: forward slope 2, backward (1 + 2h − (−1 + …))/h huge.
        let h = 1e-6;
        let f = |x: f64| lac_runtime::sgn(x) + 2.0 * x;
        let x = 0.3 * h;
        let s = one_sided(f(x + h) - f(x), f(x) - f(x - h), h);
        assert!((s - 2.0).abs() < 1e-6, "{s}");
    }

    #[test]
    fn rounding_up_keeps_two_digits_and_never_goes_below() {
        for (x, want) in [
            (0.0312, 0.032),
            (0.05, 0.05),
            (1.234, 1.3),
            (99.1, 100.0),
            (0.00071, 0.00071),
        ] {
            let r = round_up_2(x);
            assert!(r >= x, "{x} → {r}");
            assert!((r - want).abs() < 1e-12 * want, "{x} → {r}, want {want}");
        }
    }
}
