//! `lipgen`: the command line of lipschitz-ac.
//!
//! - `lipgen generate SPEC [-o FILE]` derives the controller of a spec, prints its law in
//!   readable math and writes the Rust code (to FILE, or to standard output). A spec with
//!   mistakes exits with status 1, every mistake reported as `file:line:col`, and writes nothing.
//! - `lipgen verify SPEC` proves or refutes every bound, a table row each; exit 0 only when
//!   every bound is proved, 1 on a refutation, 2 on an unknown bound (0 with `--allow-unknown`).
//! - `lipgen simulate SPEC [--theta a=1,b=2] [--plot out.svg]` runs the closed loop with the
//!   spec's plant and reports how e, V and the estimates went (progress on standard error for
//!   runs longer than a second on a terminal; `--progress always|never`).
//! - `lipgen run SPEC -o FILE --plot out.svg`: all three, the main job, with `verify`'s exit
//!   status.
//! - `lipgen init NAME [--path CHECKOUT]` writes a crate of the user's own into `./NAME`: a spec
//!   with its plant, a verifying `build.rs`, the closed loop and tests; exit 2 when `./NAME`
//!   exists and is not empty, 64 when NAME is not a crate name.
//!
//! `check`, `verify` and `simulate` take `--format human|json|junit` ([`machine`]): one JSON
//! document or one JUnit report on standard output, the same exit status.
//!
//! Any other failure (a spec that does not compile, a file that cannot be read) exits 1; a
//! mistake on the command line exits 64, so that 2 always means "unknown".

mod arm;
mod bounds;
mod cases;
mod csv;
mod guarantee;
mod init;
mod json;
mod junit;
mod machine;
mod plot;
mod progress;
mod sampled;
mod xml;

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use lac_generator::Options;
use lac_generator::model::Real;
use machine::Format;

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
    /// Derive a spec's controller: print the law, write the Rust (or C99) code.
    Generate {
        /// The spec file (`.lac`).
        spec: PathBuf,
        /// Where to write the code — a file for Rust; for C a directory (`NAME.h` and `NAME.c`
        /// in it, NAME the spec file's stem) or a `.c` or `.h` path (the pair beside it, NAME
        /// its stem); standard output when absent.
        #[arg(short, long)]
        output: Option<PathBuf>,
        /// Emit this float type instead of the spec's (`f64` unless it says `real f32;`).
        #[arg(long, value_parser = ["f32", "f64"])]
        real: Option<String>,
        /// The language: `rust`, or `c` for a C99 header and source.
        #[arg(long, value_parser = ["rust", "c"], default_value = "rust")]
        lang: String,
        /// With `--lang c`: one header, NAME.h, that defines every function `static inline`
        /// (no NAME.c), so that a control loop in any file can have `step` inlined.
        #[arg(long)]
        header_only: bool,
        /// Controller specs: the spec's gains, ε and limit as constants (Rust) or macros (C),
        /// not fields, so the compiler folds them into `step`; no retuning at run time.
        #[arg(long)]
        fixed_tuning: bool,
        /// The path of the runtime in the crate that includes the Rust code:
        /// `::lipschitz_ac::runtime` for a crate that depends on the `lipschitz-ac` façade.
        #[arg(long, default_value = lac_generator::runtime_path::DEFAULT, value_parser = runtime_path)]
        runtime: String,
    },
    /// Check a spec and print its law, writing nothing.
    Check {
        /// The spec file (`.lac`).
        spec: PathBuf,
        /// `human`: the law; `json`: one document; `junit`: one test case, `compiles`.
        #[arg(long, value_enum, default_value_t = Format::Human)]
        format: Format,
    },
    /// Prove or refute every bound of a spec (z3, then intervals); exit 0 only if all are proved.
    #[command(after_help = EXIT_STATUS)]
    Verify {
        /// The spec file (`.lac`).
        spec: PathBuf,
        #[command(flatten)]
        proof: ProofArgs,
        /// `human`: the table as claims are decided; `json`: one document on standard output
        /// when all are (its schema: README, "Machine-readable output"); `junit`: a JUnit
        /// report, a test case per claim (unknown ones as errors, never passes).
        #[arg(long, value_enum, default_value_t = Format::Human)]
        format: Format,
        #[command(flatten)]
        deploy: DeployArgs,
    },
    /// Show every bound of a controller spec, derived or declared: ∂f/∂θ, L, its verdict and
    /// how tight it is.
    #[command(after_help = EXIT_STATUS)]
    Bounds {
        /// The spec file (`.lac`).
        spec: PathBuf,
        #[command(flatten)]
        proof: ProofArgs,
    },
    /// Simulate the closed loop with the spec's plant block.
    Simulate {
        /// The spec file (`.lac`).
        spec: PathBuf,
        #[command(flatten)]
        sim: SimArgs,
        /// `human`: the summary; `json`: one document; `junit`: the loop's outcomes as test
        /// cases (the exit status of a run that completes stays 0).
        #[arg(long, value_enum, default_value_t = Format::Human)]
        format: Format,
    },
    /// Generate, verify and simulate: the whole job on one spec, with a report.
    #[command(after_help = EXIT_STATUS)]
    Run {
        /// The spec file (`.lac`).
        spec: PathBuf,
        /// Where to write the code.
        #[arg(short, long)]
        output: PathBuf,
        #[command(flatten)]
        proof: ProofArgs,
        #[command(flatten)]
        sim: SimArgs,
    },
    /// Create a crate of your own in ./NAME: a spec with its plant block, a build.rs that
    /// proves the bounds and generates the controller, the closed loop, and tests.
    Init {
        /// The crate's name, and its directory (which must not exist, or be empty).
        name: String,
        /// The lipschitz-ac checkout the crate depends on by path (default: the one this
        /// lipgen was built from).
        #[arg(long, visible_alias = "lac-path")]
        path: Option<PathBuf>,
    },
}

