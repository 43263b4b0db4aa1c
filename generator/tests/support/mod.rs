//! Generating a spec in every output mode and compiling what `generate` hands back, one case per
//! compiler invocation (so that one error cannot hide another): Rust with `rustc` against the
//! runtime (and nalgebra, for robots) as a `no_std` library, type-checked to the end
//! (`--emit metadata`); C with `cc -std=c99 -pedantic -Wall -Wextra -Werror -fsyntax-only`.

#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

use lac_generator::emit::c::CSource;
use lac_generator::model::Real;
use lac_generator::{Diagnostics, Options};

/// One output mode of `lipgen generate`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// Rust, f64.
    RustF64,
    /// Rust, f32.
    RustF32,
    /// Rust, f64, fixed tuning (gains, ε and the limit as constants).
    RustFixed,
    /// C (a header and a source), f64.
    C,
    /// C, f32.
    CF32,
    /// C, fixed tuning.
    CFixed,
    /// C, one header that defines every function `static inline`.
    CHeader,
}

/// Every output mode.
pub const MODES: [Mode; 7] = [
    Mode::RustF64,
    Mode::RustF32,
    Mode::RustFixed,
    Mode::C,
    Mode::CF32,
    Mode::CFixed,
    Mode::CHeader,
];

impl Mode {
    /// A short name, for module names and messages.
    pub fn name(self) -> &'static str {
        match self {
            Mode::RustF64 => "rust_f64",
            Mode::RustF32 => "rust_f32",
            Mode::RustFixed => "rust_fixed",
            Mode::C => "c_f64",
            Mode::CF32 => "c_f32",
            Mode::CFixed => "c_fixed",
            Mode::CHeader => "c_header",
        }
    }

    /// The options `lipgen generate` passes for this mode.
    pub fn options(self) -> Options {
        let real = match self {
            Mode::RustF32 | Mode::CF32 => Some(Real::F32),
            _ => None,
        };
        Options {
            real,
            fixed_tuning: matches!(self, Mode::RustFixed | Mode::CFixed),
            c_header_only: self == Mode::CHeader,
            ..Options::default()
        }
    }

    /// Whether the mode emits C.
    pub fn is_c(self) -> bool {
        matches!(self, Mode::C | Mode::CF32 | Mode::CFixed | Mode::CHeader)
    }
}

/// What one mode generated.
#[derive(Clone, Debug)]
pub enum Output {
    /// Formatted Rust.
    Rust(String),
    /// The C files, under the base name `base`.
    C { base: String, files: CSource },
}

/// Generates `source` (the file `file`) in `mode`, as `lipgen generate` would.
pub fn generate(mode: Mode, file: &str, source: &str) -> Result<Output, Diagnostics> {
    if mode.is_c() {
        let files = lac_generator::generate_c(file, source, mode.options(), "")?;
        let stem = Path::new(file)
            .file_stem()
            .map_or("controller".into(), |s| s.to_string_lossy().into_owned());
        let base = lac_generator::emit::c::file_base(&stem);
        Ok(Output::C { base, files })
    } else {
        lac_generator::generate_with(file, source, mode.options()).map(|g| Output::Rust(g.code))
    }
}

/// The scratch directory of the cases compiled by this test binary.
fn scratch() -> PathBuf {
    Path::new(env!("CARGO_TARGET_TMPDIR")).join("compiled")
}

