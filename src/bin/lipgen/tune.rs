//! `lipgen tune SPEC --dt T`: a manipulator spec's design knobs searched for the board's
//! period ([`lac_verify::tune`]), a table before and after, the spec lines to change, and with
//! `-o` the tuned spec written out.

use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use lac_generator::robot::CompiledRobot;
use lac_verify::simulate::number;
use lac_verify::tune::{self, Request, Score, Tuned};

use crate::{Failure, positive, progress, read_source};

/// The options of `tune`.
#[derive(clap::Args)]
pub struct TuneArgs {
    /// The board's controller period in seconds.
    #[arg(long, value_parser = positive)]
    pub dt: f64,
    /// Simulated seconds of each scenario (the error is measured over the second half); the
    /// sampled-data check of `verify --dt` runs 10 s.
    #[arg(long, default_value_t = 10.0, value_parser = positive)]
    pub time: f64,
    /// Wall-clock budget of the search, in seconds (`60` or `60s`).
    #[arg(long, default_value = "60", value_parser = seconds)]
    pub budget: Duration,
    /// The largest torque rate |dτ_i/dt| a design may ask for, in N·m/s (not bounded when absent).
    #[arg(long, value_parser = positive)]
    pub max_torque_rate: Option<f64>,
    /// Write the tuned spec here (the spec with the changed lines replaced).
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// A line per design evaluated, on standard error: `auto` on a terminal, `always`, `never`.
    #[arg(long, value_enum, default_value_t = progress::When::Auto)]
    pub progress: progress::When,
}

/// A duration in seconds, with an optional `s`.
fn seconds(text: &str) -> Result<Duration, String> {
    let v = positive(text.strip_suffix('s').unwrap_or(text))?;
    Ok(Duration::from_secs_f64(v))
}

/// `lipgen tune`: `Ok(true)` when an admissible design was found.
pub fn run(spec: &Path, args: &TuneArgs) -> Result<bool, Failure> {
    let source = read_source(spec)?;
    let file = spec.display().to_string();
    if !lac_generator::robot::is_robot(&source) {
        return Err(Failure::Usage(format!(
            "{file}: `lipgen tune` designs manipulator specs (`robot … {{ }}`); for a controller spec, \
             `lipgen verify {file} --dt {}` finds the period and the ε that pass",
            number(args.dt)
        )));
    }
    let c = lac_generator::robot::compile_str(&file, &source).map_err(|d| d.to_string())?;
    let req = Request {
        dt: args.dt,
        time: args.time,
        budget: args.budget,
        max_torque_rate: args.max_torque_rate,
    };
    print_plan(&c, &req);
    let tuned = search(&c, &req, args.progress).map_err(|e| format!("{file}: {e}"))?;
    let changed = print_result(&c, &tuned);
    if let Some(path) = &args.output {
        let mut text = tune::rewrite(&source, &changed);
        if let Some(urdf) = &c.robot.urdf {
            text = moved_urdf(&text, urdf, spec, path)?;
        }
        std::fs::write(path, text).map_err(|e| format!("{}: {e}", path.display()))?;
        println!("    wrote {}", path.display());
    }
    Ok(tuned.after.1.admissible())
}

/// The search's first lines: the knobs, the scenarios, the budget.
fn print_plan(c: &CompiledRobot, req: &Request) {
    let knobs = tune::Knobs::of(c);
    let some = |on: bool, what: &'static str| if on { what } else { "" };
    println!(
        "tuning `{}` for T = {} s: {} knobs (K_D and Λ per joint{}{}{}), {} scenarios of {} s, budget {} s",
        c.robot.name,
        number(req.dt),
        knobs.len(),
        some(
            knobs.gains.iter().any(Option::is_some),
            ", a factor per gain set"
        ),
        some(knobs.eps.is_some(), ", ε"),
        some(knobs.startup.is_some(), ", the start-up blend"),
        tune::scenarios(c, req).len(),
        number(req.time),
        number(req.budget.as_secs_f64())
    );
    for (label, _) in tune::scenarios(c, req) {
        println!("    scenario: {label}");
    }
}

