//! The start-up blend of a manipulator: a reference that starts where the arm is and joins the
//! desired trajectory q_d(t) smoothly over a declared time T (the spec's `startup T;`), so that
//! an arm switched on away from q_d(0) is not asked for the torque a step in q̃ would need.
//!
//! With δ = q(0) − q_d(0) and ρ = q̇(0) − q̇_d(0), measured once at t = 0, and τ = t/T,
//!
//! ```text
//! q_r(t) = q_d(t) + δ·h₀(τ) + ρ·T·h₁(τ)          for 0 ≤ t < T, q_d(t) after,
//! h₀(τ)  = 1 − 10τ³ + 15τ⁴ − 6τ⁵                 h₀(0) = 1, h₀(1) = 0
//! h₁(τ)  = τ − 6τ³ + 8τ⁴ − 3τ⁵                   h₁′(0) = 1, h₁(1) = h₁′(1) = 0
//! ```
//!
//! h₀ and h₁ are the quintic Hermite basis: q_r(0) = q(0) and q̇_r(0) = q̇(0), so q̃(0) = 0 and
//! q̃̇(0) = 0 and the law starts with s = 0; q_r, q̇_r and q̈_r join q_d, q̇_d and q̈_d at t = T
//! with no jump (h₀, h₁ and their first two derivatives vanish at τ = 1, and the second ones at
//! τ = 0). The blended reference is a C² trajectory like any other, so the paper's guarantees
//! (Theorems 6–8) hold for it unchanged; the blend only decides which trajectory is tracked.
//!
//! Its peak speed is |δ|·15/(8T) (h₀′ at τ = ½) and its peak acceleration |δ|·10/(√3·T²)
//! (h₀″ at τ = ½ ∓ √3/6), which is how to choose T for a joint's speed and torque limits.

/// The blend, measured at t = 0: the duration and each joint's offsets.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Startup<const N: usize> {
    /// T in seconds; 0 (or less) blends nothing.
    pub duration: f64,
    /// δ = q(0) − q_d(0).
    pub offset: [f64; N],
    /// ρ = q̇(0) − q̇_d(0).
    pub rate: [f64; N],
}

/// |h₀′| at its peak, τ = ½: the blend's peak speed is `PEAK_SPEED`·|δ|/T.
pub const PEAK_SPEED: f64 = 15.0 / 8.0;

/// |h₀″| at its peaks, τ = ½ ∓ √3/6: the blend's peak acceleration is `PEAK_ACCELERATION`·|δ|/T².
pub const PEAK_ACCELERATION: f64 = 5.773_502_691_896_258; // 10/√3

impl<const N: usize> Startup<N> {
    /// The blend of duration `duration` from the measured q(0), q̇(0) to the desired q_d(0),
    /// q̇_d(0).
    pub fn begin(
        duration: f64,
        q: &[f64; N],
        dq: &[f64; N],
        qd: &[f64; N],
        dqd: &[f64; N],
    ) -> Self {
        Startup {
            duration,
            offset: core::array::from_fn(|i| q[i] - qd[i]),
            rate: core::array::from_fn(|i| dq[i] - dqd[i]),
        }
    }

    /// q_d(t), q̇_d(t), q̈_d(t) replaced by the blended q_r, q̇_r, q̈_r (unchanged for t ≥ T,
    /// for T ≤ 0 and for a t that is not a number; t < 0 counts as 0).
    pub fn apply(&self, t: f64, qd: &mut [f64; N], dqd: &mut [f64; N], ddqd: &mut [f64; N]) {
        apply(self.duration, &self.offset, &self.rate, t, qd, dqd, ddqd);
    }
}

/// [`Startup::apply`] on slices of one length, for simulators whose joint count is not a
/// constant.
pub fn apply(
    duration: f64,
    offset: &[f64],
    rate: &[f64],
    t: f64,
    qd: &mut [f64],
    dqd: &mut [f64],
    ddqd: &mut [f64],
) {
    let big_t = duration;
    if !(big_t > 0.0 && t < big_t) {
        return;
    }
    let s = if t > 0.0 { t / big_t } else { 0.0 };
    let [h0, dh0, ddh0] = h0(s);
    let [h1, dh1, ddh1] = h1(s);
    for i in 0..qd.len() {
        let (d, r) = (offset[i], rate[i]);
        qd[i] += d * h0 + r * big_t * h1;
        dqd[i] += d * dh0 / big_t + r * dh1;
        ddqd[i] += d * ddh0 / (big_t * big_t) + r * ddh1 / big_t;
    }
}

/// h₀(τ), h₀′(τ), h₀″(τ).
fn h0(s: f64) -> [f64; 3] {
    let (s2, s3) = (s * s, s * s * s);
    [
        1.0 - 10.0 * s3 + 15.0 * s3 * s - 6.0 * s3 * s2,
        -30.0 * s2 + 60.0 * s3 - 30.0 * s2 * s2,
        -60.0 * s + 180.0 * s2 - 120.0 * s3,
    ]
}

