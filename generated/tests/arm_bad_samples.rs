//! Bad samples for the manipulator controllers: NaN, ±∞ and spikes up to f64::MAX in any
//! component of (q, q̇, q_d, q̇_d, q̈_d), interleaved with ordinary samples. For every arm of
//! `generated/`: `step` always returns a finite τ and the estimates stay finite (and within
//! `limit` when one is set), a NaN in q, q̇, q_d or q̇_d is counted as rejected, and a closed
//! loop on the arm's own model (H q̈ = τ − C q̇ − g − friction, with the spec's true
//! parameters) recovers from a burst of non-finite samples as a clean run does.

use lac_generated::arm2_89::Arm2Scalar;
use lac_generated::arm2_95::Arm2Smooth;
use lac_generated::arm2_95_exp::Arm2SmoothExp;
use lac_generated::arm2_97::Arm2Lp;
use lac_generated::arm2_97_exp::Arm2LpExp;
use lac_runtime::Manipulator;
use proptest::prelude::*;

/// Sample time of the open-loop sequences.
const DT: f64 = 1e-3;
/// Sample time of the closed loops (at 1 ms the stiff friction of the clean loop already
/// chatters out of bounds with RK4 at one step per sample).
const LOOP_DT: f64 = 2e-4;
/// A limit for the runs that set one: above any torque and estimate these loops need.
const LIMIT: f64 = 100.0;

/// An arm as the tests drive it.
trait Arm: Manipulator<2, Params = [f64; 11]> + Default + Clone {
    const TRUTH: [f64; 11];
    fn set_limit(&mut self, limit: f64);
    fn desired(t: f64) -> [[f64; 2]; 3];
}

macro_rules! arm {
    ($ty:ty) => {
        impl Arm for $ty {
            const TRUTH: [f64; 11] = <$ty>::TRUTH;
            fn set_limit(&mut self, limit: f64) {
                self.limit = limit;
            }
            fn desired(t: f64) -> [[f64; 2]; 3] {
                let [q, dq, ddq] = <$ty>::desired(t);
                [q.data.0[0], dq.data.0[0], ddq.data.0[0]]
            }
        }
    };
}
arm!(Arm2Scalar);
arm!(Arm2Smooth);
arm!(Arm2SmoothExp);
arm!(Arm2Lp);
arm!(Arm2LpExp);

/// A value a glitching sensor or a corrupted trajectory can deliver.
fn bad_value() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        Just(f64::MAX),
        Just(-f64::MAX),
        Just(1.3e154),
        (150.0f64..308.0, any::<bool>()).prop_map(|(e, neg)| {
            let v = 10f64.powf(e).min(f64::MAX);
            if neg { -v } else { v }
        }),
    ]
}

/// One sample of a sequence: an ordinary state near the desired trajectory at time `t`, or
/// that state with component `slot` (0..10: q1, q2, q̇1, …, q̈_d2) replaced by a bad value.
#[derive(Clone, Debug)]
struct Sample {
    t: f64,
    offset: [f64; 4],
    glitch: Option<(usize, f64)>,
}

fn sample() -> impl Strategy<Value = Sample> {
    (
        0.0f64..20.0,
        prop::array::uniform4(-0.5f64..0.5),
        prop::option::weighted(0.4, (0usize..10, bad_value())),
    )
        .prop_map(|(t, offset, glitch)| Sample { t, offset, glitch })
}

/// The five inputs of `step` for a sample.
fn inputs<A: Arm>(s: &Sample) -> [[f64; 2]; 5] {
    let [qd, dqd, ddqd] = A::desired(s.t);
    let q = [qd[0] + s.offset[0], qd[1] + s.offset[1]];
    let dq = [dqd[0] + s.offset[2], dqd[1] + s.offset[3]];
    let mut x = [q, dq, qd, dqd, ddqd];
    if let Some((slot, v)) = s.glitch {
        x[slot / 2][slot % 2] = v;
    }
    x
}

