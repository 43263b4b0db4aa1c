//! The small, dependency-free (but for `libm`) `no_std` runtime that generated controllers use:
//! the [`Controller`] trait every generated controller implements, the helpers of the laws,
//! [`sgn`], [`sat`] (eq. 14) and [`dead_zone`] (eq. 15), and [`guard`] (for manipulators
//! [`guard_all`]), the test `step` applies to a sample's results before it accepts them; and
//! [`libm`], the math the emitted code calls — `std`'s with the default `std` feature, the
//! `libm` crate's without it.
#![no_std]

#[cfg(feature = "std")]
extern crate std;

#[path = "math.rs"]
pub mod libm;
pub mod startup;

/// The float types controllers are generated for.
pub trait Real:
    Copy
    + PartialOrd
    + core::ops::Neg<Output = Self>
    + core::ops::Add<Output = Self>
    + core::ops::Sub<Output = Self>
    + core::ops::Mul<Output = Self>
    + core::ops::Div<Output = Self>
{
    /// 0.
    const ZERO: Self;
    /// 1.
    const ONE: Self;
    /// The largest finite value.
    const MAX: Self;
    /// The bits of the value (`to_bits`), the sign in bit 63 (f32's shifted up).
    fn bits(self) -> u64;
}

impl Real for f64 {
    const ZERO: Self = 0.0;
    const ONE: Self = 1.0;
    const MAX: Self = f64::MAX;
    #[inline(always)]
    fn bits(self) -> u64 {
        self.to_bits()
    }
}

impl Real for f32 {
    const ZERO: Self = 0.0;
    const ONE: Self = 1.0;
    const MAX: Self = f32::MAX;
    #[inline(always)]
    fn bits(self) -> u64 {
        u64::from(self.to_bits()) << 32
    }
}

/// sgn(x) with sgn(0) = 0, as the paper uses it (NaN stays NaN).
#[inline(always)]
pub fn sgn<R: Real>(x: R) -> R {
    if x > R::ZERO {
        R::ONE
    } else if x < R::ZERO {
        -R::ONE
    } else {
        x
    }
}

/// sat(x) = x clamped to [−1, 1]: eq. (14) is sat(e/ε).
#[inline(always)]
pub fn sat<R: Real>(x: R) -> R {
    if x > R::ONE {
        R::ONE
    } else if x < -R::ONE {
        -R::ONE
    } else {
        x
    }
}

/// The dead-zone error e_ε = e − ε·sat(e/ε) of eq. (15), 0 inside |e| ≤ ε.
#[inline(always)]
pub fn dead_zone<R: Real>(e: R, eps: R) -> R {
    e - eps * sat(e / eps)
}

/// θ̂ projected into [`lo`, `hi`], the box its target lies in under the spec's declared
/// parameter ranges (±∞ for a missing end): a generated `step`'s projection. Never panics
/// (unlike `clamp` with NaN ends).
#[inline(always)]
#[allow(clippy::manual_clamp)]
pub fn project<R: Real>(x: R, lo: R, hi: R) -> R {
    if x < lo {
        lo
    } else if x > hi {
        hi
    } else {
        x
    }
}

/// `u` clipped to [`lo`, `hi`], the actuator's range of `limit u in [lo, hi]`; returns whether
/// it was outside (a NaN u counts as outside and is left to [`guard`]).
#[inline(always)]
pub fn clip<R: Real>(u: &mut R, lo: R, hi: R) -> bool {
    let inside = (*u >= lo) & (*u <= hi);
    if !inside {
        *u = project(*u, lo, hi);
    }
    !inside
}

/// The test a generated `step` applies to a sample's results before it accepts them: `u` and
/// every new estimate must be finite. Then u is saturated to ±`bound` (the plausibility guard:
/// the largest command the actuator should ever be sent). The estimates are only tested: the
/// emitted `step` then projects each into its box, whose open ends are ±`bound`
/// ([`project`]). Returns whether the sample is accepted; `u` is meaningful only then. A NaN or
/// infinite `bound` clamps nothing; non-finite values are rejected whatever the bound.
#[inline(always)]
pub fn guard<R: Real, const N: usize>(bound: R, u: &mut R, next: &[R; N]) -> bool {
    let mut us = [*u];
    let ok = guard_all(bound, &mut us, next);
    *u = us[0];
    ok
}

