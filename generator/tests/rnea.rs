//! The Slotine–Li recursion in the IR (`robot::rnea`) against Pinocchio's fixtures for the
//! vendored Panda and UR5: H (crba), C q̇ + g (rnea at zero acceleration), g, τ, the matrix C,
//! the joint torque regressor and H q̈_r + C q̇_r + g, at each fixture's 200 states, to 1e-10
//! relative; and, at 1000 random states of their own, Y·π = H q̈_r + C q̇_r + g and Ḣ − 2C skew.

use lac_generator::ir::eval::{Env, eval_many, unit_samples};
use lac_generator::ir::{Graph, Id, Var};
use lac_generator::robot::rnea::{self, GRAVITY, Kinematics, Rates};
use lac_generator::robot::urdf::Chain;
use serde_json::Value;

mod pinocchio;
use pinocchio::{CHAIN_RP, PANDA, UR5, chain, fixtures, floats};

fn matrix(v: &Value) -> Vec<f64> {
    v.as_array()
        .expect("rows")
        .iter()
        .flat_map(floats)
        .collect()
}

/// The chain's expressions with q = Signal(0..n), q̇ = Signal(n..2n), q̇_r = Signal(2n..3n),
/// q̈_r = Signal(3n..4n), π = Param(0..10n).
struct Model {
    graph: Graph,
    n: usize,
    /// Y(q, q̇, q̇_r, q̈_r), row-major n × 10n.
    y: Vec<Id>,
    /// H, C (row-major n × n), g.
    h: Vec<Id>,
    c: Vec<Id>,
    g: Vec<Id>,
    /// Y·π by `rnea::times` (O(n)).
    y_pi: Vec<Id>,
    /// Yᵀy by `rnea::transpose_times` (O(n)), y = Signal(4n..5n).
    y_t: Vec<Id>,
    /// H x by `rnea::times` with q̈_r = x = Signal(4n..5n), nothing moving, no gravity.
    h_x: Vec<Id>,
}

impl Model {
    fn new(chain: &Chain) -> Model {
        let n = chain.joints.len();
        let mut graph = Graph::new();
        let vars = |g: &mut Graph, k: usize| -> Vec<Id> {
            (0..n)
                .map(|i| g.var(Var::Signal((k * n + i) as u16)))
                .collect()
        };
        let (q, dq, dqr, ddqr) = (
            vars(&mut graph, 0),
            vars(&mut graph, 1),
            vars(&mut graph, 2),
            vars(&mut graph, 3),
        );
        let x = vars(&mut graph, 4);
        let k = Kinematics::new(&mut graph, chain, &q);
        let rates = Rates {
            dq: &dq,
            dqr: &dqr,
            ddqr: &ddqr,
            gravity: GRAVITY,
        };
        let y = rnea::regressor(&mut graph, &k, &rates);
        let pi: Vec<Id> = (0..rnea::PER_BODY * n)
            .map(|p| graph.var(Var::Param(p as u16)))
            .collect();
        let d = rnea::dynamics(&mut graph, &k, &dq, GRAVITY, &pi);
        let y_pi = rnea::times(&mut graph, &k, &rates, &pi);
        let y_t = rnea::transpose_times(&mut graph, &k, &rates, &x);
        let zeros = vec![graph.constant(0.0); n];
        let still = Rates {
            dq: &zeros,
            dqr: &zeros,
            ddqr: &x,
            gravity: [0.0; 3],
        };
        let h_x = rnea::times(&mut graph, &k, &still, &pi);
        Model {
            graph,
            n,
            y: y.concat(),
            h: d.inertia.concat(),
            c: d.coriolis.concat(),
            g: d.gravity,
            y_pi,
            y_t,
            h_x,
        }
    }

    fn eval(&self, roots: &[Id], signals: &[f64], params: &[f64]) -> Vec<f64> {
        let env = Env {
            signals,
            params,
            ..Env::default()
        };
        eval_many(&self.graph, roots, &env)
    }
}

fn mat_vec(m: &[f64], v: &[f64]) -> Vec<f64> {
    let cols = v.len();
    m.chunks(cols)
        .map(|row| row.iter().zip(v).map(|(a, b)| a * b).sum())
        .collect()
}

fn add(a: &[f64], b: &[f64]) -> Vec<f64> {
    a.iter().zip(b).map(|(x, y)| x + y).collect()
}

/// ‖got − want‖_∞ ≤ tol·‖want‖_∞ (‖want‖ at least 1e-300, so a zero want needs a zero got).
fn close(what: &str, got: &[f64], want: &[f64], tol: f64) {
    assert_eq!(got.len(), want.len(), "{what}: length");
    let scale = want.iter().fold(1e-300f64, |m, x| m.max(x.abs()));
    let err = got
        .iter()
        .zip(want)
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    assert!(
        err <= tol * scale,
        "{what}: max error {err:e} against a largest entry {scale:e} (relative {:e})",
        err / scale
    );
}

