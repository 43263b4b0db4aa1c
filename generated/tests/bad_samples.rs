//! Bad samples: NaN, ±∞ and spikes up to f64::MAX, interleaved with the true samples of a
//! closed loop. For every controller of `generated/` (the arms aside: they are emitted by the
//! robot path): `step` always returns a finite u, the estimates stay finite (and within the
//! controller's `limit`, to which u is saturated and into which they are projected), and once
//! the glitches stop the loop recovers as a clean run does.
//!
//! The Stribeck controllers run on the paper's motor shaft, ẍ = u − F(ẋ) (eq. 46–47) with
//! e = x + ẋ (eq. 48); the others on their error dynamics ė = −k·e + φ₀(x, e) + f(x, θ) + u
//! (eq. 33) along bounded smooth signals x(t).

use common::bad_value;
use lac_generated::full_lipschitz::FullLipschitz;
use lac_generated::lp_34::LpPlantSign;
use lac_generated::lp_35::LpPlantSmooth;
use lac_generated::stribeck_52::StribeckShaftSign;
use lac_generated::stribeck_53::StribeckShaft;
use lac_generated::stribeck_53_f32::StribeckShaftF32;
use lac_generated::stribeck_55::StribeckShaftReparam;
use lac_generated::stribeck_56::StribeckShaftCoulomb;
use lac_runtime::{Controller, Zeroed};
use proptest::prelude::*;

mod common;

/// Sample time of every run.
const DT: f64 = 1e-3;
/// Duration of every run; the glitches fall in its first `GLITCH_STEPS` samples.
const STEPS: usize = 20_000;
const GLITCH_STEPS: usize = 3_000;
/// The error is judged over the last 5 s.
const TAIL: usize = 5_000;
/// The limit the tests give the controllers: an actuator range and a bound on the estimates
/// well above what these loops need (|θ| ≤ 3.5), far below what a glitch gives.
const LIMIT: f64 = 10.0;

/// Friction of the paper's shaft: F_C = 0.49, F_S = 3.5, F_v = 0.15, v_s = 0.189 (eq. 47).
fn friction(v: f64) -> f64 {
    let s = v.signum() * f64::from(u8::from(v != 0.0));
    let stribeck = (-(v / 0.189).powi(2)).exp();
    0.49 * s * (1.0 - stribeck) + 3.5 * s * stribeck + 0.15 * v
}

/// A controller as the tests drive it: its samples and u in f64, whatever its float type.
trait Driven: Controller + Default + Clone {
    /// Sets the controller's plausibility limit.
    fn set_guard(&mut self, limit: f64);
    /// `step` with the sample converted to the controller's float type.
    fn step_f64(&mut self, x: &[f64], e: f64, dt: f64) -> f64;
    /// The estimates in f64.
    fn estimates_f64(&self) -> Vec<f64>;
}

macro_rules! driven {
    ($ty:ty, $real:ty) => {
        impl Driven for $ty {
            fn set_guard(&mut self, limit: f64) {
                self.guard = limit as $real;
            }
            fn step_f64(&mut self, x: &[f64], e: f64, dt: f64) -> f64 {
                let mut xs = <<Self as Controller>::Signals as Zeroed>::zeroed();
                for (d, s) in xs.iter_mut().zip(x) {
                    *d = *s as $real;
                }
                f64::from(Controller::step(self, &xs, e as $real, dt as $real))
            }
            fn estimates_f64(&self) -> Vec<f64> {
                self.estimates().iter().map(|&v| f64::from(v)).collect()
            }
        }
    };
}

driven!(StribeckShaftSign, f64);
driven!(StribeckShaft, f64);
driven!(StribeckShaftF32, f32);
driven!(StribeckShaftReparam, f64);
driven!(StribeckShaftCoulomb, f64);
driven!(FullLipschitz, f64);
driven!(LpPlantSign, f64);
driven!(LpPlantSmooth, f64);

/// One bad sample: at step `at`, channel `channel` (a signal, or the error past the last
/// signal) reads `value` instead of the truth.
#[derive(Clone, Copy, Debug)]
struct Glitch {
    at: usize,
    channel: usize,
    value: f64,
}

/// NaN or ±∞: a sample that is always rejected.
fn non_finite() -> impl Strategy<Value = f64> {
    prop_oneof![Just(f64::NAN), Just(f64::INFINITY), Just(f64::NEG_INFINITY)]
}

