//! `lipgen init NAME`: a crate of the user's own in the style docs/guide.md recommends — the spec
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

/// The files of a crate around a spec of the user's own (`--spec`), by kind: closed loop, main,
/// tests.
const CONTROLLER_FILES: [&str; 3] = [
    include_str!("init/spec/controller_loop.rs"),
    include_str!("init/spec/controller_main.rs"),
    include_str!("init/spec/controller_tests.rs"),
];
const ROBOT_FILES: [&str; 3] = [
    include_str!("init/spec/robot_loop.rs"),
    include_str!("init/spec/robot_main.rs"),
    include_str!("init/spec/robot_tests.rs"),
];

/// What a crate around a user's spec is filled in with.
struct Own {
    /// The spec file's stem: `specs/{stem}.lac`, `$OUT_DIR/{stem}.rs`.
    stem: String,
    /// The spec's text.
    text: String,
    /// The controller's (or robot's) type name.
    ty: String,
    /// A robot: its joint count; `None` for a controller.
    joints: Option<usize>,
    /// A controller: its plant's state count.
    states: usize,
    /// Files to copy beside the spec (a robot's URDF): (path in the crate, source).
    extra: Vec<(PathBuf, PathBuf)>,
}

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
/// the checkout at `lac` (this binary's own when `None`): around the shaft of (53), or with
/// `spec`, around the user's own spec (a controller with a plant block, or a robot).
pub fn run(name: &str, lac: Option<&Path>, spec: Option<&Path>) -> Result<(), Refusal> {
    check_name(name).map_err(Refusal::Name)?;
    let lac = checkout(lac).map_err(Refusal::Other)?;
    let own = spec.map(own).transpose().map_err(Refusal::Other)?;
    let dir = Path::new(name);
    if dir.exists() && !is_empty_dir(dir) {
        return Err(Refusal::Exists(format!(
            "`{name}` already exists and is not empty: choose another name, or remove it first"
        )));
    }
    let files: Vec<(String, String)> = match &own {
        None => FILES
            .iter()
            .map(|(file, text)| (file.to_string(), fill(file, text, name, &lac)))
            .collect(),
        Some(own) => own_files(own, name, &lac),
    };
    for (file, text) in &files {
        write(&dir.join(file), text).map_err(Refusal::Other)?;
        println!("wrote {name}/{file}");
    }
    for (to, from) in own.iter().flat_map(|o| &o.extra) {
        let target = dir.join(to);
        if let Some(parent) = target.parent() {
            std::fs::create_dir_all(parent)
                .map_err(|e| Refusal::Other(format!("{}: {e}", parent.display())))?;
        }
        std::fs::copy(from, &target)
            .map_err(|e| Refusal::Other(format!("{}: {e}", from.display())))?;
        println!("wrote {name}/{}", to.display());
    }
    println!(
        "\n`{name}` depends on lipschitz-ac at {}.\nNext: cd {name} && cargo run  (proves the \
         bounds, then runs the closed loop), and cargo test.",
        lac.display()
    );
    Ok(())
}