fn agrees_with_pinocchio(robot: &str, urdf: &str) {
    let chain = chain(robot, urdf);
    let model = Model::new(&chain);
    let n = model.n;
    let all = fixtures(robot);
    let pi = floats(&all["meta"]["parameters"]);
    assert_eq!(pi.len(), 10 * n);
    let states = all["states"].as_array().expect("states");
    assert!(states.len() >= 200, "{robot}: {} states", states.len());
    for (k, s) in states.iter().enumerate() {
        let (q, dq, ddq) = (floats(&s["q"]), floats(&s["dq"]), floats(&s["ddq"]));
        let (dqr, ddqr) = (floats(&s["dqr"]), floats(&s["ddqr"]));
        let at = |a: &[f64], b: &[f64]| [q.as_slice(), &dq, a, b].concat();
        let here = |what: &str| format!("{robot} state {k}: {what}");

        let h = model.eval(&model.h, &at(&dqr, &ddqr), &pi);
        let c = model.eval(&model.c, &at(&dqr, &ddqr), &pi);
        let g = model.eval(&model.g, &at(&dqr, &ddqr), &pi);
        close(&here("H"), &h, &matrix(&s["H"]), 1e-10);
        close(&here("C"), &c, &matrix(&s["C"]), 1e-10);
        close(&here("g"), &g, &floats(&s["g"]), 1e-10);
        close(
            &here("C q̇ + g"),
            &add(&mat_vec(&c, &dq), &g),
            &floats(&s["nle"]),
            1e-10,
        );

        // The regressor with q̇_r = q̇, q̈_r = q̈ is Pinocchio's, column for column.
        let y = model.eval(&model.y, &at(&dq, &ddq), &pi);
        close(&here("Y"), &y, &matrix(&s["Y"]), 1e-10);
        close(
            &here("Y·π = τ"),
            &mat_vec(&y, &pi),
            &floats(&s["tau"]),
            1e-10,
        );
        // Slotine–Li: Y(q, q̇, q̇_r, q̈_r)·π = H q̈_r + C q̇_r + g with Pinocchio's C.
        let y_sl = model.eval(&model.y, &at(&dqr, &ddqr), &pi);
        close(
            &here("Y_SL·π"),
            &mat_vec(&y_sl, &pi),
            &floats(&s["slotine_li"]),
            1e-10,
        );
    }
}

#[test]
fn the_panda_recursion_agrees_with_pinocchio() {
    agrees_with_pinocchio("panda", PANDA);
}

#[test]
fn the_ur5_recursion_agrees_with_pinocchio() {
    agrees_with_pinocchio("ur5", UR5);
}

/// Prismatic joints (docs/urdf.md §5), along x and along an unaligned axis, between revolute
/// ones.
#[test]
fn the_prismatic_chains_recursion_agrees_with_pinocchio() {
    let chain = chain("chain_rp", CHAIN_RP);
    let kinds: Vec<_> = chain.joints.iter().map(|j| j.kind).collect();
    use lac_generator::robot::urdf::JointKind::{Prismatic, Revolute};
    assert_eq!(kinds, [Revolute, Prismatic, Revolute, Prismatic]);
    agrees_with_pinocchio("chain_rp", CHAIN_RP);
}

#[test]
fn the_prismatic_chains_regressor_and_skew_symmetry_hold_at_1000_states() {
    properties_hold("chain_rp", CHAIN_RP, 1000);
}

