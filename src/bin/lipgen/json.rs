//! `lipgen verify --format json`: one JSON document for CI, on standard output once every
//! claim is decided; the exit status is the human format's. The schema (README,
//! "Verification"):
//!
//! ```text
//! { "spec": file, "name": controller or robot,
//!   "proved": n, "refuted": n, "unknown": n,
//!   "claims": [ { "name", "line", "column", "claim" (the inequality in words),
//!                 "form": "derivative" | "two-point", "method": "z3" | "intervals" |
//!                 "search" | null, "time_ms", "verdict": "proved" | "refuted" | "unknown",
//!                 "why": reason (unknown only),
//!                 "counterexample": { "x": {name: value}, "theta": {…}, "theta_bar": {…},
//!                                     "lhs", "rhs", "note", "derivative" } (refuted only) } ],
//!   "sampled": (with --dt only) { "dt", "passed",
//!               "scenarios": [ { "scenario", "passed", "failure", "k_eff" } ],
//!               "searched", "largest_passing_dt", "smallest_failing_dt", "predicted_dt",
//!               "suggestion": { "eps": [..], "line", "replace", "with" } or null } }
//! ```
//!
//! With `--dt`, a loop that fails at T makes the status 1, as in the human format.
//!
//! Numbers are f64 at round-trip precision; a non-finite one is written as a string.

use std::path::Path;

use lac_verify::claim::Form;
use lac_verify::prove::{Budget, Counterexample, Outcome, Verdict, check, problem};
use serde_json::{Map, Value, json};

use super::{DeployArgs, ProofArgs, Status, conclude, read_source, sampled, with_sampled_spec};

/// Decides every claim (and with `--dt` runs the sampled-data check) and prints the document;
/// the status as `verify`'s.
pub fn verify(spec: &Path, args: &ProofArgs, deploy: &DeployArgs) -> Result<Status, String> {
    let source = read_source(spec)?;
    let file = spec.display().to_string();
    let (name, pb) = problem(&file, &source).map_err(|d| d.to_string())?;
    let budget = Budget {
        z3_timeout_ms: args.timeout_ms,
        ..Budget::default()
    };
    let verdicts: Vec<Verdict> = pb.claims.iter().map(|c| check(&pb, c, budget)).collect();
    let count = |f: fn(&Outcome) -> bool| verdicts.iter().filter(|v| f(&v.outcome)).count();
    let mut doc = json!({
        "spec": file,
        "name": name,
        "proved": count(Outcome::is_proved),
        "refuted": count(Outcome::is_refuted),
        "unknown": count(Outcome::is_unknown),
        "claims": verdicts.iter().map(record).collect::<Vec<_>>(),
    });
    let mut loop_passed = true;
    if let Some(dt) = deploy.dt {
        let part = with_sampled_spec(spec, |_, source, s| {
            let a = sampled::assess(s, dt, deploy.max_dt, deploy.progress)?;
            loop_passed = a.at.passed();
            Ok(sampled::json(source, s, dt, &a))
        })?;
        doc["sampled"] = part;
    }
    println!(
        "{}",
        serde_json::to_string_pretty(&doc).map_err(|e| e.to_string())?
    );
    let proved: Vec<String> = verdicts
        .iter()
        .filter(|v| v.outcome.is_proved())
        .map(|v| v.claim.name.clone())
        .collect();
    let (refuted, unknown): (Vec<Verdict>, Vec<Verdict>) = verdicts
        .into_iter()
        .filter(|v| !v.outcome.is_proved())
        .partition(|v| v.outcome.is_refuted());
    let status = conclude(&file, &proved, &refuted, &unknown, args.allow_unknown);
    Ok(if loop_passed { status } else { Status::Refuted })
}

fn record(v: &Verdict) -> Value {
    let c = &v.claim;
    let mut r = Map::new();
    r.insert("name".into(), json!(c.name));
    r.insert("line".into(), json!(c.at.line));
    r.insert("column".into(), json!(c.at.column));
    r.insert("claim".into(), json!(c.what));
    let form = match c.form {
        Form::Derivative => "derivative",
        Form::TwoPoint => "two-point",
    };
    r.insert("form".into(), json!(form));
    r.insert("time_ms".into(), number(v.time.as_secs_f64() * 1e3));
    let (verdict, method) = match &v.outcome {
        Outcome::Proved { by } => ("proved", json!(by)),
        Outcome::Refuted(cx) => {
            r.insert("counterexample".into(), counterexample(cx));
            ("refuted", json!(cx.by))
        }
        Outcome::Unknown { why } => {
            r.insert("why".into(), json!(why));
            ("unknown", Value::Null)
        }
    };
    r.insert("method".into(), method);
    r.insert("verdict".into(), json!(verdict));
    Value::Object(r)
}

fn counterexample(cx: &Counterexample) -> Value {
    let named = |vs: &[(String, f64)]| -> Value {
        Value::Object(vs.iter().map(|(n, v)| (n.clone(), number(*v))).collect())
    };
    json!({
        "x": named(&cx.x),
        "theta": named(&cx.theta),
        "theta_bar": named(&cx.theta_bar),
        "lhs": number(cx.lhs),
        "rhs": number(cx.rhs),
        "note": cx.note,
        "derivative": cx.bounded,
    })
}

/// An f64 as a JSON number (serde_json writes the shortest round-trip digits), or as a string
/// when it is not finite.
pub fn number(v: f64) -> Value {
    serde_json::Number::from_f64(v).map_or_else(|| json!(v.to_string()), Value::Number)
}
