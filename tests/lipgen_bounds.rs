//! `lipgen bounds` and the design warnings of `lipgen check`, as a new user meets them.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn lipgen(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_lipgen"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("lipgen runs")
}

fn spec_file(name: &str, text: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("lipgen_bounds");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

/// A positioning stage with a tanh presliding term written as a product: h(x, 0) = tanh(0) =
/// 0 and g(x, 0) = 0, so w₂ = 0 and θ̂ never moves — `check` says so at the term.
#[test]
fn a_still_estimate_is_warned_of_at_its_term() {
    let path = spec_file(
        "stage.lac",
        "pub controller Stage {\n    signals v;\n    error e: rate 2;\n    params a in [0, 2], b in [0, 50];\n    product presliding: [a] * [tanh(b * v)];\n    law smooth(eps = 0.01);\n}\n",
    );
    let out = lipgen(&["check", path.to_str().unwrap()]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    assert!(
        stderr.contains(
            "stage.lac:5:25: warning: the estimate θ̂_presliding of term `presliding` never moves"
        ),
        "{stderr}"
    );
}

/// The table: derived bounds with ∂f/∂θ, L, the verdict and the tightness; exit 0 when all
/// are proved, 1 when a declared one is refuted.
#[test]
fn the_bounds_table_shows_derived_bounds_proved_and_tight() {
    let path = spec_file(
        "presliding.lac",
        "pub controller Stage { signals v; error e: rate 1; params a in [0, 2], b >= 0;\n    lipschitz presliding: a * tanh(b * v); law sign; }\n",
    );
    let out = lipgen(&["bounds", path.to_str().unwrap()]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(0), "{stdout}");
    for line in [
        "presliding.b  [derived]",
        "    ∂f/∂θ = a·(v·(1 − tanh(b·v)²))",
        "    L     = 2·|v|",
        "tightness 1.00",
    ] {
        assert!(stdout.contains(line), "missing {line:?} in\n{stdout}");
    }
    let wrong = spec_file(
        "wrong.lac",
        "pub controller Stage { signals v; error e: rate 1; params a in [0, 2], b >= 0;\n    lipschitz presliding: a * tanh(b * v) bounds {a: 1, b: abs(v)}; law sign; }\n",
    );
    let out = lipgen(&["bounds", wrong.to_str().unwrap()]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(1), "{stdout}");
    assert!(
        stdout.contains("presliding.b  [declared]") && stdout.contains("REFUTED"),
        "{stdout}"
    );
}
