//! `--format json|junit` of `lipgen check`, `verify` and `simulate`: every JSON document has
//! exactly the members the reference's schema tables list (docs/reference.md), with their types; every JUnit report
//! is read by quick-junit (cargo-nextest's JUnit parser) and agrees with the same run in JSON —
//! counts, names, verdicts, counterexamples — and with the exit status.

use std::collections::BTreeSet;
use std::process::{Command, Output};

use quick_junit::{NonSuccessKind, Report, TestCaseStatus};
use serde_json::Value;

fn lipgen(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_lipgen"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("lipgen runs")
}

/// The JSON document on standard output and the exit status.
fn json(args: &[&str]) -> (Option<i32>, Value) {
    let out = lipgen(args);
    let doc = serde_json::from_slice(&out.stdout).unwrap_or_else(|e| {
        panic!(
            "not JSON ({e}):\n{}\n{}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        )
    });
    (out.status.code(), doc)
}

/// The JUnit report on standard output, as quick-junit reads it, and the exit status.
fn junit(args: &[&str]) -> (Option<i32>, Report, String) {
    let out = lipgen(args);
    let text = String::from_utf8(out.stdout).expect("UTF-8");
    let report =
        Report::deserialize_from_str(&text).unwrap_or_else(|e| panic!("not JUnit ({e}):\n{text}"));
    (out.status.code(), report, text)
}

// ---- the reference's schemas ----

/// A schema: each member's path (`claims[].name`) and its allowed types.
type Schema = Vec<(String, Vec<String>)>;

/// The table under the reference's heading `### `title``.
fn schema(title: &str) -> Schema {
    let reference = include_str!("../docs/reference.md");
    let heading = format!("\n### `{title}`\n");
    let at = reference
        .find(&heading)
        .unwrap_or_else(|| panic!("docs/reference.md has no {heading}"));
    let rows: Schema = reference[at + heading.len()..]
        .lines()
        .skip_while(|l| !l.starts_with('|'))
        .take_while(|l| l.starts_with('|'))
        .skip(2)
        .map(|row| {
            let cells: Vec<&str> = row.split(" | ").collect();
            let member = cells[0].trim_start_matches("| ").trim_matches('`');
            let types = cells[1].split(" or ").map(str::to_owned).collect();
            (member.to_owned(), types)
        })
        .collect();
    assert!(rows.len() > 5, "{title}: {rows:?}");
    rows
}

/// Whether `v` is of the schema type `ty`.
fn is(ty: &str, v: &Value) -> bool {
    let number = |v: &Value| {
        v.is_number()
            || v.as_str()
                .is_some_and(|s| s.parse::<f64>().is_ok_and(|x| !x.is_finite()))
    };
    match ty {
        "string" => v.is_string(),
        "integer" => v.is_u64() || v.is_i64(),
        "number" => number(v),
        "boolean" => v.is_boolean(),
        "null" => v.is_null(),
        "object" => v.is_object(),
        "array" => v.is_array(),
        "map of number" => v.as_object().is_some_and(|m| m.values().all(number)),
        lit if lit.starts_with('"') => v.as_str() == Some(lit.trim_matches('"')),
        other => panic!("the reference's schema has an unknown type `{other}`"),
    }
}

/// Every member of `v` at `path` (an object's members, an array's elements) against `schema`:
/// documented, of a documented type, and nothing documented and required left out.
fn conforms(schema: &Schema, path: &str, v: &Value) -> Result<(), String> {
    let types = |p: &str| schema.iter().find(|(m, _)| m == p).map(|(_, t)| t);
    match v {
        Value::Object(members)
            if types(path).is_none_or(|t| !t.iter().any(|t| t == "map of number")) =>
        {
            let prefix = if path.is_empty() {
                String::new()
            } else {
                format!("{path}.")
            };
            for (key, value) in members {
                let p = format!("{prefix}{key}");
                let t = types(&p).ok_or_else(|| format!("`{p}` is not in the schema"))?;
                if !t.iter().any(|t| is(t, value)) {
                    return Err(format!("`{p}` = {value} is not {}", t.join(" or ")));
                }
                conforms(schema, &p, value)?;
            }
            for (m, t) in schema {
                let child = m
                    .strip_prefix(&prefix)
                    .filter(|rest| !rest.contains(['.', '[']));
                if let Some(key) = child
                    && !members.contains_key(key)
                    && !t.iter().any(|t| t == "absent")
                {
                    return Err(format!("`{m}` is missing"));
                }
            }
            Ok(())
        }
        Value::Array(items) => {
            let p = format!("{path}[]");
            for item in items {
                if let Some(t) = types(&p)
                    && !t.iter().any(|t| is(t, item))
                {
                    return Err(format!("`{p}` = {item} is not {}", t.join(" or ")));
                }
                conforms(schema, &p, item)?;
            }
            Ok(())
        }
        _ => Ok(()),
    }
}

#[test]
fn the_schema_check_catches_extra_missing_and_mistyped_members() {
    let s = schema("lipgen check --format json");
    let good = serde_json::json!({
        "spec": "x.lac", "name": "C", "ok": true, "law": ["u = 0"], "derived": [],
        "warnings": [], "errors": [{"line": 1, "column": 2, "message": "m"}],
    });
    assert_eq!(conforms(&s, "", &good), Ok(()));
    let mut extra = good.clone();
    extra["extra"] = Value::Bool(true);
    assert!(conforms(&s, "", &extra).unwrap_err().contains("`extra`"));
    let mut missing = good.clone();
    missing.as_object_mut().unwrap().remove("ok");
    assert!(
        conforms(&s, "", &missing)
            .unwrap_err()
            .contains("`ok` is missing")
    );
    let mut mistyped = good.clone();
    mistyped["errors"][0]["line"] = Value::String("1".into());
    assert!(
        conforms(&s, "", &mistyped)
            .unwrap_err()
            .contains("errors[].line")
    );
    let mut nested = good;
    nested["errors"][0]["hint"] = Value::Null;
    assert!(
        conforms(&s, "", &nested)
            .unwrap_err()
            .contains("errors[].hint")
    );
}

#[test]
fn verify_json_has_exactly_the_documented_members() {
    let s = schema("lipgen verify --format json");
    for (spec, status) in [
        ("generated/specs/stribeck_53.lac", 0),
        ("tests/specs/half_bound.lac", 1),
    ] {
        let (code, doc) = json(&["verify", "--format", "json", spec]);
        assert_eq!(code, Some(status), "{doc:#}");
        conforms(&s, "", &doc).unwrap_or_else(|e| panic!("{spec}: {e}\n{doc:#}"));
    }
    let (code, doc) = json(&[
        "verify",
        "--format",
        "json",
        "--timeout-ms",
        "300",
        "tests/specs/unknown_bound.lac",
    ]);
    assert_eq!(code, Some(2), "{doc:#}");
    assert_eq!(doc["unknown"], 2);
    conforms(&s, "", &doc).unwrap_or_else(|e| panic!("{e}\n{doc:#}"));
}

#[test]
fn check_json_has_exactly_the_documented_members() {
    let s = schema("lipgen check --format json");
    let (code, good) = json(&["check", "--format", "json", "generated/specs/lp_34.lac"]);
    assert_eq!(code, Some(0), "{good:#}");
    conforms(&s, "", &good).unwrap_or_else(|e| panic!("{e}\n{good:#}"));
    assert_eq!(good["ok"], true);
    assert!(!good["law"].as_array().unwrap().is_empty(), "{good:#}");
    assert!(!good["derived"].as_array().unwrap().is_empty(), "{good:#}");

    let (code, bad) = json(&["check", "--format", "json", "tests/specs/mistakes.lac"]);
    assert_eq!(code, Some(1), "{bad:#}");
    conforms(&s, "", &bad).unwrap_or_else(|e| panic!("{e}\n{bad:#}"));
    let at: Vec<(u64, u64)> = bad["errors"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| (e["line"].as_u64().unwrap(), e["column"].as_u64().unwrap()))
        .collect();
    // Every mistake of the spec, at the places the human format shows them.
    assert_eq!(
        at,
        [(4, 19), (6, 21), (7, 21), (7, 31), (7, 36), (8, 22)],
        "{bad:#}"
    );
    assert_eq!(
        bad["errors"][2]["message"],
        "unknown parameter `fcc`; did you mean `fc`?"
    );
}

#[test]
fn simulate_json_has_exactly_the_documented_members() {
    let s = schema("lipgen simulate --format json");
    let (code, doc) = json(&[
        "simulate",
        "--format",
        "json",
        "generated/specs/stribeck_53.lac",
    ]);
    assert_eq!(code, Some(0), "{doc:#}");
    conforms(&s, "", &doc).unwrap_or_else(|e| panic!("{e}\n{doc:#}"));
    assert_eq!(doc["kind"], "controller");
    assert_eq!(doc["samples"], 20_000, "{doc:#}");
    // The README's run: e enters |e| ≤ 0.05 at t ≈ 3.377 s.
    let entered = doc["band"]["entered_at"].as_f64().unwrap();
    assert!((entered - 3.377).abs() < 5e-4, "{doc:#}");
    assert_eq!(doc["theta"]["fs"], 3.5);

    let (code, arm) = json(&[
        "simulate",
        "--format",
        "json",
        "--time",
        "0.5",
        "generated/specs/arm2_95.lac",
    ]);
    assert_eq!(code, Some(0), "{arm:#}");
    conforms(&s, "", &arm).unwrap_or_else(|e| panic!("{e}\n{arm:#}"));
    assert_eq!(arm["kind"], "robot");
    assert_eq!(arm["joints"].as_array().unwrap().len(), 2, "{arm:#}");
    assert!(arm["diverged"].is_null(), "{arm:#}");
}

// ---- JUnit ----

/// The case of each claim: (name, status) in report order, with the one suite's checks.
fn claims_of(report: &Report, spec: &str, name: &str) -> Vec<(String, TestCaseStatus)> {
    assert_eq!(report.test_suites.len(), 1);
    let suite = &report.test_suites[0];
    assert_eq!(suite.name.as_str(), name);
    assert_eq!(suite.tests, suite.test_cases.len());
    assert_eq!(report.tests, suite.tests);
    let counted = |k: NonSuccessKind| {
        suite
            .test_cases
            .iter()
            .filter(|c| matches!(&c.status, TestCaseStatus::NonSuccess { kind, .. } if *kind == k))
            .count()
    };
    assert_eq!(suite.failures, counted(NonSuccessKind::Failure));
    assert_eq!(suite.errors, counted(NonSuccessKind::Error));
    assert_eq!(
        (report.failures, report.errors),
        (suite.failures, suite.errors)
    );
    let sum: f64 = suite
        .test_cases
        .iter()
        .map(|c| c.time.expect("every case has a time").as_secs_f64())
        .sum();
    let total = suite.time.expect("the suite has a time").as_secs_f64();
    assert!(
        (sum - total).abs() <= 1e-3 * (suite.tests as f64 + 1.0),
        "{sum} vs {total}"
    );
    suite
        .test_cases
        .iter()
        .map(|c| {
            assert_eq!(c.classname.as_deref(), Some(spec));
            (c.name.to_string(), c.status.clone())
        })
        .collect()
}

#[test]
fn verify_junit_of_a_proved_spec_passes_every_claim_the_json_lists() {
    let spec = "generated/specs/stribeck_53.lac";
    let (_, doc) = json(&["verify", "--format", "json", spec]);
    let (code, report, _) = junit(&["verify", "--format", "junit", spec]);
    assert_eq!(code, Some(0));
    let cases = claims_of(&report, spec, "StribeckShaft");
    let names: Vec<&str> = cases.iter().map(|(n, _)| n.as_str()).collect();
    let expected: Vec<&str> = doc["claims"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["name"].as_str().unwrap())
        .collect();
    assert_eq!(names, expected);
    assert_eq!(names.len(), 6);
    assert!(
        cases
            .iter()
            .all(|(_, s)| matches!(s, TestCaseStatus::Success { .. }))
    );
    assert_eq!((report.failures, report.errors), (0, 0));
}

/// `name = value` pairs of an assignment `v = 1.5, w = 2, w̄ = 0`.
fn assignment(text: &str) -> Vec<(String, f64)> {
    text.split(", ")
        .map(|item| {
            let (n, v) = item.split_once(" = ").expect("name = value");
            (n.to_owned(), v.parse().expect("a number"))
        })
        .collect()
}

#[test]
fn verify_junit_fails_each_refuted_claim_with_the_jsons_counterexample() {
    let spec = "tests/specs/half_bound.lac";
    let (_, doc) = json(&["verify", "--format", "json", spec]);
    let (code, report, _) = junit(&["verify", "--format", "junit", spec]);
    assert_eq!(code, Some(1));
    let cases = claims_of(&report, spec, "Half");
    assert_eq!(report.failures, 2);
    assert_eq!(report.errors, 0);
    let claims = doc["claims"].as_array().unwrap();
    assert_eq!(cases.len(), claims.len());
    for ((name, status), claim) in cases.iter().zip(claims) {
        assert_eq!(name, claim["name"].as_str().unwrap());
        let refuted = claim["verdict"] == "refuted";
        let TestCaseStatus::NonSuccess {
            kind,
            message,
            ty,
            description,
            ..
        } = status
        else {
            assert!(!refuted, "{name} passed but was refuted");
            continue;
        };
        assert!(refuted, "{name}: {status:?}");
        assert_eq!(*kind, NonSuccessKind::Failure);
        assert_eq!(ty.as_deref(), Some("refuted"));
        let message = message.as_deref().unwrap();
        let prefix = format!(
            "bound `{name}` is refuted: {} fails at ",
            claim["counterexample"]["checked"].as_str().unwrap()
        );
        let point = message
            .strip_prefix(&prefix)
            .unwrap_or_else(|| panic!("{message}"));
        // The point is the JSON counterexample's: the variables the claim uses, exactly.
        let cx = &claim["counterexample"];
        let mut want: Vec<(String, f64)> = Vec::new();
        for (member, suffix) in [("x", ""), ("theta", ""), ("theta_bar", "\u{304}")] {
            for (n, v) in cx[member].as_object().unwrap() {
                want.push((format!("{n}{suffix}"), v.as_f64().unwrap()));
            }
        }
        let got = assignment(point);
        let set = |v: &[(String, f64)]| v.iter().map(|(n, _)| n.clone()).collect::<BTreeSet<_>>();
        assert_eq!(set(&got), set(&want), "{message}");
        for (n, v) in &want {
            assert!(got.contains(&(n.clone(), *v)), "{n} = {v} not in {message}");
        }
        let text = description.as_deref().expect("the counterexample's text");
        let at = format!("{spec}:{}:{}: ", claim["line"], claim["column"]);
        assert!(text.starts_with(&at), "{text}");
        match cx["derivative"].as_str() {
            Some(d) => assert!(
                text.contains(&format!("the derivative bounded: {d}")),
                "{text}"
            ),
            None => assert!(!text.contains("derivative bounded"), "{text}"),
        }
    }
    // The refuted ones are the h bounds `tests/lipgen.rs` expects.
    let failed: Vec<&str> = cases
        .iter()
        .filter(|(_, s)| !matches!(s, TestCaseStatus::Success { .. }))
        .map(|(n, _)| n.as_str())
        .collect();
    assert_eq!(failed, ["stribeck.h[0].w", "stribeck.h[1].w"]);
}

#[test]
fn verify_junit_never_passes_an_unknown_claim_even_when_allowed() {
    let spec = "tests/specs/unknown_bound.lac";
    for (flags, status) in [(&[][..], 2), (&["--allow-unknown"][..], 0)] {
        let mut args = vec!["verify", "--format", "junit", "--timeout-ms", "300", spec];
        args.extend(flags);
        let (code, report, _) = junit(&args);
        assert_eq!(code, Some(status), "{flags:?}");
        let cases = claims_of(&report, spec, "Undecided");
        assert_eq!(cases.len(), 2);
        assert_eq!((report.failures, report.errors), (0, 2));
        for (name, s) in &cases {
            let TestCaseStatus::NonSuccess {
                kind, ty, message, ..
            } = s
            else {
                panic!("{name} passed, but it is unknown");
            };
            assert_eq!(
                (*kind, ty.as_deref()),
                (NonSuccessKind::Error, Some("unknown"))
            );
            let message = message.as_deref().unwrap();
            assert!(
                message.starts_with(&format!(
                    "bound `{name}` is unknown, neither proved nor refuted: "
                )),
                "{message}"
            );
        }
    }
}

#[test]
fn check_junit_is_one_case_failed_with_every_mistake() {
    let (code, report, _) = junit(&["check", "--format", "junit", "generated/specs/lp_34.lac"]);
    assert_eq!(code, Some(0));
    let case = &report.test_suites[0].test_cases[0];
    assert_eq!(case.name.as_str(), "compiles");
    assert!(matches!(case.status, TestCaseStatus::Success { .. }));

    let spec = "tests/specs/mistakes.lac";
    let (code, report, _) = junit(&["check", "--format", "junit", spec]);
    assert_eq!(code, Some(1));
    assert_eq!((report.tests, report.failures, report.errors), (1, 1, 0));
    let TestCaseStatus::NonSuccess {
        message,
        description,
        ..
    } = &report.test_suites[0].test_cases[0].status
    else {
        panic!("a spec with mistakes passed");
    };
    assert_eq!(
        message.as_deref(),
        Some("6 errors in tests/specs/mistakes.lac")
    );
    let text = description.as_deref().unwrap();
    assert!(
        text.contains("unknown parameter `fcc`") && text.contains("help: did you mean `fc`?"),
        "{text}"
    );
}

#[test]
fn simulate_junit_fails_the_band_case_of_a_run_too_short_to_enter_it() {
    let spec = "generated/specs/stribeck_53.lac";
    let status = |args: &[&str]| {
        let mut all = vec!["simulate", "--format", "junit", spec];
        all.extend(args);
        let (code, report, _) = junit(&all);
        assert_eq!(code, Some(0), "a run that completes exits 0");
        let suite = &report.test_suites[0];
        assert_eq!(suite.name.as_str(), "StribeckShaft");
        suite
            .test_cases
            .iter()
            .map(|c| {
                let failed = match &c.status {
                    TestCaseStatus::NonSuccess { ty, .. } => ty.as_deref().map(str::to_owned),
                    _ => None,
                };
                (c.name.to_string(), failed)
            })
            .collect::<Vec<_>>()
    };
    let finite = ("the loop stays finite".to_owned(), None);
    // The README's run enters the band at t ≈ 3.4 s; one of 2 s does not.
    assert_eq!(
        status(&[]),
        [finite.clone(), ("e enters |e| ≤ ε = 0.05".into(), None)]
    );
    assert_eq!(
        status(&["--time", "2"]),
        [
            finite,
            ("e enters |e| ≤ ε = 0.05".into(), Some("band".into()))
        ]
    );
}

#[test]
fn verify_dt_adds_the_sampled_check_in_both_formats() {
    let spec = "generated/specs/stribeck_53.lac";
    let args = |format| {
        [
            "verify",
            "--format",
            format,
            "--progress",
            "never",
            "--dt",
            "0.001",
            spec,
        ]
    };
    let (code, doc) = json(&args("json"));
    assert_eq!(code, Some(0), "{doc:#}");
    conforms(&schema("lipgen verify --format json"), "", &doc)
        .unwrap_or_else(|e| panic!("{e}\n{doc:#}"));
    assert_eq!(doc["sampled"]["passed"], true, "{doc:#}");
    let scenarios: Vec<&str> = doc["sampled"]["scenarios"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["scenario"].as_str().unwrap())
        .collect();
    let (code, report, _) = junit(&args("junit"));
    assert_eq!(code, Some(0));
    assert_eq!(report.test_suites.len(), 2);
    let sampled = &report.test_suites[1];
    assert_eq!(
        sampled.name.as_str(),
        "StribeckShaft: sampled-data check at T = 0.001 s"
    );
    let names: Vec<&str> = sampled.test_cases.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(names, scenarios);
    assert_eq!((sampled.failures, sampled.errors), (0, 0));
    assert_eq!(report.tests, 6 + scenarios.len());
}

#[test]
fn an_unknown_format_is_a_command_line_mistake() {
    for cmd in ["check", "verify", "simulate"] {
        let out = lipgen(&[cmd, "--format", "xml", "generated/specs/stribeck_53.lac"]);
        assert_eq!(out.status.code(), Some(64), "{cmd}");
        assert!(out.stdout.is_empty(), "{cmd}: nothing on standard output");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains("'xml'") && err.contains("junit"),
            "{cmd}: {err}"
        );
    }
}
