//! The `build.rs` path, in the style of prost-build:
//!
//! ```no_run
//! // build.rs
//! fn main() -> Result<(), Box<dyn std::error::Error>> {
//!     lac_generator::Builder::new().spec("specs/shaft.lac").compile()?;
//!     Ok(())
//! }
//! ```
//!
//! and in the crate, `include!(concat!(env!("OUT_DIR"), "/shaft.rs"));`. Each spec `x.lac`
//! becomes `x.rs` in the output directory — and with [`Builder::c_output`] also `x.h` and
//! `x.c`, the C99 of the spec ([`crate::emit::c`], [`crate::robot::emit_c`]) for a `cc` build
//! next to it (`x.h` alone, everything `static inline`, with [`Builder::c_header_only`]); Cargo
//! reruns the build when a spec changes; a spec with mistakes fails the build with
//! a rustc-style error for every one of them (` --> file:line:col`, the line, a caret).

use std::fmt;
use std::path::{Path, PathBuf};

use crate::diag::Diagnostics;

/// Configures and runs code generation for a set of spec files.
#[derive(Clone, Debug, Default)]
pub struct Builder {
    specs: Vec<PathBuf>,
    out_dir: Option<PathBuf>,
    cargo: bool,
    c: bool,
    options: crate::Options,
}

/// Why a build failed.
pub enum Error {
    /// A spec could not be read, or the output written.
    Io(PathBuf, std::io::Error),
    /// Specs with mistakes, every one located.
    Spec(Vec<Diagnostics>),
    /// No output directory: not run by Cargo and none was set.
    NoOutDir,
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Io(p, e) => write!(f, "{}: {e}", p.display()),
            Error::Spec(ds) => {
                for (i, d) in ds.iter().enumerate() {
                    if i > 0 {
                        writeln!(f)?;
                    }
                    write!(f, "{d}")?;
                }
                Ok(())
            }
            Error::NoOutDir => write!(
                f,
                "no output directory: call `.out_dir(…)` or run from a Cargo build script"
            ),
        }
    }
}

impl fmt::Debug for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        // Build scripts that return `Err` print it with Debug: show the readable form.
        write!(f, "\n{self}")
    }
}

impl std::error::Error for Error {}

impl Builder {
    /// A builder with no specs, writing to `$OUT_DIR`, printing Cargo directives.
    pub fn new() -> Self {
        Builder {
            specs: Vec::new(),
            out_dir: None,
            cargo: true,
            c: false,
            options: crate::Options::default(),
        }
    }

    /// Adds a spec file.
    pub fn spec(mut self, path: impl AsRef<Path>) -> Self {
        self.specs.push(path.as_ref().to_owned());
        self
    }

    /// Sets the output directory (default `$OUT_DIR`).
    pub fn out_dir(mut self, dir: impl AsRef<Path>) -> Self {
        self.out_dir = Some(dir.as_ref().to_owned());
        self
    }

    /// Emits `f32` (or `f64`) code whatever the specs say.
    pub fn real(mut self, real: crate::model::Real) -> Self {
        self.options.real = Some(real);
        self
    }

    /// The path of the runtime in the crate that includes the code (default `::lac_runtime`;
    /// [`crate::runtime_path::FACADE`] for a crate that depends on `lipschitz-ac` alone).
    pub fn runtime(mut self, path: &'static str) -> Self {
        self.options.runtime = Some(path);
        self
    }

    /// Whether to write each spec's C99 too, `x.h` and `x.c` beside `x.rs` (default false).
    pub fn c_output(mut self, on: bool) -> Self {
        self.c = on;
        self
    }

    /// Whether the C is one header, `x.h`, that defines every function `static inline` (no
    /// `x.c`), so that a control loop in any file can have `step` inlined (default false); on
    /// implies [`Builder::c_output`].
    pub fn c_header_only(mut self, on: bool) -> Self {
        self.options.c_header_only = on;
        self.c |= on;
        self
    }

    /// Whether the Rust of a controller spec has fixed tuning (default false): its gains, ε and
    /// limit as associated constants the compiler folds into `step`, not fields; a robot's Λ,
    /// K_D and ε folded into its law ([`crate::Options::fixed_tuning`]).
    pub fn fixed_tuning(mut self, on: bool) -> Self {
        self.options.fixed_tuning = on;
        self
    }

    /// Whether to print `cargo:rerun-if-changed` lines (default true).
    pub fn cargo_directives(mut self, on: bool) -> Self {
        self.cargo = on;
        self
    }

    /// Generates every spec; writes nothing unless all of them compile.
    pub fn compile(self) -> Result<Vec<PathBuf>, Error> {
        let out_dir = match self
            .out_dir
            .clone()
            .or_else(|| std::env::var_os("OUT_DIR").map(PathBuf::from))
        {
            Some(d) => d,
            None => return Err(Error::NoOutDir),
        };
        let mut outputs = Vec::new();
        let mut failures = Vec::new();
        for spec in &self.specs {
            if self.cargo {
                println!("cargo:rerun-if-changed={}", spec.display());
            }
            match self.generate(spec, &out_dir)? {
                Ok(files) => outputs.extend(files),
                Err(d) => failures.push(d),
            }
        }
        if !failures.is_empty() {
            return Err(Error::Spec(failures));
        }
        let mut paths = Vec::new();
        for (path, code) in outputs {
            std::fs::write(&path, code).map_err(|e| Error::Io(path.clone(), e))?;
            paths.push(path);
        }
        Ok(paths)
    }
}

impl Builder {
    /// One spec's output paths and texts (`x.rs`, then `x.h` and `x.c` with C output, `x.h`
    /// alone header-only), or its
    /// mistakes (a file that is not UTF-8 among them).
    fn generate(
        &self,
        spec: &Path,
        out_dir: &Path,
    ) -> Result<Result<Vec<(PathBuf, String)>, Diagnostics>, Error> {
        let file = spec.display().to_string();
        let bytes = std::fs::read(spec).map_err(|e| Error::Io(spec.to_owned(), e))?;
        let generated = crate::diag::decode(&file, bytes).and_then(|source| {
            if self.cargo {
                for w in crate::warnings_str(&file, &source) {
                    println!("cargo:warning={w}");
                }
            }
            let g = crate::generate_with(&file, &source, self.options)?;
            let stem = spec
                .file_stem()
                .map_or_else(|| g.name.clone(), |s| s.to_string_lossy().into_owned());
            let mut files = vec![(out_dir.join(format!("{stem}.rs")), g.code)];
            if self.c {
                let c = crate::generate_c(&file, &source, self.options, &stem)?;
                for (ext, text) in c.files() {
                    files.push((out_dir.join(format!("{stem}.{ext}")), text.to_owned()));
                }
            }
            Ok(files)
        });
        Ok(generated)
    }
}

/// The one-call shortcut: generates each spec into `$OUT_DIR`.
pub fn compile_specs(specs: &[impl AsRef<Path>]) -> Result<Vec<PathBuf>, Error> {
    specs
        .iter()
        .fold(Builder::new(), |b, s| b.spec(s))
        .compile()
}
