//! `lipgen verify --format json`: the document parses, follows the reference's schema
//! (docs/reference.md), and agrees with the exit status; a refutation carries a counterexample
//! that violates the claim.

use std::process::Command;

use serde_json::Value;

fn verify_json(spec: &str) -> (Option<i32>, Value) {
    let out = Command::new(env!("CARGO_BIN_EXE_lipgen"))
        .args(["verify", "--format", "json", spec])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("lipgen runs");
    let doc = serde_json::from_slice(&out.stdout)
        .unwrap_or_else(|e| panic!("not JSON ({e}):\n{}", String::from_utf8_lossy(&out.stdout)));
    (out.status.code(), doc)
}

#[test]
fn a_proved_spec_gives_a_record_per_claim() {
    let (code, doc) = verify_json("generated/specs/stribeck_53.lac");
    assert_eq!(code, Some(0), "{doc:#}");
    assert_eq!(doc["name"], "StribeckShaft");
    let claims = doc["claims"].as_array().expect("claims");
    assert_eq!(doc["proved"].as_u64(), Some(claims.len() as u64));
    assert_eq!(
        (doc["refuted"].as_u64(), doc["unknown"].as_u64()),
        (Some(0), Some(0))
    );
    let names: Vec<&str> = claims.iter().map(|c| c["name"].as_str().unwrap()).collect();
    assert!(names.contains(&"stribeck.h[1].w"), "{names:?}");
    for c in claims {
        assert_eq!(c["verdict"], "proved", "{c:#}");
        assert!(
            ["z3", "intervals"].contains(&c["method"].as_str().unwrap()),
            "{c:#}"
        );
        assert!(c["line"].as_u64().unwrap() > 0 && c["time_ms"].as_f64().unwrap() >= 0.0);
        assert!(["derivative", "two-point"].contains(&c["form"].as_str().unwrap()));
    }
}

#[test]
fn a_refuted_claim_carries_its_counterexample() {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("verify_json");
    std::fs::create_dir_all(&dir).unwrap();
    let spec = dir.join("wrong.lac");
    // |∂f/∂a| = |cos(a·v)·v| reaches |v|: the bound 0.5·|v| is false.
    std::fs::write(
        &spec,
        "pub controller C { signals v; error e: rate 1; params a >= 0;\n    lipschitz nl: sin(a * v) bounds {a: 0.5 * abs(v)}; law sign; }\n",
    )
    .unwrap();
    let (code, doc) = verify_json(spec.to_str().unwrap());
    assert_eq!(code, Some(1), "{doc:#}");
    let claim = doc["claims"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["name"] == "nl.a")
        .expect("nl.a");
    assert_eq!(claim["verdict"], "refuted");
    let cx = &claim["counterexample"];
    let (v, lhs, rhs) = (
        cx["x"]["v"].as_f64().unwrap(),
        cx["lhs"].as_f64().unwrap(),
        cx["rhs"].as_f64().unwrap(),
    );
    assert!(lhs > rhs, "{cx:#}");
    assert_eq!(
        rhs,
        0.5 * v.abs()
            * (cx["theta_bar"]["a"].as_f64().unwrap() - cx["theta"]["a"].as_f64().unwrap()).abs(),
        "{cx:#}"
    );
    // The derivative form's claim: the derivative that was bounded, in the spec's names.
    if claim["form"] == "derivative" {
        let d = cx["derivative"].as_str().expect("the bounded derivative");
        assert!(d.contains("cos(") && d.contains("0.5·|v|"), "{d}");
    } else {
        assert!(cx["derivative"].is_null(), "{cx:#}");
    }
}
