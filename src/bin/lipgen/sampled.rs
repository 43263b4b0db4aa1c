//! `lipgen verify SPEC --dt T [--max-dt]`: the sampled-data check at the deployment period
//! (`lac_verify::simulate::sampled`) after the proofs — the verdict at T, the largest period that passes
//! beside the predicted one, and for a failing smooth law the ε that passes, as the spec line
//! to change.

use lac_verify::simulate::fastest_mode::Mode;
use lac_verify::simulate::sampled::{self, Options, Spec, Verdict};

use crate::period::period;
use crate::progress::Ticker;

/// What the check found at the period T: the verdict, and where asked (`--max-dt`) or when T
/// fails, the period the sampled map's linearisation predicts, the bracket of the largest
/// passing period, and for a failing loop the ε that passes (`Some(None)`: none does). With
/// `--no-search` only the verdict.
pub struct Assessment {
    /// The verdict at T.
    pub at: Verdict,
    /// The predicted largest period (`sampled::predict`), when searched.
    pub predicted: Option<f64>,
    /// (largest passing, smallest failing) period, when searched.
    pub bracket: Option<Bracket>,
    /// The ε that passes at T, when T fails.
    pub suggestion: Option<Option<Vec<f64>>>,
    /// A manipulator's fastest mode, when T fails: that of the largest passing period's runs
    /// where one was found (a failing period's late states are the damage it did), else T's.
    pub mode: Option<Mode>,
}

/// Runs the check on a compiled spec at `dt` (progress on standard error as `--progress`
/// says): the verdict at `dt`; then, with `--max-dt` or when `dt` fails, and unless
/// `--no-search`, the predicted period, the largest period that passes warm-started from it,
/// and the ε that passes at a failing `dt`.
pub fn assess(
    spec: Spec,
    dt: f64,
    deploy: &crate::verify::DeployArgs,
) -> Result<Assessment, String> {
    let opts = Options::default();
    let ticker = std::cell::RefCell::new(Ticker::new(deploy.progress));
    let probe = |what: &str, v: &Verdict| {
        let eps = v
            .eps
            .as_ref()
            .map(|e| format!(", {}", spec.law_line(e)))
            .unwrap_or_default();
        ticker.borrow_mut().show(&format!(
            "{what} {}{eps}: {}",
            period(v.dt),
            if v.passed() { "passes" } else { "fails" }
        ));
    };
    let mut scenarios = |done: usize, all: usize| {
        ticker.borrow_mut().show(&format!(
            "checking {}: {done} of {all} scenarios pass",
            period(dt)
        ));
    };
    let at = sampled::check_with(spec, dt, None, &opts, &mut scenarios)?;
    probe("checked", &at);
    let passed = at.passed();
    if deploy.no_search || (passed && !deploy.max_dt) {
        ticker.borrow_mut().finish();
        let mode = (!passed).then(|| at.fastest_mode().cloned()).flatten();
        return Ok(Assessment {
            at,
            predicted: None,
            bracket: None,
            suggestion: None,
            mode,
        });
    }
    // A passing T: the prediction from its runs, and the search from it by steps of √2.
    // A failing T: its late states measure the damage the period did (a ringing loop pumps up
    // β̂), so the search goes from T by 2, and the prediction is made from the runs of the
    // largest period found to pass.
    let (predicted, bracket, mode) = if passed {
        let (predicted, bracket) = search_from_passing(spec, dt, &at, &opts, &ticker, &probe)?;
        (predicted, bracket, None)
    } else {
        search_from_failing(spec, dt, &at, &opts, &ticker, &probe)?
    };
    let bracket = Some(bracket);
    let suggestion = if passed {
        None
    } else {
        let first = sampled::eps_factor_guess(dt, bracket.and_then(|(pass, _)| pass));
        Some(sampled::suggest_eps_from(spec, dt, first, &opts, |v| {
            probe("trying", v)
        })?)
    };
    ticker.borrow_mut().finish();
    Ok(Assessment {
        at,
        predicted,
        bracket,
        suggestion,
        mode,
    })
}

/// The largest passing and the smallest failing period a search found.
pub type Bracket = (Option<f64>, Option<f64>);

/// What the searches say while they run.
const LINEARISING: &str = "linearising the sampled map along the runs";

/// From a passing T: the prediction from its runs, and the largest passing period searched from
/// it by steps of √2 (by 2 when there is no prediction).
fn search_from_passing(
    spec: Spec,
    dt: f64,
    at: &Verdict,
    opts: &Options,
    ticker: &std::cell::RefCell<Ticker>,
    probe: &dyn Fn(&str, &Verdict),
) -> Result<(Option<f64>, Bracket), String> {
    ticker.borrow_mut().show(LINEARISING);
    let predicted = sampled::predict(spec, at, opts)?;
    let start = predicted.map_or(dt, |p| p.max(dt / 8.0));
    let step = if predicted.is_some() {
        std::f64::consts::SQRT_2
    } else {
        2.0
    };
    let known = [(dt, true)];
    let bracket = sampled::max_dt_from(spec, None, start, step, &known, opts, |v| {
        probe("trying", v)
    })?;
    Ok((predicted, bracket))
}

