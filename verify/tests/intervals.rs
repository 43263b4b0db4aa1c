//! The interval fallback proves on its own what it can (bounds with constant L, here Coulomb's
//! |∂f/∂F_c| = |sgn v| ≤ 1 and Stribeck's |∂g/∂F_s| ≤ 1), and never proves a false claim.

use lac_verify::branch;
use lac_verify::claim::claims;

fn problem(spec: &str) -> lac_verify::claim::Problem {
    claims(&lac_generator::compile_str("t.lac", spec).unwrap_or_else(|d| panic!("{d}")))
}

#[test]
fn intervals_prove_constant_bounds_and_reject_false_ones() {
    let pb = problem(lac_generated::stribeck_56::StribeckShaftCoulomb::SPEC);
    for name in ["coulomb.fc", "stribeck.g[0].d"] {
        let c = pb.claims.iter().find(|c| c.name == name).unwrap();
        assert!(
            branch::prove(&pb, c.lhs, c.rhs, 20_000),
            "{name} should be shown by intervals"
        );
    }
    let wrong = problem(
        "pub controller W {
            signals v;
            error e: rate 1, known 0;
            params fc >= 0;
            lipschitz c: -fc * (2 * sgn(v)) bounds {fc: 1.5};
            law sign;
        }",
    );
    let c = wrong.claims.iter().find(|c| c.name == "c.fc").unwrap();
    assert!(
        !branch::prove(&wrong, c.lhs, c.rhs, 20_000),
        "|2·sgn v| ≤ 1.5 is false"
    );
}