/// The exit statuses of `verify` and `run`, for their `--help`.
const EXIT_STATUS: &str = "Exit status: 0 when every bound is proved; 1 when any bound is refuted \
(or the spec does not compile); 2 when any bound is unknown, neither proved nor refuted (0 with \
--allow-unknown, the unknown bounds listed as warnings); 64 for a mistake on the command line.";

/// The exit status of a command-line mistake (sysexits' EX_USAGE), distinct from 2 = unknown.
const USAGE: u8 = 64;

#[derive(clap::Args)]
struct ProofArgs {
    /// z3's timeout per bound, in milliseconds (at least 1).
    #[arg(long, default_value_t = 10_000, value_parser = clap::value_parser!(u32).range(1..))]
    timeout_ms: u32,
    /// Exit 0 even when some bounds are unknown (neither proved nor refuted); each is listed
    /// as a warning. Refuted bounds still exit 1.
    #[arg(long)]
    allow_unknown: bool,
}

#[derive(clap::Args)]
struct DeployArgs {
    /// Also run the sampled-data check at this controller period in seconds (the board's):
    /// the closed loop with a zero-order hold over a campaign of scenarios; exit 1 when it
    /// fails, with the largest period that passes and, for the smooth law, the ε that would.
    #[arg(long, value_parser = positive)]
    dt: Option<f64>,
    /// With --dt: also search the largest period that passes when the loop passes at --dt.
    #[arg(long, requires = "dt")]
    max_dt: bool,
    /// Each probe of the period and ε searches on standard error: `auto` on a terminal,
    /// `always`, or `never`.
    #[arg(long, value_enum, default_value_t = progress::When::Auto)]
    progress: progress::When,
}

