//! The fastest mode of a manipulator's loop at a sample, and the design knob that sets it.
//!
//! Linearised about the sample, q̈ ≈ −H⁻¹·K·q̇ + … with K = −∂τ/∂q̇ of the law (its symmetric
//! part: H is symmetric positive definite, so H⁻¹K has real eigenvalues). The fast mode's rate
//! k_eff is the spectral radius of H⁻¹K, by power iteration; its eigenvector says which joint
//! moves in it (the largest component), and K's diagonal on that joint says what makes the
//! joint stiff: K_D_i, or the boundary layer's slope (the robust gain over ε), which is the rest
//! of −∂τ_i/∂q̇_i inside the band. A light distal link is a small λ_min(H): the same gain
//! makes a faster mode there, which a sampled loop destabilises first.

// Matrices are indexed by joint, as the paper writes them.
#![allow(clippy::needless_range_loop)]

use crate::simulate::arm::Arm;
use crate::simulate::plant::Eliminated;

/// The fastest mode at one sample.
#[derive(Clone, Debug, PartialEq)]
pub struct Mode {
    /// Its rate: the spectral radius of H⁻¹·K, 1/s.
    pub k_eff: f64,
    /// The joint that moves most in it (0-based).
    pub joint: usize,
    /// −∂τ_j/∂q̇_j on that joint (N·m·s/rad).
    pub gain: f64,
    /// The spec's K_D on that joint.
    pub kd: f64,
    /// The smallest eigenvalue of H at the sample.
    pub lambda_min_h: f64,
}

/// What sets a mode's rate on its joint.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Knob {
    /// The derivative gain K_D: at least half of −∂τ_j/∂q̇_j.
    Kd,
    /// The boundary layer: the robust gain over ε is the larger part of −∂τ_j/∂q̇_j.
    Eps,
}

impl Mode {
    /// The knob that sets the mode: the larger part of −∂τ_j/∂q̇_j.
    pub fn knob(&self) -> Knob {
        if self.kd >= 0.5 * self.gain {
            Knob::Kd
        } else {
            Knob::Eps
        }
    }

    /// The mode as a designer reads it: "K_D on joint 6 (10 of −∂τ6/∂q̇6 = 10.4) against
    /// λ_min(H) = 9e-5, k_eff = 1.2e5 /s".
    pub fn sentence(&self) -> String {
        let j = self.joint + 1;
        let num = three_digits;
        let what = match self.knob() {
            Knob::Kd => format!("K_D on joint {j} ({} of ", num(self.kd)),
            Knob::Eps => format!(
                "ε on joint {j} (the boundary layer's slope, {} of ",
                num(self.gain - self.kd)
            ),
        };
        format!(
            "{what}−∂τ{j}/∂q̇{j} = {}) against λ_min(H) = {}, k_eff = {} /s",
            num(self.gain),
            num(self.lambda_min_h),
            num(self.k_eff)
        )
    }
}

/// `v` to three significant digits, as a person quotes a gain: 10.4, 0.0512, 1.2e5, 9e-5.
fn three_digits(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let trim = |s: String| -> String {
        match s.split_once('e') {
            Some((m, e)) if m.contains('.') => {
                format!("{}e{e}", m.trim_end_matches('0').trim_end_matches('.'))
            }
            _ if s.contains('.') => s.trim_end_matches('0').trim_end_matches('.').into(),
            _ => s,
        }
    };
    let magnitude = v.abs().log10().floor() as i32;
    if (1e3..1e5).contains(&v.abs()) {
        // Whole numbers: the digits past the third rounded away (29736 → 29700).
        let p = 10f64.powi(magnitude - 2);
        format!("{}", (v / p).round() * p)
    } else if (1e-3..1e3).contains(&v.abs()) {
        let digits = (2 - magnitude).max(0) as usize;
        trim(format!("{v:.digits$}"))
    } else {
        trim(format!("{v:.2e}"))
    }
}

/// The rate of the fastest mode at a sample, with its eigenvector and what it is taken from.
pub struct Rate {
    /// The spectral radius of H⁻¹·K (0 where H is singular or K vanishes).
    pub k_eff: f64,
    v: Vec<f64>,
    k_diag: Vec<f64>,
    h: Vec<Vec<f64>>,
}