/// [`tune::search`] with a progress line per design on standard error when `when` says so,
/// and the count of designs after it.
fn search(c: &CompiledRobot, req: &Request, when: progress::When) -> Result<Tuned, String> {
    let show = match when {
        progress::When::Always => true,
        progress::When::Never => false,
        progress::When::Auto => std::io::stderr().is_terminal(),
    };
    let redraw = std::io::stderr().is_terminal();
    let start = Instant::now();
    let tuned = tune::search(c, req, |k, best| {
        if show {
            let line = format!(
                "  {k} designs in {:.0} s, best RMS q̃ = {}",
                start.elapsed().as_secs_f64(),
                mrad(best.rms)
            );
            let mut err = std::io::stderr();
            let _ = if redraw {
                write!(err, "\r{line}\x1b[K")
            } else {
                writeln!(err, "{line}")
            };
        }
    })?;
    if show && redraw {
        eprint!("\r\x1b[K");
    }
    println!(
        "    {} designs ({} stopped once they could not win) in {:.1} s{}",
        tuned.evaluations,
        tuned.stopped,
        start.elapsed().as_secs_f64(),
        if tuned.cut_short {
            " (the budget ran out before the search converged: --budget gives it more)"
        } else {
            ", converged"
        }
    );
    Ok(tuned)
}

/// The table before and after and the spec lines to change, which it returns.
fn print_result(c: &CompiledRobot, tuned: &Tuned) -> Vec<(&'static str, String)> {
    println!();
    println!(
        "    {:<8} {:>14} {:>16} {:>14} {:>20}  admissible",
        "", "RMS q̃ (mrad)", "max |q̃| (mrad)", "peak τ (N·m)", "peak dτ/dt (N·m/s)"
    );
    for (name, (_, score)) in [("before", &tuned.before), ("after", &tuned.after)] {
        println!("    {}", row(name, score));
    }
    println!();
    let (before, after) = (tuned.before.0.lines(c), tuned.after.0.lines(c));
    let changed: Vec<(&str, String)> = after
        .iter()
        .filter(|l| !before.contains(l))
        .cloned()
        .collect();
    if changed.is_empty() {
        println!("    the spec's design is the best found: nothing to change");
    } else {
        println!("    spec lines to change:");
        for (_, line) in &changed {
            println!("        {line}");
        }
    }
    if !tuned.after.1.admissible() {
        println!(
            "    no admissible design was found: {}",
            tuned.after.1.fault.as_deref().unwrap_or("")
        );
    }
    changed
}

/// A value in milliradians, 3 significant digits (∞ for a design that diverged).
fn mrad(x: f64) -> String {
    if x.is_finite() {
        format!("{:.3}", 1e3 * x)
    } else {
        "∞".into()
    }
}

/// One row of the before/after table.
fn row(name: &str, s: &Score) -> String {
    format!(
        "{name:<8} {:>14} {:>16} {:>14.2} {:>20.4e}  {}",
        mrad(s.rms),
        mrad(s.max_error),
        s.peak_torque,
        s.peak_rate,
        match &s.fault {
            None => "yes".to_string(),
            Some(why) => format!("no — {why}"),
        }
    )
}

/// The spec's text with its `urdf "…"` path made relative to the folder of `out` instead of the
/// spec's own, so that the tuned spec finds the same URDF wherever it is written.
fn moved_urdf(text: &str, urdf: &str, spec: &Path, out: &Path) -> Result<String, String> {
    let folder = |p: &Path| -> Result<PathBuf, String> {
        let dir = p
            .parent()
            .filter(|d| !d.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        std::fs::canonicalize(dir).map_err(|e| format!("{}: {e}", dir.display()))
    };
    let (from, to) = (folder(spec)?, folder(out)?);
    if from == to {
        return Ok(text.to_string());
    }
    let target = std::fs::canonicalize(from.join(urdf))
        .map_err(|e| format!("{}: {e}", from.join(urdf).display()))?;
    let common = target
        .components()
        .zip(to.components())
        .take_while(|(a, b)| a == b)
        .count();
    let mut rel = PathBuf::new();
    for _ in to.components().skip(common) {
        rel.push("..");
    }
    for part in target.components().skip(common) {
        rel.push(part);
    }
    let rel = rel.to_string_lossy().replace('\\', "/");
    Ok(text.replacen(&format!("\"{urdf}\""), &format!("\"{rel}\""), 1))
}
