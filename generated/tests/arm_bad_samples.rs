//! Bad samples for the manipulator controllers: NaN, ±∞ and spikes up to f64::MAX in any
//! component of (q, q̇, q_d, q̇_d, q̈_d), interleaved with ordinary samples. For every arm of
//! `generated/`: `step` always returns a finite τ and the estimates stay finite (and within
//! `limit` when one is set), a NaN in q, q̇, q_d or q̇_d is counted as rejected, and a closed
//! loop on the arm's own model (H q̈ = τ − C q̇ − g − friction, with the spec's true
//! parameters) recovers from a burst of non-finite samples as a clean run does. With the
//! actuators' limit set, the closed loop also survives random sequences of finite spikes up to
//! f64::MAX interleaved with NaN and ±∞ in any component: τ and the estimates finite and within
//! the limit throughout, and the tracking error back within a tolerance stated per arm (at the
//! end of the file). 12 cases per arm, 100 with `LAC_HEAVY=1`.

use lac_generated::arm2_89::Arm2Scalar;
use lac_generated::arm2_95::Arm2Smooth;
use lac_generated::arm2_95_exp::Arm2SmoothExp;
use lac_generated::arm2_97::Arm2Lp;
use lac_generated::arm2_97_exp::Arm2LpExp;
use lac_runtime::Manipulator;
use proptest::prelude::*;

mod common;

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
    fn set_guard(&mut self, limit: f64);
    fn desired(t: f64) -> [[f64; 2]; 3];
}

