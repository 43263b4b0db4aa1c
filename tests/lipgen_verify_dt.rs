//! `lipgen verify SPEC --dt T`: the sampled-data check after the proofs — the verdict at T, the
//! largest period that passes beside the predicted one, the ε to write when T fails, and exit
//! status 1 when it fails, in the human format and in `--format json`. On the Stribeck shaft,
//! whose loop is cheap to run; the 2-DOF arm's check (a minute in a debug build) is the library
//! test `verify/tests/sampled.rs`.

use std::process::Command;

fn verify_dt(spec: &str, dt: &str, extra: &[&str]) -> (Option<i32>, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_lipgen"))
        .args(["verify", spec, "--dt", dt, "--progress", "never"])
        .args(extra)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("lipgen runs");
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
    )
}

#[test]
fn a_period_the_shaft_tolerates_passes_and_exits_0() {
    let (code, out) = verify_dt("generated/specs/stribeck_53.lac", "0.001", &["--max-dt"]);
    assert_eq!(code, Some(0), "{out}");
    assert!(out.contains("the loop passes at 1 ms"), "{out}");
    assert!(out.contains("largest period that passes: "), "{out}");
    assert!(out.contains("predicted "), "{out}");
    assert!(!out.contains("suggestion"), "{out}");
}

#[test]
fn a_period_the_shaft_does_not_tolerate_fails_with_the_eps_to_write() {
    let (code, out) = verify_dt("generated/specs/stribeck_53.lac", "0.2", &[]);
    assert_eq!(code, Some(1), "{out}");
    assert!(out.contains("FAILS:  the plant block's own"), "{out}");
    assert!(out.contains("the loop fails at 0.2 s"), "{out}");
    assert!(out.contains("largest period that passes: 0.10"), "{out}");
    assert!(
        out.contains("change generated/specs/stribeck_53.lac:12\n        law smooth(eps = 0.05);"),
        "{out}"
    );
    assert!(out.contains("to\n        law smooth(eps = 0.17);"), "{out}");
}

#[test]
fn json_carries_the_sampled_check_and_its_status() {
    let (code, out) = verify_dt(
        "generated/specs/stribeck_53.lac",
        "0.2",
        &["--format", "json"],
    );
    assert_eq!(code, Some(1), "the loop fails at 0.2 s: {out}");
    let doc: serde_json::Value = serde_json::from_str(&out).expect("one JSON document");
    assert_eq!(doc["refuted"], 0, "{doc}");
    let s = &doc["sampled"];
    assert_eq!(s["dt"], 0.2);
    assert_eq!(s["passed"], false);
    assert_eq!(s["scenarios"][0]["passed"], false, "{s}");
    assert!(s["scenarios"][0]["failure"].is_string(), "{s}");
    let largest = s["largest_passing_dt"].as_f64().expect("a number");
    let failing = s["smallest_failing_dt"].as_f64().expect("a number");
    assert!(
        (0.1..0.11).contains(&largest) && failing > largest && failing <= 1.03 * largest,
        "{s}"
    );
    assert!(s["predicted_dt"].as_f64().is_some_and(|p| p > 0.0), "{s}");
    assert_eq!(s["suggestion"]["line"], 12, "{s}");
    assert_eq!(s["suggestion"]["replace"], "law smooth(eps = 0.05);");
    assert_eq!(s["suggestion"]["with"], "law smooth(eps = 0.17);");
    assert_eq!(s["suggestion"]["eps"][0], 0.17);
    // A period it tolerates: exit 0, no search unless asked, no suggestion.
    let (code, out) = verify_dt(
        "generated/specs/stribeck_53.lac",
        "0.001",
        &["--format", "json"],
    );
    assert_eq!(code, Some(0), "{out}");
    let doc: serde_json::Value = serde_json::from_str(&out).expect("one JSON document");
    let s = &doc["sampled"];
    assert_eq!(s["passed"], true, "{s}");
    assert_eq!(s["searched"], false, "{s}");
    assert!(
        s["largest_passing_dt"].is_null() && s["suggestion"].is_null(),
        "{s}"
    );
}

