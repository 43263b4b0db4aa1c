//! `lipgen init NAME`: a crate of the user's own in the style the README recommends — the spec
//! of controller (53) with its plant block to edit, a `build.rs` that proves the bounds and
//! generates the controller, the closed loop in `src/`, and tests that prove the bounds again
//! and run the lemma property tests. It depends on this checkout of lipschitz-ac by path.

use std::path::{Path, PathBuf};

/// The files of the crate: path in it, text (filled in by [`fill`]).
const FILES: [(&str, &str); 8] = [
    ("Cargo.toml", include_str!("init/Cargo.toml.in")),
    (".gitignore", include_str!("init/gitignore")),
    ("specs/shaft.lac", SPEC),
    ("build.rs", include_str!("init/build.rs")),
    ("src/lib.rs", include_str!("init/lib.rs")),
    ("src/closed_loop.rs", include_str!("init/closed_loop.rs")),
    ("src/main.rs", include_str!("init/main.rs")),
    ("tests/controller.rs", include_str!("init/controller.rs")),
];

/// The spec: the paper's (53) on the motor shaft, with its plant.
const SPEC: &str = concat!(
    "// The controller's spec: edit the plant block (and src/closed_loop.rs) for your plant.\n",
    "// `cargo build` proves every bound before it generates the controller.\n",
    include_str!("../../../generated/specs/stribeck_53.lac")
);

/// Why `init` refused.
pub enum Refusal {
    /// NAME is not a crate name; what would be right.
    Name(String),
    /// The directory exists and is not empty.
    Exists(String),
    /// `--path` is not a lipschitz-ac checkout, or a file could not be written.
    Other(String),
}

/// Writes the crate `name` into `./name` (which must not exist or be empty), depending on
/// the checkout at `lac` (this binary's own when `None`).
pub fn run(name: &str, lac: Option<&Path>) -> Result<(), Refusal> {
    check_name(name).map_err(Refusal::Name)?;
    let lac = checkout(lac).map_err(Refusal::Other)?;
    let dir = Path::new(name);
    if dir.exists() && !is_empty_dir(dir) {
        return Err(Refusal::Exists(format!(
            "`{name}` already exists and is not empty: choose another name, or remove it first"
        )));
    }
    for (file, text) in FILES {
        write(&dir.join(file), &fill(file, text, name, &lac)).map_err(Refusal::Other)?;
        println!("wrote {name}/{file}");
    }
    println!(
        "\n`{name}` depends on lipschitz-ac at {}.\nNext: cd {name} && cargo run  (proves the \
         bounds, then runs the closed loop), and cargo test.",
        lac.display()
    );
    Ok(())
}

/// A file's text for crate `name` depending on the checkout `lac`: the manifest's `{name}`,
/// `{path}` and `{version}`, the Rust files' `your_crate`.
fn fill(file: &str, text: &str, name: &str, lac: &Path) -> String {
    if file == "Cargo.toml" {
        text.replace("{name}", name)
            .replace("{path}", &toml_string(&lac.display().to_string()))
            .replace("{version}", env!("CARGO_PKG_VERSION"))
    } else {
        text.replace("your_crate", &name.replace('-', "_"))
    }
}

/// `Ok` for a name Cargo accepts for a new package that does not clash with lipschitz-ac's
/// own crates; else what would be right.
fn check_name(name: &str) -> Result<(), String> {
    let what = "a crate name: ASCII letters, digits, `-` and `_`, starting with a letter";
    let Some(first) = name.chars().next() else {
        return Err(format!("the name is empty: give {what}"));
    };
    if let Some(c) = name
        .chars()
        .find(|c| !(c.is_ascii_alphanumeric() || *c == '-' || *c == '_'))
    {
        return Err(format!("`{name}` has `{c}`: give {what}"));
    }
    if !first.is_ascii_alphabetic() {
        return Err(format!("`{name}` starts with `{first}`: give {what}"));
    }
    let lib = name.replace('-', "_");
    if RESERVED.contains(&lib.as_str()) {
        return Err(format!(
            "`{name}` is a Rust keyword or the name of a crate it would depend on: choose another"
        ));
    }
    Ok(())
}

/// Names a new crate cannot take: Rust's keywords, the standard crates and lipschitz-ac's.
const RESERVED: &[&str] = &[
    "as",
    "async",
    "await",
    "break",
    "const",
    "continue",
    "crate",
    "dyn",
    "else",
    "enum",
    "extern",
    "false",
    "fn",
    "for",
    "if",
    "impl",
    "in",
    "let",
    "loop",
    "match",
    "mod",
    "move",
    "mut",
    "pub",
    "ref",
    "return",
    "self",
    "static",
    "struct",
    "super",
    "trait",
    "true",
    "type",
    "unsafe",
    "use",
    "where",
    "while",
    "abstract",
    "become",
    "box",
    "do",
    "final",
    "gen",
    "macro",
    "override",
    "priv",
    "try",
    "typeof",
    "unsized",
    "virtual",
    "yield",
    "std",
    "core",
    "alloc",
    "proc_macro",
    "test",
    "lipschitz_ac",
    "lac_generator",
    "lac_macros",
    "lac_runtime",
    "lac_generated",
    "lac_verify",
];

/// The lipschitz-ac checkout to depend on, absolute: `given`, or the one this binary was
/// built from. It must hold the `lipschitz-ac` package.
fn checkout(given: Option<&Path>) -> Result<PathBuf, String> {
    let dir = given.unwrap_or(Path::new(env!("CARGO_MANIFEST_DIR")));
    let dir = std::path::absolute(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let manifest = std::fs::read_to_string(dir.join("Cargo.toml")).unwrap_or_default();
    if !manifest.contains("name = \"lipschitz-ac\"") {
        return Err(format!(
            "{} is not a lipschitz-ac checkout (no `lipschitz-ac` package in its Cargo.toml): \
             give the checkout's directory with --path",
            dir.display()
        ));
    }
    Ok(dir)
}

/// Whether `dir` is a directory with nothing in it.
fn is_empty_dir(dir: &Path) -> bool {
    std::fs::read_dir(dir).is_ok_and(|mut entries| entries.next().is_none())
}

/// `text` as a TOML basic string.
fn toml_string(text: &str) -> String {
    format!("\"{}\"", text.replace('\\', "\\\\").replace('"', "\\\""))
}

/// Writes `text` to `path`, creating its directory.
fn write(path: &Path, text: &str) -> Result<(), String> {
    if let Some(parent) = path.parent() {
        std::fs::create_dir_all(parent).map_err(|e| format!("{}: {e}", parent.display()))?;
    }
    std::fs::write(path, text).map_err(|e| format!("{}: {e}", path.display()))
}