/// Up to 40 glitches of `values`, in bursts or alone, over the first `GLITCH_STEPS` samples.
fn glitches(
    channels: usize,
    values: impl Strategy<Value = f64>,
) -> impl Strategy<Value = Vec<Glitch>> {
    let one = (0..GLITCH_STEPS, 0..channels, values, 1..4usize);
    proptest::collection::vec(one, 1..40).prop_map(|gs| {
        let mut out = Vec::new();
        for (at, channel, value, burst) in gs {
            for k in 0..burst {
                out.push(Glitch {
                    at: at + k,
                    channel,
                    value,
                });
            }
        }
        out.sort_by_key(|g| g.at);
        out
    })
}

/// What a run shows.
#[derive(Debug)]
struct Run {
    /// max |e| over the last `TAIL` samples.
    tail: f64,
    /// Whether every u `step` returned was finite.
    u_finite: bool,
    /// The largest |estimate| after any sample (NaN counts as infinite).
    worst_estimate: f64,
    /// Samples the controller rejected.
    rejected: u32,
}

/// The sample the controller sees at step `k`: the truth, or a glitch.
fn corrupt(truth: &mut [f64], k: usize, glitches: &[Glitch]) {
    for g in glitches.iter().filter(|g| g.at == k) {
        truth[g.channel] = g.value;
    }
}

/// Tracks u and the estimates of one run.
fn observe<C: Driven>(c: &C, u: f64, u_finite: &mut bool, worst: &mut f64) {
    *u_finite &= u.is_finite();
    for v in c.estimates_f64() {
        *worst = worst.max(if v.is_finite() {
            v.abs()
        } else {
            f64::INFINITY
        });
    }
}

/// The shaft in closed loop, x(0) = 1, ẋ(0) = 0; RK4 in 10 sub-steps per sample under the held
/// u. The controller sees [v, e] with glitches.
fn shaft<C: Driven>(mut c: C, glitches: &[Glitch]) -> Run {
    let (mut x, mut v) = (1.0f64, 0.0f64);
    let (mut tail, mut u_finite, mut worst) = (0.0f64, true, 0.0f64);
    for k in 0..STEPS {
        let e = x + v;
        if k >= STEPS - TAIL {
            tail = tail.max(e.abs());
        }
        let mut seen = [v, e];
        corrupt(&mut seen, k, glitches);
        let u = c.step_f64(&seen[..1], seen[1], DT);
        observe(&c, u, &mut u_finite, &mut worst);
        let accel = |v: f64| u - friction(v);
        let h = DT / 10.0;
        for _ in 0..10 {
            let (k1x, k1v) = (v, accel(v));
            let (k2x, k2v) = (v + 0.5 * h * k1v, accel(v + 0.5 * h * k1v));
            let (k3x, k3v) = (v + 0.5 * h * k2v, accel(v + 0.5 * h * k2v));
            let (k4x, k4v) = (v + h * k3v, accel(v + h * k3v));
            x += h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
            v += h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
        }
    }
    let rejected = c.rejected();
    Run {
        tail,
        u_finite,
        worst_estimate: worst,
        rejected,
    }
}

/// Bounded smooth signals x_i(t) = sin(ω_i·t + i) + 0.5·cos(2.3·ω_i·t), |x_i| ≤ 1.5.
fn signal(i: usize, t: f64, out: &mut [f64]) {
    for (j, o) in out.iter_mut().enumerate().take(i) {
        let w = 0.7 + 0.45 * j as f64;
        *o = (w * t + j as f64).sin() + 0.5 * (2.3 * w * t).cos();
    }
}

