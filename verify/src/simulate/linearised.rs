//! The discrete-time linearisation of a sampled loop: the predicted largest period.
//!
//! Over one period T the closed loop with a zero-order hold is a map x_{k+1} = Φ_T(x_k) of the
//! plant's state (a controller's plant states; a manipulator's q and q̇), with the law sampled
//! at x_k and held while the plant moves, the estimates and the reference held for that period
//! (they move slowly beside the fast mode that a period destabilises). The loop is locally
//! stable at T where the spectral radius ρ of ∂Φ_T/∂x is at most 1 at the states it passes
//! through. The prediction is the largest T with ρ₋ ≤ 1 + [`MARGIN`] ([`sampling_radius`]) at states recorded along a
//! run of the check (finite differences of Φ_T there, eigenvalues by a real Schur form): an
//! accurate local test where 2/k_eff is only the continuous-time rate.
//!
//! Only the eigenvalues in the left half-plane (Re λ < 0) count: the mode a period destabilises
//! leaves the unit circle there (λ ≈ 1 − T·k through −1, or a pair turned past ±90°), while a
//! mode that leaves it near +1 (λ ≈ e^{Tμ}, μ small) is the continuous loop's own — a mode the
//! law does not control (|λ| = 1 at every T), or one the plant makes locally unstable (a
//! negative Stribeck slope) — and is there at every period, however small. The margin keeps
//! rounding on the circle from counting, and costs nothing in T, since the destabilised mode
//! leaves it fast.

/// How far beyond the unit circle an eigenvalue must lie to count as unstable.
pub const MARGIN: f64 = 1e-3;

/// The spectral radius max |λ| of a square matrix given by rows (∞ if an entry is not finite).
pub fn spectral_radius(a: &[Vec<f64>]) -> f64 {
    let n = a.len();
    if n == 0 {
        return 0.0;
    }
    if a.iter().flatten().any(|v| !v.is_finite()) {
        return f64::INFINITY;
    }
    let m = nalgebra::DMatrix::from_fn(n, n, |i, j| a[i][j]);
    m.complex_eigenvalues()
        .iter()
        .map(|z| z.norm())
        .fold(0.0, f64::max)
}

/// The largest |λ| of a square matrix's eigenvalues with Re λ < 0, where a sampled loop's
/// period-made instability shows (0 if there are none; ∞ if an entry is not finite).
pub fn sampling_radius(a: &[Vec<f64>]) -> f64 {
    let n = a.len();
    if n == 0 {
        return 0.0;
    }
    if a.iter().flatten().any(|v| !v.is_finite()) {
        return f64::INFINITY;
    }
    let m = nalgebra::DMatrix::from_fn(n, n, |i, j| a[i][j]);
    m.complex_eigenvalues()
        .iter()
        .filter(|z| z.re < 0.0)
        .map(|z| z.norm())
        .fold(0.0, f64::max)
}

/// ∂Φ/∂x at `x` by differences of step h_j = 10⁻⁶·(1 + |x_j|), column by column: of the forward
/// and the backward difference, the one of smaller norm, so that a jump of the law (sgn) just
/// beside x is not taken for a gain. `None` where Φ jumps on the side taken too (the difference
/// at h/2 is not about half the one at h): there Φ has no derivative to linearise — a plant's
/// Coulomb friction sgn(q̇) at q̇ = 0, where a run from rest starts.
pub fn jacobian(mut map: impl FnMut(&[f64]) -> Vec<f64>, x: &[f64]) -> Option<Vec<Vec<f64>>> {
    let n = x.len();
    let base = map(x);
    let mut jac = vec![vec![0.0; n]; base.len()];
    let mut at = x.to_vec();
    let norm = |v: &[f64], w: &[f64]| -> f64 {
        v.iter()
            .zip(w)
            .map(|(a, b)| (a - b) * (a - b))
            .sum::<f64>()
            .sqrt()
    };
    for j in 0..n {
        let h = 1e-6 * (1.0 + x[j].abs());
        let mut moved = |d: f64| {
            at[j] = x[j] + d;
            let v = map(&at);
            at[j] = x[j];
            v
        };
        let (up, down) = (moved(h), moved(-h));
        let sign = if norm(&up, &base) <= norm(&base, &down) {
            1.0
        } else {
            -1.0
        };
        let side = if sign > 0.0 { up } else { down };
        let half = moved(sign * h / 2.0);
        let (full, halved) = (norm(&side, &base), norm(&half, &base));
        if full > 0.0 && (halved / full - 0.5).abs() > 0.2 {
            return None;
        }
        for (row, (s, b)) in jac.iter_mut().zip(side.iter().zip(&base)) {
            row[j] = sign * (s - b) / h;
        }
    }
    Some(jac)
}

