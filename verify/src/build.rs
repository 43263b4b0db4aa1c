//! The `build.rs` path with proofs: generate each spec's controller (as
//! [`lac_generator::Builder`] does) and fail the build, at the bound's place in the spec, when
//! a declared bound is refuted.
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

use crate::claim::claims;
use crate::prove::{Budget, Outcome, check};

/// Generates and verifies a set of specs.
#[derive(Clone, Debug)]
pub struct Builder {
    generator: lac_generator::Builder,
    specs: Vec<PathBuf>,
    budget: Budget,
}

/// Why the build failed.
pub enum Error {
    /// The generator's error (a spec mistake, or I/O).
    Generate(lac_generator::builder::Error),
    /// Refuted bounds, each as `file:line:col: error: …`.
    Refuted(Vec<String>),
    /// A spec could not be read.
    Io(PathBuf, std::io::Error),
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Generate(e) => write!(f, "{e}"),
            Error::Refuted(lines) => write!(f, "{}", lines.join("\n")),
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

impl Builder {
    /// A builder writing to `$OUT_DIR`, with the default proof budget.
    pub fn new() -> Self {
        Builder {
            generator: lac_generator::Builder::new(),
            specs: Vec::new(),
            budget: Budget::default(),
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

    /// Whether to print Cargo directives (default true).
    pub fn cargo_directives(mut self, on: bool) -> Self {
        self.generator = self.generator.cargo_directives(on);
        self
    }

    /// The proof budget.
    pub fn budget(mut self, budget: Budget) -> Self {
        self.budget = budget;
        self
    }

    /// Verifies every spec, then generates them; a refuted bound fails with its location and
    /// counterexample, and nothing is written.
    pub fn compile(self) -> Result<Vec<PathBuf>, Error> {
        let mut refuted = Vec::new();
        for spec in &self.specs {
            let source = std::fs::read_to_string(spec).map_err(|e| Error::Io(spec.clone(), e))?;
            let file = spec.display().to_string();
            let Ok(compiled) = lac_generator::compile_str(&file, &source) else {
                continue; // the generator reports spec mistakes below
            };
            let pb = claims(&compiled);
            for claim in &pb.claims {
                if let Outcome::Refuted(c) = check(&pb, claim, self.budget).outcome {
                    let at: Vec<String> =
                        c.x.iter()
                            .chain(&c.theta)
                            .map(|(n, v)| format!("{n} = {v:e}"))
                            .collect();
                    let bar: Vec<String> = c
                        .theta_bar
                        .iter()
                        .map(|(n, v)| format!("{n}̄ = {v:e}"))
                        .collect();
                    refuted.push(format!(
                        "{file}:{}:{}: error: bound `{}` is refuted: {} fails at {}{}{} ({:e} > {:e})",
                        claim.at.line,
                        claim.at.column,
                        claim.name,
                        claim.what,
                        at.join(", "),
                        if bar.is_empty() { "" } else { ", " },
                        bar.join(", "),
                        c.lhs,
                        c.rhs
                    ));
                }
            }
        }
        if !refuted.is_empty() {
            return Err(Error::Refuted(refuted));
        }
        self.generator.compile().map_err(Error::Generate)
    }
}
