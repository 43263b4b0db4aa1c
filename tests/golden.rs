//! The checked-in controllers in `generated/src/` (Rust; `_fixed` with fixed tuning),
//! `generated/c/` (C99, a header and a source each) and `generated/c/inline/` (C99
//! header-only) are exactly what the generator makes of `generated/specs/`. Edit a generated file by
//! hand and this fails; change a spec or the generator and regenerate with
//! `LAC_BLESS=1 cargo test --test golden`.

use std::path::{Path, PathBuf};

/// The specs checked in with fixed tuning too, as `src/{stem}_fixed.rs`, `c/{stem}_fixed.h`
/// and `.c`, and `c/inline/{stem}_fixed.h`: a controller's (gains, ε and the limit folded) and
/// a robot's (Λ, K_D and ε folded, the code robots had before those became fields).
const FIXED_TUNING: [&str; 2] = ["stribeck_53", "arm2_95"];

fn specs() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("generated/specs");
    let mut specs: Vec<PathBuf> = std::fs::read_dir(&dir)
        .expect("generated/specs exists")
        .map(|e| e.expect("readable entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == "lac"))
        .collect();
    specs.sort();
    specs
}

fn first_difference(a: &str, b: &str) -> String {
    for (i, (x, y)) in a.lines().zip(b.lines()).enumerate() {
        if x != y {
            return format!("line {}:\n  checked in: {x}\n  generated:  {y}", i + 1);
        }
    }
    format!(
        "lengths differ: {} vs {} lines",
        a.lines().count(),
        b.lines().count()
    )
}

#[test]
fn generated_controllers_are_fresh() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let bless = std::env::var_os("LAC_BLESS").is_some();
    let specs = specs();
    assert!(
        specs.len() >= 8,
        "expected the paper's §2 specs, found {}",
        specs.len()
    );
    let mut stale = Vec::new();
    for spec in &specs {
        let stem = spec.file_stem().unwrap().to_string_lossy().into_owned();
        let source = std::fs::read_to_string(spec).unwrap();
        // Named as from the workspace's root, as `lipgen generate generated/specs/….lac` and
        // rustc name files: the path the generated `SPEC` carries.
        let name = format!("generated/specs/{stem}.lac");
        let generated =
            lac_generator::generate_str(&name, &source).unwrap_or_else(|d| panic!("{d}"));
        let mut files = vec![(format!("src/{stem}.rs"), generated.code)];
        if FIXED_TUNING.contains(&stem.as_str()) {
            let options = lac_generator::Options {
                fixed_tuning: true,
                ..Default::default()
            };
            let fixed = lac_generator::generate_with(&name, &source, options)
                .unwrap_or_else(|d| panic!("{d}"));
            files.push((format!("src/{stem}_fixed.rs"), fixed.code));
        }
        let fixed = FIXED_TUNING.contains(&stem.as_str());
        for fixed_tuning in [false, true] {
            if fixed_tuning && !fixed {
                continue;
            }
            let base = if fixed_tuning {
                format!("{stem}_fixed")
            } else {
                stem.clone()
            };
            for (dir, header_only) in [("c", false), ("c/inline", true)] {
                let options = lac_generator::Options {
                    c_header_only: header_only,
                    fixed_tuning,
                    ..Default::default()
                };
                let c = lac_generator::generate_c(&name, &source, options, &base)
                    .unwrap_or_else(|d| panic!("{d}"));
                for (ext, text) in c.files() {
                    files.push((format!("{dir}/{base}.{ext}"), text.to_owned()));
                }
            }
        }
        for (path, code) in files {
            let target = root.join("generated").join(&path);
            let current = std::fs::read_to_string(&target).unwrap_or_default();
            if current != code {
                if bless {
                    std::fs::create_dir_all(target.parent().unwrap()).unwrap();
                    std::fs::write(&target, &code).unwrap();
                } else {
                    stale.push(format!(
                        "generated/{path} differs from its spec, {}",
                        first_difference(&current, &code)
                    ));
                }
            }
        }
    }
    assert!(
        stale.is_empty(),
        "{}\n\nregenerate with `LAC_BLESS=1 cargo test --test golden` (never edit generated files by hand)",
        stale.join("\n")
    );
}

#[test]
fn every_spec_is_a_module_of_the_generated_crate() {
    let lib =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("generated/src/lib.rs"))
            .unwrap();
    for spec in specs() {
        let stem = spec.file_stem().unwrap().to_string_lossy().into_owned();
        assert!(
            lib.contains(&format!("pub mod {stem};")),
            "generated/src/lib.rs lacks `pub mod {stem};`"
        );
    }
}
