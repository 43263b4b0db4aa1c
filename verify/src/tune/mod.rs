//! `lipgen tune`: the design knobs of a manipulator spec chosen for the board's period T.
//!
//! The knobs are K_D and Λ per joint, one factor per adaptation-gain set (Γ_a, Γ_α, Γ_β), one
//! factor on every joint's ε (smooth and layer laws) and, when the spec has one, the start-up
//! blend's duration. Each design is run as the board runs it — the law sampled every T with
//! its torque held, the arm integrated between samples ([`crate::simulate::arm`]) — over the
//! sampled-data check's own scenarios and an offset start ([`scenarios`]); its cost is the
//! largest RMS tracking error of any joint over the second half of any scenario ([`Score`]). A
//! design is **admissible** when every scenario passes as `lipgen verify --dt` judges it (the
//! loop stays finite, V never rises above V(0) by more than the sampling allowance
//! [`crate::simulate::sampled::V_RISE`], a smooth law's s enters its band), no joint spends more
//! than [`SATURATED`] of the samples at its torque limit, and, when one is given, no torque
//! changes faster than the declared rate. A tuned design therefore passes the check at T.
//!
//! The search ([`search`]) is a coordinate search in log space from the spec's own design: each
//! knob is tried ×f and ÷f (the design-wide knobs first, [`visiting_order`]), and a trial that
//! beats the best design so far replaces it at once and is repeated in the same direction while
//! it keeps winning ([`descend`]); when a whole pass improves nothing f
//! shrinks (2 → √2 → …) until it is below 1.05 or the budget is spent. It is deterministic: the
//! same spec, period and budget give the same design, unless the budget (wall-clock) cuts it
//! short.
//!
//! Most trials of a coordinate search lose, and a loss shows before every scenario has run: once
//! the best design is admissible, a trial's scenarios run in rounds of the machine's cores, the
//! scenario that set the best design's error first, and the trial stops after the first round
//! with a fault or an RMS error at or above the best one ([`evaluate_against`]). The cost is a
//! maximum over the scenarios, so a stopped trial could not have won: the search takes the same
//! path as one that runs every scenario of every trial.
//!
//! Tuning is simulation, not proof: the tuned spec's bounds are proved as any spec's are, and
//! `lipgen verify --dt` checks it over its own campaign.

mod knobs;

use std::time::{Duration, Instant};

use lac_generator::robot::CompiledRobot;

pub use knobs::{Knobs, rewrite};

use crate::simulate::arm::ArmSetup;
use crate::simulate::robot::Run;
use crate::simulate::sampled;

/// The largest share of samples a joint may spend at its torque limit in an admissible run.
pub const SATURATED: f64 = 0.01;

/// What a tuning run is asked for.
#[derive(Clone, Debug)]
pub struct Request {
    /// The board's period T in seconds.
    pub dt: f64,
    /// The simulated time of each scenario in seconds.
    pub time: f64,
    /// Wall-clock budget for the search.
    pub budget: Duration,
    /// The largest |dτ_i/dt| allowed, N·m/s (`None`: not bounded).
    pub max_torque_rate: Option<f64>,
}

/// How one design did over the scenarios.
#[derive(Clone, Debug, PartialEq)]
pub struct Score {
    /// max over scenarios and joints of the RMS q̃_i over the second half (∞ when not finite).
    pub rms: f64,
    /// max |q̃_i| over the second half, any scenario, any joint.
    pub max_error: f64,
    /// max |τ_i| over every scenario.
    pub peak_torque: f64,
    /// max |τ_i(k+1) − τ_i(k)|/T over every scenario.
    pub peak_rate: f64,
    /// Simulated seconds lost to divergence, summed over the scenarios (0 when none diverged).
    pub lost: f64,
    /// How far a finite design is from admissible: the largest ratio of a measured constraint
    /// to its bound over the scenarios (a joint's share of samples at its torque limit to
    /// [`SATURATED`], a torque rate to `--max-torque-rate`), ∞ for a fault the check reports
    /// without a measure (V above its allowance, s never in its band); 0 when none is broken.
    pub excess: f64,
    /// Why the design is not admissible, if it is not: the first reason found.
    pub fault: Option<String>,
    /// The scenario (index in [`scenarios`]) whose RMS error is `rms`.
    pub worst: usize,
    /// Whether the evaluation stopped before every scenario ran, the design having lost
    /// ([`evaluate_against`]): then the numbers cover only the scenarios that ran.
    pub stopped: bool,
}