/// `--extern` and `-L` arguments naming lac-runtime and nalgebra as the workspace builds them
/// (its lock, its pinned nalgebra), built once into the scratch directory by a nested cargo.
fn rust_deps() -> &'static [String] {
    static DEPS: OnceLock<Vec<String>> = OnceLock::new();
    DEPS.get_or_init(|| {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
        let workspace = std::fs::read_to_string(root.join("Cargo.toml")).expect("manifest");
        let nalgebra = workspace
            .lines()
            .find(|l| l.starts_with("nalgebra ="))
            .expect("the workspace pins nalgebra");
        let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("compile-deps");
        std::fs::create_dir_all(dir.join("src")).expect("deps crate");
        let runtime = root.join("generator/runtime");
        std::fs::write(
            dir.join("Cargo.toml"),
            format!(
                "[package]\nname = \"deps\"\nversion = \"0.1.0\"\nedition = \"2024\"\n\n\
                 [dependencies]\nlac-runtime = {{ path = {:?} }}\n{nalgebra}\n\n[workspace]\n",
                runtime.display().to_string()
            ),
        )
        .expect("deps manifest");
        std::fs::copy(root.join("Cargo.lock"), dir.join("Cargo.lock")).expect("lock file");
        std::fs::write(dir.join("src/lib.rs"), "#![no_std]\n").expect("lib.rs");
        let target = dir.join("target");
        let out = Command::new(env!("CARGO"))
            .args(["build", "--lib", "--offline", "--message-format", "json"])
            .arg("--target-dir")
            .arg(&target)
            .current_dir(&dir)
            .output()
            .expect("cargo runs");
        assert!(
            out.status.success(),
            "the runtime did not build:\n{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let mut args = vec![format!(
            "-Ldependency={}",
            target.join("debug/deps").display()
        )];
        for line in String::from_utf8_lossy(&out.stdout).lines() {
            let Ok(msg) = serde_json::from_str::<serde_json::Value>(line) else {
                continue;
            };
            let name = msg["target"]["name"].as_str().unwrap_or_default();
            if msg["reason"] == "compiler-artifact" && matches!(name, "lac_runtime" | "nalgebra") {
                let rlib = msg["filenames"]
                    .as_array()
                    .into_iter()
                    .flatten()
                    .filter_map(|f| f.as_str())
                    .find(|f| f.ends_with(".rlib"))
                    .expect("an rlib");
                args.push(format!("--extern={name}={rlib}"));
            }
        }
        assert_eq!(args.len(), 3, "lac_runtime and nalgebra: {args:?}");
        args
    })
}

/// A fresh directory for the case `name`.
fn case_dir(name: &str) -> PathBuf {
    let dir = scratch().join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("case directory");
    dir
}

/// Compiles `out` as the case `name` (unique in this test binary); `Err` holds the compiler's
/// errors.
pub fn compile(name: &str, out: &Output) -> Result<(), String> {
    let dir = case_dir(name);
    let output = match out {
        Output::Rust(code) => {
            std::fs::write(dir.join("controller.rs"), code).expect("module");
            std::fs::write(dir.join("lib.rs"), "#![no_std]\npub mod controller;\n").expect("lib");
            Command::new(std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into()))
                .args(["--edition=2024", "--crate-type=lib", "--emit=metadata"])
                .args(["--crate-name", "case", "--cap-lints", "allow"])
                .args(rust_deps())
                .arg("--out-dir")
                .arg(&dir)
                .arg(dir.join("lib.rs"))
                .output()
        }
        Output::C { base, files } => {
            for (ext, text) in files.files() {
                std::fs::write(dir.join(format!("{base}.{ext}")), text).expect("C file");
            }
            let unit = if files.source.is_some() {
                dir.join(format!("{base}.c"))
            } else {
                let main = dir.join("use_header.c");
                std::fs::write(&main, format!("#include \"{base}.h\"\n")).expect("C unit");
                main
            };
            Command::new(std::env::var("CC").unwrap_or_else(|_| "cc".into()))
                .args(["-std=c99", "-pedantic", "-Wall", "-Wextra", "-Werror"])
                .args(["-fsyntax-only", "-I"])
                .arg(&dir)
                .arg(unit)
                .output()
        }
    }
    .expect("the compiler runs");
    if output.status.success() {
        Ok(())
    } else {
        Err(String::from_utf8_lossy(&output.stderr).into_owned())
    }
}
