//! The simulated arm of a URDF chain takes C(q, q̇)q̇ + g(q) from one pass of the recursion
//! (`from_urdf::bias`) instead of the n columns of C: on the Panda's spec, at random states and
//! parameters, it is the spec's own Σ_k C_ik q̇_k + g_i to 1e-10 relative, and H is the spec's.

use lac_generator::ir::eval::{Env, eval_many, unit_samples};
use lac_verify::simulate::arm::Arm;

#[test]
fn the_pandas_one_pass_bias_is_its_c_times_dq_plus_g() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../generated/specs/panda_95.lac"
    );
    let source = std::fs::read_to_string(path).expect("the Panda's spec");
    let c = lac_generator::robot::compile_str(path, &source).unwrap_or_else(|d| panic!("{d}"));
    let r = &c.robot;
    let n = r.n;
    assert!(r.chain.is_some(), "the Panda is a URDF chain");
    let arm = Arm::new(&c);
    let mut unit = unit_samples(0xB1A5);
    for _ in 0..50 {
        let q: Vec<f64> = (0..n).map(|_| 6.0 * unit() - 3.0).collect();
        let dq: Vec<f64> = (0..n).map(|_| 4.0 * unit() - 2.0).collect();
        let theta: Vec<f64> = r.truth.iter().map(|t| t * (0.5 + unit())).collect();
        let (h, rest) = arm.model(&q, &dq, &theta);
        let signals = [q.as_slice(), dq.as_slice()].concat();
        let env = Env {
            signals: &signals,
            params: &theta,
            ..Env::default()
        };
        let cs: Vec<_> = r.coriolis.iter().flatten().copied().collect();
        let cv = eval_many(&r.graph, &cs, &env);
        let gv = eval_many(&r.graph, &r.gravity, &env);
        let hs: Vec<_> = r.inertia.iter().flatten().copied().collect();
        let hv = eval_many(&r.graph, &hs, &env);
        let fs: Vec<_> = r.friction.iter().chain(&c.law.f_n).copied().collect();
        let fv = eval_many(&r.graph, &fs, &env);
        for i in 0..n {
            let want: f64 = (0..n).map(|k| cv[i * n + k] * dq[k]).sum::<f64>() + gv[i];
            let friction = fv[i] + fv[n + i];
            let got = rest[i] - friction;
            let scale = 1.0 + want.abs();
            assert!(
                (got - want).abs() <= 1e-10 * scale,
                "joint {}: C q̇ + g = {want}, one pass {got}",
                i + 1
            );
            for k in 0..n {
                assert_eq!(h[i][k], hv[i * n + k], "H{}{}", i + 1, k + 1);
            }
        }
    }
}