impl Score {
    /// Whether the design meets every constraint.
    pub fn admissible(&self) -> bool {
        self.fault.is_none()
    }

    /// Lower is better: admissible designs by their error; then finite ones that break a
    /// constraint, by how far they break it and then by their error; then diverging ones, by
    /// the time they lose — so a search from a design that diverges or saturates still moves
    /// towards one that does not.
    fn cost(&self) -> (u8, f64, f64) {
        match (&self.fault, self.lost > 0.0) {
            (None, _) => (0, self.rms, 0.0),
            (Some(_), false) => (1, self.excess, self.rms),
            (Some(_), true) => (2, self.lost, 0.0),
        }
    }

    /// Whether `self` is a better design than `other`.
    pub fn beats(&self, other: &Score) -> bool {
        let (a, b) = (self.cost(), other.cost());
        a.0 < b.0 || a.0 == b.0 && (a.1 < b.1 || a.1 == b.1 && a.2 < b.2)
    }
}

/// The order a pass of [`search`] tries the knobs in: the design-wide ones first (the
/// adaptation-gain factors, ε, the blend), then K_D and Λ per joint. One step of ε or of a gain
/// set moves every joint's fastest mode at once, which is what a design that saturates or
/// diverges at T needs first; a pass over a 7-joint arm's 14 per-joint knobs costs 28 designs
/// before ε would otherwise be tried.
fn visiting_order(k: &Knobs) -> Vec<usize> {
    let per_joint = 2 * k.kd.len();
    (per_joint..k.len()).chain(0..per_joint).collect()
}

/// The outcome of [`search`].
#[derive(Clone, Debug)]
pub struct Tuned {
    /// The spec's own design and how it did.
    pub before: (Knobs, Score),
    /// The best design found and how it did.
    pub after: (Knobs, Score),
    /// Designs evaluated.
    pub evaluations: usize,
    /// Of those, the ones stopped once they could not win ([`evaluate_against`]).
    pub stopped: usize,
    /// Whether the budget ran out before the search converged.
    pub cut_short: bool,
}

/// The scenarios every design runs, in order: (label, setup) — the sampled-data check's own
/// campaign at T over `req.time` ([`sampled::robot_scenarios`]: the spec's truth and trajectory
/// from rest, then perturbed masses, friction, starts and trajectories), then the lighter arm
/// from 0.1 rad off q_d(0) on every joint (inside its range), the start a blend is for.
pub fn scenarios(c: &CompiledRobot, req: &Request) -> Vec<(String, ArmSetup)> {
    let opts = sampled::Options {
        t_end: Some(req.time),
        ..sampled::Options::default()
    };
    let mut out: Vec<(String, ArmSetup)> = sampled::robot_scenarios(c, req.dt, &opts)
        .into_iter()
        .map(|(setup, label)| (label, setup))
        .collect();
    let base = ArmSetup {
        substeps: opts.substeps,
        ..ArmSetup::of_spec(c, req.dt, req.time)
    };
    let offset: Vec<f64> = base
        .q0
        .iter()
        .zip(&c.robot.ranges)
        .map(|(q, r)| match r {
            Some((lo, hi)) => (q + 0.1).clamp(*lo, *hi),
            None => q + 0.1,
        })
        .collect();
    out.push((
        "a and friction ×0.8, from 0.1 rad off q_d(0)".into(),
        ArmSetup {
            theta: base.theta.iter().map(|t| t * 0.8).collect(),
            q0: offset,
            ..base
        },
    ));
    out
}

