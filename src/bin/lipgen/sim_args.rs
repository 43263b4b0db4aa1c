//! What both simulations — a controller's ([`crate::simulate`]) and a manipulator's
//! ([`crate::arm`]) — take from the command line: the options of `simulate` and `run`, the
//! true θ and the initial state with their overrides, and how a run's numbers are shown.

use std::path::PathBuf;

use crate::machine::Format;
use crate::{nonnegative, positive, progress};

#[derive(clap::Args)]
pub struct SimArgs {
    /// True parameters, overriding the plant's `theta` (e.g. `fc=0.5,w=30`).
    #[arg(long, value_delimiter = ',')]
    pub theta: Vec<String>,
    /// Initial state, overriding the plant's `states` values (e.g. `x=0.5,xd=0`); for a robot,
    /// `q1=0.5,dq1=0` (at rest on the trajectory's start q_d(0) by default).
    #[arg(long, value_delimiter = ',')]
    pub x0: Vec<String>,
    /// Simulated time in seconds (> 0).
    #[arg(long, default_value_t = 20.0, value_parser = positive)]
    pub time: f64,
    /// Controller sample time in seconds, > 0 (the plant takes 4 RK4 steps per sample).
    #[arg(long, default_value_t = 1e-3, value_parser = positive)]
    pub dt: f64,
    /// Sensor noise: the controller sees each signal and e with uniform noise of this
    /// amplitude (≥ 0; the plant and the reported e are the true ones).
    #[arg(long, default_value_t = 0.0, value_parser = nonnegative)]
    pub noise: f64,
    /// Sensor quantisation: signals and e rounded to multiples of this step (≥ 0; 0: none).
    #[arg(long, default_value_t = 0.0, value_parser = nonnegative)]
    pub quantize: f64,
    /// Sensor lag, a time constant in seconds (≥ 0; 0: none): for a controller, each signal and e
    /// reach it through a first-order low-pass, as a velocity from a filtered difference lags;
    /// for a robot, q̇ is the filtered difference of the measured q.
    #[arg(long, default_value_t = 0.0, value_parser = nonnegative)]
    pub velocity_filter: f64,
    /// Write e, u and the estimates as an SVG figure.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Write the stored trajectory as CSV: t, e, u, V and the estimates (for a robot: t, q̃_i,
    /// τ_i, V and the estimates), one row per stored sample.
    #[arg(long)]
    pub csv: Option<PathBuf>,
    /// Progress on standard error: `auto` on a terminal for runs longer than a second,
    /// `always` also into a pipe or a log (a line per tenth of the samples), or `never`.
    #[arg(long, value_enum, default_value_t = progress::When::Auto)]
    pub progress: progress::When,
}

/// `, sensor noise ±σ, quantised to q` when the run has sensor realism.
pub fn sensor_text(s: &lac_verify::simulate::Sensor) -> String {
    let mut out = String::new();
    if s.noise > 0.0 {
        out.push_str(&format!(", sensor noise ±{}", s.noise));
    }
    if s.quantum > 0.0 {
        out.push_str(&format!(", quantised to {}", s.quantum));
    }
    if s.filter > 0.0 {
        out.push_str(&format!(", low-pass τ = {} s", s.filter));
    }
    out
}

/// A line for a person: on standard output in the human format, else on standard error (the
/// machine formats keep standard output to their document).
pub fn say(format: Format, text: String) {
    if format == Format::Human {
        println!("{text}");
    } else {
        eprintln!("{text}");
    }
}

/// `name = value, …` of the true parameters, for a run's header.
pub fn shown(params: &[lac_generator::model::Param], theta: &[f64]) -> String {
    let items: Vec<String> = params
        .iter()
        .zip(theta)
        .map(|(p, v)| format!("{} = {}", p.name, fixed(*v)))
        .collect();
    items.join(", ")
}

/// `name=value` items of the command-line `flag`: each name one of `names` (else
/// `unknown(name)`), given once, its value a finite number; (index, value) pairs in order.
fn assignments(
    flag: &str,
    names: &[String],
    items: &[String],
    unknown: impl Fn(&str) -> String,
) -> Result<Vec<(usize, f64)>, String> {
    let mut out: Vec<(usize, f64)> = Vec::new();
    for item in items {
        let (name, value) = item
            .split_once('=')
            .ok_or_else(|| format!("{flag} {item}: expected name=value"))?;
        let name = name.trim();
        let k = names
            .iter()
            .position(|n| n == name)
            .ok_or_else(|| format!("{flag}: {}", unknown(name)))?;
        if out.iter().any(|&(j, _)| j == k) {
            return Err(format!("{flag}: `{name}` is given twice"));
        }
        let v: f64 = value
            .trim()
            .parse()
            .map_err(|e| format!("{flag} {item}: {e}"))?;
        if !v.is_finite() {
            return Err(format!("{flag} {item}: the value must be a finite number"));
        }
        out.push((k, v));
    }
    Ok(out)
}

/// The true parameters: `theta` with the `--theta name=value` overrides, each in its range.
pub fn true_theta(
    params: &[lac_generator::model::Param],
    mut theta: Vec<f64>,
    overrides: &[String],
) -> Result<Vec<f64>, String> {
    let names: Vec<String> = params.iter().map(|p| p.name.to_string()).collect();
    let given = assignments("--theta", &names, overrides, |name| {
        format!("`{name}` is not a parameter of the spec")
    })?;
    for (j, v) in given {
        let range = &params[j].range;
        if !range.admits(v) {
            return Err(format!(
                "--theta {}={v}: the spec declares {}; give a value in that range",
                names[j],
                range.describe(&names[j])
            ));
        }
        theta[j] = v;
    }
    Ok(theta)
}

/// The initial state: `state` per name of `names`, with the `--x0 name=value` overrides.
pub fn initial_state(
    names: &[String],
    mut state: Vec<f64>,
    overrides: &[String],
) -> Result<Vec<f64>, String> {
    let given = assignments("--x0", names, overrides, |name| {
        format!(
            "`{name}` is not a state; the states are {}",
            names.join(", ")
        )
    })?;
    for (k, v) in given {
        state[k] = v;
    }
    Ok(state)
}

/// A value with 4 decimals, or 4 significant digits and an exponent when very large or small.
pub fn fixed(v: f64) -> String {
    if v == 0.0 || (1e-4..1e6).contains(&v.abs()) {
        format!("{v:.4}")
    } else {
        format!("{v:.4e}")
    }
}