/// [`guard`] for a vector of outputs, as a manipulator's `step` applies it: every τ_i in `u`
/// and every new estimate in `next` must be finite; then each τ_i is saturated to ±`bound`.
/// Returns whether the sample is accepted; `u` is meaningful only then. A NaN or infinite
/// `bound` clamps nothing.
#[inline(always)]
#[allow(clippy::eq_op)] // x - x is the point: it is NaN exactly when x is not finite
pub fn guard_all<R: Real, const M: usize, const N: usize>(
    bound: R,
    u: &mut [R; M],
    next: &[R; N],
) -> bool {
    // x − x is ±0 (no bit set but the sign, bit 63) for every finite x and NaN (exponent bits
    // set) for ±∞ and NaN: OR-ing the bits of the differences tests every value at once, in
    // integer operations the compiler may reorder and vectorise (a chain of float comparisons
    // it may not). (−0 arises only under a directed rounding mode.)
    let mut bad = 0u64;
    for &x in u.iter() {
        bad |= (x - x).bits();
    }
    for &x in next.iter() {
        bad |= (x - x).bits();
    }
    let ok = bad << 1 == 0;
    if bound < R::MAX {
        for x in u.iter_mut() {
            *x = if *x > bound {
                bound
            } else if *x < -bound {
                -bound
            } else {
                *x
            };
        }
    }
    ok
}

/// What every generated controller offers, so simulators and verifiers can take any of them
/// (and hand-written ones).
pub trait Controller {
    /// f64 or f32.
    type Real: Real;
    /// The measured signals x, in spec order.
    type Signals: Copy + Zeroed + AsRef<[Self::Real]> + AsMut<[Self::Real]>;
    /// The true parameters θ, in spec order.
    type Params: Copy + Zeroed + AsRef<[Self::Real]> + AsMut<[Self::Real]>;
    /// The estimates, in the order of `rates`.
    type Estimates: Copy + Zeroed + AsRef<[Self::Real]> + AsMut<[Self::Real]>;
    /// The bounds L(x), in declaration order.
    type Bounds: Copy + Zeroed + AsRef<[Self::Real]> + AsMut<[Self::Real]>;
    /// The spec the controller was generated from (empty for hand-written ones).
    const SPEC: &'static str;
    /// The rate k > 0 of ė = −k·e + φ₀ + f + u.
    const RATE: Self::Real;
    /// The control u(x, e, θ̂).
    fn control(&self, x: &Self::Signals, e: Self::Real) -> Self::Real;
    /// The update laws θ̂'.
    fn rates(&self, x: &Self::Signals, e: Self::Real) -> Self::Estimates;
    /// u now, then the estimates integrated over `dt`. A generated controller rejects a sample
    /// whose u or new estimates are not finite: it keeps the estimates, returns the last
    /// accepted u and counts the sample in [`Controller::rejected`].
    fn step(&mut self, x: &Self::Signals, e: Self::Real, dt: Self::Real) -> Self::Real;
    /// The law's Lyapunov function for the true θ.
    fn lyapunov(&self, e: Self::Real, theta: &Self::Params) -> Self::Real;
    /// The uncertainty f(x, θ).
    fn model(x: &Self::Signals, e: Self::Real, theta: &Self::Params) -> Self::Real;
    /// The known part φ₀(x, e).
    fn known(x: &Self::Signals, e: Self::Real) -> Self::Real;
    /// The known input gain b(x) of ė = −k·e + φ₀ + f + b(x)·u (1 unless the spec says
    /// `input b(x)`).
    fn input(x: &Self::Signals) -> Self::Real {
        let _ = x;
        Self::Real::ONE
    }
    /// The bounds L(x).
    fn bounds(x: &Self::Signals, e: Self::Real) -> Self::Bounds;
    /// The current estimates.
    fn estimates(&self) -> Self::Estimates;
    /// Sets the estimates.
    fn set_estimates(&mut self, v: &Self::Estimates);
    /// The adaptation gains, per estimate.
    fn gains(&self) -> Self::Estimates;
    /// Sets the adaptation gains.
    fn set_gains(&mut self, v: &Self::Estimates);
    /// ε of the smooth law; `None` for the sign law.
    fn eps(&self) -> Option<Self::Real>;
    /// How many samples `step` has rejected so far (0 for controllers that never reject).
    fn rejected(&self) -> u32 {
        0
    }
}

/// The parts of a controller's uncertainty f = Σ_t f_t, term by term, as emitted: what the
/// property tests of Assumptions 2–3 and Lemmas 1–5 evaluate. Indices follow the spec's order;
/// an index out of range gives NaN.
pub trait Terms: Controller {
    /// f_t(x, e, θ) of term `t`.
    fn term(t: usize, x: &Self::Signals, e: Self::Real, theta: &Self::Params) -> Self::Real;
    /// Component `k` of g (`which` = 0) or h (`which` = 1) of product term `t`.
    fn factor(
        t: usize,
        which: usize,
        k: usize,
        x: &Self::Signals,
        e: Self::Real,
        theta: &Self::Params,
    ) -> Self::Real;
    /// The law's weights [w₁, w₂] = [L·ℓ, ‖h₀‖*·L + ‖g₀‖·ℓ] of product term `t` (eq. 70).
    fn weights(t: usize, x: &Self::Signals, e: Self::Real) -> [Self::Real; 2];
}