macro_rules! arm {
    ($ty:ty) => {
        impl Arm for $ty {
            const TRUTH: [f64; 11] = <$ty>::TRUTH;
            fn set_guard(&mut self, limit: f64) {
                self.guard = limit;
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
        c.set_guard(l);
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
    let r = run::<A>(A::default(), steps, 1000, |k, x| {
        if burst.contains(&k) {
            x[1][0] = bad;
            x[0][1] = bad;
        }
    });
    (r.tail, r.rejected, r.tau_finite)
}

/// What a closed loop shows.
#[derive(Clone, Debug)]
struct Loop {
    /// max |q̃_i| over the tail (the last `tail_len` samples of [`run`]).
    tail: f64,
    /// Samples `step` rejected.
    rejected: u32,
    /// Whether every τ was finite.
    tau_finite: bool,
    /// The largest |estimate| after any sample (NaN counts as infinite).
    worst_estimate: f64,
    /// The largest |τ_i| `step` returned.
    max_tau: f64,
}

/// Runs `c` for `steps` samples from rest at q = 0 (RK4, one step per sample) on the arm's
/// model; `see(k, x)` may change what the controller sees at sample k, x = (q, q̇, q_d, q̇_d,
/// q̈_d), while the arm follows the true q_d. The tail is the last `tail_len` samples.
fn run<A: Arm>(
    mut c: A,
    steps: usize,
    tail_len: usize,
    see: impl Fn(usize, &mut [[f64; 2]; 5]),
) -> Loop {
    let (mut q, mut dq) = ([0.0; 2], [0.0; 2]);
    let (mut tail, mut finite, mut worst, mut max_tau) = (0.0f64, true, 0.0f64, 0.0f64);
    for k in 0..steps {
        let t = k as f64 * LOOP_DT;
        let [qd, dqd, ddqd] = A::desired(t);
        let mut x = [q, dq, qd, dqd, ddqd];
        see(k, &mut x);
        let [qm, dqm, qdm, dqdm, ddqdm] = x;
        let tau = c.step(&qm, &dqm, &qdm, &dqdm, &ddqdm, LOOP_DT);
        finite &= tau.iter().all(|v| v.is_finite());
        max_tau = max_tau.max(tau[0].abs().max(tau[1].abs()));
        for v in c.estimates().as_ref() {
            worst = worst.max(if v.is_finite() {
                v.abs()
            } else {
                f64::INFINITY
            });
        }
        if k + tail_len >= steps {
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
    Loop {
        tail,
        rejected: c.rejected(),
        tau_finite: finite,
        worst_estimate: worst,
        max_tau,
    }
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

/// One corrupted reading: at sample `at`, component `slot` (0..10: q1, q2, q̇1, …, q̈_d2) of
/// what the controller sees is `value`.
#[derive(Clone, Copy, Debug)]
struct Spike {
    at: usize,
    slot: usize,
    value: f64,
}

/// The spikes fall in samples 100..4 000 (0.02 to 0.8 s) of a 20 s loop, judged over its
/// last second.
const SPIKES: std::ops::Range<usize> = 100..4_000;
const SPIKE_LOOP: usize = 100_000;
const SPIKE_TAIL: usize = 5_000;
/// The limit of the spiked loops: the actuators' range of the paper's experiment (§4.4.3,
/// |τ| ≤ 5 N·m), above the 3.9 N·m the clean loops need. Without a limit an accepted finite
/// spike (q̈_d = 10⁸, say) gives a finite τ of any size, which the arm then receives.
const SPIKE_LIMIT: f64 = 5.0;

/// 1 to 40 spikes, alone or in bursts of up to 3 samples, in any component.
fn spikes() -> impl Strategy<Value = Vec<Spike>> {
    let one = (SPIKES, 0usize..10, common::bad_value(), 1..4usize);
    prop::collection::vec(one, 1..40).prop_map(|v| {
        let mut out: Vec<Spike> = v
            .into_iter()
            .flat_map(|(at, slot, value, burst)| {
                (0..burst).map(move |k| Spike {
                    at: at + k,
                    slot,
                    value,
                })
            })
            .collect();
        out.sort_by_key(|s| s.at);
        out
    })
}

/// Theorem 6's ultimate bound on |q̃_i|, (√3−1)ε_i/(2λ_i), the largest over the joints.
fn theorem_6<A: Arm>() -> f64 {
    let eps = A::EPS.expect("a continuous law");
    (0..2)
        .map(|i| (3f64.sqrt() - 1.0) * eps[i] / (2.0 * A::LAMBDA[i]))
        .fold(0.0, f64::max)
}

/// The closed loop with `spikes` in what the controller sees and `limit` set to
/// [`SPIKE_LIMIT`]: τ finite and within the limit at every sample, the estimates too (a finite
/// spike the guard accepts may push them to ±limit, never past it), and over the last second
/// of 20 s, max |q̃_i| ≤ `recovered`.
fn recovers_from_spikes<A: Arm>(spikes: &[Spike], recovered: f64) -> Result<(), TestCaseError> {
    let mut c = A::default();
    c.set_guard(SPIKE_LIMIT);
    let r = run::<A>(c, SPIKE_LOOP, SPIKE_TAIL, |k, x| {
        for s in spikes.iter().filter(|s| s.at == k) {
            x[s.slot / 2][s.slot % 2] = s.value;
        }
    });
    prop_assert!(r.tau_finite && r.max_tau <= SPIKE_LIMIT, "{r:?}");
    prop_assert!(r.worst_estimate <= SPIKE_LIMIT, "{r:?}");
    prop_assert!(
        r.tail <= recovered,
        "max |q̃| over the last second {:.3e} > {recovered:.3e} after {} spikes: {r:?}",
        r.tail,
        spikes.len()
    );
    Ok(())
}

/// Cases of the spike test per arm: 12, 100 with `LAC_HEAVY=1`.
fn spike_config() -> ProptestConfig {
    let heavy = std::env::var_os("LAC_HEAVY").is_some_and(|v| v != "0");
    ProptestConfig {
        cases: if heavy { 100 } else { 12 },
        ..ProptestConfig::default()
    }
}

fn config() -> ProptestConfig {
    ProptestConfig {
        cases: 24,
        ..ProptestConfig::default()
    }
}

macro_rules! arm_tests {
    ($($name:ident: $ty:ty, recovered $recovered:expr;)*) => {$(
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
            proptest! {
                #![proptest_config(spike_config())]
                #[test]
                fn closed_loop_recovers_after_finite_and_non_finite_spikes(spikes in spikes()) {
                    recovers_from_spikes::<$ty>(&spikes, $recovered)?;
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

// How close each arm gets back to q_d over the last second of 20 s, after spikes in its first
// 0.8 s (max |q̃_i|; in brackets the largest of 100 random cases and the clean loop's):
// - (89): within Theorem 6's ultimate bound (√3−1)ε/(2λ) = 3.7e-3 rad [2.7e-3; 1.7e-3];
// - (95): within 8 times it, 2.9e-2 rad [1.8e-2; 9.4e-4]: a spike the guard accepts leaves β̂
//   at the limit (its law only raises it) and â far from a, which the gradient law brings
//   back over seconds;
// - (97): 0.06 rad [3.6e-2; 1.8e-2];
// - the experiment's gains (Table 2, Γ_a = 0.05·I, a hundredth of the others): bounded only,
//   within 0.75 rad [0.30 for (95), 0.45 for (97); 2.2e-2 and 6.9e-2]: their â, pushed to
//   ±limit, are still coming back after 20 s.
arm_tests! {
    scalar_89: Arm2Scalar, recovered theorem_6::<Arm2Scalar>();
    smooth_95: Arm2Smooth, recovered 8.0 * theorem_6::<Arm2Smooth>();
    smooth_95_exp: Arm2SmoothExp, recovered 0.75;
    lp_97: Arm2Lp, recovered 0.06;
    lp_97_exp: Arm2LpExp, recovered 0.75;
}
