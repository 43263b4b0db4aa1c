//! `lipgen`: the command line of lipschitz-ac.
//!
//! - `lipgen generate SPEC [-o FILE]` derives the controller of a spec, prints its law in
//!   readable math and writes the Rust code (to FILE, or to standard output). A spec with
//!   mistakes exits with status 1, every mistake reported as `file:line:col`, and writes nothing.
//! - `lipgen verify SPEC` proves or refutes every bound, a table row each; exit 1 on a refutation.
//! - `lipgen simulate SPEC [--theta a=1,b=2] [--plot out.svg]` runs the closed loop with the
//!   spec's plant and reports how e, V and the estimates went.
//! - `lipgen run SPEC -o FILE --plot out.svg`: all three, the main job.

mod plot;

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use lac_generator::Options;
use lac_generator::model::Real;

#[derive(Parser)]
#[command(
    name = "lipgen",
    version,
    about = "Generate verified adaptive controllers from model specs"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Derive a spec's controller: print the law, write the Rust code.
    Generate {
        /// The spec file (`.lac`).
        spec: PathBuf,
        /// Where to write the code; standard output when absent.
        #[arg(short, long)]
        output: Option<PathBuf>,
        /// Emit this float type instead of the spec's (`f64` unless it says `real f32;`).
        #[arg(long, value_parser = ["f32", "f64"])]
        real: Option<String>,
    },
    /// Check a spec and print its law, writing nothing.
    Check {
        /// The spec file (`.lac`).
        spec: PathBuf,
    },
    /// Prove or refute every bound of a spec (z3, then intervals); exit 1 on any refutation.
    Verify {
        /// The spec file (`.lac`).
        spec: PathBuf,
        /// z3's timeout per bound, in milliseconds.
        #[arg(long, default_value_t = 10_000)]
        timeout_ms: u32,
    },
    /// Simulate the closed loop with the spec's plant block.
    Simulate {
        /// The spec file (`.lac`).
        spec: PathBuf,
        #[command(flatten)]
        sim: SimArgs,
    },
    /// Generate, verify and simulate: the whole job on one spec, with a report.
    Run {
        /// The spec file (`.lac`).
        spec: PathBuf,
        /// Where to write the code.
        #[arg(short, long)]
        output: PathBuf,
        #[command(flatten)]
        sim: SimArgs,
    },
}

#[derive(clap::Args)]
struct SimArgs {
    /// True parameters, overriding the plant's `theta` (e.g. `fc=0.5,w=30`).
    #[arg(long, value_delimiter = ',')]
    theta: Vec<String>,
    /// Simulated time in seconds.
    #[arg(long, default_value_t = 20.0)]
    time: f64,
    /// Controller sample time in seconds (the plant takes 4 RK4 steps per sample).
    #[arg(long, default_value_t = 1e-3)]
    dt: f64,
    /// Write e, u and the estimates as an SVG figure.
    #[arg(long)]
    plot: Option<PathBuf>,
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(cli.command) {
        Ok(()) => ExitCode::SUCCESS,
        Err(msg) => {
            eprintln!("{msg}");
            ExitCode::FAILURE
        }
    }
}

fn run(command: Command) -> Result<(), String> {
    let (spec, output, write, real) = match command {
        Command::Generate { spec, output, real } => (spec, output, true, real),
        Command::Check { spec } => (spec, None, false, None),
        Command::Verify { spec, timeout_ms } => return verify(&spec, timeout_ms),
        Command::Simulate { spec, sim } => return simulate(&spec, &sim),
        Command::Run { spec, output, sim } => {
            run(Command::Generate {
                spec: spec.clone(),
                output: Some(output),
                real: None,
            })?;
            println!();
            let verified = verify(&spec, 10_000);
            println!();
            simulate(&spec, &sim)?;
            return verified;
        }
    };
    let real = real.map(|r| if r == "f32" { Real::F32 } else { Real::F64 });
    let source = std::fs::read_to_string(&spec).map_err(|e| format!("{}: {e}", spec.display()))?;
    let generated =
        lac_generator::generate_with(&spec.display().to_string(), &source, Options { real })
            .map_err(|d| d.to_string())?;
    // The law goes to standard error only when the code goes to standard output.
    let say = |text: String| {
        if write && output.is_none() {
            eprintln!("{text}")
        } else {
            println!("{text}")
        }
    };
    say(format!("{}: `{}`", spec.display(), generated.name));
    for line in generated.law.lines() {
        say(format!("    {line}"));
    }
    if !write {
        return Ok(());
    }
    match output {
        None => print!("{}", generated.code),
        Some(path) => {
            // Write next to the target, then rename, so a failed run never leaves half a file.
            let tmp = path.with_extension("rs.tmp");
            std::fs::write(&tmp, &generated.code).map_err(|e| format!("{}: {e}", tmp.display()))?;
            std::fs::rename(&tmp, &path).map_err(|e| format!("{}: {e}", path.display()))?;
            println!("wrote {}", path.display());
        }
    }
    Ok(())
}

