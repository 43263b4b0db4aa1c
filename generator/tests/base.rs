//! The base parameters of a URDF chain (docs/urdf.md §6): their number against Pinocchio's
//! rank of its own stacked regressors, and Y_b β = Y π at random states for random π.

mod pinocchio;

use lac_generator::ir::eval::{Env, eval_many, unit_samples};
use lac_generator::ir::{Graph, Var};
use lac_generator::robot::base::base_set;
use lac_generator::robot::rnea::{self, GRAVITY, Kinematics, PER_BODY, Rates};
use pinocchio::{CHAIN_RP, PANDA, UR5, chain, fixtures};

/// The rank Pinocchio's fixtures give (an SVD of 200 stacked regressors), the base set's
/// size, and at `states` random states and random π ∈ [−1, 1]: Y_b β(π) = Y π to 1e-10 of the
/// largest entry, Y_b the kept columns of the Slotine–Li Y.
fn base_parameters_hold(robot: &str, urdf: &str, states: usize) {
    let chain = chain(robot, urdf);
    let n = chain.joints.len();
    let base = base_set(&chain).unwrap_or_else(|e| panic!("{robot}: {e}"));
    let rank = fixtures(robot)["meta"]["regressor_rank"].as_u64().unwrap() as usize;
    assert_eq!(
        base.kept.len(),
        rank,
        "{robot}: base parameters against Pinocchio's rank"
    );
    assert!(
        base.gap.0 < 1e-12 && base.gap.1 > 1e-6,
        "{robot}: the residuals straddle the tolerance: {:?}",
        base.gap
    );
    let mut g = Graph::new();
    let vars = |g: &mut Graph, k: usize| -> Vec<_> {
        (0..n)
            .map(|i| g.var(Var::Signal((k * n + i) as u16)))
            .collect()
    };
    let (q, dq, dqr, ddqr) = (
        vars(&mut g, 0),
        vars(&mut g, 1),
        vars(&mut g, 2),
        vars(&mut g, 3),
    );
    let k = Kinematics::new(&mut g, &chain, &q);
    let rates = Rates {
        dq: &dq,
        dqr: &dqr,
        ddqr: &ddqr,
        gravity: GRAVITY,
    };
    let y = rnea::regressor(&mut g, &k, &rates);
    let mut unit = unit_samples(0xBA5E ^ n as u64);
    let mut draw = |lo: f64, hi: f64| lo + (hi - lo) * unit();
    for s in 0..states {
        let signals: Vec<f64> = (0..4 * n)
            .map(|i| {
                if i < n {
                    draw(-3.2, 3.2)
                } else {
                    draw(-2.0, 2.0)
                }
            })
            .collect();
        let pi: Vec<f64> = (0..PER_BODY * n).map(|_| draw(-1.0, 1.0)).collect();
        let beta = base.beta(&pi);
        let env = Env {
            signals: &signals,
            ..Env::default()
        };
        for (i, row) in y.iter().enumerate() {
            let v = eval_many(&g, row, &env);
            let full: f64 = v.iter().zip(&pi).map(|(a, b)| a * b).sum();
            let reduced: f64 = base.kept.iter().zip(&beta).map(|(&c, b)| v[c] * b).sum();
            let scale = v.iter().fold(1.0f64, |m, x| m.max(x.abs()));
            assert!(
                (full - reduced).abs() <= 1e-10 * scale,
                "{robot} state {s}, row {i}: Y π = {full:e}, Y_b β = {reduced:e}"
            );
        }
    }
}

#[test]
fn the_pandas_base_parameters_reproduce_its_torques() {
    base_parameters_hold("panda", PANDA, 1000);
}

#[test]
fn the_ur5s_base_parameters_reproduce_its_torques() {
    base_parameters_hold("ur5", UR5, 1000);
}

#[test]
fn the_prismatic_chains_base_parameters_reproduce_its_torques() {
    base_parameters_hold("chain_rp", CHAIN_RP, 1000);
}

/// The Panda's grouping carries its URDF's geometry exactly: panda_joint4 sits 0.316 m along
/// link 3 (`xyz="0 -0.316 0"`), so m_3 joins hy_2's combination with −0.316 and ixx_2's with
/// 0.316² = 0.099856 — to the last bit, after the solve's rounding is taken off.
#[test]
fn the_pandas_base_parameters_group_with_its_link_lengths() {
    let chain = chain("panda", PANDA);
    let base = base_set(&chain).expect("a clear rank");
    let group_of = |leading: usize| {
        let j = base.kept.iter().position(|&k| k == leading).expect("kept");
        base.grouped[j].clone()
    };
    // Standard order: body 2's hy is 10 + 2, its ixx 10 + 4; body 3's m is 20.
    assert!(group_of(12).contains(&(20, -0.316)), "{:?}", group_of(12));
    assert!(group_of(14).contains(&(20, 0.099856)), "{:?}", group_of(14));
}
