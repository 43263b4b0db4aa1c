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

/// A one-link arm from a URDF in `verify/tests/specs/`.
fn one_link(urdf: &str) -> Problem {
    let file = format!("{}/tests/specs/one_link.lac", env!("CARGO_MANIFEST_DIR"));
    let spec = format!(
        "pub robot OneLink {{
            urdf \"{urdf}\" joints [j1];
            params standard within 50%;
            lambda [5];
            kd [10];
            gains a [5];
            law lp;
            desired q1 = sin(t);
        }}"
    );
    let c = lac_generator::robot::compile_str(&file, &spec).unwrap_or_else(|d| panic!("{d}"));
    robot_claims(&c)
}

#[test]
fn a_link_violating_the_triangle_inequality_is_refuted_at_its_line() {
    // Issue 22: izz = 0.05 > ixx + iyy = 0.02 is no rigid body, though its spatial inertia is
    // positive definite (every other claim is proved).
    let pb = one_link("flat_link.urdf");
    let v = verdict(&pb, "link arm: physical");
    let Outcome::Refuted(cx) = &v.outcome else {
        panic!("{v}");
    };
    // The smallest of m and the principal minors of ½tr(I_C)·1 − I_C: its (3, 3) entry,
    // ½(ixx + iyy − izz) = −0.015.
    assert!((cx.rhs - -0.015).abs() < 1e-12 && cx.lhs == 0.0, "{v}");
    let text = include_str!("specs/flat_link.urdf");
    let line = position(text, "<link name=\"arm\">").0;
    assert!(
        v.claim
            .what
            .contains(&format!("link `arm` at flat_link.urdf:{line}")),
        "{v}"
    );
    // The body's pseudo-inertia (about the joint's origin) is not positive semidefinite either.
    assert!(matches!(
        verdict(&pb, "body 1: J ⪰ 0").outcome,
        Outcome::Refuted(_)
    ));
    for name in ["body 1: m > 0", "body 1: μ·1 ≺ I", "H ⪰ m·I", "H ⪯ M·I"] {
        assert!(proved(&verdict(&pb, name)), "{name}");
    }
    // izz = 0.015 ≤ 0.02: consistent.
    let pb = one_link("solid_link.urdf");
    for name in ["link arm: physical", "body 1: J ⪰ 0"] {
        assert!(proved(&verdict(&pb, name)), "{name}");
    }
}

/// The names of a problem's claims.
fn names(pb: &Problem) -> Vec<&str> {
    pb.claims.iter().map(|c| c.name.as_str()).collect()
}

/// The number a claim states after `key = ` in its text (`m = 0.0021 (…`).
fn stated(pb: &Problem, name: &str, key: &str) -> f64 {
    let c = pb.claims.iter().find(|c| c.name == name).unwrap();
    let tail = &c.what[c.what.find(&format!("{key} = ")).unwrap() + key.len() + 3..];
    let end = tail.find([' ', ',', ')']).unwrap_or(tail.len());
    tail[..end]
        .parse()
        .unwrap_or_else(|e| panic!("{}: {e}", c.what))
}

#[test]
fn every_claim_kind_of_a_written_arm_exists() {
    // One test per kind: a kind that disappears (as the skew claim did for a kinked H) fails.
    const ARM2_95: &str = include_str!("../../generated/specs/arm2_95.lac");
    let with_gbar = ARM2_95.replacen("hbar: 1;", "hbar: 1, gbar: 1;", 1);
    assert_ne!(with_gbar, ARM2_95);
    let pb = robot(&with_gbar);
    let have = names(&pb);
    for (kind, want) in [
        (
            "Assumption 3",
            vec!["joint1.g[0].d1", "joint1.h[0].w1", "joint2.h[0].w2"],
        ),
        ("Remark 2", vec!["joint1: h̄", "joint1: ḡ", "joint2: h̄"]),
        ("(62)", vec!["joint1: (62)", "joint2: (62)"]),
        ("H = Hᵀ", vec!["H: H12 = H21"]),
        ("H ≻ 0", vec!["H ≻ 0: Δ1", "H ≻ 0: Δ2"]),
        ("m·I ≺ H", vec!["H ⪰ m·I: Δ1", "H ⪰ m·I: Δ2"]),
        ("H ≺ M·I", vec!["H ⪯ M·I: Δ1", "H ⪯ M·I: Δ2"]),
        (
            "Ḣ − 2C",
            vec!["Ḣ − 2C: skew 11", "Ḣ − 2C: skew 12", "Ḣ − 2C: skew 22"],
        ),
    ] {
        for w in want {
            assert!(have.contains(&w), "{kind}: no `{w}` in {have:?}");
        }
    }
    for name in ["joint1: ḡ", "H ⪰ m·I: Δ2", "H ⪯ M·I: Δ2"] {
        assert!(proved(&verdict(&pb, name)), "{name}");
    }
}

