//! The laws other than (95) on the URDF arms, through the O(n) recursions the generator emits:
//! (97) at the true estimates is −K_D s + H q̈_r + C q̇_r + g + Zα with H, C, g, Zα the model's
//! own (its O(n²) entries), on the Panda and the UR5, with standard and with base parameters;
//! and the scalar estimator (89) derives for both arms.

use lac_generator::ir::eval::{Env, eval_many};
use lac_generator::robot::{self, CompiledRobot};
use lac_verify::rng::Rng;
use lac_verify::simulate::arm::Arm;

/// A checked-in spec of `arm` with its law line replaced (and `params` too, when given).
fn variant(arm: &str, law: &str, params: Option<&str>) -> CompiledRobot {
    let file = format!(
        "{}/../generated/specs/{arm}_95.lac",
        env!("CARGO_MANIFEST_DIR")
    );
    let source = std::fs::read_to_string(&file).expect("the spec");
    let mut text: String = source
        .lines()
        .map(|l| {
            if l.trim_start().starts_with("law ") {
                format!("    {law}")
            } else if let (Some(p), true) = (params, l.trim_start().starts_with("params standard"))
            {
                format!("    {p}")
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    text.push('\n');
    robot::compile_str(&file, &text).unwrap_or_else(|d| panic!("{d}"))
}

/// At 100 random states: (97)'s τ at â = a, α̂ = α against the model's H, C, g and Zα.
fn lp_is_the_model_at_the_truth(c: &CompiledRobot) {
    let r = &c.robot;
    let n = r.n;
    let arm = Arm::new(c);
    let est = &r.truth[..r.n_a + r.n_alpha];
    assert!(
        est.iter().all(|x| x.is_finite()),
        "every a and α has a truth"
    );
    assert_eq!(c.law.estimates.len(), est.len(), "(97): â and α̂ only");
    let mut rng = Rng::new(0x0097_0013 ^ n as u64);
    let mut scratch = Vec::new();
    let model: Vec<_> = r
        .inertia
        .iter()
        .flatten()
        .chain(r.coriolis.iter().flatten())
        .chain(&r.gravity)
        .chain(&r.friction)
        .copied()
        .collect();
    for k in 0..100 {
        let mut draw = |lo: f64, hi: f64| rng.uniform(lo, hi);
        let inputs: Vec<f64> = (0..5 * n).map(|_| draw(-1.5, 1.5)).collect();
        let (tau, _) = arm.law(&inputs, est, &mut scratch);
        let (q, dq) = (&inputs[..n], &inputs[n..2 * n]);
        let (qd, dqd, ddqd) = (
            &inputs[2 * n..3 * n],
            &inputs[3 * n..4 * n],
            &inputs[4 * n..],
        );
        let signals = [q, dq].concat();
        let env = Env {
            signals: &signals,
            params: &r.truth,
            ..Env::default()
        };
        let v = eval_many(&r.graph, &model, &env);
        let (h, rest) = v.split_at(n * n);
        let (cm, rest) = rest.split_at(n * n);
        let (g, za) = rest.split_at(n);
        let want: Vec<f64> = (0..n)
            .map(|i| {
                let (qt, qtd) = (q[i] - qd[i], dq[i] - dqd[i]);
                let s = qtd + r.lambda[i] * qt;
                let mut t = -r.kd[i] * s + g[i] + za[i];
                for j in 0..n {
                    let qrd = dqd[j] - r.lambda[j] * (q[j] - qd[j]);
                    let qrdd = ddqd[j] - r.lambda[j] * (dq[j] - dqd[j]);
                    t += h[i * n + j] * qrdd + cm[i * n + j] * qrd;
                }
                t
            })
            .collect();
        let scale = want.iter().fold(1.0f64, |m, x| m.max(x.abs()));
        for i in 0..n {
            assert!(
                (tau[i] - want[i]).abs() <= 1e-9 * scale,
                "{} state {k}, joint {}: τ = {:e}, the model gives {:e}",
                r.name,
                i + 1,
                tau[i],
                want[i]
            );
        }
    }
}

#[test]
fn the_pandas_lp_law_is_its_model_at_the_truth() {
    lp_is_the_model_at_the_truth(&variant("panda", "law lp;", None));
}

#[test]
fn the_ur5s_lp_law_is_its_model_at_the_truth() {
    lp_is_the_model_at_the_truth(&variant("ur5", "law lp;", None));
}

#[test]
fn the_lp_law_with_base_parameters_is_the_model_at_the_truth() {
    let c = variant("ur5", "law lp;", Some("params base within 50%;"));
    assert_eq!(c.robot.n_a, 36, "the UR5's base parameters");
    lp_is_the_model_at_the_truth(&c);
}

#[test]
fn the_scalar_estimator_derives_for_both_arms() {
    for (arm, n) in [("panda", 7), ("ur5", 6)] {
        let eps = vec!["0.05"; n].join(", ");
        let law = format!("law smooth(eps = [{eps}]);\n    estimator scalar;");
        let c = variant(arm, &law, None);
        let n = c.robot.n;
        assert_eq!(c.law.estimates.len(), 3, "{arm}: â, α̂, β̂ of (89)");
        let a = Arm::new(&c);
        let inputs: Vec<f64> = (0..5 * n).map(|k| 0.1 * (k as f64).sin()).collect();
        let (tau, rates) = a.law(&inputs, &[1.0, 1.0, 1.0], &mut Vec::new());
        assert!(
            tau.iter().chain(&rates).all(|x| x.is_finite()),
            "{arm}: {tau:?}"
        );
        // (89)'s rates are γ·Σ_i (·)_max,i |s̄_i| ≥ 0.
        assert!(rates.iter().all(|&x| x >= 0.0), "{arm}: {rates:?}");
    }
}