#[derive(clap::Args)]
struct SimArgs {
    /// True parameters, overriding the plant's `theta` (e.g. `fc=0.5,w=30`).
    #[arg(long, value_delimiter = ',')]
    theta: Vec<String>,
    /// Initial state, overriding the plant's `states` values (e.g. `x=0.5,xd=0`); for a robot,
    /// `q1=0.5,dq1=0` (zeros by default).
    #[arg(long, value_delimiter = ',')]
    x0: Vec<String>,
    /// Simulated time in seconds (> 0).
    #[arg(long, default_value_t = 20.0, value_parser = positive)]
    time: f64,
    /// Controller sample time in seconds, > 0 (the plant takes 4 RK4 steps per sample).
    #[arg(long, default_value_t = 1e-3, value_parser = positive)]
    dt: f64,
    /// Sensor noise: the controller sees each signal and e with uniform noise of this
    /// amplitude (≥ 0; the plant and the reported e are the true ones).
    #[arg(long, default_value_t = 0.0, value_parser = nonnegative)]
    noise: f64,
    /// Sensor quantisation: signals and e rounded to multiples of this step (≥ 0; 0: none).
    #[arg(long, default_value_t = 0.0, value_parser = nonnegative)]
    quantize: f64,
    /// Sensor lag, a time constant in seconds (≥ 0; 0: none): for a controller, each signal and e
    /// reach it through a first-order low-pass, as a velocity from a filtered difference lags;
    /// for a robot, q̇ is the filtered difference of the measured q.
    #[arg(long, default_value_t = 0.0, value_parser = nonnegative)]
    velocity_filter: f64,
    /// Write e, u and the estimates as an SVG figure.
    #[arg(long)]
    plot: Option<PathBuf>,
    /// Write the stored trajectory as CSV: t, e, u, V and the estimates (for a robot: t, q̃_i,
    /// τ_i, V and the estimates), one row per stored sample.
    #[arg(long)]
    csv: Option<PathBuf>,
    /// Progress on standard error: `auto` on a terminal for runs longer than a second,
    /// `always` also into a pipe or a log (a line per tenth of the samples), or `never`.
    #[arg(long, value_enum, default_value_t = progress::When::Auto)]
    progress: progress::When,
}

/// `, sensor noise ±σ, quantised to q` when the run has sensor realism.
fn sensor_text(s: &lac_verify::simulate::Sensor) -> String {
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

/// A Rust path, for `--runtime`.
fn runtime_path(text: &str) -> Result<String, String> {
    lac_generator::runtime_path::parse(text).map(|_| text.to_string())
}

/// A finite number ≥ 0, for sensor noise and quantisation.
fn nonnegative(text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(v) if v.is_finite() && v >= 0.0 => Ok(v),
        Ok(v) => Err(format!("must be a finite number ≥ 0, found {v}")),
        Err(e) => Err(e.to_string()),
    }
}

/// A finite number > 0, for durations.
fn positive(text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
        Ok(v) => Err(format!("must be a finite number > 0, found {v}")),
        Err(e) => Err(e.to_string()),
    }
}

/// How a command came out: its exit status (verification's, for `verify` and `run`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Status {
    /// Done; for verification, every bound proved (or the rest allowed unknown).
    Success = 0,
    /// Some bound refuted.
    Refuted = 1,
    /// Some bound unknown, not allowed.
    Unknown = 2,
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) if e.use_stderr() => {
            let _ = e.print();
            return ExitCode::from(USAGE);
        }
        Err(e) => e.exit(), // --help and --version
    };
    match run(cli.command) {
        Ok(status) => ExitCode::from(status as u8),
        Err(Failure::Usage(msg)) => {
            eprintln!("{msg}");
            ExitCode::from(USAGE)
        }
        Err(Failure::Other(msg)) => {
            eprintln!("{msg}");
            ExitCode::FAILURE
        }
        Err(Failure::Taken(msg)) => {
            eprintln!("{msg}");
            ExitCode::from(2)
        }
    }
}

/// Why a command failed: a mistake on the command line (exit 64) or anything else (exit 1).
enum Failure {
    /// An option's value that cannot work, found after parsing (a `--theta`, `--time`/`--dt`).
    Usage(String),
    /// A spec that does not compile, a file that cannot be read or written, …
    Other(String),
    /// `lipgen init` into a directory that exists and is not empty (exit 2).
    Taken(String),
}

impl From<String> for Failure {
    fn from(msg: String) -> Self {
        Failure::Other(msg)
    }
}