/// Steps `A` through `samples`; every τ and estimate finite (within `limit` if given), every
/// NaN in q, q̇, q_d or q̇_d rejected, and no more rejections than glitches.
fn open_loop<A: Arm>(samples: &[Sample], limit: Option<f64>) -> Result<(), TestCaseError> {
    let mut c = A::default();
    if let Some(l) = limit {
        c.set_limit(l);
    }
    let bound = limit.unwrap_or(f64::MAX);
    let mut must_reject = 0;
    for (k, s) in samples.iter().enumerate() {
        let [q, dq, qd, dqd, ddqd] = inputs::<A>(s);
        let before = c.rejected();
        let tau = c.step(&q, &dq, &qd, &dqd, &ddqd, DT);
        prop_assert!(
            tau.iter().all(|v| v.is_finite() && v.abs() <= bound),
            "sample {k} {s:?}: τ = {tau:?}"
        );
        let est = c.estimates().as_ref().to_vec();
        prop_assert!(
            est.iter().all(|v| v.is_finite() && v.abs() <= bound),
            "sample {k} {s:?}: estimates {est:?}"
        );
        if let Some((slot, v)) = s.glitch
            && v.is_nan()
            && slot < 8
        {
            must_reject += 1;
            prop_assert_eq!(c.rejected(), before + 1, "sample {} {:?} accepted", k, s);
        }
    }
    let glitches = samples.iter().filter(|s| s.glitch.is_some()).count();
    prop_assert!(must_reject as u32 <= c.rejected() && c.rejected() as usize <= glitches);
    Ok(())
}

/// q̈ of the arm's model at the true parameters.
fn acceleration<A: Arm>(q: &[f64; 2], dq: &[f64; 2], tau: &[f64; 2]) -> [f64; 2] {
    let th = A::TRUTH;
    let h = A::inertia(q, &th);
    let c = A::coriolis(q, dq, &th);
    let g = A::gravity(q, &th);
    let f = A::friction(q, dq, &th);
    let r: [f64; 2] =
        std::array::from_fn(|i| tau[i] - c[i][0] * dq[0] - c[i][1] * dq[1] - g[i] - f[i]);
    let det = h[0][0] * h[1][1] - h[0][1] * h[1][0];
    [
        (h[1][1] * r[0] - h[0][1] * r[1]) / det,
        (h[0][0] * r[1] - h[1][0] * r[0]) / det,
    ]
}

/// A closed loop of `steps` samples from rest at q = 0 (RK4, one step per sample); the
/// controller sees `bad` instead of q̇₁ (and q₂) during samples `burst`. Returns max |q̃| over
/// the last 1000 samples, the number of rejected samples and whether every τ was finite.
fn closed_loop<A: Arm>(steps: usize, burst: std::ops::Range<usize>, bad: f64) -> (f64, u32, bool) {
    let mut c = A::default();
    let (mut q, mut dq) = ([0.0; 2], [0.0; 2]);
    let (mut tail, mut finite) = (0.0f64, true);
    for k in 0..steps {
        let t = k as f64 * LOOP_DT;
        let [qd, dqd, ddqd] = A::desired(t);
        let (mut qm, mut dqm) = (q, dq);
        if burst.contains(&k) {
            dqm[0] = bad;
            qm[1] = bad;
        }
        let tau = c.step(&qm, &dqm, &qd, &dqd, &ddqd, LOOP_DT);
        finite &= tau.iter().all(|v| v.is_finite());
        if k + 1000 >= steps {
            tail = tail.max((q[0] - qd[0]).abs()).max((q[1] - qd[1]).abs());
        }
        let f = |q: &[f64; 2], dq: &[f64; 2]| acceleration::<A>(q, dq, &tau);
        let add = |x: &[f64; 2], d: &[f64; 2], w: f64| [x[0] + w * d[0], x[1] + w * d[1]];
        let k1 = (dq, f(&q, &dq));
        let (q2, v2) = (
            add(&q, &k1.0, LOOP_DT / 2.0),
            add(&dq, &k1.1, LOOP_DT / 2.0),
        );
        let k2 = (v2, f(&q2, &v2));
        let (q3, v3) = (
            add(&q, &k2.0, LOOP_DT / 2.0),
            add(&dq, &k2.1, LOOP_DT / 2.0),
        );
        let k3 = (v3, f(&q3, &v3));
        let (q4, v4) = (add(&q, &k3.0, LOOP_DT), add(&dq, &k3.1, LOOP_DT));
        let k4 = (v4, f(&q4, &v4));
        for i in 0..2 {
            q[i] += LOOP_DT / 6.0 * (k1.0[i] + 2.0 * k2.0[i] + 2.0 * k3.0[i] + k4.0[i]);
            dq[i] += LOOP_DT / 6.0 * (k1.1[i] + 2.0 * k2.1[i] + 2.0 * k3.1[i] + k4.1[i]);
        }
    }
    (tail, c.rejected(), finite)
}