#[test]
fn every_claim_kind_of_a_urdf_arm_exists() {
    let file = format!(
        "{}/../generated/specs/ur5_95.lac",
        env!("CARGO_MANIFEST_DIR")
    );
    let source = std::fs::read_to_string(&file).unwrap();
    let c = lac_generator::robot::compile_str(&file, &source).unwrap();
    let pb = robot_claims(&c);
    let have = names(&pb);
    for want in [
        "body 1: m > 0",
        "body 6: I_C ≻ 0: Δ3",
        "link shoulder_link: physical",
        "link wrist_3_link: physical",
        "body 1: J ⪰ 0",
        "body 6: J ⪰ 0",
        "body 1: μ·1 ≺ I",
        "body 6: I ≺ λ̄·1",
        "H ⪰ m·I",
        "H ⪯ M·I",
    ] {
        assert!(have.contains(&want), "no `{want}` in {have:?}");
    }
}

/// λ_min and λ_max of H(q) at the truth over `samples` random q: in [−3.2, 3.2] for a revolute
/// joint (a whole period) and within its URDF limits for a prismatic one.
fn sampled_spectrum(c: &lac_generator::robot::CompiledRobot, samples: usize) -> (f64, f64) {
    use lac_generator::robot::urdf::JointKind;
    let arm = lac_verify::simulate::arm::Arm::new(c);
    let r = &c.robot;
    let range = |i: usize| match r.chain.as_ref().map(|ch| &ch.joints[i]) {
        Some(j) if j.kind == JointKind::Prismatic => {
            let l = j.limits.unwrap();
            (l.lower, l.upper)
        }
        _ => (-3.2, 3.2),
    };
    let mut rng = lac_verify::rng::Rng::new(22);
    let theta: Vec<f64> = r
        .truth
        .iter()
        .map(|t| if t.is_finite() { *t } else { 0.0 })
        .collect();
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for _ in 0..samples {
        let q: Vec<f64> = (0..r.n)
            .map(|i| {
                let (a, b) = range(i);
                rng.uniform(a, b)
            })
            .collect();
        let (h, _) = arm.model(&q, &vec![0.0; r.n], &theta);
        let (a, b) = lac_verify::claim::robot::symmetric_eigen_extremes(h);
        lo = lo.min(a);
        hi = hi.max(b);
    }
    (lo, hi)
}

