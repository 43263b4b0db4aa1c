//! A crate that depends on the `lipschitz-ac` façade alone, with its default features:
//! `lipschitz_ac::controller! { … }` compiles and computes what the checked-in (53) computes,
//! and its dependency tree (`cargo tree -e normal`) has no z3, clap or plotters — the tree the
//! guide shows (docs/guide.md, "Three ways in"). A real offline Cargo build of a scratch crate,
//! in the target directory the user-crate tests share. And each opt-in feature of the façade
//! pulls in what the guide's feature table says (`cargo tree` of the façade with that feature
//! alone).

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The scratch crate's manifest: the façade by path, default features.
fn manifest(root: &Path) -> String {
    format!(
        "[package]\nname = \"facade-only\"\nversion = \"0.1.0\"\nedition = \"2024\"\n\n\
         [dependencies]\nlipschitz-ac = {{ path = {:?} }}\n\n[workspace]\n",
        root.display().to_string()
    )
}

/// Its `main`: (53) through the macro, one step printed at round-trip precision.
fn main_rs() -> String {
    format!(
        "lipschitz_ac::controller! {{\n{}\n}}\n\nfn main() {{\n    let mut c = StribeckShaft::new();\n    println!(\"{{}}\", c.step(0.3, 0.2, 1e-3));\n}}\n",
        include_str!("../generated/specs/stribeck_53.lac")
    )
}

/// `cargo ARGS --offline` in `dir`, with the shared target directory.
fn cargo(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO"))
        .args(args)
        .arg("--offline")
        .current_dir(dir)
        .env("CARGO_TARGET_DIR", shared_target())
        .output()
        .expect("cargo runs")
}

/// The target directory of the scratch crates, under this workspace's.
fn shared_target() -> PathBuf {
    Path::new(env!("CARGO_TARGET_TMPDIR")).join("user-crates")
}

/// The guide's `cargo tree` of the scratch crate ("Three ways in").
fn guide_tree() -> &'static str {
    let guide = include_str!("../docs/guide.md");
    let start = guide
        .find("```text\nfacade-only v")
        .expect("the guide shows the tree")
        + "```text\n".len();
    let len = guide[start..].find("```").expect("the block ends");
    &guide[start..start + len]
}

#[test]
fn the_macro_compiles_from_the_facade_alone_without_z3() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("facade-only");
    std::fs::create_dir_all(dir.join("src")).unwrap();
    std::fs::write(dir.join("Cargo.toml"), manifest(root)).unwrap();
    std::fs::write(dir.join("src/main.rs"), main_rs()).unwrap();
    // The workspace's versions, so the shared target directory is reused.
    std::fs::copy(root.join("Cargo.lock"), dir.join("Cargo.lock")).unwrap();

    let run = cargo(&dir, &["run", "--quiet"]);
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(run.status.success(), "the scratch crate fails:\n{stderr}");
    let u: f64 = String::from_utf8_lossy(&run.stdout).trim().parse().unwrap();
    let expected = lac_generated::stribeck_53::StribeckShaft::new().step(0.3, 0.2, 1e-3);
    assert_eq!(
        u, expected,
        "the macro's (53) and the checked-in one differ"
    );

    let tree = cargo(&dir, &["tree", "-e", "normal"]);
    assert!(tree.status.success());
    let tree = String::from_utf8_lossy(&tree.stdout);
    for needed in ["lipschitz-ac v", "lac-runtime v", "lac-macros v", "libm v"] {
        assert!(tree.contains(needed), "`{needed}` is missing from\n{tree}");
    }
    for absent in ["z3", "clap", "plotters", "lac-verify", "serde_json"] {
        assert!(!tree.contains(absent), "`{absent}` is in the tree:\n{tree}");
    }
    // The scratch directory is inside the checkout: replace it first.
    let shown = tree
        .replace(&dir.display().to_string(), "/path/to/facade-only")
        .replace(&root.display().to_string(), "/path/to/lipschitz-ac");
    assert_eq!(
        shown.trim_end(),
        guide_tree().trim_end(),
        "the guide's tree is not this one: update it"
    );
}

/// The crates the guide's feature table speaks of ("pulls in").
const WATCHED: [&str; 7] = [
    "z3",
    "proptest",
    "clap",
    "plotters",
    "serde_json",
    "syn",
    "prettyplease",
];

/// The guide's feature table: (feature, its "pulls in" cell).
fn guide_features() -> Vec<(String, String)> {
    let guide = include_str!("../docs/guide.md");
    let start = guide
        .find("| feature | gives | pulls in |")
        .expect("the guide has the feature table");
    guide[start..]
        .lines()
        .skip(2)
        .take_while(|l| l.starts_with('|'))
        .map(|row| {
            let cells: Vec<&str> = row.split('|').map(str::trim).collect();
            let name = cells[1].trim_matches('`');
            let name = name.split(['`', ' ']).next().unwrap_or(name);
            (name.to_string(), cells[3].to_string())
        })
        .collect()
}

/// The watched crates the table says `feature` pulls in, through the features its cell names.
fn said(feature: &str, table: &[(String, String)]) -> BTreeSet<&'static str> {
    let (_, cell) = table
        .iter()
        .find(|(f, _)| f == feature)
        .unwrap_or_else(|| panic!("the guide's feature table has no row `{feature}`"));
    let words: Vec<&str> = cell
        .split(|c: char| !(c.is_alphanumeric() || c == '_'))
        .collect();
    let mut crates: BTreeSet<&str> = WATCHED.into_iter().filter(|c| words.contains(c)).collect();
    for (other, _) in table {
        if other != feature && cell.contains(&format!("`{other}`")) {
            crates.extend(said(other, table));
        }
    }
    crates
}

#[test]
fn each_opt_in_feature_pulls_in_what_the_guide_says() {
    let table = guide_features();
    for feature in ["generator", "verify", "cli"] {
        let tree = Command::new(env!("CARGO"))
            .args([
                "tree",
                "-p",
                "lipschitz-ac",
                "-e",
                "normal",
                "--prefix",
                "none",
            ])
            .args(["--no-default-features", "--features", feature, "--offline"])
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .output()
            .expect("cargo runs");
        assert!(
            tree.status.success(),
            "{}",
            String::from_utf8_lossy(&tree.stderr)
        );
        let tree = String::from_utf8_lossy(&tree.stdout);
        let found: BTreeSet<&str> = WATCHED
            .into_iter()
            .filter(|c| tree.lines().any(|l| l.split(' ').next() == Some(*c)))
            .collect();
        assert_eq!(
            found,
            said(feature, &table),
            "feature `{feature}`: `cargo tree` (left) and the guide's feature table, \"Three ways \
             in\" (right), disagree: update the table or the features"
        );
    }
}
