//! `--format junit`: each command's results as JUnit test cases ([`crate::junit`]).
//!
//! - `verify`: a suite named after the controller, a case per claim (name: the claim's,
//!   classname: the spec file, time: its proof's). Proved passes; refuted is a `<failure
//!   type="refuted">` with the counterexample — the variables the claim uses, both sides, and
//!   for the derivative form the derivative that was bounded; unknown is an `<error
//!   type="unknown">` with the reason, with or without `--allow-unknown` (which changes only the
//!   exit status): unknown is never a pass. With `--dt`, a second suite with a case per
//!   scenario of the sampled-data check (`<failure type="sampled">`).
//! - `check`: one case, `compiles`, failed (`type="spec"`) with every mistake.
//! - `simulate`: `the loop stays finite` (`type="diverged"`) and, for the smooth law,
//!   `e enters |e| ≤ ε` (`type="band"`); the exit status of a run that completes stays 0.

use lac_verify::prove::{Outcome, Verdict, real};

use crate::junit::{Case, Fault, Result, Suite, document};
use crate::outcome::{CheckOutcome, Decided, SimKind, Simulated};

/// The report of `verify`.
pub fn verify(d: &Decided) -> String {
    let mut suites = vec![Suite {
        name: d.name.clone(),
        cases: d.verdicts.iter().map(|v| claim(&d.file, v)).collect(),
    }];
    if let Some(s) = &d.sampled {
        suites.push(Suite {
            name: format!(
                "{}: sampled-data check at T = {} s",
                d.name,
                lac_verify::simulate::number(s.dt)
            ),
            cases: s
                .scenarios
                .iter()
                .map(|(label, failure)| Case {
                    name: label.clone(),
                    classname: d.file.clone(),
                    time: 0.0,
                    result: match failure {
                        None => Result::Passed,
                        Some(why) => Result::Failure(Fault {
                            kind: "sampled",
                            message: why.clone(),
                            detail: format!("{label}: {why}"),
                        }),
                    },
                })
                .collect(),
        });
    }
    document("lipgen verify", &suites)
}

/// One claim's case.
fn claim(file: &str, v: &Verdict) -> Case {
    let c = &v.claim;
    let at = format!("{file}:{}:{}", c.at.line, c.at.column);
    let result = match &v.outcome {
        Outcome::Proved { .. } => Result::Passed,
        Outcome::Refuted(cx) => {
            let mut detail = format!(
                "{}: {} fails at {}: {} {} {}",
                at,
                cx.checked,
                cx.assignment(),
                real(cx.lhs),
                c.violation(),
                real(cx.rhs)
            );
            if let Some(b) = &cx.bounded {
                detail.push_str(&format!("\nthe derivative bounded: {b}"));
            }
            if let Some(n) = &cx.note {
                detail.push_str(&format!("\nnote: {n}"));
            }
            detail.push_str(&format!("\nfound by: {}", cx.by));
            Result::Failure(Fault {
                kind: "refuted",
                message: format!(
                    "bound `{}` is refuted: {} fails at {}",
                    c.name,
                    cx.checked,
                    cx.assignment()
                ),
                detail,
            })
        }
        Outcome::Unknown { why, .. } => Result::Error(Fault {
            kind: "unknown",
            message: format!(
                "bound `{}` is unknown, neither proved nor refuted: {why}",
                c.name
            ),
            detail: format!("{at}: {}: not proved: {why}", c.what),
        }),
    };
    Case {
        name: c.name.clone(),
        classname: file.to_owned(),
        time: v.time.as_secs_f64(),
        result,
    }
}

/// The report of `check`.
pub fn check(file: &str, c: &CheckOutcome) -> String {
    let (name, result) = match c {
        Ok(c) => (c.name.clone(), Result::Passed),
        Err(d) => (
            file.to_owned(),
            Result::Failure(Fault {
                kind: "spec",
                message: format!(
                    "{} error{} in {file}",
                    d.items.len(),
                    if d.items.len() == 1 { "" } else { "s" }
                ),
                detail: d.to_string(),
            }),
        ),
    };
    let case = Case {
        name: "compiles".into(),
        classname: file.to_owned(),
        time: 0.0,
        result,
    };
    document(
        "lipgen check",
        &[Suite {
            name,
            cases: vec![case],
        }],
    )
}

/// The report of `simulate`.
pub fn simulate(s: &Simulated) -> String {
    let case = |name: &str, result| Case {
        name: name.into(),
        classname: s.file.clone(),
        time: s.seconds,
        result,
    };
    let finite = match &s.diverged {
        None => Result::Passed,
        Some((t, what)) => Result::Failure(Fault {
            kind: "diverged",
            message: format!(
                "the loop diverged at t = {} s: {what} became infinite or not a number",
                lac_verify::simulate::time(*t)
            ),
            detail: format!("{} finite samples before it", s.samples),
        }),
    };
    let mut cases = vec![case("the loop stays finite", finite)];
    if let SimKind::Controller { band: Some(b), .. } = &s.kind {
        let eps = lac_verify::simulate::number(b.eps);
        let result = match b.entered {
            Some(_) => Result::Passed,
            None => Result::Failure(Fault {
                kind: "band",
                message: format!("e did not enter |e| ≤ ε = {eps}"),
                detail: b.closest.map_or(String::new(), |(m, t)| {
                    format!(
                        "the closest was |e| = {} at t = {} s",
                        real(m),
                        lac_verify::simulate::time(t)
                    )
                }),
            }),
        };
        cases.push(case(&format!("e enters |e| ≤ ε = {eps}"), result));
    }
    document(
        "lipgen simulate",
        &[Suite {
            name: s.name.clone(),
            cases,
        }],
    )
}
