//! Trigonometric identities z3 rewrites by (each tested in `axioms.rs`): a Coriolis matrix
//! written with sin(2·q)/2 where Ḣ has sin q·cos q is skew-proved by the double-angle
//! identities, and with the factor ½ left out it is refuted; a slope that only the angle-sum
//! identity shows is proved, and half of it refuted.

use lac_verify::claim::robot_claims;
use lac_verify::prove::check;
use lac_verify::{Budget, Outcome};

const ARM: &str = include_str!("specs/double_angle_arm.lac");

fn skew_verdicts(spec: &str) -> Vec<lac_verify::prove::Verdict> {
    let c = lac_generator::robot::compile_str("arm.lac", spec).unwrap_or_else(|d| panic!("{d}"));
    let pb = robot_claims(&c);
    let skew: Vec<_> = pb
        .claims
        .iter()
        .filter(|c| c.name.starts_with("Ḣ − 2C: skew"))
        .collect();
    assert_eq!(skew.len(), 3, "skew 11, 12, 22");
    skew.into_iter()
        .map(|c| check(&pb, c, Budget::default()))
        .collect()
}

#[test]
fn a_coriolis_matrix_with_double_angles_is_skew_proved() {
    for v in skew_verdicts(ARM) {
        assert!(matches!(v.outcome, Outcome::Proved { .. }), "{v}");
    }
}

#[test]
fn the_same_matrix_without_its_half_is_refuted() {
    let wrong = ARM.replace("[[a2 * sin(2 * q2) / 2 * dq2,", "[[a2 * sin(2 * q2) * dq2,");
    assert_ne!(wrong, ARM);
    let refuted = skew_verdicts(&wrong)
        .into_iter()
        .filter(|v| matches!(v.outcome, Outcome::Refuted(_)))
        .count();
    assert!(refuted >= 1);
}

/// sin(a + x) − sin a·cos x is cos a·sin x: its slope in a is bounded by |sin x| only through
/// the angle-sum identity, which z3 rewrites by (tested in `axioms.rs`); half the bound is
/// refuted.
#[test]
fn a_sum_of_angles_is_expanded_for_z3() {
    let spec = |bound: &str| {
        format!(
            "pub controller S {{ signals x; error e: rate 1; params a;
                lipschitz nl: sin(a + x) - sin(a) * cos(x) bounds {{a: {bound}}}; law sign; }}"
        )
    };
    let r = lac_verify::prove(&spec("abs(sin(x))"));
    assert!(r.all_proved(), "{r}");
    let r = lac_verify::prove(&spec("0.5 * abs(sin(x))"));
    let v = r.verdict("nl.a").unwrap();
    assert!(matches!(v.outcome, Outcome::Refuted(_)), "{v}");
}