/// The largest period T with `stable(T)`, from `start`: doubling or halving to a bracket, then
/// geometric bisection to within 3%; `None` when even `start / 2¹⁶` is unstable, `start · 2¹⁰`
/// when that is still stable.
pub fn largest_stable(start: f64, mut stable: impl FnMut(f64) -> bool) -> Option<f64> {
    let (mut lo, mut hi);
    if stable(start) {
        lo = start;
        hi = None;
        for _ in 0..10 {
            if stable(2.0 * lo) {
                lo *= 2.0;
            } else {
                hi = Some(2.0 * lo);
                break;
            }
        }
        let Some(h) = hi else { return Some(lo) };
        hi = Some(h);
    } else {
        hi = Some(start);
        lo = 0.0;
        for _ in 0..16 {
            let h = hi.expect("set");
            if stable(h / 2.0) {
                lo = h / 2.0;
                break;
            }
            hi = Some(h / 2.0);
        }
        if lo == 0.0 {
            return None;
        }
    }
    let mut hi = hi.expect("a bracket");
    while hi / lo > 1.03 {
        let mid = (lo * hi).sqrt();
        if stable(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Some(lo)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_radius_of_a_rotation_and_of_a_jordan_block() {
        let (c, s) = (0.6f64, 0.8f64);
        let rot = vec![vec![1.1 * c, -1.1 * s], vec![1.1 * s, 1.1 * c]];
        assert!((spectral_radius(&rot) - 1.1).abs() < 1e-12);
        let jordan = vec![vec![-0.9, 1e3], vec![0.0, -0.9]];
        assert!((spectral_radius(&jordan) - 0.9).abs() < 1e-9);
        assert_eq!(spectral_radius(&[vec![f64::NAN]]), f64::INFINITY);
    }

    #[test]
    fn the_sampling_radius_sees_the_left_half_plane_only() {
        // A slow unstable mode at +1.01 and a flipped one at −0.95: the latter counts.
        let a = vec![vec![1.01, 0.3], vec![0.0, -0.95]];
        assert!((sampling_radius(&a) - 0.95).abs() < 1e-12);
        assert!((spectral_radius(&a) - 1.01).abs() < 1e-12);
        let b = vec![vec![1.01, 0.0], vec![0.0, -1.2]];
        assert!((sampling_radius(&b) - 1.2).abs() < 1e-12);
        assert_eq!(sampling_radius(&[vec![0.5]]), 0.0);
    }

    #[test]
    fn forward_euler_of_a_stable_rate_is_stable_below_two_over_the_rate() {
        // x' = −k x under a held input u = −k x: Φ_T(x) = (1 − kT) x, unstable past T = 2/k.
        let k = 40.0;
        let rho = |t: f64| {
            let jac = jacobian(|x| vec![x[0] * (1.0 - k * t)], &[0.3]).expect("smooth");
            sampling_radius(&jac)
        };
        let t = largest_stable(1e-3, |t| rho(t) <= 1.0 + MARGIN).expect("small T is stable");
        assert!(t <= 2.0 / k * (1.0 + MARGIN) && t >= 2.0 / k / 1.03, "{t}");
    }

    #[test]
    fn the_smaller_difference_beside_a_jump_is_taken() {
        // sgn(x) + 2x just right of 0: forward slope 2, backward about 2/h.
        let x = 0.3e-6;
        let jac = jacobian(|v| vec![v[0].signum() + 2.0 * v[0]], &[x]).expect("smooth forward");
        assert!((jac[0][0] - 2.0).abs() < 1e-6, "{:?}", jac);
        // At the jump itself both sides jump: no derivative.
        assert!(jacobian(|v| vec![lac_runtime::sgn(v[0]) + 2.0 * v[0]], &[0.0]).is_none());
    }
}