/// A spec file's text; not UTF-8 is an error at the `file:line:col` of the first bad byte.
fn read_source(spec: &Path) -> Result<String, String> {
    let bytes = std::fs::read(spec).map_err(|e| format!("{}: {e}", spec.display()))?;
    lac_generator::diag::decode(&spec.display().to_string(), bytes).map_err(|d| d.to_string())
}

fn run(command: Command) -> Result<Status, Failure> {
    match command {
        Command::Generate {
            spec,
            output,
            real,
            lang,
            header_only,
            fixed_tuning,
            ..
        } if lang == "c" => Ok(generate_c(&spec, output, real, header_only, fixed_tuning)?),
        Command::Generate {
            header_only: true, ..
        } => Err(Failure::Usage(
            "lipgen generate: --header-only is for C: add --lang c".into(),
        )),
        Command::Generate {
            spec,
            output,
            real,
            runtime,
            fixed_tuning,
            ..
        } => {
            // One path for the one run of the process.
            let runtime: &'static str = Box::leak(runtime.into_boxed_str());
            let options = Options {
                real: real.map(|r| if r == "f32" { Real::F32 } else { Real::F64 }),
                runtime: Some(runtime),
                c_header_only: false,
                fixed_tuning,
            };
            Ok(generate(&spec, output, true, options)?)
        }
        Command::Check {
            spec,
            format: Format::Human,
        } => Ok(generate(&spec, None, false, Options::default())?),
        Command::Check { spec, format } => Ok(machine::check_spec(&spec, format)?),
        Command::Verify {
            spec,
            proof,
            format,
            deploy,
        } if format != Format::Human => Ok(machine::verify(&spec, &proof, &deploy, format)?),
        Command::Verify {
            spec,
            proof,
            deploy,
            ..
        } => {
            let status = verify(&spec, &proof)?;
            let Some(dt) = deploy.dt else {
                return Ok(status);
            };
            println!();
            let passed = deploy_check(&spec, dt, deploy.max_dt, deploy.progress)?;
            Ok(if passed { status } else { Status::Refuted })
        }
        Command::Bounds { spec, proof } => {
            let (refuted, unknown) = bounds::run(&spec, proof.timeout_ms)?;
            Ok(match (refuted, unknown) {
                (0, 0) => Status::Success,
                (0, _) if proof.allow_unknown => Status::Success,
                (0, _) => Status::Unknown,
                _ => Status::Refuted,
            })
        }
        Command::Simulate { spec, sim, format } => {
            simulate(&spec, &sim, format).map(|()| Status::Success)
        }
        Command::Run {
            spec,
            output,
            proof,
            sim,
        } => {
            generate(&spec, Some(output), true, Options::default())?;
            println!();
            let verified = verify(&spec, &proof);
            println!();
            simulate(&spec, &sim, Format::Human)?;
            Ok(verified?)
        }
        Command::Init { name, path } => match init::run(&name, path.as_deref()) {
            Ok(()) => Ok(Status::Success),
            Err(init::Refusal::Name(msg)) => Err(Failure::Usage(format!("lipgen init: {msg}"))),
            Err(init::Refusal::Exists(msg)) => Err(Failure::Taken(format!("lipgen init: {msg}"))),
            Err(init::Refusal::Other(msg)) => Err(Failure::Other(format!("lipgen init: {msg}"))),
        },
    }
}