/// Runs every scenario of the design `knobs` on the machine's cores and scores it, each judged
/// first as the sampled-data check judges it; `Err` when the design cannot be built.
pub fn evaluate(c: &CompiledRobot, knobs: &Knobs, req: &Request) -> Result<Score, String> {
    evaluate_against(c, knobs, req, None)
}

/// [`evaluate`], stopped as soon as the design is known to lose against `bar`, an admissible
/// score of the same scenarios: they run in rounds of the machine's cores, `bar.worst` first,
/// and the evaluation ends after a round that leaves a fault or an RMS error at or above
/// `bar.rms` (the score is then [`Score::stopped`] and does not beat `bar`). With `bar` `None`
/// or not admissible, every scenario runs.
pub fn evaluate_against(
    c: &CompiledRobot,
    knobs: &Knobs,
    req: &Request,
    bar: Option<&Score>,
) -> Result<Score, String> {
    let design = knobs.apply(c)?;
    let cases = scenarios(&design, req);
    let parts = sampled::RobotParts::new(&design);
    let bar = bar.filter(|b| b.admissible());
    let mut order: Vec<usize> = (0..cases.len()).collect();
    let round = match bar {
        Some(b) if b.worst < cases.len() => {
            order.retain(|&i| i != b.worst);
            order.insert(0, b.worst);
            crate::parallel::threads(0, cases.len())
        }
        _ => cases.len(),
    };
    let mut score = Score {
        rms: 0.0,
        max_error: 0.0,
        peak_torque: 0.0,
        peak_rate: 0.0,
        lost: 0.0,
        excess: 0.0,
        fault: None,
        worst: order.first().copied().unwrap_or(0),
        stopped: false,
    };
    let limits = design.robot.limits.as_deref();
    for (r, chunk) in order.chunks(round).enumerate() {
        let runs = crate::parallel::map(chunk, 0, |_, &i| {
            let (label, setup) = &cases[i];
            sampled::robot_scenario(&parts, setup, label.clone())
        });
        for (&i, run) in chunk.iter().zip(runs) {
            let (outcome, run) = run?;
            let label = &cases[i].0;
            let before = score.rms;
            judge(&run, label, limits, req, &mut score);
            if score.rms > before {
                score.worst = i;
            }
            if let Some(why) = outcome.failure {
                score.excess = f64::INFINITY;
                if score.fault.is_none() {
                    score.fault = Some(format!("{label}: {why}"));
                }
            }
        }
        let lost = bar.is_some_and(|b| score.fault.is_some() || score.rms >= b.rms);
        if lost && (r + 1) * round < order.len() {
            score.stopped = true;
            break;
        }
    }
    Ok(score)
}

/// Folds one scenario's run into `score`: its errors and torques, a divergence's lost time, and
/// the faults the check itself does not judge (the torque limits and rate).
fn judge(run: &Run, label: &str, limits: Option<&[(f64, f64)]>, req: &Request, score: &mut Score) {
    let fault = |score: &mut Score, why: String| {
        if score.fault.is_none() {
            score.fault = Some(format!("{label}: {why}"));
        }
    };
    if let Some(d) = &run.diverged {
        score.rms = f64::INFINITY;
        score.lost += (req.time - d.t).max(f64::MIN_POSITIVE);
        fault(score, format!("diverged at t = {:.3} s ({})", d.t, d.what));
        return;
    }
    let after = req.time / 2.0;
    let n = run.error.first().map_or(0, Vec::len);
    for i in 0..n {
        score.rms = score
            .rms
            .max(run.rms_error(i, after).unwrap_or(f64::INFINITY));
        score.max_error = score
            .max_error
            .max(run.max_error(i, after).unwrap_or(f64::INFINITY));
        let tau: Vec<f64> = run.torque.iter().map(|t| t[i]).collect();
        let peak = tau.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        score.peak_torque = score.peak_torque.max(peak);
        let rate = tau
            .windows(2)
            .fold(0.0f64, |m, w| m.max((w[1] - w[0]).abs() / req.dt));
        score.peak_rate = score.peak_rate.max(rate);
        if let Some(&(lo, hi)) = limits.and_then(|l| l.get(i)) {
            let at = tau
                .iter()
                .filter(|&&x| x <= lo * (1.0 - 1e-9) || x >= hi * (1.0 - 1e-9))
                .count();
            let share = at as f64 / tau.len().max(1) as f64;
            if share > SATURATED {
                score.excess = score.excess.max(share / SATURATED);
                fault(
                    score,
                    format!(
                        "τ{} at its limit in {:.1} % of the samples",
                        i + 1,
                        100.0 * share
                    ),
                );
            }
        }
        if let Some(max) = req.max_torque_rate
            && rate > max
        {
            score.excess = score.excess.max(rate / max);
            fault(
                score,
                format!("τ{} changes at {rate:.4e} N·m/s, above {max}", i + 1),
            );
        }
    }
}

