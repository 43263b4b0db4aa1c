//! JUnit XML for CI dashboards: `<testsuites>` of `<testsuite>`s of `<testcase>`s, in the
//! shape Jenkins, GitLab and cargo-nextest read (the Ant schema's required attributes:
//! `name`, `tests`, `failures`, `errors`, `time` on suites; `name`, `classname`, `time` on
//! cases). A case that did not pass carries one `<failure>` (the claim is false) or one
//! `<error>` (it could not be decided); nothing that was not shown passes.

use std::fmt::Write;

use crate::xml;

/// One `<testsuite>`: a spec's claims, or its check, or its simulation.
pub struct Suite {
    /// The suite's name (the controller's, and what was run).
    pub name: String,
    /// Its cases, in order.
    pub cases: Vec<Case>,
}

/// One `<testcase>`.
pub struct Case {
    /// The case's name (a claim's, a scenario's).
    pub name: String,
    /// The spec file.
    pub classname: String,
    /// Seconds it took.
    pub time: f64,
    /// How it came out.
    pub result: Result,
}

/// How a case came out.
pub enum Result {
    /// Shown to hold.
    Passed,
    /// Shown not to hold: `<failure type=kind message=message>detail</failure>`.
    Failure(Fault),
    /// Neither shown nor refuted: `<error …>`.
    Error(Fault),
}

/// What a failing or undecided case says.
pub struct Fault {
    /// The `type` attribute: `refuted`, `unknown`, `spec`, `diverged`, ….
    pub kind: &'static str,
    /// The one-line `message` attribute.
    pub message: String,
    /// The element's text: the counterexample and notes.
    pub detail: String,
}

impl Suite {
    fn count(&self, f: fn(&Result) -> bool) -> usize {
        self.cases.iter().filter(|c| f(&c.result)).count()
    }

    fn failures(&self) -> usize {
        self.count(|r| matches!(r, Result::Failure(_)))
    }

    fn errors(&self) -> usize {
        self.count(|r| matches!(r, Result::Error(_)))
    }

    fn time(&self) -> f64 {
        self.cases.iter().map(|c| c.time).sum()
    }
}

/// The document: every suite inside one `<testsuites name=name>` with the totals.
pub fn document(name: &str, suites: &[Suite]) -> String {
    let total = |f: fn(&Suite) -> usize| suites.iter().map(f).sum::<usize>();
    let mut out = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let _ = writeln!(
        out,
        "<testsuites name=\"{}\" tests=\"{}\" failures=\"{}\" errors=\"{}\" time=\"{}\">",
        xml::attr(name),
        total(|s| s.cases.len()),
        total(Suite::failures),
        total(Suite::errors),
        seconds(suites.iter().map(Suite::time).sum())
    );
    for suite in suites {
        write_suite(&mut out, suite);
    }
    out.push_str("</testsuites>\n");
    out
}

fn write_suite(out: &mut String, s: &Suite) {
    let _ = writeln!(
        out,
        "  <testsuite name=\"{}\" tests=\"{}\" failures=\"{}\" errors=\"{}\" skipped=\"0\" time=\"{}\">",
        xml::attr(&s.name),
        s.cases.len(),
        s.failures(),
        s.errors(),
        seconds(s.time())
    );
    for case in &s.cases {
        let open = format!(
            "    <testcase name=\"{}\" classname=\"{}\" time=\"{}\"",
            xml::attr(&case.name),
            xml::attr(&case.classname),
            seconds(case.time)
        );
        let (tag, fault) = match &case.result {
            Result::Passed => {
                let _ = writeln!(out, "{open}/>");
                continue;
            }
            Result::Failure(f) => ("failure", f),
            Result::Error(f) => ("error", f),
        };
        let _ = writeln!(
            out,
            "{open}>\n      <{tag} type=\"{}\" message=\"{}\">{}</{tag}>\n    </testcase>",
            fault.kind,
            xml::attr(&fault.message),
            xml::text(&fault.detail)
        );
    }
    out.push_str("  </testsuite>\n");
}

/// Seconds with millisecond resolution, as JUnit's `time` (a decimal, never inf or NaN).
fn seconds(t: f64) -> String {
    if t.is_finite() && t >= 0.0 {
        format!("{t:.3}")
    } else {
        "0.000".into()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn case(name: &str, result: Result) -> Case {
        Case {
            name: name.into(),
            classname: "x.lac".into(),
            time: 0.25,
            result,
        }
    }

    #[test]
    fn counts_and_escapes() {
        let fault = |kind| Fault {
            kind,
            message: "a < b & \"c\"".into(),
            detail: "x = 1\n<y>".into(),
        };
        let suite = Suite {
            name: "C".into(),
            cases: vec![
                case("p", Result::Passed),
                case("r", Result::Failure(fault("refuted"))),
                case("u", Result::Error(fault("unknown"))),
            ],
        };
        let doc = document("lipgen verify", &[suite]);
        assert!(
            doc.contains(
                "<testsuites name=\"lipgen verify\" tests=\"3\" failures=\"1\" errors=\"1\" time=\"0.750\">"
            ),
            "{doc}"
        );
        assert!(doc.contains(
            "<failure type=\"refuted\" message=\"a &lt; b &amp; &quot;c&quot;\">x = 1\n&lt;y&gt;</failure>"
        ));
        assert!(doc.contains("<error type=\"unknown\""), "{doc}");
        assert!(doc.contains("<testcase name=\"p\" classname=\"x.lac\" time=\"0.250\"/>"));
    }

    #[test]
    fn times_are_always_decimals() {
        assert_eq!(seconds(f64::NAN), "0.000");
        assert_eq!(seconds(1.23456), "1.235");
    }
}
