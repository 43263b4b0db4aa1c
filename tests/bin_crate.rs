//! Generated code in a user's binary crate, included as the `build.rs` path does (`include!`
//! in a private module) and used only through `new` and `step`: it builds with
//! `RUSTFLAGS=-D warnings` (dead code included). A real Cargo build of a scratch crate that
//! depends on lac-runtime by path, offline.

use std::path::Path;
use std::process::Command;

#[test]
fn a_binary_crate_using_only_step_builds_without_warnings() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("bin-crate");
    std::fs::create_dir_all(dir.join("src")).unwrap();
    let runtime = root.join("generator/runtime");
    std::fs::write(
        dir.join("Cargo.toml"),
        format!(
            "[package]\nname = \"bin-crate\"\nversion = \"0.1.0\"\nedition = \"2024\"\n\n[dependencies]\nlac-runtime = {{ path = {:?} }}\n\n[workspace]\n",
            runtime.display().to_string()
        ),
    )
    .unwrap();
    let shaft = root.join("generated/src/stribeck_53.rs");
    std::fs::write(
        dir.join("src/main.rs"),
        format!(
            "mod shaft {{\n    include!({:?});\n}}\n\nfn main() {{\n    let mut c = shaft::StribeckShaft::new();\n    println!(\"{{}}\", c.step(0.1, 0.2, 1e-3));\n}}\n",
            shaft.display().to_string()
        ),
    )
    .unwrap();
    let out = Command::new(env!("CARGO"))
        .args(["build", "--offline", "--quiet"])
        .current_dir(&dir)
        .env("RUSTFLAGS", "-D warnings")
        .env("CARGO_TARGET_DIR", dir.join("target"))
        .output()
        .expect("cargo runs");
    assert!(
        out.status.success(),
        "the scratch crate does not build warning-free:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
}