/// At `states` random states (q in [−π, π], rates in [−2, 2], π the URDF's): Y·π equals
/// H q̈_r + C q̇_r + g from the generated H, C, g, and Ḣ − 2C is skew, with Ḣ by central
/// differences of H along q̇ (step 1e-6; the tolerance 1e-6 relative is the difference's error).
fn properties_hold(robot: &str, urdf: &str, states: usize) {
    let chain = chain(robot, urdf);
    let model = Model::new(&chain);
    let n = model.n;
    let pi: Vec<f64> = chain.joints.iter().flat_map(|j| j.parameters).collect();
    let mut unit = unit_samples(0x5EED_0013 ^ n as u64);
    let mut draw = |lo: f64, hi: f64| lo + (hi - lo) * unit();
    for k in 0..states {
        let q: Vec<f64> = (0..n)
            .map(|_| draw(-std::f64::consts::PI, std::f64::consts::PI))
            .collect();
        let rates: Vec<f64> = (0..3 * n).map(|_| draw(-2.0, 2.0)).collect();
        let (dq, dqr, ddqr) = (&rates[..n], &rates[n..2 * n], &rates[2 * n..]);
        let signals = [q.as_slice(), dq, dqr, ddqr].concat();
        let y = model.eval(&model.y, &signals, &pi);
        let h = model.eval(&model.h, &signals, &pi);
        let c = model.eval(&model.c, &signals, &pi);
        let g = model.eval(&model.g, &signals, &pi);
        let sum = add(&add(&mat_vec(&h, ddqr), &mat_vec(&c, dqr)), &g);
        close(
            &format!("{robot} random state {k}: Y·π = H q̈_r + C q̇_r + g"),
            &mat_vec(&y, &pi),
            &sum,
            1e-10,
        );
        // Ḣ = ∂H/∂q · q̇ by a central difference.
        let step = 1e-6;
        let shifted = |sign: f64| -> Vec<f64> {
            let qs: Vec<f64> = q.iter().zip(dq).map(|(a, b)| a + sign * step * b).collect();
            let s = [qs.as_slice(), dq, dqr, ddqr].concat();
            model.eval(&model.h, &s, &pi)
        };
        let (up, down) = (shifted(1.0), shifted(-1.0));
        let hdot: Vec<f64> = up
            .iter()
            .zip(&down)
            .map(|(a, b)| (a - b) / (2.0 * step))
            .collect();
        let scale = hdot.iter().fold(1e-300f64, |m, x| m.max(x.abs()));
        for i in 0..n {
            for j in 0..n {
                let m_ij = hdot[i * n + j] - 2.0 * c[i * n + j];
                let m_ji = hdot[j * n + i] - 2.0 * c[j * n + i];
                assert!(
                    (m_ij + m_ji).abs() <= 1e-6 * scale,
                    "{robot} random state {k}: (Ḣ − 2C) + (Ḣ − 2C)ᵀ at [{i}][{j}] is {:e}, ‖Ḣ‖ {scale:e}",
                    m_ij + m_ji
                );
            }
        }
    }
}

#[test]
fn the_panda_regressor_and_skew_symmetry_hold_at_1000_states() {
    properties_hold("panda", PANDA, 1000);
}

#[test]
fn the_ur5_regressor_and_skew_symmetry_hold_at_1000_states() {
    properties_hold("ur5", UR5, 1000);
}

/// At `states` random states, random π in [−1, 1] and random y: the O(n) recursions the laws
/// emit agree with Y's entries — `times` with Y·π, `transpose_times` with Yᵀy, and `times`
/// with q̈_r = x and nothing moving with H x — to 1e-12 of the largest entry.
fn operators_agree(robot: &str, urdf: &str, states: usize) {
    let chain = chain(robot, urdf);
    let model = Model::new(&chain);
    let n = model.n;
    let mut unit = unit_samples(0x0E7A_0013 ^ n as u64);
    let mut draw = |lo: f64, hi: f64| lo + (hi - lo) * unit();
    for k in 0..states {
        let q: Vec<f64> = (0..n)
            .map(|_| draw(-std::f64::consts::PI, std::f64::consts::PI))
            .collect();
        let rates: Vec<f64> = (0..4 * n).map(|_| draw(-2.0, 2.0)).collect();
        let pi: Vec<f64> = (0..rnea::PER_BODY * n).map(|_| draw(-1.0, 1.0)).collect();
        let signals = [q.as_slice(), &rates].concat();
        let x = &rates[3 * n..];
        let y = model.eval(&model.y, &signals, &pi);
        let yt_x: Vec<f64> = (0..rnea::PER_BODY * n)
            .map(|c| (0..n).map(|i| y[i * model.y.len() / n + c] * x[i]).sum())
            .collect();
        let at = format!("{robot} random state {k}");
        close(
            &format!("{at}: times = Y·π"),
            &model.eval(&model.y_pi, &signals, &pi),
            &mat_vec(&y, &pi),
            1e-12,
        );
        close(
            &format!("{at}: transpose_times = Yᵀy"),
            &model.eval(&model.y_t, &signals, &pi),
            &yt_x,
            1e-12,
        );
        let h = model.eval(&model.h, &signals, &pi);
        close(
            &format!("{at}: times at q̈_r = x, still = H x"),
            &model.eval(&model.h_x, &signals, &pi),
            &mat_vec(&h, x),
            1e-12,
        );
    }
}

#[test]
fn the_panda_operators_agree_with_the_regressor_at_300_states() {
    operators_agree("panda", PANDA, 300);
}

#[test]
fn the_ur5_operators_agree_with_the_regressor_at_300_states() {
    operators_agree("ur5", UR5, 300);
}

#[test]
fn the_prismatic_chains_operators_agree_with_the_regressor_at_300_states() {
    operators_agree("chain_rp", CHAIN_RP, 300);
}
