//! `--format json|junit` for `check`, `verify` and `simulate`: the command's results are
//! decided once, then written to standard output as one JSON document ([`crate::json`]) or one
//! JUnit report ([`crate::cases`]); everything meant for a person goes to standard error. The
//! exit status is the human format's.

use std::path::Path;

use lac_verify::prove::{Budget, Verdict, check_all, problem};

pub use crate::outcome::{
    Band, CheckOutcome, Checked, Decided, Format, Sampled, SimKind, Simulated,
};
use crate::verify::{DeployArgs, ProofArgs, conclude, with_sampled_spec};
use crate::{Status, read_source, sampled};

/// `lipgen verify --format json|junit`: decides every claim (and with `--dt` runs the
/// sampled-data check), prints the document, lists what is not proved on standard error;
/// the status as the human format's.
pub fn verify(
    spec: &Path,
    args: &ProofArgs,
    deploy: &DeployArgs,
    format: Format,
) -> Result<Status, String> {
    let d = decide(spec, args, deploy)?;
    match format {
        Format::Junit => print!("{}", crate::cases::verify(&d)),
        _ => println!("{}", pretty(&crate::json::verify(&d))?),
    }
    let proved: Vec<String> = d
        .verdicts
        .iter()
        .filter(|v| v.outcome.is_proved())
        .map(|v| v.claim.name.clone())
        .collect();
    let loop_passed = d.sampled.as_ref().is_none_or(|s| s.passed);
    let (refuted, unknown): (Vec<Verdict>, Vec<Verdict>) = d
        .verdicts
        .into_iter()
        .filter(|v| !v.outcome.is_proved())
        .partition(|v| v.outcome.is_refuted());
    let status = conclude(
        &d.file,
        &d.source,
        &proved,
        &refuted,
        &unknown,
        args.allow_unknown,
    );
    Ok(if loop_passed { status } else { Status::Refuted })
}

/// Every claim of the spec decided within the budget, then the sampled-data check.
fn decide(spec: &Path, args: &ProofArgs, deploy: &DeployArgs) -> Result<Decided, String> {
    let source = read_source(spec)?;
    let file = spec.display().to_string();
    let (name, pb) = problem(&file, &source).map_err(|d| d.to_string())?;
    let budget = Budget {
        z3_timeout_ms: args.timeout_ms,
        ..Budget::default()
    };
    let verdicts: Vec<Verdict> = check_all(&pb, budget);
    let sampled = match deploy.dt {
        None => None,
        Some(dt) => Some(with_sampled_spec(spec, |_, source, s| {
            let a = sampled::assess(s, dt, deploy)?;
            Ok(Sampled {
                dt,
                json: sampled::json(source, s, dt, &a),
                scenarios: a
                    .at
                    .outcomes
                    .iter()
                    .map(|o| (o.label.clone(), o.failure.clone()))
                    .collect(),
                passed: a.at.passed(),
            })
        })?),
    };
    Ok(Decided {
        file,
        source,
        name,
        verdicts,
        sampled,
    })
}

/// `lipgen check --format json|junit`: the law and the derived bounds, or every mistake of
/// the spec located; exit 1 (after the document) when the spec does not compile.
pub fn check_spec(spec: &Path, format: Format) -> Result<Status, String> {
    let source = read_source(spec)?;
    let file = spec.display().to_string();
    let checked: CheckOutcome = lac_generator::generate_with(&file, &source, Default::default())
        .map(|g| Checked {
            name: g.name,
            law: g.law.lines().map(str::to_owned).collect(),
            derived: lac_generator::compile_str(&file, &source)
                .map(|c| lac_generator::model::auto::listing(&c.model))
                .unwrap_or_default(),
            warnings: lac_generator::warnings_str(&file, &source),
        });
    match format {
        Format::Junit => print!("{}", crate::cases::check(&file, &checked)),
        _ => println!("{}", pretty(&crate::json::check(&file, &checked))?),
    }
    match checked {
        Ok(_) => Ok(Status::Success),
        Err(d) => Err(d.to_string()),
    }
}

fn pretty(doc: &serde_json::Value) -> Result<String, String> {
    serde_json::to_string_pretty(doc).map_err(|e| e.to_string())
}

/// Prints a finished run as `format` says (never [`Format::Human`], which `simulate` prints
/// itself).
pub fn simulated(format: Format, s: &Simulated) -> Result<(), String> {
    match format {
        Format::Junit => print!("{}", crate::cases::simulate(s)),
        _ => println!("{}", pretty(&crate::json::simulate(s))?),
    }
    Ok(())
}