/// The error dynamics ė = −k·e + φ₀(x, e) + f(x, θ) + u along x(t), e(0) = 1; RK4 in 10
/// sub-steps per sample under the held u. The controller sees [x…, e] with glitches.
fn error_dynamics<C: Driven>(mut c: C, theta: &[f64], glitches: &[Glitch]) -> Run
where
    C::Real: From<f32> + Into<f64>,
{
    let n = C::Signals::zeroed().as_ref().len();
    let real = |v: f64| C::Real::from(v as f32);
    let mut th = C::Params::zeroed();
    for (d, s) in th.as_mut().iter_mut().zip(theta) {
        *d = real(*s);
    }
    let mut xs = C::Signals::zeroed();
    let mut xt = vec![0.0; n];
    let mut rhs = |t: f64, e: f64, u: f64| {
        signal(n, t, &mut xt);
        for (d, s) in xs.as_mut().iter_mut().zip(&xt) {
            *d = real(*s);
        }
        let (k, e_r) = (C::RATE.into(), real(e));
        -k * e + C::known(&xs, e_r).into() + C::model(&xs, e_r, &th).into() + u
    };
    let mut e = 1.0f64;
    let (mut tail, mut u_finite, mut worst) = (0.0f64, true, 0.0f64);
    let mut seen = vec![0.0; n + 1];
    for k in 0..STEPS {
        let t = k as f64 * DT;
        if k >= STEPS - TAIL {
            tail = tail.max(e.abs());
        }
        signal(n, t, &mut seen);
        seen[n] = e;
        corrupt(&mut seen, k, glitches);
        let u = c.step_f64(&seen[..n], seen[n], DT);
        observe(&c, u, &mut u_finite, &mut worst);
        let h = DT / 10.0;
        for s in 0..10 {
            let ts = t + s as f64 * h;
            let k1 = rhs(ts, e, u);
            let k2 = rhs(ts + 0.5 * h, e + 0.5 * h * k1, u);
            let k3 = rhs(ts + 0.5 * h, e + 0.5 * h * k2, u);
            let k4 = rhs(ts + h, e + h * k3, u);
            e += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
        }
    }
    let rejected = c.rejected();
    Run {
        tail,
        u_finite,
        worst_estimate: worst,
        rejected,
    }
}

/// The controller with the tests' limit.
fn limited<C: Driven>() -> C {
    let mut c = C::default();
    c.set_guard(LIMIT);
    c
}

/// Checks one glitched run against the clean run of the same loop: u always finite, the
/// estimates finite and within the limit, and the loop bounded. With `rejected_only` (every
/// glitch NaN or ±∞, so every one is rejected and only holds u for a sample) the error ends as
/// small as in the clean run. Finite glitches are accepted, u saturated and the estimates
/// projected; they may leave estimates at the limit (these laws only raise them), so then the
/// loop is asked only to stay bounded: it recovers more slowly.
fn judge(name: &str, clean: &Run, run: &Run, glitches: &[Glitch], rejected_only: bool) {
    assert!(
        clean.u_finite && clean.rejected == 0,
        "{name}: clean run {clean:?}"
    );
    assert!(
        run.u_finite,
        "{name}: a non-finite u, {run:?}, glitches {glitches:?}"
    );
    assert!(
        run.worst_estimate <= LIMIT,
        "{name}: an estimate left ±{LIMIT}: {run:?}, glitches {glitches:?}"
    );
    let bound = if rejected_only {
        1.1 * clean.tail + 0.005
    } else {
        1.0
    };
    assert!(
        run.tail <= bound,
        "{name}: max |e| over the last 5 s is {} against {} without glitches; glitches {glitches:?}",
        run.tail,
        clean.tail
    );
}

fn config() -> ProptestConfig {
    ProptestConfig {
        cases: 16,
        ..ProptestConfig::default()
    }
}

macro_rules! shaft_tests {
    ($($test:ident: $ty:ty),* $(,)?) => {$(
        proptest! {
            #![proptest_config(config())]
            #[test]
            fn $test(
                any in glitches(2, bad_value()),
                rejected in glitches(2, non_finite()),
            ) {
                let clean = shaft(limited::<$ty>(), &[]);
                let run = shaft(limited::<$ty>(), &any);
                judge(stringify!($ty), &clean, &run, &any, false);
                let run = shaft(limited::<$ty>(), &rejected);
                judge(stringify!($ty), &clean, &run, &rejected, true);
                prop_assert!(run.rejected > 0);
            }
        }
    )*};
}

shaft_tests! {
    shaft_52_survives_bad_samples: StribeckShaftSign,
    shaft_53_survives_bad_samples: StribeckShaft,
    shaft_53_f32_survives_bad_samples: StribeckShaftF32,
    shaft_55_survives_bad_samples: StribeckShaftReparam,
    shaft_56_survives_bad_samples: StribeckShaftCoulomb,
}

macro_rules! error_tests {
    ($($test:ident: $ty:ty, $theta:expr),* $(,)?) => {$(
        proptest! {
            #![proptest_config(config())]
            #[test]
            fn $test(
                any in glitches(<<$ty as Controller>::Signals as Zeroed>::zeroed().len() + 1, bad_value()),
                rejected in glitches(<<$ty as Controller>::Signals as Zeroed>::zeroed().len() + 1, non_finite()),
            ) {
                let clean = error_dynamics(limited::<$ty>(), &$theta, &[]);
                let run = error_dynamics(limited::<$ty>(), &$theta, &any);
                judge(stringify!($ty), &clean, &run, &any, false);
                let run = error_dynamics(limited::<$ty>(), &$theta, &rejected);
                judge(stringify!($ty), &clean, &run, &rejected, true);
            }
        }
    )*};
}

