//! Issue 22, the robot items: periodicity decided on exact rationals, no claim dropped
//! silently (a non-smooth H, C or g is a located error; every claim kind exists), the uniform
//! bounds m·I ≺ H(q) ≺ M·I with explicit m > 0 and M, and the physical consistency of every
//! URDF link's inertia.

use lac_verify::claim::{Problem, robot_claims};
use lac_verify::prove::{Verdict, check};
use lac_verify::{Budget, Outcome};

fn robot(spec: &str) -> Problem {
    let c = lac_generator::robot::compile_str("spec.lac", spec).unwrap_or_else(|d| panic!("{d}"));
    robot_claims(&c)
}

/// The verdict of the claim named `name`, which must exist.
fn verdict(pb: &Problem, name: &str) -> Verdict {
    let claim = pb
        .claims
        .iter()
        .find(|c| c.name == name)
        .unwrap_or_else(|| {
            let names: Vec<&str> = pb.claims.iter().map(|c| c.name.as_str()).collect();
            panic!("no claim `{name}` among {names:?}")
        });
    check(pb, claim, Budget::default())
}

fn proved(v: &Verdict) -> bool {
    matches!(v.outcome, Outcome::Proved { .. })
}

/// A one-joint arm with inertia `h` and Coriolis term `c` (1×1), gravity-free, truth a1 = 0.5,
/// a2 = 1.
fn one_joint(h: &str, c: &str) -> String {
    format!(
        "pub robot One {{
            joints 1;
            params a1, a2;
            inertia [[{h}]];
            coriolis [[{c}]];
            lambda [5];
            kd [10];
            gains a [5, 5];
            law lp;
            truth a1 = 0.5, a2 = 1;
            desired q1 = sin(t);
        }}"
    )
}

#[test]
fn a_coefficient_that_rounds_to_an_integer_is_not_a_period() {
    // Issue 22 item 1: 1 + 1e-17 is 1.0 in f64, so an f64 test reduced q1 modulo 2π and
    // proved H ≻ 0 "over one period", though H(2π·5·10¹⁶) = 0.5 − 1 < 0.
    let spec = one_joint(
        "a1 + a2 * cos(q1) * cos((1 + 1e-17) * q1)",
        "-a2 * (sin(q1) * cos((1 + 1e-17) * q1) + (1 + 1e-17) * cos(q1) * sin((1 + 1e-17) * q1)) * dq1 / 2",
    );
    let pb = robot(&spec);
    let v = verdict(&pb, "H ≻ 0: Δ1");
    assert!(!proved(&v), "{v}");
    assert!(
        v.claim.what.contains("pointwise")
            && v.claim.what.contains("not an integer")
            && !v.claim.what.contains("one period"),
        "{}",
        v.claim.what
    );
    for k in ["H ⪰ m·I: Δ1", "H ⪯ M·I: Δ1"] {
        let v = verdict(&pb, k);
        assert!(v.claim.what.contains("q ∈ ℝ for q1"), "{v}");
    }
    let v = verdict(&pb, "H ⪰ m·I: Δ1");
    assert!(!proved(&v), "{v}");
    // The integer coefficient 1 is a period: the same H with cos(q1) stays proved.
    let spec = one_joint(
        "a1 + a2 * cos(q1) * cos(q1)",
        "-a2 * sin(q1) * cos(q1) * dq1",
    );
    let pb = robot(&spec);
    for name in ["H ≻ 0: Δ1", "H ⪰ m·I: Δ1", "H ⪯ M·I: Δ1", "Ḣ − 2C: skew 11"] {
        let v = verdict(&pb, name);
        assert!(proved(&v), "{v}");
    }
    assert!(
        pb.claims
            .iter()
            .find(|c| c.name == "H ≻ 0: Δ1")
            .is_some_and(|c| c.what.contains("one period")),
    );
}

#[test]
fn a_coefficient_known_only_by_an_enclosure_is_not_a_period() {
    // π·q1 has period 2, not 2π; and π is not rational: no reduction, and the claim says why.
    let spec = one_joint(
        "a1 + a2 * cos(pi * q1) * cos(q1)",
        "-a2 * (pi * sin(pi * q1) * cos(q1) + cos(pi * q1) * sin(q1)) * dq1 / 2",
    );
    let pb = robot(&spec);
    let c = pb.claims.iter().find(|c| c.name == "H ≻ 0: Δ1").unwrap();
    assert!(c.what.contains("not known exactly"), "{}", c.what);
}