/// The loop with a burst of `len` bad samples from `start` ends as close to q_d as the clean
/// loop does (within a factor 2 and 1e-3 rad), after rejecting every bad sample.
fn recovers<A: Arm>(start: usize, len: usize, bad: f64) -> Result<(), TestCaseError> {
    const STEPS: usize = 15_000;
    let (clean, none, _) = closed_loop::<A>(STEPS, 0..0, bad);
    prop_assert_eq!(none, 0);
    let (tail, rejected, finite) = closed_loop::<A>(STEPS, start..start + len, bad);
    prop_assert!(finite);
    prop_assert_eq!(rejected as usize, len);
    prop_assert!(
        tail <= 2.0 * clean + 1e-3,
        "burst of {len} at sample {start}: max |q̃| over the last 1000 samples {tail:.3e}, clean {clean:.3e}"
    );
    Ok(())
}

fn config() -> ProptestConfig {
    ProptestConfig {
        cases: 24,
        ..ProptestConfig::default()
    }
}

macro_rules! arm_tests {
    ($($name:ident: $ty:ty,)*) => {$(
        mod $name {
            use super::*;
            proptest! {
                #![proptest_config(config())]
                #[test]
                fn tau_and_estimates_stay_finite(samples in prop::collection::vec(sample(), 1..300)) {
                    open_loop::<$ty>(&samples, None)?;
                }
                #[test]
                fn with_a_limit_they_stay_within_it(samples in prop::collection::vec(sample(), 1..300)) {
                    open_loop::<$ty>(&samples, Some(LIMIT))?;
                }
            }
            proptest! {
                #![proptest_config(ProptestConfig { cases: 4, ..ProptestConfig::default() })]
                #[test]
                fn closed_loop_recovers_after_a_burst(
                    start in 100usize..4_000,
                    len in 1usize..300,
                    bad in prop_oneof![Just(f64::NAN), Just(f64::INFINITY), Just(f64::NEG_INFINITY)],
                ) {
                    recovers::<$ty>(start, len, bad)?;
                }
            }
            #[test]
            fn huge_velocity_is_rejected_not_nan() {
                // q̇₁ = 1.3e154: its square overflows, which made τ NaN before the guard.
                let mut c = <$ty>::default();
                let z = [0.0; 2];
                let tau = Manipulator::step(&mut c, &z, &[1.3e154, 0.0], &z, &z, &z, DT);
                assert!(tau.iter().all(|v| v.is_finite()), "{tau:?}");
                assert!(Manipulator::estimates(&c).iter().all(|v| v.is_finite()));
                assert_eq!(c.rejected(), 1);
                assert_eq!(tau, [0.0; 2]);
            }
        }
    )*};
}

arm_tests! {
    scalar_89: Arm2Scalar,
    smooth_95: Arm2Smooth,
    smooth_95_exp: Arm2SmoothExp,
    lp_97: Arm2Lp,
    lp_97_exp: Arm2LpExp,
}