/// The coordinate search from the spec's design, calling `progress(evaluations, best)` after
/// each evaluation.
pub fn search(
    c: &CompiledRobot,
    req: &Request,
    mut progress: impl FnMut(usize, &Score),
) -> Result<Tuned, String> {
    let clock = Instant::now();
    let origin = Knobs::of(c);
    let first = evaluate(c, &origin, req)?;
    progress(1, &first);
    let found = descend(
        Start {
            design: origin.clone(),
            score: first.clone(),
            clock,
            budget: req.budget,
        },
        visiting_order,
        |k, i, f| k.scaled(i, f),
        |trial, bar| evaluate_against(c, trial, req, Some(bar)).ok(),
        progress,
    );
    Ok(Tuned {
        before: (origin, first),
        after: (found.design, found.score),
        evaluations: found.evaluations,
        stopped: found.stopped,
        cut_short: found.cut_short,
    })
}

/// Where [`descend`] starts: a design, its score, and the wall-clock budget counted from
/// `clock` (the start of the search, the first design's evaluation included).
struct Start<K> {
    design: K,
    score: Score,
    clock: Instant,
    budget: Duration,
}

/// What [`descend`] found.
struct Found<K> {
    design: K,
    score: Score,
    evaluations: usize,
    stopped: usize,
    cut_short: bool,
}