/// The 1-based line and column of the first occurrence of `needle` in `text` (columns count
/// characters, as the diagnostics do).
fn position(text: &str, needle: &str) -> (usize, usize) {
    let at = text.find(needle).unwrap_or_else(|| panic!("no `{needle}`"));
    let before = &text[..at];
    let line = before.matches('\n').count() + 1;
    let col = before[before.rfind('\n').map_or(0, |i| i + 1)..]
        .chars()
        .count()
        + 1;
    (line, col)
}

/// Asserts the spec is rejected with exactly one error, at `needle`, saying H must be
/// differentiable in q and naming the function and the joint.
fn rejected_at(spec: &str, needle: &str, f: &str, q: &str) {
    let d = match lac_generator::robot::compile_str("spec.lac", spec) {
        Ok(_) => panic!("accepted: {spec}"),
        Err(d) => d,
    };
    assert_eq!(d.items.len(), 1, "{d}");
    let (line, col, msg) = &d.items[0];
    assert_eq!((*line, *col), position(spec, needle), "{d}");
    assert!(
        msg.starts_with("H(q) must be differentiable in q")
            && msg.contains(&format!("`{f}` of an expression in `{q}`"))
            && msg.contains("`friction`"),
        "{msg}"
    );
}

#[test]
fn a_kink_of_h_in_q_is_an_error_at_its_call() {
    // Issue 22 item 2: Ḣ − 2C = a2·sgn(sin q1)·cos q1·q̇1 ≠ 0, and the skew claim was dropped.
    let spec = one_joint("a1 + a2 * abs(sin(q1))", "0");
    rejected_at(&spec, "abs(sin(q1))", "abs", "q1");
    // In a 2×2 H, at the `max` itself.
    const ARM2_95: &str = include_str!("../../generated/specs/arm2_95.lac");
    let old = "[a3 + a1 * cos(q2), a3]]";
    assert!(ARM2_95.contains(old));
    let spec = ARM2_95.replace(old, "[a3 + a1 * cos(q2), a3 + a3 * max(cos(q2), 0)]]");
    rejected_at(&spec, "max(cos(q2), 0)", "max", "q2");
    // C and g may not have one either; q̇ alone inside sgn is not a kink in q.
    let spec = one_joint("a1 + a2 * cos(q1)^2", "-a2 * sgn(q1) * dq1");
    let d = lac_generator::robot::compile_str("spec.lac", &spec)
        .err()
        .unwrap();
    assert!(
        d.items[0]
            .2
            .starts_with("C(q, q̇) must be differentiable in q"),
        "{d}"
    );
    let spec = one_joint(
        "a1 + a2 * cos(q1)^2",
        "-a2 * sin(q1) * cos(q1) * dq1 + a2 * abs(dq1) * 0",
    );
    assert!(lac_generator::robot::compile_str("spec.lac", &spec).is_ok());
}

#[test]
fn a_non_differentiable_h_is_a_refused_skew_claim_never_none() {
    // An H lowering did not see (built in the graph directly): the skew claim is the refusal
    // 1 ≤ 0, refuted at every point, not an empty list.
    let spec = one_joint("a1 + a2 * cos(q1)^2", "-a2 * sin(q1) * cos(q1) * dq1");
    let mut c = lac_generator::robot::compile_str("spec.lac", &spec).unwrap();
    let r = &mut c.robot;
    let q1 = r.graph.var(r.q(0));
    let s = r.graph.call(lac_generator::ir::Fun::Sin, q1);
    let kink = r.graph.call(lac_generator::ir::Fun::Abs, s);
    r.inertia[0][0] = r.graph.add(r.inertia[0][0], kink);
    let pb = robot_claims(&c);
    let skew: Vec<_> = pb
        .claims
        .iter()
        .filter(|c| c.name.starts_with("Ḣ − 2C"))
        .collect();
    assert_eq!(skew.len(), 1);
    assert!(
        skew[0].what.contains("H11 is not differentiable in q1"),
        "{}",
        skew[0].what
    );
    let v = verdict(&pb, "Ḣ − 2C: not differentiable");
    assert!(matches!(v.outcome, Outcome::Refuted(_)), "{v}");
    // The smooth H has its skew claim, proved.
    let pb = robot(&spec);
    assert!(proved(&verdict(&pb, "Ḣ − 2C: skew 11")));
}