#[test]
fn the_stated_m_and_m_bound_the_spectrum_of_h_at_random_states() {
    // The derivation for URDF chains (‖X_k‖ ≤ 1 + |r|₁/2 + |r|²/8, μ_k·1 ≺ I_k ≺ λ̄_k·1) checked against
    // the model's own H: every sampled eigenvalue lies in [m, M].
    for arm in ["ur5_95", "panda_95"] {
        let file = format!(
            "{}/../generated/specs/{arm}.lac",
            env!("CARGO_MANIFEST_DIR")
        );
        let source = std::fs::read_to_string(&file).unwrap();
        let c = lac_generator::robot::compile_str(&file, &source).unwrap();
        let pb = robot_claims(&c);
        let (m, big_m) = (stated(&pb, "H ⪰ m·I", "m"), stated(&pb, "H ⪯ M·I", "M"));
        let (lo, hi) = sampled_spectrum(&c, 300);
        println!("{arm}: m = {m}, M = {big_m}, sampled spectrum of H [{lo:.3e}, {hi:.3e}]");
        assert!(
            0.0 < m && m <= lo && hi <= big_m,
            "{arm}: m = {m}, M = {big_m}, sampled [{lo}, {hi}]"
        );
    }
    // A revolute–prismatic chain: the bounds hold within the prismatic joints' limits.
    let file = format!(
        "{}/../generated/robots/synthetic/chain_rp.lac",
        env!("CARGO_MANIFEST_DIR")
    );
    let spec = "pub robot ChainRp {
        urdf \"chain_rp.urdf\" joints [joint_1, joint_2, joint_3, joint_4];
        params standard within 50%;
        lambda [5, 5, 5, 5];
        kd [10, 10, 10, 10];
        gains a [1];
        law lp;
        desired q1 = sin(t), q2 = 0.1 * sin(t), q3 = sin(t), q4 = 0.1 * sin(t);
    }";
    let c = lac_generator::robot::compile_str(&file, spec).unwrap_or_else(|d| panic!("{d}"));
    let pb = robot_claims(&c);
    let (m, big_m) = (stated(&pb, "H ⪰ m·I", "m"), stated(&pb, "H ⪯ M·I", "M"));
    assert!(
        pb.claims
            .iter()
            .any(|c| c.what.contains("prismatic joints within their URDF limits"))
    );
    let (lo, hi) = sampled_spectrum(&c, 1000);
    println!("chain_rp: m = {m}, M = {big_m}, sampled spectrum of H [{lo:.3e}, {hi:.3e}]");
    assert!(
        0.0 < m && m <= lo && hi <= big_m,
        "chain_rp: m = {m}, M = {big_m}, [{lo}, {hi}]"
    );
    for name in ["H ⪰ m·I", "H ⪯ M·I"] {
        assert!(proved(&verdict(&pb, name)), "{name}");
    }
    // A written arm: the claims' m and M bracket the sampled spectrum too, with the factor 2.
    const ARM2_95: &str = include_str!("../../generated/specs/arm2_95.lac");
    let c = lac_generator::robot::compile_str("spec.lac", ARM2_95).unwrap();
    let pb = robot_claims(&c);
    let (m, big_m) = (
        stated(&pb, "H ⪰ m·I: Δ1", "m"),
        stated(&pb, "H ⪯ M·I: Δ1", "M"),
    );
    let (lo, hi) = sampled_spectrum(&c, 2000);
    println!("arm2_95: m = {m}, M = {big_m}, sampled spectrum of H [{lo:.3e}, {hi:.3e}]");
    assert!(
        0.0 < m && m <= lo / 2.0 && 2.0 * hi <= big_m && big_m <= 2.2 * hi,
        "m = {m}, M = {big_m}, [{lo}, {hi}]"
    );
}

#[test]
fn an_inertia_with_infimum_zero_is_refuted_uniformly() {
    // Issue 22 item 3: a1/(1 + q1²) > 0 everywhere (the pointwise claim is proved), but no
    // m > 0 bounds it below: the uniform claim is refuted at a large q1.
    let spec = one_joint("a1 / (1 + q1^2)", "-a1 * q1 / (1 + q1^2)^2 * dq1");
    let pb = robot(&spec);
    assert!(proved(&verdict(&pb, "H ≻ 0: Δ1")));
    let v = verdict(&pb, "H ⪰ m·I: Δ1");
    let Outcome::Refuted(cx) = &v.outcome else {
        panic!("{v}");
    };
    let q1 = cx.x.iter().find(|(n, _)| n == "q1").unwrap().1;
    let m = stated(&pb, "H ⪰ m·I: Δ1", "m");
    assert!(0.5 / (1.0 + q1 * q1) <= m, "q1 = {q1}, m = {m}: {v}");
}
