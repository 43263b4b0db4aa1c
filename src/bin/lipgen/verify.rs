//! `lipgen verify`: every claim decided, a table row each, what is not proved as a rustc-style
//! diagnostic at its bound, and with `--dt` the sampled-data check.

use std::path::Path;

use crate::{Status, guarantee, positive, progress, read_source, sampled};

#[derive(clap::Args)]
pub struct ProofArgs {
    /// z3's timeout per bound, in milliseconds (at least 1).
    #[arg(long, default_value_t = 10_000, value_parser = clap::value_parser!(u32).range(1..))]
    pub timeout_ms: u32,
    /// Exit 0 even when some bounds are unknown (neither proved nor refuted); each is listed
    /// as a warning. Refuted bounds still exit 1.
    #[arg(long)]
    pub allow_unknown: bool,
}

#[derive(clap::Args)]
pub struct DeployArgs {
    /// Also run the sampled-data check at this controller period in seconds (the board's):
    /// the closed loop with a zero-order hold over a campaign of scenarios; exit 1 when it
    /// fails, with the largest period that passes and, for the smooth law, the ε that would.
    #[arg(long, value_parser = positive)]
    pub dt: Option<f64>,
    /// With --dt: also search the largest period that passes when the loop passes at --dt.
    #[arg(long, requires = "dt")]
    pub max_dt: bool,
    /// With --dt: check at --dt only, with no prediction and no period or ε search.
    #[arg(long, requires = "dt", conflicts_with = "max_dt")]
    pub no_search: bool,
    /// Progress on standard error: `auto` on a terminal once the check takes over a second,
    /// `always` (each scenario and probe of the searches, into a pipe or a log too), or `never`.
    #[arg(long, value_enum, default_value_t = progress::When::Auto)]
    pub progress: progress::When,
}

/// `lipgen verify`: one table row per claim as soon as it is decided, then every bound that
/// is not proved as a rustc-style error at its bound (or a warning for unknown ones when
/// allowed).
pub fn verify(spec: &Path, args: &ProofArgs) -> Result<Status, String> {
    use lac_verify::prove::{Budget, HEADER, Outcome, check_each, problem};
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
    // In parallel, each row printed in the claims' order as soon as it is decided.
    check_each(&problem, budget, 0, |v| {
        println!("{v}");
        match &v.outcome {
            Outcome::Proved { .. } => proved.push(v.claim.name.clone()),
            Outcome::Refuted(_) => refuted.push(v),
            Outcome::Unknown { .. } => unknown.push(v),
        }
    });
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

/// `lipgen verify --dt`: the sampled-data check of a controller, manipulator or chain spec.
pub fn deploy_check(spec: &Path, dt: f64, deploy: &DeployArgs) -> Result<bool, String> {
    let source = read_source(spec)?;
    if lac_generator::backstep::is_chain(&source) {
        let file = spec.display().to_string();
        let c = lac_generator::backstep::compile_str(&file, &source).map_err(|d| d.to_string())?;
        return Ok(crate::chain_sampled::report(
            &c,
            dt,
            deploy.max_dt,
            deploy.no_search,
        ));
    }
    with_sampled_spec(spec, |file, source, s| {
        sampled::report(file, source, s, dt, deploy)
    })
}

/// `f(file, source, spec)` on the spec compiled for the sampled-data check, a controller or a
/// manipulator (a chain's check, [`deploy_check`], has no machine-readable form); its errors
/// prefixed with the file.
pub fn with_sampled_spec<R>(
    spec: &Path,
    f: impl FnOnce(&str, &str, lac_verify::simulate::sampled::Spec) -> Result<R, String>,
) -> Result<R, String> {
    use lac_verify::simulate::sampled::Spec;
    let source = read_source(spec)?;
    let file = spec.display().to_string();
    if lac_generator::robot::is_robot(&source) {
        let c = lac_generator::robot::compile_str(&file, &source).map_err(|d| d.to_string())?;
        f(&file, &source, Spec::Robot(&c))
    } else if lac_generator::backstep::is_chain(&source) {
        Err("a chain's sampled-data check is reported as text only: run `lipgen verify --dt` without `--format`".into())
    } else {
        let c = lac_generator::compile_str(&file, &source).map_err(|d| d.to_string())?;
        f(&file, &source, Spec::Controller(&c))
    }
    .map_err(|e| format!("{file}: sampled-data check: {e}"))
}

/// Lists every bound that is not proved on standard error, and the exit status: refuted
/// before unknown, unknown only if not allowed.
pub fn conclude(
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