/// `lipgen generate` (`write`) and `lipgen check`: the law, and the code unless checking.
fn generate(
    spec: &Path,
    output: Option<PathBuf>,
    write: bool,
    options: Options,
) -> Result<Status, String> {
    let source = read_source(spec)?;
    let generated = lac_generator::generate_with(&spec.display().to_string(), &source, options)
        .map_err(|d| d.to_string())?;
    // The law goes to standard error only when the code goes to standard output.
    let say = |text: String| {
        if write && output.is_none() {
            eprintln!("{text}")
        } else {
            println!("{text}")
        }
    };
    for w in lac_generator::warnings_str(&spec.display().to_string(), &source) {
        eprintln!("{w}");
    }
    say(format!("{}: `{}`", spec.display(), generated.name));
    for line in generated.law.lines() {
        say(format!("    {line}"));
    }
    if let Ok(c) = lac_generator::compile_str(&spec.display().to_string(), &source) {
        let derived = lac_generator::model::auto::listing(&c.model);
        if !derived.is_empty() {
            say(
                "    derived bounds (`lipgen bounds` proves them and measures their tightness):"
                    .into(),
            );
        }
        for (name, l) in derived {
            say(format!("      {name}: L = {l}"));
        }
        let refs: Vec<String> = lac_generator::model::reference_listing(&c.model)
            .into_iter()
            .map(|(name, v)| format!("{name}₀ = {v}"))
            .collect();
        if !refs.is_empty() {
            say(format!(
                "    reference point (the law compares f(x, θ) with f(x, θ₀), the estimates track θ − θ₀): {}",
                refs.join(", ")
            ));
        }
    }
    if !write {
        return Ok(Status::Success);
    }
    match output {
        None => print!("{}", generated.code),
        Some(path) => {
            write_output(&path, &path.with_extension("rs.tmp"), &generated.code)?;
            println!("wrote {}", path.display());
        }
    }
    Ok(Status::Success)
}

/// Writes `text` to `path`. A regular file (or a path where nothing is yet) is written as `tmp`
/// next to it and renamed over it, so a failed run never leaves half a file; anything else —
/// `/dev/null`, a pipe, a terminal, a symbolic link — is written in place, since a rename would
/// replace the device, the pipe or the link itself with a regular file.
fn write_output(path: &Path, tmp: &Path, text: &str) -> Result<(), String> {
    let replaceable = match std::fs::symlink_metadata(path) {
        Ok(m) => m.file_type().is_file(),
        Err(_) => true,
    };
    if replaceable {
        std::fs::write(tmp, text).map_err(|e| format!("{}: {e}", tmp.display()))?;
        std::fs::rename(tmp, path).map_err(|e| format!("{}: {e}", path.display()))
    } else {
        std::fs::write(path, text).map_err(|e| format!("{}: {e}", path.display()))
    }
}

/// `lipgen generate --lang c`: the header and source (the header alone, `header_only`) into
/// directory `output` (each written next to its target, then renamed), or to standard output.
fn generate_c(
    spec: &Path,
    output: Option<PathBuf>,
    real: Option<String>,
    header_only: bool,
    fixed_tuning: bool,
) -> Result<Status, String> {
    let real = real.map(|r| if r == "f32" { Real::F32 } else { Real::F64 });
    let source = read_source(spec)?;
    let file = spec.display().to_string();
    // `-o firmware/ctrl.c` (or `.h`) names the pair: ctrl.h and ctrl.c in firmware/.
    let (output, named) = match output {
        Some(path) if path.extension().is_some_and(|e| e == "c" || e == "h") => {
            let stem = path.file_stem().map(|s| s.to_string_lossy().into_owned());
            let dir = path
                .parent()
                .filter(|d| !d.as_os_str().is_empty())
                .map_or_else(|| PathBuf::from("."), Path::to_path_buf);
            (Some(dir), stem)
        }
        other => (other, None),
    };
    let c = lac_generator::generate_c(
        &file,
        &source,
        Options {
            real,
            c_header_only: header_only,
            fixed_tuning,
            ..Options::default()
        },
        named.as_deref().unwrap_or(""),
    )
    .map_err(|d| d.to_string())?;
    let base = named.unwrap_or_else(|| {
        spec.file_stem()
            .map_or_else(|| "controller".into(), |s| s.to_string_lossy().into_owned())
    });
    match output {
        None => {
            let files: Vec<String> = c
                .files()
                .iter()
                .map(|(ext, text)| format!("/* ---- {base}.{ext} ---- */\n{text}"))
                .collect();
            print!("{}", files.join("\n"));
        }
        Some(dir) => {
            std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
            for (ext, text) in c.files() {
                let path = dir.join(format!("{base}.{ext}"));
                write_output(&path, &dir.join(format!("{base}.{ext}.tmp")), text)?;
                println!("wrote {}", path.display());
            }
        }
    }
    Ok(Status::Success)
}

