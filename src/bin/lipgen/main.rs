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
//! - `lipgen tune SPEC --dt T` searches a manipulator spec's gains, ε and start-up blend for the
//!   board's period and prints the spec lines to change (`-o FILE`: the tuned spec).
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
mod chain_sampled;
mod csv;
mod generate;
mod guarantee;
mod init;
mod json;
mod junit;
mod machine;
mod outcome;
mod period;
mod plot;
mod progress;
mod sampled;
mod sim_args;
mod simulate;
mod tune;
mod verify;
mod xml;

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use lac_generator::Options;
use lac_generator::model::Real;
use machine::Format;
use sim_args::SimArgs;
use verify::{DeployArgs, ProofArgs};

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

/// The options of `generate`.
#[derive(clap::Args)]
struct GenerateArgs {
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
    /// not fields, so the compiler folds them into `step`; no retuning at run time. Robot
    /// specs: Λ, K_D and ε folded into the law (read-only tables), their gains still fields.
    #[arg(long)]
    fixed_tuning: bool,
    /// The path of the runtime in the crate that includes the Rust code:
    /// `::lipschitz_ac::runtime` for a crate that depends on the `lipschitz-ac` façade.
    #[arg(long, default_value = lac_generator::runtime_path::DEFAULT, value_parser = runtime_path)]
    runtime: String,
}

#[derive(Subcommand)]
enum Command {
    /// Derive a spec's controller: print the law, write the Rust (or C99) code.
    Generate(GenerateArgs),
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
        /// when all are (its schema: docs/reference.md, "Machine-readable output"); `junit`: a
        /// JUnit report, a test case per claim (unknown ones as errors, never passes).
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
    /// Choose a manipulator spec's K_D, Λ, adaptation gains, ε and start-up blend for the
    /// board's period: the sampled loop over a few scenarios, a table before and after, the spec
    /// lines to change.
    Tune {
        /// The spec file (`.lac`), a `robot`.
        spec: PathBuf,
        #[command(flatten)]
        tune: tune::TuneArgs,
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
        /// Build the crate around this spec of yours instead of the shaft: a controller with a
        /// `plant { … }` block, or a robot with its `truth` (its URDF is copied beside it).
        #[arg(long)]
        spec: Option<PathBuf>,
    },
}

/// The exit statuses of `verify` and `run`, for their `--help`.
const EXIT_STATUS: &str = "Exit status: 0 when every bound is proved; 1 when any bound is refuted \
(or the spec does not compile); 2 when any bound is unknown, neither proved nor refuted (0 with \
--allow-unknown, the unknown bounds listed as warnings); 64 for a mistake on the command line.";

/// The exit status of a command-line mistake (sysexits' EX_USAGE), distinct from 2 = unknown.
const USAGE: u8 = 64;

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

/// `lipgen generate`, Rust or C.
fn run_generate(args: GenerateArgs) -> Result<Status, Failure> {
    let GenerateArgs {
        spec,
        output,
        real,
        lang,
        header_only,
        fixed_tuning,
        runtime,
    } = args;
    if lang == "c" {
        return Ok(generate::generate_c(
            &spec,
            output,
            real,
            header_only,
            fixed_tuning,
        )?);
    }
    if header_only {
        return Err(Failure::Usage(
            "lipgen generate: --header-only is for C: add --lang c".into(),
        ));
    }
    // One path for the one run of the process.
    let runtime: &'static str = Box::leak(runtime.into_boxed_str());
    let options = Options {
        real: real.map(|r| if r == "f32" { Real::F32 } else { Real::F64 }),
        runtime: Some(runtime),
        c_header_only: false,
        fixed_tuning,
    };
    Ok(generate::generate(&spec, output, true, options)?)
}

/// `lipgen init`, its refusals mapped to their exit codes.
fn run_init(name: &str, path: Option<&Path>, spec: Option<&Path>) -> Result<Status, Failure> {
    match init::run(name, path, spec) {
        Ok(()) => Ok(Status::Success),
        Err(init::Refusal::Name(msg)) => Err(Failure::Usage(format!("lipgen init: {msg}"))),
        Err(init::Refusal::Exists(msg)) => Err(Failure::Taken(format!("lipgen init: {msg}"))),
        Err(init::Refusal::Other(msg)) => Err(Failure::Other(format!("lipgen init: {msg}"))),
    }
}

fn run(command: Command) -> Result<Status, Failure> {
    match command {
        Command::Generate(args) => run_generate(args),
        Command::Check {
            spec,
            format: Format::Human,
        } => Ok(generate::generate(&spec, None, false, Options::default())?),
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
            let status = verify::verify(&spec, &proof)?;
            let Some(dt) = deploy.dt else {
                return Ok(status);
            };
            println!();
            let passed = verify::deploy_check(&spec, dt, &deploy)?;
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
            simulate::simulate(&spec, &sim, format).map(|()| Status::Success)
        }
        Command::Run {
            spec,
            output,
            proof,
            sim,
        } => {
            generate::generate(&spec, Some(output), true, Options::default())?;
            println!();
            let verified = verify::verify(&spec, &proof);
            println!();
            simulate::simulate(&spec, &sim, Format::Human)?;
            Ok(verified?)
        }
        Command::Tune { spec, tune } => Ok(if tune::run(&spec, &tune)? {
            Status::Success
        } else {
            Status::Refuted
        }),
        Command::Init { name, path, spec } => run_init(&name, path.as_deref(), spec.as_deref()),
    }
}