/// From a failing T, whose late states measure the damage the period did (a ringing loop pumps
/// up β̂): the search from T by 2, then the prediction and the fastest mode from the runs of the
/// largest period found to pass (T's own mode when none does).
fn search_from_failing(
    spec: Spec,
    dt: f64,
    at: &Verdict,
    opts: &Options,
    ticker: &std::cell::RefCell<Ticker>,
    probe: &dyn Fn(&str, &Verdict),
) -> Result<(Option<f64>, Bracket, Option<Mode>), String> {
    let mut healthy: Option<Verdict> = None;
    let bracket = sampled::max_dt_from(spec, None, dt, 2.0, &[(dt, false)], opts, |v| {
        probe("trying", v);
        if v.passed() && healthy.as_ref().is_none_or(|h| h.dt < v.dt) {
            healthy = Some(v.clone());
        }
    })?;
    ticker.borrow_mut().show(LINEARISING);
    let predicted = match &healthy {
        Some(h) => sampled::predict(spec, h, opts)?,
        None => None,
    };
    let mode = healthy
        .as_ref()
        .and_then(Verdict::fastest_mode)
        .or(at.fastest_mode())
        .cloned();
    Ok((predicted, bracket, mode))
}

/// Runs the check on a compiled spec and prints the report; `Ok(true)` when the loop passes at
/// `dt`.
pub fn report(
    file: &str,
    source: &str,
    spec: Spec,
    dt: f64,
    deploy: &crate::verify::DeployArgs,
) -> Result<bool, String> {
    println!(
        "sampled-data check at T = {} ({} scenarios, zero-order hold, the plant by RK4 in 4 sub-steps):",
        period(dt),
        Options::default().scenarios
    );
    let a = assess(spec, dt, deploy)?;
    for o in &a.at.outcomes {
        match &o.failure {
            None => println!("    passes: {}", o.label),
            Some(why) => println!("    FAILS:  {}: {why}", o.label),
        }
    }
    let passed = a.at.passed();
    println!(
        "    {}",
        if passed {
            format!(
                "the loop passes at {}: V never rose beyond the sampling's allowance and the tracking variable reached its band",
                period(dt)
            )
        } else {
            format!("the loop fails at {}", period(dt))
        }
    );
    if let Some(m) = &a.mode {
        println!("    fastest mode: {}", m.sentence());
    }
    if let Some((lo, hi)) = a.bracket {
        let k = match a.predicted {
            Some(p) => format!(
                "predicted {} (the largest T at which the ZOH-sampled loop's linearisation along the runs keeps its left-half-plane eigenvalues in the unit circle)",
                period(p)
            ),
            None => "no prediction: the linearisation is unstable at every period tried".into(),
        };
        match (lo, hi) {
            (Some(lo), Some(hi)) => println!(
                "    largest period that passes: {} (simulated, between {} and {}); {k}",
                period(lo),
                period(lo),
                period(hi)
            ),
            (Some(lo), None) => {
                println!("    the loop passes up to {} and beyond; {k}", period(lo))
            }
            (None, hi) => println!(
                "    the loop fails even at {}; {k}",
                period(hi.unwrap_or(dt))
            ),
        }
    }
    match &a.suggestion {
        None => {}
        Some(Some(eps)) => {
            let (line, text) = law_line(source);
            println!(
                "    suggestion: a wider boundary layer passes at {}; change {file}:{line}\n        {text}\n      to\n        {}",
                period(dt),
                spec.law_line(eps)
            );
        }
        Some(None) if spec.eps().is_some() => println!(
            "    no ε up to 1000 times the spec's passes at {}; lower the gains or the period",
            period(dt)
        ),
        Some(None) => println!(
            "    this law has no ε to widen; use a shorter period, lower gains, or `law smooth(eps = …)`"
        ),
    }
    Ok(passed)
}

/// The assessment as the `sampled` member of `lipgen verify --format json` (docs/guide.md,
/// "Running it on a board"): periods in seconds, a bound that was not found as null.
pub fn json(source: &str, spec: Spec, dt: f64, a: &Assessment) -> serde_json::Value {
    use serde_json::json;
    let num = |v: f64| crate::json::number(v);
    let scenarios: Vec<serde_json::Value> =
        a.at.outcomes
            .iter()
            .map(|o| {
                json!({
                    "scenario": o.label,
                    "passed": o.failure.is_none(),
                    "failure": o.failure,
                    "k_eff": num(o.k_eff),
                })
            })
            .collect();
    let (largest, failing) = a.bracket.unwrap_or((None, None));
    let suggestion = match &a.suggestion {
        Some(Some(eps)) => {
            let (line, text) = law_line(source);
            json!({
                "eps": eps.iter().map(|&e| num(e)).collect::<Vec<_>>(),
                "line": line,
                "replace": text,
                "with": spec.law_line(eps),
            })
        }
        _ => serde_json::Value::Null,
    };
    json!({
        "dt": num(dt),
        "passed": a.at.passed(),
        "scenarios": scenarios,
        "searched": a.bracket.is_some(),
        "largest_passing_dt": largest.map(num),
        "smallest_failing_dt": failing.map(num),
        "predicted_dt": a.predicted.map(num),
        "suggestion": suggestion,
        "fastest_mode": a.mode.as_ref().map(|m| json!({
            "joint": m.joint + 1,
            "knob": match m.knob() {
                lac_verify::simulate::fastest_mode::Knob::Kd => "kd",
                lac_verify::simulate::fastest_mode::Knob::Eps => "eps",
            },
            "k_eff": num(m.k_eff),
            "gain": num(m.gain),
            "kd": num(m.kd),
            "lambda_min_h": num(m.lambda_min_h),
            "sentence": m.sentence(),
        })),
    })
}

/// The line number and text of the spec's `law` item (0 and an empty text if none is found).
fn law_line(source: &str) -> (usize, String) {
    source
        .lines()
        .enumerate()
        .find(|(_, l)| l.trim_start().starts_with("law "))
        .map_or((0, String::new()), |(i, l)| (i + 1, l.trim().to_string()))
}