#[test]
fn no_search_checks_at_the_period_only() {
    let (code, out) = verify_dt("generated/specs/stribeck_53.lac", "0.2", &["--no-search"]);
    assert_eq!(code, Some(1), "the loop fails at 0.2 s: {out}");
    assert!(out.contains("the loop fails at 0.2 s"), "{out}");
    assert!(
        !out.contains("largest period")
            && !out.contains("predicted")
            && !out.contains("suggestion"),
        "{out}"
    );
    let (code, out) = verify_dt(
        "generated/specs/stribeck_53.lac",
        "0.2",
        &["--no-search", "--format", "json"],
    );
    assert_eq!(code, Some(1), "{out}");
    let doc: serde_json::Value = serde_json::from_str(&out).expect("one JSON document");
    let s = &doc["sampled"];
    assert_eq!(s["passed"], false, "{s}");
    assert_eq!(s["searched"], false, "{s}");
    assert!(
        s["predicted_dt"].is_null() && s["suggestion"].is_null(),
        "{s}"
    );
    // --no-search and --max-dt ask for opposite things.
    let (code, _) = verify_dt(
        "generated/specs/stribeck_53.lac",
        "0.2",
        &["--no-search", "--max-dt"],
    );
    assert_eq!(code, Some(64), "a usage mistake");
}

#[test]
fn a_robots_failing_period_names_the_knob_of_its_fastest_mode() {
    let spec = "verify/tests/specs/joint1_95.lac";
    let (code, out) = verify_dt(spec, "0.001", &["--no-search"]);
    assert_eq!(code, Some(1), "the joint's ε = 0.05 fails at 1 ms: {out}");
    // Inside the band the boundary layer's slope, the robust gain over ε, dwarfs K_D = 10.
    assert!(
        out.contains("    fastest mode: ε on joint 1 (the boundary layer's slope, "),
        "{out}"
    );
    assert!(out.contains(" against λ_min(H) = "), "{out}");
    let (code, out) = verify_dt(spec, "0.001", &["--no-search", "--format", "json"]);
    assert_eq!(code, Some(1), "{out}");
    let doc: serde_json::Value = serde_json::from_str(&out).expect("one JSON document");
    let m = &doc["sampled"]["fastest_mode"];
    assert_eq!(m["joint"], 1, "{m}");
    assert_eq!(m["knob"], "eps", "{m}");
    assert_eq!(m["kd"], 10.0, "{m}");
    // H = a1 = 0.05, scaled by 0.8–1.25 in the perturbed scenarios.
    let h = m["lambda_min_h"].as_f64().expect("a number");
    assert!((0.04..=0.0625).contains(&h), "{m}");
    assert!(m["gain"].as_f64().unwrap() > 10.0, "{m}");
}

/// A chain (§3): (57) at 1 ms fails (docs/backstepping.md: its loop is too stiff for a 1 ms
/// hold) with the scenario that broke the bound, and exits 1 — checked at the period alone, as
/// the search below it runs whole 20 s scenarios at 0.1 ms.
#[test]
fn a_chain_sampled_too_slowly_fails_and_exits_1() {
    let (code, out) = verify_dt("generated/specs/backstep_57.lac", "0.001", &["--no-search"]);
    assert_eq!(code, Some(1), "{out}");
    assert!(out.contains("2 proved, 0 refuted, 0 unknown"), "{out}");
    assert!(out.contains("    passes: x(0) = (1.000, 0.000)"), "{out}");
    assert!(out.contains("    FAILS:  x(0) = "), "{out}");
    assert!(out.contains("the loop fails at 1 ms"), "{out}");
    assert!(!out.contains("largest period"), "{out}");
}