/// Arrays of any length that start at zero: `[f64; K]::default()` exists only for K ≤ 32, and a
/// URDF arm has 10 dynamic parameters per link (70 for a 7-joint arm), a controller spec may
/// have 33 or more parameters or estimates. The array types of [`Controller`] and
/// [`Manipulator`] are `Zeroed`, not `Default`.
pub trait Zeroed {
    /// Every entry 0.
    fn zeroed() -> Self;
}

impl<const K: usize> Zeroed for [f64; K] {
    fn zeroed() -> Self {
        [0.0; K]
    }
}

impl<const K: usize> Zeroed for [f32; K] {
    fn zeroed() -> Self {
        [0.0; K]
    }
}

/// What every generated manipulator controller offers (paper §4), with plain arrays so that
/// simulators and verifiers need no matrix library: the law, its V, and the model it was
/// derived from (H, C, g, Zα + f_N) for simulation. Matrices are row-major.
pub trait Manipulator<const N: usize> {
    /// a, α, θ in spec order.
    type Params: Copy + Zeroed + AsRef<[f64]> + AsMut<[f64]>;
    /// The estimates, in the order of `rates`.
    type Estimates: Copy + Zeroed + AsRef<[f64]> + AsMut<[f64]>;
    /// The spec.
    const SPEC: &'static str;
    /// The spec's Λ: what `new` sets the controller's field `lambda` to (the law's own under
    /// fixed tuning, which has no such field).
    const LAMBDA: [f64; N];
    /// The spec's K_D (the field `kd`, as [`Manipulator::LAMBDA`]).
    const KD: [f64; N];
    /// The spec's ε per joint for the continuous laws (the field `eps`, as
    /// [`Manipulator::LAMBDA`]).
    const EPS: Option<[f64; N]>;
    /// Whether the law has a dynamic boundary layer (s̄ = s − u with controller states u, the
    /// first N entries of the estimates), so V' ≤ −s̄ᵀK_D s̄ holds inside the transition band too.
    const LAYER: bool = false;
    /// τ(q, q̇, q_d, q̇_d, q̈_d).
    fn torque(
        &self,
        q: &[f64; N],
        dq: &[f64; N],
        qd: &[f64; N],
        dqd: &[f64; N],
        ddqd: &[f64; N],
    ) -> [f64; N];
    /// The update laws.
    fn rates(
        &self,
        q: &[f64; N],
        dq: &[f64; N],
        qd: &[f64; N],
        dqd: &[f64; N],
        ddqd: &[f64; N],
    ) -> Self::Estimates;
    /// τ now, then the estimates over `dt`. A generated controller rejects a sample whose τ or
    /// new estimates are not finite: it keeps the estimates, returns the last accepted τ and
    /// counts the sample in [`Manipulator::rejected`].
    fn step(
        &mut self,
        q: &[f64; N],
        dq: &[f64; N],
        qd: &[f64; N],
        dqd: &[f64; N],
        ddqd: &[f64; N],
        dt: f64,
    ) -> [f64; N];
    /// V of the law at the true parameters.
    fn lyapunov(
        &self,
        q: &[f64; N],
        dq: &[f64; N],
        qd: &[f64; N],
        dqd: &[f64; N],
        ddqd: &[f64; N],
        theta: &Self::Params,
    ) -> f64;
    /// s = q̃' + Λq̃ (eq. 66) and the s̄ the law adapts with: s, s_ε = s − c(s)/√3 (eqs. 78–79),
    /// or s − u for a dynamic boundary layer.
    fn sliding(
        &self,
        q: &[f64; N],
        dq: &[f64; N],
        qd: &[f64; N],
        dqd: &[f64; N],
        ddqd: &[f64; N],
    ) -> [[f64; N]; 2];
    /// H(q, a).
    fn inertia(q: &[f64; N], theta: &Self::Params) -> [[f64; N]; N];
    /// C(q, q̇, a).
    fn coriolis(q: &[f64; N], dq: &[f64; N], theta: &Self::Params) -> [[f64; N]; N];
    /// g(q, a).
    fn gravity(q: &[f64; N], theta: &Self::Params) -> [f64; N];
    /// Zα + f_N(x, θ).
    fn friction(q: &[f64; N], dq: &[f64; N], theta: &Self::Params) -> [f64; N];
    /// The estimates.
    fn estimates(&self) -> Self::Estimates;
    /// Sets the estimates.
    fn set_estimates(&mut self, v: &Self::Estimates);
    /// How many samples `step` has rejected so far (0 for controllers that never reject).
    fn rejected(&self) -> u32 {
        0
    }
    /// The start-up blend's duration T in seconds, the spec's `startup T;` (0: none).
    const STARTUP: f64 = 0.0;
    /// The start-up blend from the measured q(0), q̇(0) to q_d(0), q̇_d(0) over
    /// [`Manipulator::STARTUP`]: apply it to q_d, q̇_d, q̈_d before each `step`
    /// ([`startup::Startup::apply`]).
    fn startup(q: &[f64; N], dq: &[f64; N], qd: &[f64; N], dqd: &[f64; N]) -> startup::Startup<N> {
        startup::Startup::begin(Self::STARTUP, q, dq, qd, dqd)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sgn_sat_dead_zone() {
        assert_eq!(sgn(0.0f64), 0.0);
        assert_eq!(sgn(-3.0f32), -1.0);
        assert_eq!(sat(0.5f64), 0.5);
        assert_eq!(sat(-7.0f64), -1.0);
        assert_eq!(dead_zone(0.03, 0.05), 0.0);
        assert!((dead_zone(0.08f64, 0.05) - 0.03).abs() < 1e-15);
        assert!((dead_zone(-0.08f64, 0.05) + 0.03).abs() < 1e-15);
    }

    #[test]
    fn guard_rejects_non_finite_values_and_saturates_u_alone() {
        let ok = |bound: f64, u: f64, next: &[f64]| {
            let (mut u, mut n) = (u, [0.0; 2]);
            n[..next.len()].copy_from_slice(next);
            (guard(bound, &mut u, &n), u, n)
        };
        assert!(ok(f64::MAX, 1.0, &[f64::MAX, -f64::MAX]).0);
        assert!(!ok(f64::MAX, f64::NAN, &[0.0]).0);
        assert!(!ok(f64::MAX, f64::INFINITY, &[0.0]).0);
        assert!(!ok(f64::MAX, 0.0, &[0.0, f64::INFINITY]).0);
        assert!(!ok(f64::MAX, 0.0, &[f64::NEG_INFINITY]).0);
        assert!(!ok(f64::MAX, 0.0, &[f64::NAN]).0);
        // Within the bound nothing changes; beyond it u saturates, and the estimates are left
        // to their boxes' projection.
        assert_eq!(ok(10.0, 3.0, &[2.0, -1.0]), (true, 3.0, [2.0, -1.0]));
        assert_eq!(
            ok(10.0, -10.5, &[10.5, -12.0]),
            (true, -10.0, [10.5, -12.0])
        );
        let (mut u, n) = (11.0f32, [11.0f32]);
        assert!(guard(10.0f32, &mut u, &n) && u == 10.0);
        // An infinite or NaN bound still requires finite values.
        assert!(!ok(f64::INFINITY, f64::INFINITY, &[]).0);
        assert!(!ok(f64::NAN, 0.0, &[f64::NAN]).0);
        assert!(ok(f64::NAN, 1e300, &[]).0);
    }

    #[test]
    fn guard_all_checks_every_output() {
        let run = |bound: f64, u: [f64; 2], n: [f64; 3]| {
            let mut u = u;
            (guard_all(bound, &mut u, &n), u, n)
        };
        assert!(run(f64::MAX, [f64::MAX, -1.0], [0.0, -f64::MAX, 2.0]).0);
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            assert!(!run(f64::MAX, [0.0, bad], [0.0; 3]).0);
            assert!(!run(f64::MAX, [bad, 0.0], [0.0; 3]).0);
            assert!(!run(f64::MAX, [0.0; 2], [0.0, 0.0, bad]).0);
            assert!(!run(10.0, [0.0; 2], [bad, 0.0, 0.0]).0);
        }
        assert_eq!(
            run(10.0, [3.0, -11.0], [12.0, -1.0, -1e300]),
            (true, [3.0, -10.0], [12.0, -1.0, -1e300])
        );
        let (mut u, n) = ([11.0f32], [0.5f32; 0]);
        assert!(guard_all(10.0f32, &mut u, &n) && u == [10.0]);
        assert!(!run(f64::INFINITY, [f64::INFINITY, 0.0], [0.0; 3]).0);
        assert!(run(f64::NAN, [1e300, 0.0], [0.0; 3]).0);
        // Zeros of either sign and subnormals are finite; f32 is tested on its own bits.
        assert!(run(f64::MAX, [-0.0, 5e-324], [-5e-324, 0.0, -f64::MIN_POSITIVE]).0);
        let run32 = |u: [f32; 2], n: [f32; 2]| {
            let mut u = u;
            guard_all(f32::INFINITY, &mut u, &n)
        };
        assert!(run32([f32::MAX, -0.0], [-f32::MAX, 1e-45]));
        for bad in [f32::NAN, f32::INFINITY, f32::NEG_INFINITY] {
            assert!(!run32([0.0, bad], [0.0; 2]));
            assert!(!run32([0.0; 2], [bad, 1.0]));
        }
    }
}