impl Rate {
    /// The mode, with λ_min(H) computed (only for the samples that are kept); `kd` is the
    /// spec's K_D per joint.
    pub fn mode(&self, kd: &[f64]) -> Mode {
        let joint = (0..self.v.len())
            .max_by(|&a, &b| self.v[a].abs().total_cmp(&self.v[b].abs()))
            .unwrap_or(0);
        let n = self.h.len();
        let h = nalgebra::DMatrix::from_fn(n, n, |i, k| self.h[i][k]);
        let lambda_min_h = h
            .symmetric_eigen()
            .eigenvalues
            .iter()
            .copied()
            .fold(f64::INFINITY, f64::min);
        Mode {
            k_eff: self.k_eff,
            joint,
            gain: self.k_diag.get(joint).copied().unwrap_or(0.0),
            kd: kd.get(joint).copied().unwrap_or(0.0),
            lambda_min_h,
        }
    }
}

/// The spectral radius of H⁻¹·K for K = −∂τ/∂q̇ at a sample (`inputs`: q, q̇, q_d, q̇_d, q̈_d),
/// by power iteration on the symmetric part of K; `slope(up, down, h)` is the derivative from
/// the forward and backward differences.
pub fn rate(
    a: &Arm,
    inputs: &[f64],
    est: &[f64],
    theta: &[f64],
    slope: impl Fn(f64, f64, f64) -> f64,
    scratch: &mut Vec<f64>,
) -> Rate {
    let n = a.n;
    let mut jac = vec![vec![0.0; n]; n];
    let t0 = a.torque(inputs, est, scratch);
    let mut up = inputs.to_vec();
    let mut dn = inputs.to_vec();
    for k in 0..n {
        let h = 1e-6 * (1.0 + inputs[n + k].abs());
        up[n + k] += h;
        dn[n + k] -= h;
        let tu = a.torque(&up, est, scratch);
        let td = a.torque(&dn, est, scratch);
        up[n + k] = inputs[n + k];
        dn[n + k] = inputs[n + k];
        for i in 0..n {
            jac[i][k] = -slope(tu[i] - t0[i], t0[i] - td[i], h);
        }
    }
    let (hm, _) = a.model(&inputs[..n], &inputs[n..2 * n], theta);
    let ks: Vec<Vec<f64>> = (0..n)
        .map(|i| (0..n).map(|k| 0.5 * (jac[i][k] + jac[k][i])).collect())
        .collect();
    let k_diag = (0..n).map(|i| ks[i][i]).collect();
    let (mut v, mut w) = (vec![1.0; n], vec![0.0; n]);
    let vanished = |v, h| Rate {
        k_eff: 0.0,
        v,
        k_diag: vec![0.0; n],
        h,
    };
    let Some(eliminated) = Eliminated::new(&hm) else {
        return vanished(v, hm);
    };
    let mut lambda = 0.0;
    for _ in 0..60 {
        for i in 0..n {
            w[i] = (0..n).map(|k| ks[i][k] * v[k]).sum();
        }
        eliminated.solve(&mut w);
        let norm = w.iter().map(|x| x * x).sum::<f64>().sqrt();
        if !(norm.is_finite() && norm > 0.0) {
            return vanished(v, hm);
        }
        lambda = norm / v.iter().map(|x| x * x).sum::<f64>().sqrt();
        for (vk, wk) in v.iter_mut().zip(&w) {
            *vk = wk / norm;
        }
    }
    Rate {
        k_eff: lambda,
        v,
        k_diag,
        h: hm,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn mode(gain: f64, kd: f64) -> Mode {
        Mode {
            k_eff: 1.2e5,
            joint: 5,
            gain,
            kd,
            lambda_min_h: 9e-5,
        }
    }

    #[test]
    fn gains_read_to_three_digits() {
        for (v, want) in [
            (10.4123, "10.4"),
            (0.051234, "0.0512"),
            (123456.0, "1.23e5"),
            (9e-5, "9e-5"),
            (85.0, "85"),
            (0.0, "0"),
        ] {
            assert_eq!(three_digits(v), want);
        }
    }

    #[test]
    fn the_knob_is_the_larger_part_of_the_joints_damping() {
        assert_eq!(mode(10.4, 10.0).knob(), Knob::Kd);
        assert_eq!(mode(20.0, 10.0).knob(), Knob::Kd);
        assert_eq!(mode(20.1, 10.0).knob(), Knob::Eps);
        let s = mode(10.4, 10.0).sentence();
        assert!(
            s.starts_with("K_D on joint 6 (10 of −∂τ6/∂q̇6 = 10.4)"),
            "{s}"
        );
        assert!(s.ends_with("λ_min(H) = 9e-5, k_eff = 1.2e5 /s"), "{s}");
        let s = mode(95.0, 10.0).sentence();
        assert!(
            s.starts_with("ε on joint 6 (the boundary layer's slope, 85 of"),
            "{s}"
        );
    }
}