/// The coordinate search itself, over any design `K`: per pass, each knob (in `order`) is moved
/// ×f and then ÷f (`scaled`); a move that beats the best design is kept and repeated in the
/// same direction while it keeps winning (so ε reaches 8× in three moves, not three passes),
/// and the other direction is then skipped (it would only go back). When a pass improves
/// nothing, f shrinks to √f, down to 1.05. `evaluate(trial, best)` scores a trial (`None`: it
/// could not be built); `progress(evaluations, best)` after each.
fn descend<K: Clone>(
    start: Start<K>,
    order: impl Fn(&K) -> Vec<usize>,
    scaled: impl Fn(&K, usize, f64) -> Option<K>,
    mut evaluate: impl FnMut(&K, &Score) -> Option<Score>,
    mut progress: impl FnMut(usize, &Score),
) -> Found<K> {
    let clock = start.clock;
    let mut found = Found {
        design: start.design,
        score: start.score,
        evaluations: 1,
        stopped: 0,
        cut_short: false,
    };
    let mut factor = 2.0f64;
    'search: while factor >= 1.05 {
        let mut improved = false;
        for k in order(&found.design) {
            for f in [factor, 1.0 / factor] {
                let mut moved = false;
                loop {
                    if clock.elapsed() >= start.budget {
                        found.cut_short = true;
                        break 'search;
                    }
                    let Some(trial) = scaled(&found.design, k, f) else {
                        break;
                    };
                    let Some(score) = evaluate(&trial, &found.score) else {
                        break;
                    };
                    found.evaluations += 1;
                    found.stopped += usize::from(score.stopped);
                    let wins = score.beats(&found.score);
                    if wins {
                        found.design = trial;
                        found.score = score;
                        moved = true;
                    }
                    progress(found.evaluations, &found.score);
                    if !wins {
                        break;
                    }
                }
                if moved {
                    improved = true;
                    break;
                }
            }
        }
        if !improved {
            factor = factor.sqrt();
        }
    }
    found
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A design scored by its squared distance in log space from (16, 0.25).
    fn distance(x: &[f64]) -> Score {
        let d = (x[0] / 16.0).ln().powi(2) + (x[1] / 0.25).ln().powi(2);
        Score {
            rms: d,
            max_error: d,
            peak_torque: 0.0,
            peak_rate: 0.0,
            lost: 0.0,
            excess: 0.0,
            fault: None,
            worst: 0,
            stopped: false,
        }
    }

    #[test]
    fn a_design_that_breaks_a_constraint_less_beats_one_with_a_smaller_error() {
        let faulty = |excess: f64, rms: f64| {
            Score {
                excess,
                fault: Some("τ1 at its limit".into()),
                ..distance(&[16.0, 0.25])
            }
            .with_rms(rms)
        };
        let (near, far) = (faulty(2.0, 0.3), faulty(16.5, 0.27));
        assert!(near.beats(&far) && !far.beats(&near));
        // At equal excess the error decides; an admissible design beats both.
        assert!(faulty(2.0, 0.1).beats(&near) && !near.beats(&faulty(2.0, 0.1)));
        let fine = distance(&[1.0, 1.0]);
        assert!(fine.admissible() && fine.beats(&near) && !near.beats(&fine));
    }

    impl Score {
        fn with_rms(mut self, rms: f64) -> Score {
            self.rms = rms;
            self
        }
    }

    #[test]
    fn the_descent_repeats_a_winning_move_and_skips_going_back() {
        let mut trials = Vec::new();
        let found = descend(
            Start {
                design: vec![1.0, 1.0],
                score: distance(&[1.0, 1.0]),
                clock: Instant::now(),
                budget: Duration::MAX,
            },
            |_| vec![0, 1],
            |x: &Vec<f64>, k, f| {
                let mut y = x.clone();
                y[k] *= f;
                Some(y)
            },
            |y, _| {
                trials.push(y.clone());
                Some(distance(y))
            },
            |_, _| {},
        );
        assert_eq!(found.design, [16.0, 0.25]);
        // Factor 2: knob 1 up four times and a fifth that loses, ÷2 skipped; knob 2 up (loses),
        // down twice and a third that loses; a second pass of 4 losing moves. Then √2, 2^¼ and
        // 2^⅛: 4 losing moves each, and 2^(1/16) < 1.05 ends it.
        assert_eq!(trials.len(), 5 + 4 + 4 + 3 * 4, "{trials:?}");
        assert_eq!(found.evaluations, 1 + trials.len());
        assert_eq!(
            trials[..5].iter().map(|t| t[0]).collect::<Vec<_>>(),
            [2.0, 4.0, 8.0, 16.0, 32.0]
        );
        assert_eq!(trials[5], [16.0, 2.0]);
        assert!(!found.cut_short);
    }

    #[test]
    fn a_pass_tries_the_design_wide_knobs_before_the_joints() {
        let k = Knobs {
            kd: vec![10.0, 20.0],
            lambda: vec![5.0, 5.0],
            gains: [Some(1.0), None, Some(1.0)],
            eps: Some(vec![0.05, 0.05]),
            startup: Some(0.5),
        };
        let order = visiting_order(&k);
        assert_eq!(order, [4, 5, 6, 7, 0, 1, 2, 3]);
        // Each index moves what its place says: ε at 6, K_D of joint 1 at 0.
        let eps = k.scaled(order[2], 2.0).unwrap();
        assert_eq!(eps.eps, Some(vec![0.1, 0.1]));
        assert_eq!(k.scaled(order[4], 2.0).unwrap().kd, [20.0, 20.0]);
    }
}