/// h₁(τ), h₁′(τ), h₁″(τ).
fn h1(s: f64) -> [f64; 3] {
    let (s2, s3) = (s * s, s * s * s);
    [
        s - 6.0 * s3 + 8.0 * s3 * s - 3.0 * s3 * s2,
        1.0 - 18.0 * s2 + 32.0 * s3 - 15.0 * s2 * s2,
        -36.0 * s + 96.0 * s2 - 60.0 * s3,
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn blended(b: &Startup<1>, t: f64) -> [f64; 3] {
        // q_d(t) = sin t.
        let (mut q, mut dq, mut ddq) = ([libm_sin(t)], [libm_cos(t)], [-libm_sin(t)]);
        b.apply(t, &mut q, &mut dq, &mut ddq);
        [q[0], dq[0], ddq[0]]
    }

    fn libm_sin(x: f64) -> f64 {
        crate::libm::sin(x)
    }

    fn libm_cos(x: f64) -> f64 {
        crate::libm::cos(x)
    }

    #[test]
    fn the_blend_starts_at_the_measured_state_and_joins_the_trajectory() {
        let b = Startup::begin(0.5, &[0.3], &[-0.2], &[0.0], &[1.0]);
        assert_eq!(b.offset, [0.3]);
        assert_eq!(b.rate, [-1.2]);
        let [q, dq, ddq] = blended(&b, 0.0);
        assert!(
            (q - 0.3).abs() < 1e-15 && (dq + 0.2).abs() < 1e-15,
            "{q} {dq}"
        );
        assert!(ddq.abs() < 1e-15, "q̈_r(0) = q̈_d(0) = 0, found {ddq}");
        // From T on, the trajectory itself.
        for t in [0.5, 0.7, 3.0] {
            assert_eq!(blended(&b, t), [libm_sin(t), libm_cos(t), -libm_sin(t)]);
        }
        // Just before T, continuous to round-off in value, speed and acceleration.
        let near = blended(&b, 0.5 - 1e-9);
        let at = [libm_sin(0.5), libm_cos(0.5), -libm_sin(0.5)];
        for k in 0..3 {
            assert!((near[k] - at[k]).abs() < 1e-6, "{k}: {near:?} {at:?}");
        }
    }

    #[test]
    fn the_blend_rates_are_the_derivatives_of_its_positions() {
        let b = Startup::begin(0.8, &[-0.7], &[0.4], &[0.1], &[0.0]);
        let h = 1e-6;
        for t in [0.05, 0.2, 0.4, 0.61, 0.79] {
            let [_, dq, ddq] = blended(&b, t);
            let (lo, hi) = (blended(&b, t - h), blended(&b, t + h));
            assert!(
                ((hi[0] - lo[0]) / (2.0 * h) - dq).abs() < 1e-6,
                "q̇_r at {t}"
            );
            assert!(
                ((hi[1] - lo[1]) / (2.0 * h) - ddq).abs() < 1e-5,
                "q̈_r at {t}"
            );
        }
    }

    #[test]
    fn the_peaks_are_where_the_doc_says() {
        let d = 0.4;
        let b = Startup::begin(2.0, &[d], &[0.0], &[0.0], &[0.0]);
        let speed = |t: f64| {
            let (mut q, mut dq, mut ddq) = ([0.0], [0.0], [0.0]);
            b.apply(t, &mut q, &mut dq, &mut ddq);
            (dq[0].abs(), ddq[0].abs())
        };
        let (v, _) = speed(1.0);
        assert!((v - PEAK_SPEED * d / 2.0).abs() < 1e-15, "{v}");
        let t_a = 2.0 * (0.5 - 3f64.sqrt() / 6.0);
        let (_, a) = speed(t_a);
        assert!((a - PEAK_ACCELERATION * d / 4.0).abs() < 1e-12, "{a}");
        let (v_max, a_max) = (0..=2000)
            .map(|k| speed(k as f64 * 1e-3))
            .fold((0.0f64, 0.0f64), |(v, a), (x, y)| (v.max(x), a.max(y)));
        assert!(
            v_max <= PEAK_SPEED * d / 2.0 + 1e-15 && a_max <= PEAK_ACCELERATION * d / 4.0 + 1e-12
        );
    }

    #[test]
    fn no_duration_blends_nothing() {
        let b = Startup::begin(0.0, &[1.0], &[1.0], &[0.0], &[0.0]);
        assert_eq!(blended(&b, 0.0), [0.0, 1.0, 0.0]);
        let b = Startup::begin(1.0, &[1.0], &[0.0], &[0.0], &[0.0]);
        let (mut q, mut dq, mut ddq) = ([2.0], [3.0], [4.0]);
        b.apply(f64::NAN, &mut q, &mut dq, &mut ddq);
        assert_eq!((q, dq, ddq), ([2.0], [3.0], [4.0]));
        // t < 0 is t = 0.
        let (mut q, mut dq, mut ddq) = ([0.0], [0.0], [0.0]);
        b.apply(-1.0, &mut q, &mut dq, &mut ddq);
        assert_eq!(q, [1.0]);
    }
}