/// `lipgen verify`: one table row per claim as soon as it is decided.
fn verify(spec: &Path, timeout_ms: u32) -> Result<(), String> {
    use lac_verify::prove::{Budget, HEADER, Outcome, check};
    let source = std::fs::read_to_string(spec).map_err(|e| format!("{}: {e}", spec.display()))?;
    let file = spec.display().to_string();
    let (name, problem) = if lac_generator::robot::is_robot(&source) {
        let robot = lac_generator::robot::compile_str(&file, &source).map_err(|d| d.to_string())?;
        (
            robot.robot.name.to_string(),
            lac_verify::claim::robot_claims(&robot),
        )
    } else {
        let compiled = lac_generator::compile_str(&file, &source).map_err(|d| d.to_string())?;
        (
            compiled.model.name.to_string(),
            lac_verify::claim::claims(&compiled),
        )
    };
    println!("{file}: {} claims of `{name}`", problem.claims.len());
    println!("{HEADER}");
    let budget = Budget {
        z3_timeout_ms: timeout_ms,
        ..Budget::default()
    };
    let (mut proved, mut refuted, mut unknown) = (0, 0, 0);
    for claim in &problem.claims {
        let v = check(&problem, claim, budget);
        match v.outcome {
            Outcome::Proved { .. } => proved += 1,
            Outcome::Refuted(_) => refuted += 1,
            Outcome::Unknown { .. } => unknown += 1,
        }
        println!("{v}");
    }
    println!("{proved} proved, {refuted} refuted, {unknown} unknown");
    if refuted > 0 {
        return Err(format!(
            "{file}: {refuted} bound(s) refuted: the controller's stability guarantee does not hold"
        ));
    }
    Ok(())
}

/// `lipgen simulate`: the closed loop through the law's IR, with a summary and a figure.
fn simulate(spec: &Path, args: &SimArgs) -> Result<(), String> {
    use lac_verify::simulate::{Setup, simulate};
    let source = std::fs::read_to_string(spec).map_err(|e| format!("{}: {e}", spec.display()))?;
    let file = spec.display().to_string();
    if lac_generator::robot::is_robot(&source) {
        return Err(format!(
            "{file}: a robot spec; simulate it with `cargo run --release --example robot_2dof` or lac_verify::robot::simulate"
        ));
    }
    let compiled = lac_generator::compile_str(&file, &source).map_err(|d| d.to_string())?;
    let model = &compiled.model;
    let plant = model
        .plant
        .as_ref()
        .ok_or_else(|| format!("{file}: no `plant {{ … }}` block to simulate"))?;
    let mut theta = plant.theta.clone();
    for item in &args.theta {
        let (name, value) = item
            .split_once('=')
            .ok_or_else(|| format!("--theta {item}: expected name=value"))?;
        let j = model
            .params
            .iter()
            .position(|p| p.name == name.trim())
            .ok_or_else(|| format!("--theta: `{name}` is not a parameter of the spec"))?;
        theta[j] = value
            .trim()
            .parse()
            .map_err(|e| format!("--theta {item}: {e}"))?;
    }
    let shown: Vec<String> = model
        .params
        .iter()
        .zip(&theta)
        .map(|(p, v)| format!("{} = {v:.4}", p.name))
        .collect();
    println!(
        "simulating `{}`: θ = ({}), dt = {} s, {} s",
        model.name,
        shown.join(", "),
        args.dt,
        args.time
    );
    let setup = Setup {
        theta,
        dt: args.dt,
        t_end: args.time,
        substeps: 4,
    };
    let start = std::time::Instant::now();
    let result = simulate(&compiled, &setup)?;
    let n = result.e.len();
    println!(
        "    {} samples in {:.2} s",
        n,
        start.elapsed().as_secs_f64()
    );
    println!(
        "    e(0) = {:.4}, max |e| over the last quarter = {:.4e}",
        result.e[0],
        result.tail_error()
    );
    match (result.eps, result.entered()) {
        (Some(eps), Some(t)) => println!("    e entered |e| ≤ ε = {eps} at t = {t:.3} s"),
        (Some(eps), None) => println!("    e did not enter |e| ≤ ε = {eps}"),
        (None, _) => {}
    }
    println!(
        "    V: {:.4e} → {:.4e}, largest rise between samples {:.2e}",
        result.v[0],
        result.v[n - 1],
        result.max_rise()
    );
    let ends: Vec<String> = result
        .names
        .iter()
        .zip(&result.estimates)
        .map(|(name, tr)| format!("{name} = {:.4}", tr[n - 1]))
        .collect();
    println!("    estimates at the end: {}", ends.join(", "));
    if let Some(path) = &args.plot {
        plot::run(
            &result,
            &format!("{} — closed loop, {file}", model.name),
            path,
        )?;
        println!("    wrote {}", path.display());
    }
    Ok(())
}
