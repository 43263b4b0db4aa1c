//! What a verdict says: counterexamples at round-trip precision that name only the variables
//! the claim uses, and `assert_all_proved` failing on anything short of proved.

use lac_verify::build::Builder;
use lac_verify::claim::{Claim, Problem};
use lac_verify::prove::falsify::{Point, sides, violates};
use lac_verify::prove::{Budget, Counterexample, Outcome, check, problem, prove_with, real};

/// `y` is a signal of the spec (in the known part) that the bound of `a` does not involve;
/// the bound |x|/2 is half the true one, so `nl.a` is refuted.
const HALF: &str = "pub controller Half {
    signals x, y;
    error e: rate 1, known y;
    params a >= 0, b >= 0;
    lipschitz nl: a * x + b bounds {a: abs(x) / 2, b: 1};
    law sign;
}";

fn claim<'a>(pb: &'a Problem, name: &str) -> &'a Claim {
    pb.claims.iter().find(|c| c.name == name).unwrap()
}

fn refuted(pb: &Problem, claim: &Claim) -> Counterexample {
    match check(pb, claim, Budget::default()).outcome {
        Outcome::Refuted(c) => *c,
        other => panic!("{} should be refuted, got {other:?}", claim.name),
    }
}

/// The point a printed assignment `x = …, a = …, ā = …` names; every variable it does not
/// name is NaN, so a claim that uses one cannot evaluate to a violation.
fn parse_point(pb: &Problem, assignment: &str) -> Point {
    let p = pb.params.len();
    let mut pt = Point {
        signals: vec![f64::NAN; pb.signals.len()],
        error: f64::NAN,
        params: vec![f64::NAN; 2 * p],
    };
    for item in assignment.split(", ") {
        let (name, value) = item.split_once(" = ").unwrap_or_else(|| panic!("{item:?}"));
        let value: f64 = value.parse().unwrap_or_else(|e| panic!("{value:?}: {e}"));
        let (base, bar) = match name.strip_suffix('\u{304}') {
            Some(base) => (base, true),
            None => (name, false),
        };
        if let Some(i) = pb.signals.iter().position(|s| s == base) {
            pt.signals[i] = value;
        } else if base == pb.error {
            pt.error = value;
        } else {
            let j = pb.params.iter().position(|d| d.name == base).unwrap();
            pt.params[j + if bar { p } else { 0 }] = value;
        }
    }
    pt
}

/// `… at ASSIGNMENT: lhs L > rhs R` or `… at ASSIGNMENT: L > R`: the three parts.
fn split_report<'a>(text: &'a str, after: &str) -> (&'a str, f64, f64) {
    let rest = &text[text.find(after).unwrap_or_else(|| panic!("{text}")) + after.len()..];
    let (assignment, sides) = rest.split_once(": ").unwrap();
    let sides = sides.trim_start_matches("lhs ").replace(" > rhs ", " > ");
    let (l, r) = sides.split_once(" > ").unwrap();
    let r = r.split_whitespace().next().unwrap();
    (assignment, l.parse().unwrap(), r.parse().unwrap())
}

