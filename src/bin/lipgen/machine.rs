//! `--format json|junit` for `check`, `verify` and `simulate`: the command's results are
//! decided once, then written to standard output as one JSON document ([`crate::json`]) or one
//! JUnit report ([`crate::cases`]); everything meant for a person goes to standard error. The
//! exit status is the human format's.

use std::path::Path;

use lac_verify::prove::{Budget, Verdict, check, problem};

use crate::{DeployArgs, ProofArgs, Status, conclude, read_source, sampled, with_sampled_spec};

/// How a command writes its results.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    /// Text for a person (tables, summaries).
    Human,
    /// One JSON document (its schema: README, "Machine-readable output").
    Json,
    /// A JUnit XML report, one test case per claim (or per check or simulation outcome).
    Junit,
}

/// Every claim of a spec decided, and the sampled-data check when asked for.
pub struct Decided {
    /// The spec file, as given.
    pub file: String,
    /// Its text.
    pub source: String,
    /// The controller's or robot's name.
    pub name: String,
    /// One verdict per claim, in claim order.
    pub verdicts: Vec<Verdict>,
    /// With `--dt`: the check at that period.
    pub sampled: Option<Sampled>,
}

/// The sampled-data check of `verify --dt T`, in both machine forms.
pub struct Sampled {
    /// The period T.
    pub dt: f64,
    /// The `sampled` member of the JSON document.
    pub json: serde_json::Value,
    /// Each scenario: its label, and why it failed.
    pub scenarios: Vec<(String, Option<String>)>,
    /// Whether the loop passed at T.
    pub passed: bool,
}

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
    let verdicts: Vec<Verdict> = pb.claims.iter().map(|c| check(&pb, c, budget)).collect();
    let sampled = match deploy.dt {
        None => None,
        Some(dt) => Some(with_sampled_spec(spec, |_, source, s| {
            let a = sampled::assess(s, dt, deploy.max_dt, deploy.progress)?;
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

/// What `check` found in a spec that compiles.
pub struct Checked {
    /// The controller's or robot's name.
    pub name: String,
    /// The control and update laws, one per line.
    pub law: Vec<String>,
    /// The bounds the generator derived, `(name, L)`.
    pub derived: Vec<(String, String)>,
    /// Design warnings, `file:line:col: warning: …`.
    pub warnings: Vec<String>,
}

/// The outcome of `check`: what it found, or the spec's mistakes.
pub type CheckOutcome = Result<Checked, lac_generator::Diagnostics>;

fn pretty(doc: &serde_json::Value) -> Result<String, String> {
    serde_json::to_string_pretty(doc).map_err(|e| e.to_string())
}

/// A finished `simulate` run, for the machine formats.
pub struct Simulated {
    /// The spec file, as given.
    pub file: String,
    /// The controller's or robot's name.
    pub name: String,
    /// The true parameters, by name.
    pub theta: Vec<(String, f64)>,
    /// The controller's sample time in seconds.
    pub dt: f64,
    /// The simulated time in seconds.
    pub time: f64,
    /// Wall-clock seconds the run took.
    pub seconds: f64,
    /// Samples with finite values.
    pub samples: usize,
    /// When and what left the reals, if the loop diverged.
    pub diverged: Option<(f64, String)>,
    /// Each estimate at the last finite sample, by field name.
    pub estimates: Vec<(String, f64)>,
    /// What only a controller or only a robot has.
    pub kind: SimKind,
}

/// The part of a run's summary particular to controllers or to robots.
pub enum SimKind {
    /// A scalar-error controller.
    Controller {
        /// e at t = 0.
        e0: Option<f64>,
        /// V at t = 0.
        v_first: Option<f64>,
        /// V at the last finite sample.
        v_last: Option<f64>,
        /// V's largest rise between consecutive samples.
        max_rise: Option<f64>,
        /// max |e| over the last quarter of the run.
        tail: Option<f64>,
        /// The smooth law's band |e| ≤ ε.
        band: Option<Band>,
    },
    /// A manipulator: per joint max |q̃|, RMS q̃ (for t ≥ `after`) and max |τ|.
    Robot {
        /// The start of the window of the error figures.
        after: f64,
        /// `(max |q̃_i|, RMS q̃_i, max |τ_i|)` per joint.
        joints: Vec<(Option<f64>, Option<f64>, Option<f64>)>,
    },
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

/// How e met the smooth law's band |e| ≤ ε in a run.
#[derive(Clone, Copy)]
pub struct Band {
    /// ε.
    pub eps: f64,
    /// When e first entered the band.
    pub entered: Option<f64>,
    /// When it did not: the smallest |e| and when it was first reached.
    pub closest: Option<(f64, f64)>,
}