/// `lipgen verify`: one table row per claim as soon as it is decided, then every bound that
/// is not proved as a rustc-style error at its bound (or a warning for unknown ones when
/// allowed).
fn verify(spec: &Path, args: &ProofArgs) -> Result<Status, String> {
    use lac_verify::prove::{Budget, HEADER, Outcome, check, problem};
    let source = read_source(spec)?;
    let file = spec.display().to_string();
    let (name, problem) = problem(&file, &source).map_err(|d| d.to_string())?;
    println!("{file}: {} claims of `{name}`", problem.claims.len());
    println!("{HEADER}");
    let budget = Budget {
        z3_timeout_ms: args.timeout_ms,
        ..Budget::default()
    };
    let (mut proved, mut refuted, mut unknown) = (Vec::new(), Vec::new(), Vec::new());
    for claim in &problem.claims {
        let v = check(&problem, claim, budget);
        println!("{v}");
        match &v.outcome {
            Outcome::Proved { .. } => proved.push(claim.name.clone()),
            Outcome::Refuted(_) => refuted.push(v),
            Outcome::Unknown { .. } => unknown.push(v),
        }
    }
    println!(
        "{} proved, {} refuted, {} unknown",
        proved.len(),
        refuted.len(),
        unknown.len()
    );
    Ok(conclude(
        &file,
        &source,
        &proved,
        &refuted,
        &unknown,
        args.allow_unknown,
    ))
}

/// `lipgen verify --dt`: the sampled-data check of a controller or manipulator spec.
fn deploy_check(spec: &Path, dt: f64, max_dt: bool, when: progress::When) -> Result<bool, String> {
    with_sampled_spec(spec, |file, source, s| {
        sampled::report(file, source, s, dt, max_dt, when)
    })
}

/// `f(file, source, spec)` on the spec compiled for the sampled-data check, a controller or a
/// manipulator; its errors prefixed with the file.
fn with_sampled_spec<R>(
    spec: &Path,
    f: impl FnOnce(&str, &str, lac_verify::simulate::sampled::Spec) -> Result<R, String>,
) -> Result<R, String> {
    use lac_verify::simulate::sampled::Spec;
    let source = read_source(spec)?;
    let file = spec.display().to_string();
    if lac_generator::robot::is_robot(&source) {
        let c = lac_generator::robot::compile_str(&file, &source).map_err(|d| d.to_string())?;
        f(&file, &source, Spec::Robot(&c))
    } else {
        let c = lac_generator::compile_str(&file, &source).map_err(|d| d.to_string())?;
        f(&file, &source, Spec::Controller(&c))
    }
    .map_err(|e| format!("{file}: sampled-data check: {e}"))
}

/// Lists every bound that is not proved on standard error, and the exit status: refuted
/// before unknown, unknown only if not allowed.
fn conclude(
    file: &str,
    source: &str,
    proved: &[String],
    refuted: &[lac_verify::prove::Verdict],
    unknown: &[lac_verify::prove::Verdict],
    allow_unknown: bool,
) -> Status {
    use lac_generator::diag::{Severity, render};
    use lac_verify::prove::{Outcome, diagnose};
    let mut broken = 0;
    for v in refuted {
        let Outcome::Refuted(c) = &v.outcome else {
            continue;
        };
        let mut d = diagnose::refuted(&v.claim, c);
        let (stands, why) = guarantee::consequence(&v.claim.name, proved);
        broken += usize::from(!stands);
        d.notes.push(why);
        eprintln!("{}\n", render(file, source, &d));
    }
    let severity = if allow_unknown {
        Severity::Warning
    } else {
        Severity::Error
    };
    let mut timed_out = 0;
    for v in unknown {
        if let Outcome::Unknown { why, timed_out: t } = &v.outcome {
            timed_out += usize::from(*t);
            let mut d = diagnose::unknown(&v.claim, why, severity);
            if *t {
                d.help
                    .push("z3 ran out of time: a larger --timeout-ms may decide it".into());
            }
            if !allow_unknown {
                d.help.push("--allow-unknown accepts it".into());
            }
            eprintln!("{}\n", render(file, source, &d));
        }
    }
    let (r, u) = (refuted.len(), unknown.len());
    if r > 0 {
        if broken > 0 {
            eprintln!(
                "{file}: {r} bound(s) refuted: the controller's stability guarantee does not hold"
            );
        } else {
            eprintln!(
                "{file}: {r} declared bound(s) refuted; the guarantee stands on the proved (62), but fix the bounds"
            );
        }
        Status::Refuted
    } else if u > 0 && !allow_unknown {
        let time = if timed_out > 0 {
            format!("{timed_out} ran out of time, a larger --timeout-ms may decide them; ")
        } else {
            String::new()
        };
        eprintln!(
            "{file}: {u} bound(s) unknown: the stability guarantee is not established \
             ({time}--allow-unknown accepts them)"
        );
        Status::Unknown
    } else {
        if u > 0 {
            eprintln!("{file}: {u} bound(s) unknown, accepted by --allow-unknown");
        }
        Status::Success
    }
}