#[test]
fn a_printed_counterexample_parses_back_to_a_violation_of_the_claim() {
    let (_, pb) = problem("half.lac", HALF).unwrap();
    for name in ["nl.a", "nl: θ = 0"] {
        let claim = claim(&pb, name);
        let c = refuted(&pb, claim);
        let verdict = check(&pb, claim, Budget::default()).to_string();
        let (assignment, lhs, rhs) = split_report(&verdict, "REFUTED at ");
        let pt = parse_point(&pb, assignment);
        let (l, r) = sides(&pb, claim.falsify, &pt);
        assert!(
            violates(l, r),
            "{name}: {l} ≤ {r} at the printed point\n{verdict}"
        );
        // Round trip: the printed numbers are the counterexample's, bit for bit.
        assert_eq!((l, r), (lhs, rhs), "{verdict}");
        assert_eq!(pt.signals[0], c.point.signals[0], "{verdict}");
        assert_eq!(pt.params[0], c.point.params[0], "{verdict}");
        // y and e are not in f or its bound, so they are not named.
        assert!(!assignment.contains("y = "), "{verdict}");
        assert!(!assignment.contains("e = "), "{verdict}");
        assert!(assignment.contains("x = "), "{verdict}");
        assert!(pt.signals[1].is_nan());
    }
    // The coordinate claim moves a only: θ̄ is named for a, not for b.
    let verdict = check(&pb, claim(&pb, "nl.a"), Budget::default()).to_string();
    assert!(
        verdict.contains("a\u{304} = ") && !verdict.contains("b\u{304} = "),
        "{verdict}"
    );
}

#[test]
fn the_builders_message_parses_back_to_a_violation_too() {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("verdicts-builder");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let spec = dir.join("half.lac");
    std::fs::write(&spec, HALF).unwrap();
    let text = Builder::new()
        .spec(&spec)
        .out_dir(&dir)
        .cargo_directives(false)
        .verify()
        .unwrap_err()
        .to_string();
    let (_, pb) = problem("half.lac", HALF).unwrap();
    // The headline names the point; the label under the caret gives both sides there.
    let lines: Vec<&str> = text.lines().collect();
    let at = lines
        .iter()
        .position(|l| l.starts_with("error: bound `nl.a` is refuted: "))
        .unwrap_or_else(|| panic!("{text}"));
    let assignment = lines[at].split_once(" fails at ").unwrap().1;
    let label = lines[at + 4]
        .split_once("^ there ")
        .unwrap_or_else(|| panic!("{text}"))
        .1;
    let (l, r) = label
        .split_once(", found by ")
        .unwrap()
        .0
        .split_once(" > ")
        .unwrap();
    let (lhs, rhs): (f64, f64) = (l.parse().unwrap(), r.parse().unwrap());
    let pt = parse_point(&pb, assignment);
    let (l, r) = sides(&pb, claim(&pb, "nl.a").falsify, &pt);
    assert!(violates(l, r), "{text}");
    assert_eq!((l, r), (lhs, rhs), "{text}");
    assert!(!assignment.contains("y = "), "{text}");
}

#[test]
fn reals_print_at_round_trip_precision() {
    for v in [
        0.1 + 0.2,
        1.0 / 3.0,
        -2.0f64.sqrt(),
        1e-7 * std::f64::consts::PI,
        1e300 / 7.0,
        f64::MIN_POSITIVE,
        5e-324,
        f64::MAX,
        -0.0,
        1.370093569446757,
    ] {
        let text = real(v);
        let back: f64 = text.parse().unwrap();
        assert_eq!(back.to_bits(), v.to_bits(), "{v:?} printed as {text}");
        assert!(text.len() <= 25, "{text} is not readable");
    }
}

#[test]
fn assert_all_proved_fails_on_an_unknown_and_on_a_refuted_bound() {
    let unknown = include_str!("../../tests/specs/unknown_bound.lac");
    let report = prove_with(unknown, Budget::default());
    assert!(report.any_unknown() && !report.any_refuted(), "{report}");
    let failed = std::panic::catch_unwind(|| report.assert_all_proved());
    assert!(failed.is_err(), "an unknown bound passed assert_all_proved");

    let report = prove_with(HALF, Budget::default());
    assert!(report.any_refuted(), "{report}");
    assert!(std::panic::catch_unwind(|| report.assert_all_proved()).is_err());

    let proved = "pub controller Fine {
        signals x;
        error e: rate 1;
        params a >= 0;
        lipschitz nl: a * x bounds {a: abs(x)};
        law sign;
    }";
    let report = prove_with(proved, Budget::default());
    assert!(report.all_proved(), "{report}");
    report.assert_all_proved();
}
