//! `lipgen`: the command line of lipschitz-ac.
//!
//! `lipgen generate SPEC [-o FILE]` derives the controller of a spec, prints its law in
//! readable math and writes the Rust code (to FILE, or to standard output). A spec with
//! mistakes exits with status 1, every mistake reported as `file:line:col`, and writes nothing.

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
    };
    let real = real.map(|r| if r == "f32" { Real::F32 } else { Real::F64 });
    let source = std::fs::read_to_string(&spec).map_err(|e| format!("{}: {e}", spec.display()))?;
    let generated =
        lac_generator::generate_with(&spec.display().to_string(), &source, Options { real })
            .map_err(|d| d.to_string())?;
    eprintln!("{}: controller `{}`", spec.display(), generated.name);
    for line in generated.law.lines() {
        eprintln!("    {line}");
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
            eprintln!("wrote {}", path.display());
        }
    }
    Ok(())
}

/// `lipgen verify`: one table row per claim as soon as it is decided.
fn verify(spec: &Path, timeout_ms: u32) -> Result<(), String> {
    use lac_verify::prove::{Budget, HEADER, Outcome, check};
    let source = std::fs::read_to_string(spec).map_err(|e| format!("{}: {e}", spec.display()))?;
    let file = spec.display().to_string();
    let compiled = lac_generator::compile_str(&file, &source).map_err(|d| d.to_string())?;
    let problem = lac_verify::claim::claims(&compiled);
    println!(
        "{file}: {} claims of controller `{}`",
        problem.claims.len(),
        compiled.model.name
    );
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
