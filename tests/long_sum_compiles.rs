//! The controller of a 10 000-term flat sum is generated, compiled by rustc in a crate of its own
//! (depending on lac-runtime only, as generated code does) and run. It needs a nested cargo
//! build (about 35 s), so it is ignored by default: `cargo test --test long_sum_compiles --
//! --ignored`. The default suite generates and parses a 2 000-term sum
//! (`generator/tests/long_sums.rs`).

use std::path::Path;
use std::process::Command;

fn spec(terms: usize) -> String {
    let f: Vec<String> = (1..=terms).map(|k| format!("{k} * v")).collect();
    format!(
        "pub controller Long {{ signals v; error e: rate 1; params a init 2;
            linear a * ({});
            law sign; }}",
        f.join(" + ")
    )
}

#[test]
#[ignore = "a nested cargo build of about 35 s: run with -- --ignored"]
fn a_ten_thousand_term_sum_compiles_and_runs() {
    let code = lac_generator::generate_str("long.lac", &spec(10_000))
        .unwrap_or_else(|d| panic!("{d}"))
        .code;
    let dir = std::env::temp_dir().join(format!("lac-long-sum-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("src")).unwrap();
    let runtime = Path::new(env!("CARGO_MANIFEST_DIR")).join("generator/runtime");
    std::fs::write(
        dir.join("Cargo.toml"),
        format!(
            "[package]\nname = \"long-sum\"\nversion = \"0.1.0\"\nedition = \"2024\"\n\n\
             [dependencies]\nlac-runtime = {{ path = {:?} }}\n\n[workspace]\n",
            runtime.display().to_string()
        ),
    )
    .unwrap();
    std::fs::write(dir.join("src/long.rs"), code).unwrap();
    // u = −â·φ with â = 2 and φ = Σ k·v = 50 005 000·v at v = 1 (e = 0: no switched term).
    std::fs::write(
        dir.join("src/main.rs"),
        "#[allow(dead_code)]\nmod long;\nfn main() { print!(\"{}\", long::Long::new().control(1.0, 0.0)); }\n",
    )
    .unwrap();
    let out = Command::new(env!("CARGO"))
        .args(["run", "--quiet", "--release", "--offline"])
        .current_dir(&dir)
        .output()
        .expect("cargo runs");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}\n{stdout}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(stdout.trim().parse::<f64>().unwrap(), -2.0 * 50_005_000.0);
    std::fs::remove_dir_all(&dir).ok();
}