/// `lipgen simulate`: the closed loop through the law's IR, with a summary and a figure.
fn simulate(spec: &Path, args: &SimArgs, format: Format) -> Result<(), Failure> {
    use lac_verify::simulate::{Setup, number, simulate_with};
    let source = read_source(spec)?;
    let file = spec.display().to_string();
    if lac_generator::robot::is_robot(&source) {
        let c = lac_generator::robot::compile_str(&file, &source).map_err(|d| d.to_string())?;
        return arm::simulate(&file, &c, args, format);
    }
    let compiled = lac_generator::compile_str(&file, &source).map_err(|d| d.to_string())?;
    let model = &compiled.model;
    let plant = model
        .plant
        .as_ref()
        .ok_or_else(|| format!("{file}: no `plant {{ … }}` block to simulate"))?;
    let state_names: Vec<String> = plant.states.iter().map(|s| s.to_string()).collect();
    let theta =
        true_theta(&model.params, plant.theta.clone(), &args.theta).map_err(Failure::Usage)?;
    if let Some(j) = theta.iter().position(|v| v.is_nan()) {
        let at = plant.span.start();
        let name = &model.params[j].name;
        return Err(Failure::Usage(format!(
            "{file}:{}:{}: the plant gives no true value for `{name}`: add it to the plant's `theta` item, or run with --theta {name}=…",
            at.line,
            at.column + 1
        )));
    }
    let setup = Setup {
        theta,
        dt: args.dt,
        t_end: args.time,
        substeps: 4,
        sensor: lac_verify::simulate::Sensor {
            noise: args.noise,
            quantum: args.quantize,
            filter: args.velocity_filter,
        },
        eps: None,
        init: Some(
            initial_state(&state_names, plant.init.clone(), &args.x0).map_err(Failure::Usage)?,
        ),
    };
    setup
        .steps()
        .map_err(|e| Failure::Usage(format!("--time, --dt: {e}")))?;
    say(
        format,
        format!(
            "simulating `{}`: θ = ({}), dt = {} s, {} s{}",
            model.name,
            shown(&model.params, &setup.theta),
            number(args.dt),
            number(args.time),
            sensor_text(&setup.sensor)
        ),
    );
    let start = std::time::Instant::now();
    let mut meter = progress::Meter::new(args.progress, args.time);
    let result = simulate_with(&compiled, &setup, |p| meter.update(p));
    meter.finish();
    let result = result?;
    let fields: Vec<String> = compiled
        .law
        .estimates
        .iter()
        .map(|e| e.field.clone())
        .collect();
    if format == Format::Human {
        report(&result, start.elapsed().as_secs_f64());
    } else {
        let sm = &result.summary;
        let names: Vec<String> = model.params.iter().map(|p| p.name.to_string()).collect();
        machine::simulated(
            format,
            &machine::Simulated {
                file: file.clone(),
                name: model.name.to_string(),
                theta: names.into_iter().zip(setup.theta.iter().copied()).collect(),
                dt: args.dt,
                time: args.time,
                seconds: start.elapsed().as_secs_f64(),
                samples: sm.samples,
                diverged: result.diverged.as_ref().map(|d| (d.t, d.what.clone())),
                estimates: fields.iter().cloned().zip(sm.estimates.clone()).collect(),
                kind: machine::SimKind::Controller {
                    e0: sm.e0,
                    v_first: sm.v_first,
                    v_last: sm.v_last,
                    max_rise: sm.max_rise,
                    tail: sm.tail_error,
                    band: result.eps.map(|eps| machine::Band {
                        eps,
                        entered: result.entered(),
                        closest: result.closest(),
                    }),
                },
            },
        )?;
    }
    if let Some(path) = &args.csv {
        csv::controller(&result, &fields, path)?;
        say(format, format!("    wrote {}", path.display()));
    }
    if let Some(path) = &args.plot {
        plot::run(
            &result,
            &format!("{} — closed loop, {file}", model.name),
            path,
        )?;
        say(format, format!("    wrote {}", path.display()));
    }
    Ok(())
}