error_tests! {
    full_lipschitz_survives_bad_samples: FullLipschitz, [0.8, 1.2],
    lp_34_survives_bad_samples: LpPlantSign, [1.0, -0.5, 0.3],
    lp_35_survives_bad_samples: LpPlantSmooth, [1.0, -0.5, 0.3],
}

/// Any sample values, finite or not, of any magnitude.
fn any_value() -> impl Strategy<Value = f64> {
    prop_oneof![
        3 => -10.0..10.0f64,
        3 => bad_value(),
        1 => any::<f64>(),
    ]
}

proptest! {
    #![proptest_config(config())]

    /// With the default limit (f64::MAX) nothing but finiteness is asked: under any sequence
    /// of samples, finite or not, u and the estimates stay finite.
    #[test]
    fn default_limit_keeps_everything_finite(
        samples in proptest::collection::vec((any_value(), any_value(), any_value()), 1..400)
    ) {
        fn run<C: Driven>(samples: &[(f64, f64, f64)]) {
            let mut c = C::default();
            let n = C::Signals::zeroed().as_ref().len();
            for &(a, b, e) in samples {
                let x = [a, b, a, b];
                let u = c.step_f64(&x[..n], e, DT);
                assert!(u.is_finite(), "u = {u} at {a}, {b}, {e}");
                assert!(c.estimates_f64().iter().all(|v| v.is_finite()), "{:?}", c.estimates_f64());
            }
        }
        run::<StribeckShaftSign>(&samples);
        run::<StribeckShaft>(&samples);
        run::<StribeckShaftF32>(&samples);
        run::<StribeckShaftReparam>(&samples);
        run::<StribeckShaftCoulomb>(&samples);
        run::<FullLipschitz>(&samples);
        run::<LpPlantSign>(&samples);
        run::<LpPlantSmooth>(&samples);
    }
}

#[test]
fn the_issue_s_spike_is_rejected_and_held() {
    // Zero estimates, v² = ∞: the law itself is NaN, the guarded step is not.
    let mut c = StribeckShaft::new();
    assert!(c.control(1.4e154, 0.0).is_nan());
    let u0 = c.step(0.5, 0.2, 1e-3);
    let before = c.estimates();
    let u = c.step(1.4e154, 0.01, 1e-3);
    assert_eq!(u, u0, "the last accepted u is held");
    assert_eq!(c.estimates(), before, "the estimates are kept");
    assert_eq!(c.rejected(), 1);
    let u = c.step(0.5, 0.2, 1e-3);
    assert!(u.is_finite() && c.rejected() == 1);
}

#[test]
fn one_spike_does_not_poison_the_sign_law() {
    // Controller (52): 1000 ordinary samples after one spike all give a finite u.
    let mut c = StribeckShaftSign::new();
    c.step(1.4e154, 0.01, 1e-3);
    for k in 0..1000 {
        let t = f64::from(k) * 1e-3;
        let u = c.step(t.sin(), 0.1 * t.cos(), 1e-3);
        assert!(u.is_finite(), "u = {u} at sample {k}");
    }
    assert!(c.estimates().iter().all(|v| v.is_finite()));
}

#[test]
fn a_rejected_first_sample_returns_zero() {
    let mut c = StribeckShaft::new();
    assert_eq!(c.step(f64::NAN, 0.3, 1e-3), 0.0);
    assert_eq!(c.rejected, 1);
}

#[test]
fn the_limit_saturates_u_and_projects_the_estimates() {
    let mut c = StribeckShaft::new();
    c.guard = LIMIT;
    // A finite glitch, v = 1e6: u saturates, α̂ is projected to the limit, nothing is rejected.
    assert_eq!(c.step(1e6, 0.2, 1e-3), -LIMIT);
    assert_eq!(c.stribeck_alpha_hat, LIMIT);
    assert_eq!(c.rejected(), 0);
    // An infinite limit still rejects non-finite results.
    c.guard = f64::INFINITY;
    assert_eq!(c.step(f64::INFINITY, 0.2, 1e-3), -LIMIT);
    assert_eq!(c.rejected(), 1);
}
