//! Every claim a robot law's proof uses is a claim (issue 7): (62) per joint with the law's own
//! weights, Remark 2's h̄/ḡ (for controllers' products too), H = Hᵀ, H ≻ 0 and Ḣ − 2C
//! skew-symmetric — proved for correct arms, refuted with the state for wrong ones.

use lac_verify::claim::{Problem, claims, robot_claims};
use lac_verify::prove::{Verdict, check, check_all};
use lac_verify::{Budget, Outcome};

const ARM2_95: &str = include_str!("../../generated/specs/arm2_95.lac");
const ARM2_BAD_HBAR: &str = include_str!("specs/arm2_bad_hbar.lac");
const ARM3: &str = include_str!("specs/arm3_christoffel.lac");
const ARM3_BAD_SKEW: &str = include_str!("specs/arm3_bad_skew.lac");
const ARM3_BAD_SYM: &str = include_str!("specs/arm3_bad_sym.lac");
const ARM3_BAD_PD: &str = include_str!("specs/arm3_bad_pd.lac");

fn robot(spec: &str) -> Problem {
    let c = lac_generator::robot::compile_str("spec.lac", spec).unwrap_or_else(|d| panic!("{d}"));
    robot_claims(&c)
}

fn controller(spec: &str) -> Problem {
    let c = lac_generator::compile_str("spec.lac", spec).unwrap_or_else(|d| panic!("{d}"));
    claims(&c)
}

fn table(vs: &[Verdict]) -> String {
    vs.iter().map(|v| format!("{v}\n")).collect()
}