/// A line for a person: on standard output in the human format, else on standard error (the
/// machine formats keep standard output to their document).
fn say(format: Format, text: String) {
    if format == Format::Human {
        println!("{text}");
    } else {
        eprintln!("{text}");
    }
}

/// `name = value, …` of the true parameters, for a run's header.
fn shown(params: &[lac_generator::model::Param], theta: &[f64]) -> String {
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
fn true_theta(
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
fn initial_state(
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
fn fixed(v: f64) -> String {
    if v == 0.0 || (1e-4..1e6).contains(&v.abs()) {
        format!("{v:.4}")
    } else {
        format!("{v:.4e}")
    }
}

/// The summary of a run: how e, V and the estimates went, or where the loop diverged; never a
/// number computed past the divergence, never inf or NaN.
fn report(result: &lac_verify::simulate::Run, seconds: f64) {
    let sm = &result.summary;
    println!("    {} samples in {seconds:.2} s", sm.samples);
    if let Some(d) = &result.diverged {
        println!(
            "    the loop diverged at t = {:.6} s: {} became infinite or not a number after {} finite \
             sample{}; nothing past that point is reported",
            d.t,
            d.what,
            sm.samples,
            if sm.samples == 1 { "" } else { "s" }
        );
    }
    if let (Some(e0), None) = (sm.e0, &result.diverged) {
        println!(
            "    e(0) = {e0:.4}, max |e| over the last quarter = {:.4e}",
            result.tail_error()
        );
    } else if let Some(e0) = sm.e0 {
        println!("    e(0) = {e0:.4}");
    }
    match (result.eps, result.entered()) {
        (Some(eps), Some(t)) => println!("    e entered |e| ≤ ε = {eps} at t = {t:.3} s"),
        (Some(eps), None) if result.diverged.is_none() => match result.closest() {
            Some((m, t)) => println!(
                "    e did not enter |e| ≤ ε = {eps}: the closest was |e| = {m:.6e} at t = {} s, {:.3e} above ε",
                lac_verify::simulate::time(t),
                m - eps
            ),
            None => println!("    e did not enter |e| ≤ ε = {eps}"),
        },
        _ => {}
    }
    if let (Some(first), Some(last)) = (sm.v_first, sm.v_last) {
        let rise = sm
            .max_rise
            .map_or(String::from("none (one sample)"), |r| format!("{r:.2e}"));
        println!("    V: {first:.4e} → {last:.4e}, largest rise between samples {rise}");
    }
    if sm.samples > 0 {
        let ends: Vec<String> = result
            .names
            .iter()
            .zip(&sm.estimates)
            .map(|(name, v)| format!("{name} = {}", fixed(*v)))
            .collect();
        let when = if result.diverged.is_some() {
            "at the last finite sample"
        } else {
            "at the end"
        };
        println!("    estimates {when}: {}", ends.join(", "));
    }
}
