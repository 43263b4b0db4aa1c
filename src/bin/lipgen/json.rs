//! `--format json`: one JSON document on standard output once the command is done
//! ([`crate::machine`]); the exit status is the human format's. The schemas are in
//! docs/reference.md ("Machine-readable output"), which `tests/lipgen_formats.rs` checks member
//! by member.
//!
//! Numbers are f64 at round-trip precision; a non-finite one is written as a string.

use lac_verify::claim::Form;
use lac_verify::prove::{Counterexample, Outcome, Verdict};
use serde_json::{Map, Value, json};

use crate::outcome::{CheckOutcome, Decided, SimKind, Simulated};

/// The document of `verify`: the counts, a record per claim, and `sampled` with `--dt`.
pub fn verify(d: &Decided) -> Value {
    let count = |f: fn(&Outcome) -> bool| d.verdicts.iter().filter(|v| f(&v.outcome)).count();
    let mut doc = json!({
        "spec": d.file,
        "name": d.name,
        "proved": count(Outcome::is_proved),
        "refuted": count(Outcome::is_refuted),
        "unknown": count(Outcome::is_unknown),
        "claims": d.verdicts.iter().map(record).collect::<Vec<_>>(),
    });
    if let Some(s) = &d.sampled {
        doc["sampled"] = s.json.clone();
    }
    doc
}

/// The document of `check`: the law, or every mistake at its line and column.
pub fn check(file: &str, c: &CheckOutcome) -> Value {
    match c {
        Ok(c) => json!({
            "spec": file,
            "name": c.name,
            "ok": true,
            "law": c.law,
            "derived": c.derived.iter().map(|(n, l)| json!({"name": n, "bound": l})).collect::<Vec<_>>(),
            "warnings": c.warnings,
            "errors": [],
        }),
        Err(d) => json!({
            "spec": file,
            "name": null,
            "ok": false,
            "law": [],
            "derived": [],
            "warnings": [],
            "errors": d.items.iter().map(|(line, column, message)| json!({
                "line": line, "column": column, "message": message,
            })).collect::<Vec<_>>(),
        }),
    }
}

/// The document of `simulate`: the setup, whether and where the loop left the reals, the
/// final estimates, and the controller's or the robot's figures.
pub fn simulate(s: &Simulated) -> Value {
    let named = |vs: &[(String, f64)]| -> Value {
        Value::Object(vs.iter().map(|(n, v)| (n.clone(), number(*v))).collect())
    };
    let opt = |v: Option<f64>| v.map_or(Value::Null, number);
    let mut doc = json!({
        "spec": s.file,
        "name": s.name,
        "theta": named(&s.theta),
        "dt": number(s.dt),
        "time": number(s.time),
        "seconds": number(s.seconds),
        "samples": s.samples,
        "diverged": s.diverged.as_ref().map_or(Value::Null, |(t, what)| json!({"t": number(*t), "what": what})),
        "estimates": named(&s.estimates),
    });
    match &s.kind {
        SimKind::Controller {
            e0,
            v_first,
            v_last,
            max_rise,
            tail,
            band,
        } => {
            doc["kind"] = json!("controller");
            doc["e0"] = opt(*e0);
            doc["v_first"] = opt(*v_first);
            doc["v_last"] = opt(*v_last);
            doc["max_rise"] = opt(*max_rise);
            doc["tail_max_abs_e"] = opt(*tail);
            doc["band"] = band.map_or(Value::Null, |b| {
                json!({
                    "eps": number(b.eps),
                    "entered_at": opt(b.entered),
                    "closest": b.closest.map_or(Value::Null, |(m, t)| json!({"abs_e": number(m), "t": number(t)})),
                })
            });
        }
        SimKind::Robot { after, joints } => {
            doc["kind"] = json!("robot");
            doc["after"] = number(*after);
            doc["joints"] = joints
                .iter()
                .map(|(e, rms, tau)| json!({"max_abs_error": opt(*e), "rms_error": opt(*rms), "max_abs_torque": opt(*tau)}))
                .collect();
        }
    }
    doc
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
        Outcome::Unknown { why, .. } => {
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
        "checked": cx.checked,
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
