//! The `build.rs` path with proofs: generate each spec's controller (as
//! [`lac_generator::Builder`] does) after proving its bounds, and fail the build, at the
//! bound's place in the spec, when a declared bound is refuted or cannot be decided. Unknown
//! bounds may be allowed with [`Builder::allow_unknown`]; each is then a `cargo:warning`.
//!
//! A failure reads as rustc's errors do (cargo shows a failing build script's output):
//!
//! ```text
//! error: bound `stribeck.h[0].w` is refuted: |∂h[0]/∂w| ≤ L fails at v = -1.17, w = 0.0015, w̄ = 0
//!  --> specs/shaft.lac:7:44
//!   |
//! 7 |         bounds g: [{fc: 1}, {fs: 1}], h: [{w: v^2 / 2}, {w: v^2 / 2}], hbar: 1;
//!   |                                            ^ there 0.0021 > 0.0011, found by search
//!   |
//!   = note: the derivative bounded: |sgn(v)·(v²·exp(−v²·w))| ≤ v²/2
//!   = help: declare a bound L(x) at least the left side at every point, or remove it …
//! ```
//!
//! ```no_run
//! // build.rs
//! fn main() -> Result<(), lac_verify::build::Error> {
//!     lac_verify::build::Builder::new().spec("specs/shaft.lac").compile()?;
//!     Ok(())
//! }
//! ```

use std::fmt;
use std::path::{Path, PathBuf};

use lac_generator::diag::{Severity, render};

use crate::claim::Claim;
use crate::prove::diagnose;
use crate::prove::{Budget, Outcome, check, problem};

/// Generates and verifies a set of specs.
#[derive(Clone, Debug)]
pub struct Builder {
    generator: lac_generator::Builder,
    specs: Vec<PathBuf>,
    budget: Budget,
    allow_unknown: bool,
    cargo: bool,
}

/// Why the build failed.
pub enum Error {
    /// The generator's error (a spec mistake, or I/O).
    Generate(lac_generator::builder::Error),
    /// Bounds not proved: refuted ones with their counterexample, and unknown ones unless
    /// allowed, each rendered as rustc renders an error (the source line, a caret under the
    /// bound, notes and help).
    Unproved(Vec<String>),
    /// A spec could not be read.
    Io(PathBuf, std::io::Error),
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Generate(e) => write!(f, "{e}"),
            Error::Unproved(errors) => write!(f, "{}", errors.join("\n\n")),
            Error::Io(p, e) => write!(f, "{}: {e}", p.display()),
        }
    }
}

impl fmt::Debug for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "\n{self}")
    }
}

impl std::error::Error for Error {}

impl Default for Builder {
    fn default() -> Self {
        Self::new()
    }
}

/// What verifying the specs found short of failing: one line per allowed unknown bound,
/// `file:line:col: bound `…` is unknown: …`.
pub type Warnings = Vec<String>;

impl Builder {
    /// A builder writing to `$OUT_DIR`, with the default proof budget; unknown bounds fail.
    pub fn new() -> Self {
        Builder {
            generator: lac_generator::Builder::new(),
            specs: Vec::new(),
            budget: Budget::default(),
            allow_unknown: false,
            cargo: true,
        }
    }

    /// Adds a spec file.
    pub fn spec(mut self, path: impl AsRef<Path>) -> Self {
        self.generator = self.generator.spec(path.as_ref());
        self.specs.push(path.as_ref().to_owned());
        self
    }

    /// Sets the output directory (default `$OUT_DIR`).
    pub fn out_dir(mut self, dir: impl AsRef<Path>) -> Self {
        self.generator = self.generator.out_dir(dir);
        self
    }

    /// The path of the runtime in the crate that includes the code (default `::lac_runtime`;
    /// [`lac_generator::runtime_path::FACADE`] for a crate that depends on `lipschitz-ac`
    /// alone).
    pub fn runtime(mut self, path: &'static str) -> Self {
        self.generator = self.generator.runtime(path);
        self
    }

    /// Whether to print Cargo directives (default true). Without them, warnings go to
    /// standard error as `warning: …`.
    pub fn cargo_directives(mut self, on: bool) -> Self {
        self.generator = self.generator.cargo_directives(on);
        self.cargo = on;
        self
    }

    /// The proof budget.
    pub fn budget(mut self, budget: Budget) -> Self {
        self.budget = budget;
        self
    }

    /// Whether a bound that is neither proved nor refuted may pass (default false: it fails
    /// the build). When allowed, each is reported as a `cargo:warning` with its location.
    pub fn allow_unknown(mut self, allow: bool) -> Self {
        self.allow_unknown = allow;
        self
    }

    /// Verifies every spec, writing nothing: the allowed unknown bounds, or every bound that
    /// fails (refuted, or unknown unless allowed) with its location. A spec that does not
    /// compile is skipped here; [`Builder::compile`] reports its mistakes.
    pub fn verify(&self) -> Result<Warnings, Error> {
        let (mut errors, mut warnings) = (Vec::new(), Vec::new());
        for spec in &self.specs {
            let source = std::fs::read_to_string(spec).map_err(|e| Error::Io(spec.clone(), e))?;
            let file = spec.display().to_string();
            let Ok((_, pb)) = problem(&file, &source) else {
                continue;
            };
            for claim in &pb.claims {
                let outcome = check(&pb, claim, self.budget).outcome;
                match self.judge(&file, &source, claim, outcome) {
                    Some(Ok(warning)) => warnings.push(warning),
                    Some(Err(error)) => errors.push(error),
                    None => {}
                }
            }
        }
        if errors.is_empty() {
            Ok(warnings)
        } else {
            Err(Error::Unproved(errors))
        }
    }

    /// One claim's report: nothing when proved, a one-line warning (a `cargo:warning` holds
    /// one line) when unknown and allowed, a rendered error otherwise.
    fn judge(
        &self,
        file: &str,
        source: &str,
        claim: &Claim,
        outcome: Outcome,
    ) -> Option<Result<String, String>> {
        let (name, what) = (&claim.name, &claim.what);
        match outcome {
            Outcome::Proved { .. } => None,
            Outcome::Refuted(c) => {
                let mut d = diagnose::refuted(claim, &c);
                d.help.push(diagnose::RAISE_BOUND.into());
                Some(Err(render(file, source, &d)))
            }
            Outcome::Unknown { why, .. } if self.allow_unknown => Some(Ok(format!(
                "{file}:{}:{}: bound `{name}` is unknown, allowed by allow_unknown(true): {what} ({why})",
                claim.at.line, claim.at.column
            ))),
            Outcome::Unknown { why, timed_out } => {
                let mut d = diagnose::unknown(claim, &why, Severity::Error);
                d.help.push(if timed_out {
                    "z3 ran out of time: a larger timeout (`.budget(…)`) may decide it, or allow it with `.allow_unknown(true)`".into()
                } else {
                    "more interval boxes (`.budget(…)`) or a simpler bound may decide it, or allow it with `.allow_unknown(true)`".into()
                });
                Some(Err(render(file, source, &d)))
            }
        }
    }

    /// Verifies every spec, then generates them: a refuted bound fails with its location and
    /// counterexample, an unknown one too unless allowed (then a `cargo:warning`), and
    /// nothing is written on failure.
    pub fn compile(self) -> Result<Vec<PathBuf>, Error> {
        for warning in self.verify()? {
            if self.cargo {
                println!("cargo:warning={warning}");
            } else {
                eprintln!("warning: {warning}");
            }
        }
        self.generator.compile().map_err(Error::Generate)
    }
}