/// Reads and compiles the user's spec: what its crate is filled in with, or why it cannot have
/// one.
fn own(spec: &Path) -> Result<Own, String> {
    let file = spec.display().to_string();
    let text = crate::read_source(spec)?;
    let stem = spec
        .file_stem()
        .map(|s| s.to_string_lossy().replace(['-', ' ', '.'], "_"))
        .filter(|s| !s.is_empty())
        .ok_or_else(|| format!("{file}: the spec file needs a name"))?;
    if lac_generator::robot::is_robot(&text) {
        let c = lac_generator::robot::compile_str(&file, &text).map_err(|d| d.to_string())?;
        let r = &c.robot;
        if let Some(j) = r.truth.iter().position(|v| !v.is_finite()) {
            return Err(format!(
                "{file}: the closed loop runs the arm at its `truth`, which gives no value for `{}`: add it",
                r.params[j].name
            ));
        }
        let mut extra = Vec::new();
        if let Some(urdf) = &r.urdf {
            let from = spec.parent().unwrap_or(Path::new(".")).join(urdf);
            let to = normalized(&Path::new("specs").join(urdf)).ok_or_else(|| {
                format!("{file}: its URDF `{urdf}` lies outside the spec's folder tree; put it beside the spec (or below) to make a crate of it")
            })?;
            extra.push((to, from));
        }
        return Ok(Own {
            stem,
            text,
            ty: r.name.to_string(),
            joints: Some(r.n),
            states: 0,
            extra,
        });
    }
    let c = lac_generator::compile_str(&file, &text).map_err(|d| d.to_string())?;
    let Some(plant) = &c.model.plant else {
        return Err(format!(
            "{file}: the crate simulates the closed loop on the spec's plant, and it has no `plant {{ … }}` block: add one (docs/guide.md, \"The error dynamics and the plant\")"
        ));
    };
    if c.model.real != lac_generator::model::Real::F64 {
        return Err(format!(
            "{file}: the crate's closed loop is in f64: remove `real f32;` (the board's f32 controller is `lipgen generate --real f32`)"
        ));
    }
    if let Some(j) = plant.theta.iter().position(|v| !v.is_finite()) {
        return Err(format!(
            "{file}: the plant gives no true value for `{}`: add it to the plant's `theta` item",
            c.model.params[j].name
        ));
    }
    Ok(Own {
        stem,
        text,
        ty: c.model.name.to_string(),
        joints: None,
        states: plant.states.len(),
        extra: Vec::new(),
    })
}

/// `path` with `.` and `..` resolved, if it stays inside (does not climb above its start).
fn normalized(path: &Path) -> Option<PathBuf> {
    let mut out = PathBuf::new();
    for part in path.components() {
        match part {
            std::path::Component::Normal(p) => out.push(p),
            std::path::Component::CurDir => {}
            std::path::Component::ParentDir => {
                if !out.pop() {
                    return None;
                }
            }
            _ => return None,
        }
    }
    Some(out)
}

/// The files of a crate around the user's spec.
fn own_files(own: &Own, name: &str, lac: &Path) -> Vec<(String, String)> {
    let lib_name = name.replace('-', "_");
    let spec = format!("specs/{}.lac", own.stem);
    let put = |text: &str| {
        text.replace("your_crate", &lib_name)
            .replace("YourType", &own.ty)
            .replace("your_spec", &own.stem)
            .replace("YOUR_STATES", &own.states.to_string())
            .replace("YOUR_JOINTS", &own.joints.unwrap_or(0).to_string())
            .replace("YOUR_DT", "2e-4")
    };
    let [closed_loop, main, tests] = match own.joints {
        Some(_) => ROBOT_FILES,
        None => CONTROLLER_FILES,
    };
    let mut manifest = fill("Cargo.toml", include_str!("init/Cargo.toml.in"), name, lac)
        .replace("specs/shaft.lac", &spec);
    if own.joints.is_some() {
        // The robot's emitted code names its vectors in nalgebra's types.
        manifest = manifest.replace(
            "[build-dependencies]",
            "nalgebra = { version = \"0.35\", default-features = false }\n\n[build-dependencies]",
        );
    }
    let shaft = |text: &str| {
        text.replace("specs/shaft.lac", &spec)
            .replace("/shaft.rs", &format!("/{}.rs", own.stem))
            .replace("shaft.rs", &format!("{}.rs", own.stem))
    };
    let test_file = if own.joints.is_some() {
        "tests/robot.rs"
    } else {
        "tests/controller.rs"
    };
    vec![
        ("Cargo.toml".into(), manifest),
        (".gitignore".into(), include_str!("init/gitignore").into()),
        (spec.clone(), own.text.clone()),
        ("build.rs".into(), shaft(include_str!("init/build.rs"))),
        (
            "src/lib.rs".into(),
            shaft(include_str!("init/lib.rs")).replace("closed loop on its plant", "closed loop"),
        ),
        ("src/closed_loop.rs".into(), put(closed_loop)),
        ("src/main.rs".into(), put(main)),
        (test_file.into(), put(tests)),
    ]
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