fn assert_all_proved(pb: &Problem) {
    let vs = check_all(pb, Budget::default());
    assert!(
        vs.iter()
            .all(|v| matches!(v.outcome, Outcome::Proved { .. })),
        "not all proved:\n{}",
        table(&vs)
    );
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

/// Asserts the claim is refuted at a point whose named coordinates include every one of
/// `names`, and returns that point's value of each.
fn refuted_at(pb: &Problem, name: &str, names: &[&str]) -> Vec<f64> {
    let v = verdict(pb, name);
    let Outcome::Refuted(cx) = &v.outcome else {
        panic!("`{name}` is not refuted: {v}");
    };
    let violated = if v.claim.strict {
        cx.lhs >= cx.rhs
    } else {
        cx.lhs > cx.rhs
    };
    assert!(violated, "{v}");
    names
        .iter()
        .map(|n| {
            cx.x.iter()
                .chain(&cx.theta)
                .find(|(m, _)| m == n)
                .unwrap_or_else(|| panic!("the counterexample of `{name}` does not name {n}: {v}"))
                .1
        })
        .collect()
}

#[test]
fn arm2_95_has_every_claim_of_its_proof_and_all_are_proved() {
    let pb = robot(ARM2_95);
    let names: Vec<&str> = pb.claims.iter().map(|c| c.name.as_str()).collect();
    for want in [
        "joint1.g[0].d1",
        "joint1.h[0].w1",
        "joint1: h̄",
        "joint1: (62)",
        "joint2: h̄",
        "joint2: (62)",
        "H: H12 = H21",
        "H ≻ 0: Δ1",
        "H ≻ 0: Δ2",
        "Ḣ − 2C: skew 11",
        "Ḣ − 2C: skew 12",
        "Ḣ − 2C: skew 22",
    ] {
        assert!(names.contains(&want), "no `{want}` in {names:?}");
    }
    assert_pd_claims_strict(&pb, 2);
    assert_all_proved(&pb);
}

#[test]
fn a_too_small_hbar_refutes_62_at_the_true_theta_and_the_hbar_claim() {
    // Issue 7 item 5: with h̄ = 0.01, w₁ = [q̇₁², 0.01]; (62) fails at the spec's own truth.
    let pb = robot(ARM2_BAD_HBAR);
    let x = refuted_at(&pb, "joint1: h̄", &["dq1"]);
    assert!(x[0] != 0.0, "h(x, 0) = sgn(q̇₁) is 0 only at q̇₁ = 0");
    refuted_at(&pb, "joint1: (62)", &["dq1", "d1", "w1"]);
    assert!(matches!(
        verdict(&pb, "joint2: (62)").outcome,
        Outcome::Proved { .. }
    ));
}

#[test]
fn the_62_claim_is_false_at_the_specs_truth_with_dq1_001() {
    // The same point the issue names, evaluated directly: θ = truth, q̇₁ = 0.01.
    let pb = robot(ARM2_BAD_HBAR);
    let claim = pb.claims.iter().find(|c| c.name == "joint1: (62)").unwrap();
    let c = lac_generator::robot::compile_str("spec.lac", ARM2_BAD_HBAR).unwrap();
    let mut signals = vec![0.0; pb.signals.len()];
    signals[2] = 0.01; // dq1 (signals are q1, q2, dq1, dq2, …)
    assert_eq!(pb.signals[2], "dq1");
    let mut params = c.robot.truth.clone();
    params.extend_from_within(..);
    let at = lac_verify::prove::falsify::Point {
        signals,
        error: 0.0,
        params,
    };
    let (l, r) = lac_verify::prove::falsify::sides(&pb, claim.falsify, &at);
    assert!(l > r, "(62) at the truth with q̇₁ = 0.01: lhs {l}, rhs {r}");
    assert!(lac_verify::prove::falsify::recheck(&pb, claim, at).is_some());
}

#[test]
fn the_christoffel_3_link_arm_with_gravity_is_proved() {
    let pb = robot(ARM3);
    assert_eq!(
        pb.claims
            .iter()
            .filter(|c| c.name.starts_with("Ḣ − 2C"))
            .count(),
        6
    );
    assert_pd_claims_strict(&pb, 3);
    assert_all_proved(&pb);
}

#[test]
fn a_coriolis_matrix_with_the_right_c_qdot_but_not_skew_is_refuted_with_the_state() {
    let pb = robot(ARM3_BAD_SKEW);
    let vs = check_all(&pb, Budget::default());
    let skew: Vec<&Verdict> = vs
        .iter()
        .filter(|v| v.claim.name.starts_with("Ḣ − 2C"))
        .collect();
    assert!(
        skew.iter()
            .any(|v| matches!(v.outcome, Outcome::Refuted(_))),
        "{}",
        table(&vs)
    );
    // (N + Nᵀ)₁₁ = 4q̇₂(a4 sin q2 + a5 sin(q2 + q3)) + 4q̇₃(a5 sin(q2 + q3) + a6 sin q3),
    // recomputed at the counterexample's state and parameters.
    let x = refuted_at(
        &pb,
        "Ḣ − 2C: skew 11",
        &["q2", "q3", "dq2", "dq3", "a4", "a5", "a6"],
    );
    let [q2, q3, dq2, dq3, a4, a5, a6] = x[..] else {
        unreachable!()
    };
    let s23 = (q2 + q3).sin();
    let e11 = 4.0 * dq2 * (a4 * q2.sin() + a5 * s23) + 4.0 * dq3 * (a5 * s23 + a6 * q3.sin());
    let Outcome::Refuted(cx) = verdict(&pb, "Ḣ − 2C: skew 11").outcome else {
        unreachable!()
    };
    assert!(
        e11 != 0.0 && (e11.abs() - cx.lhs).abs() <= 1e-9 * cx.lhs,
        "(N + Nᵀ)₁₁ = {e11} by hand, {} by the claim",
        cx.lhs
    );
    // Symmetry and positive definiteness do not depend on C.
    for v in &vs {
        if v.claim.name.starts_with('H') {
            assert!(matches!(v.outcome, Outcome::Proved { .. }), "{v}");
        }
    }
}

#[test]
fn a_non_symmetric_inertia_matrix_is_refuted_with_the_state() {
    let pb = robot(ARM3_BAD_SYM);
    let x = refuted_at(&pb, "H: H12 = H21", &["q3", "a6"]);
    // H₁₂ − H₂₁ = a6·cos q3, recomputed at the counterexample.
    let Outcome::Refuted(cx) = verdict(&pb, "H: H12 = H21").outcome else {
        unreachable!()
    };
    let by_hand = (x[1] * x[0].cos()).abs();
    assert!(
        by_hand > 0.0 && (by_hand - cx.lhs).abs() <= 1e-6 * by_hand,
        "|a6·cos q3| = {by_hand}, the claim's lhs {}",
        cx.lhs
    );
    for name in ["H: H13 = H31", "H: H23 = H32"] {
        assert!(
            matches!(verdict(&pb, name).outcome, Outcome::Proved { .. }),
            "{name}"
        );
    }
}

#[test]
fn an_inertia_matrix_not_positive_definite_somewhere_is_refuted_with_the_state() {
    let pb = robot(ARM3_BAD_PD);
    let v = verdict(&pb, "H ≻ 0: Δ2");
    let Outcome::Refuted(cx) = &v.outcome else {
        panic!("{v}");
    };
    // The claim is the strict 0 < Δ₂(q), with no margin: refuted only where Δ₂ ≤ 0.
    assert!(v.claim.strict && cx.lhs == 0.0, "{v}");
    // Δ₂ = H₁₁H₂₂ − H₁₂² at the true a and the reduced q2, q3 the counterexample names.
    let at = |n: &str| cx.x.iter().find(|(m, _)| m == n).unwrap().1;
    let (q2, q3) = (at("q2 mod 2π"), at("q3 mod 2π"));
    let (a1, a2, a4, a5, a6) = (0.546, 0.04, 0.18, 0.0375, 0.03);
    let (c2, c3, c23) = (q2.cos(), q3.cos(), (q2 + q3).cos());
    let h11 = a1 + 2.0 * a4 * c2 + 2.0 * a5 * c23 + 2.0 * a6 * c3;
    let h12 = a2 + a4 * c2 + a5 * c23 + 2.0 * a6 * c3;
    let h22 = a2 + 2.0 * a6 * c3;
    let delta2 = h11 * h22 - h12 * h12;
    assert!(
        delta2 <= 0.0 && (delta2 - cx.rhs).abs() <= 1e-12,
        "Δ₂ = {delta2} by hand, {} by the claim: {v}",
        cx.rhs
    );
    assert!(matches!(
        verdict(&pb, "H ≻ 0: Δ1").outcome,
        Outcome::Proved { .. }
    ));
    assert!(v.to_string().contains("lhs 0 ≥ rhs -"), "{v}");
}

/// The H ≻ 0 claims of a robot: one per leading minor, each the strict 0 < Δ_k(q).
fn assert_pd_claims_strict(pb: &Problem, n: usize) {
    let pd: Vec<_> = pb
        .claims
        .iter()
        .filter(|c| c.name.starts_with("H ≻ 0"))
        .collect();
    assert_eq!(pd.len(), n);
    for (k, c) in pd.iter().enumerate() {
        let want = format!("0 < Δ{}(q) (true a, one period)", k + 1);
        assert!(c.strict && c.what == want, "{}: {}", c.name, c.what);
    }
}

const SHAFT_53: &str = include_str!("../../generated/specs/stribeck_53.lac");

#[test]
fn a_controllers_declared_hbar_is_a_claim_proved_when_true_refuted_when_too_small() {
    let pb = controller(SHAFT_53);
    assert!(matches!(
        verdict(&pb, "stribeck: h̄").outcome,
        Outcome::Proved { .. }
    ));
    let small = SHAFT_53.replace("hbar: 1;", "hbar: 0.5;");
    assert_ne!(small, SHAFT_53);
    let pb = controller(&small);
    let v = refuted_at(&pb, "stribeck: h̄", &["v"]);
    assert!(v[0] != 0.0);
}

#[test]
fn a_controllers_declared_gbar_is_a_claim_refuted_when_too_small() {
    // g(x, 0) = [1 + v²]: ‖g(x, 0)‖₁ = 1 + v², so ḡ = 1 + v² holds and ḡ = 1 fails at v ≠ 0.
    let spec = |gbar: &str| {
        format!(
            "pub controller P {{ signals v; error e: rate 1; params a >= 0, b >= 0;
             product p: [1 + v^2 + a] * [v * b] bounds g: [{{a: 1}}], h: [{{b: abs(v)}}], gbar: {gbar};
             law sign; }}"
        )
    };
    let pb = controller(&spec("1 + v^2"));
    assert!(matches!(
        verdict(&pb, "p: ḡ").outcome,
        Outcome::Proved { .. }
    ));
    let pb = controller(&spec("1"));
    let v = refuted_at(&pb, "p: ḡ", &["v"]);
    assert!(v[0] != 0.0);
}

#[test]
fn every_other_generated_robot_spec_is_proved() {
    for spec in [
        include_str!("../../generated/specs/arm2_89.lac"),
        include_str!("../../generated/specs/arm2_95_exp.lac"),
        include_str!("../../generated/specs/arm2_97.lac"),
        include_str!("../../generated/specs/arm2_97_exp.lac"),
    ] {
        assert_all_proved(&robot(spec));
    }
    // (97) does not compensate f_N: its proof uses no (62).
    let lp = robot(include_str!("../../generated/specs/arm2_97.lac"));
    assert!(lp.claims.iter().all(|c| !c.name.ends_with("(62)")));
    assert!(lp.claims.iter().any(|c| c.name == "H ≻ 0: Δ2"));
}
