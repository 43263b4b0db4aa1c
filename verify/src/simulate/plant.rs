//! The arm a robot controller is simulated against, when it is not the controller's model
//! (issue 13, "a plant that is not the model").
//!
//! A [`Plant`] answers one question: the acceleration q̈ it takes under a torque τ at (q, q̇).
//! [`Model`] is a [`Manipulator`] type's own H(q)q̈ + C(q, q̇)q̇ + g(q) + Zα + f_N = τ at
//! parameters θ — what [`crate::simulate::robot::simulate`] integrates, at the true θ, and, with another
//! type than the controller's, an arm of another family. [`add_point_mass`] changes one body's
//! standard parameters by a payload, exactly, so a payload plant is [`Model`] at the changed θ:
//! still in the model's family, with a true θ at which the controller's V is defined (though
//! the estimates' projection may not contain it). [`ExtraFriction`] adds joint friction the
//! model does not have: that plant is outside the family, no θ describes it and V is not
//! defined; [`crate::simulate::robot::simulate_on`] then records no V.

use std::marker::PhantomData;

use lac_runtime::Manipulator;

/// An arm to simulate: q̈ of H(q)q̈ + C(q, q̇)q̇ + g(q) + f(q, q̇) = τ, whatever its H, C, g and
/// friction f are. Not finite (NaN) when the plant cannot say (a singular H).
pub trait Plant<const N: usize> {
    /// q̈ at (q, q̇) under the torque τ.
    fn acceleration(&self, q: &[f64; N], dq: &[f64; N], tau: &[f64; N]) -> [f64; N];
}

/// The manipulator type `M`'s own dynamics — its `inertia`, `coriolis`, `gravity` and
/// `friction` — at the parameters θ (a, α, θ in spec order).
pub struct Model<M: Manipulator<N>, const N: usize> {
    /// The plant's parameters.
    pub theta: M::Params,
    model: PhantomData<fn() -> M>,
}

impl<M: Manipulator<N>, const N: usize> Model<M, N> {
    /// `M`'s dynamics at `theta`.
    pub fn new(theta: M::Params) -> Self {
        Model {
            theta,
            model: PhantomData,
        }
    }
}

impl<M: Manipulator<N>, const N: usize> Clone for Model<M, N> {
    fn clone(&self) -> Self {
        Model::new(self.theta)
    }
}

impl<M: Manipulator<N>, const N: usize> Plant<N> for Model<M, N> {
    fn acceleration(&self, q: &[f64; N], dq: &[f64; N], tau: &[f64; N]) -> [f64; N] {
        acceleration::<M, N>(q, dq, tau, &self.theta)
    }
}

/// The standard parameters of one body, π = [m, h_x, h_y, h_z, I_xx, I_xy, I_yy, I_xz, I_yz,
/// I_zz] (h = m·c, Ī the inertia about the body frame's origin; the order of `docs/urdf.md`
/// and of `params standard`), found at `theta[first..first + 10]`, with a point mass m_p added
/// at c (in the body's frame, rigidly attached to it):
///
///   m += m_p,   h += m_p·c,   Ī += m_p·(|c|²·1 − c cᵀ)
///
/// — exact, since π is additive over the mass a body carries and a point mass at c has
/// Ī = m_p·S(c)ᵀS(c) about the origin. `first` is the index of the body's `m_k` (for a spec
/// with `params standard`, 10·(k − 1) for joint k's body). A negative m_p takes mass away; the
/// body must keep a positive mass. Errors, leaving `theta` unchanged: a body that does not fit
/// in `theta`, an m_p or c that is not finite, a body left with m ≤ 0 or a parameter that
/// overflows.
pub fn add_point_mass(
    theta: &mut [f64],
    first: usize,
    mass: f64,
    at: [f64; 3],
) -> Result<(), String> {
    let len = theta.len();
    let Some(pi) = first
        .checked_add(10)
        .filter(|&end| end <= len)
        .map(|end| &mut theta[first..end])
    else {
        return Err(format!(
            "no body at index {first}: its 10 standard parameters would end past the {len} of θ"
        ));
    };
    if !mass.is_finite() || at.iter().any(|x| !x.is_finite()) {
        return Err(format!(
            "a point mass needs a finite mass and position, not {mass} at {at:?}"
        ));
    }
    let [x, y, z] = at;
    let r2 = x * x + y * y + z * z;
    // m, h, then Ī's [xx, xy, yy, xz, yz, zz] of m_p·(|c|²·1 − c cᵀ).
    let add = [
        1.0,
        x,
        y,
        z,
        r2 - x * x,
        -x * y,
        r2 - y * y,
        -x * z,
        -y * z,
        r2 - z * z,
    ]
    .map(|v| mass * v);
    let new: Vec<f64> = pi.iter().zip(&add).map(|(p, d)| p + d).collect();
    if new[0] <= 0.0 || new[0].is_nan() {
        return Err(format!(
            "the body's mass would be {} (it has {}, the point mass {mass}): it must stay positive",
            new[0], pi[0]
        ));
    }
    if new.iter().any(|v| !v.is_finite()) {
        return Err(format!(
            "the body's parameters would overflow with a point mass {mass} at {at:?}"
        ));
    }
    pi.copy_from_slice(&new);
    Ok(())
}

/// A plant with joint friction its model lacks, added in the plant only: per joint
/// f_u,i = b_i·q̇_i + F_i·tanh(q̇_i / v_i) — viscous, plus a smooth Coulomb-like term that
/// reaches F_i once |q̇_i| ≫ v_i — so the arm is H q̈ + C q̇ + g + Zα + f_N + f_u = τ. No
/// parameters of the model's family describe it: V is not defined along its runs.
#[derive(Clone, Debug)]
pub struct ExtraFriction<P, const N: usize> {
    plant: P,
    viscous: [f64; N],
    coulomb: [f64; N],
    speed: [f64; N],
}

impl<P: Plant<N>, const N: usize> ExtraFriction<P, N> {
    /// `plant` with the friction of b = `viscous` [N·m·s/rad], F = `coulomb` [N·m] and
    /// v = `speed` [rad/s] per joint added. Errors: a b or F that is negative or not finite
    /// (friction that feeds energy in is not friction), a v that is not positive and finite.
    pub fn new(
        plant: P,
        viscous: [f64; N],
        coulomb: [f64; N],
        speed: [f64; N],
    ) -> Result<Self, String> {
        let bad = |name: &str, xs: &[f64; N], ok: fn(f64) -> bool| {
            xs.iter().position(|&x| !ok(x)).map(|i| {
                format!(
                    "joint {}'s {name} is {}; it must be finite and {}",
                    i + 1,
                    xs[i],
                    if name == "speed" {
                        "positive"
                    } else {
                        "at least 0"
                    }
                )
            })
        };
        let nonnegative = |x: f64| x.is_finite() && x >= 0.0;
        let positive = |x: f64| x.is_finite() && x > 0.0;
        if let Some(e) = bad("viscous coefficient", &viscous, nonnegative)
            .or_else(|| bad("Coulomb level", &coulomb, nonnegative))
            .or_else(|| bad("speed", &speed, positive))
        {
            return Err(e);
        }
        Ok(ExtraFriction {
            plant,
            viscous,
            coulomb,
            speed,
        })
    }

    /// f_u(q̇), the friction the model does not know.
    pub fn torque(&self, dq: &[f64; N]) -> [f64; N] {
        std::array::from_fn(|i| {
            self.viscous[i] * dq[i] + self.coulomb[i] * (dq[i] / self.speed[i]).tanh()
        })
    }
}

impl<P: Plant<N>, const N: usize> Plant<N> for ExtraFriction<P, N> {
    fn acceleration(&self, q: &[f64; N], dq: &[f64; N], tau: &[f64; N]) -> [f64; N] {
        let f = self.torque(dq);
        self.plant
            .acceleration(q, dq, &std::array::from_fn(|i| tau[i] - f[i]))
    }
}

/// Solves H x = b by Gaussian elimination with partial pivoting; `None` if H is singular.
pub fn solve<const N: usize>(mut h: [[f64; N]; N], mut b: [f64; N]) -> Option<[f64; N]> {
    solve_rows(&mut h, &mut b).then_some(b)
}

/// Solves H x = b in place, by Gaussian elimination with partial pivoting, for H given by its
/// rows: `b` becomes x. `false` (with H and b spoiled) when H is singular.
pub fn solve_rows<R: AsMut<[f64]>>(h: &mut [R], b: &mut [f64]) -> bool {
    let n = b.len();
    for col in 0..n {
        let Some(piv) = (col..n).max_by(|&i, &j| {
            let (x, y) = (h[i].as_mut()[col].abs(), h[j].as_mut()[col].abs());
            x.total_cmp(&y)
        }) else {
            return false;
        };
        let p = h[piv].as_mut()[col];
        if p.abs() < 1e-300 || p.is_nan() {
            return false;
        }
        h.swap(col, piv);
        b.swap(col, piv);
        for row in col + 1..n {
            let (upper, lower) = h.split_at_mut(row);
            let (pr, r) = (upper[col].as_mut(), lower[0].as_mut());
            let f = r[col] / pr[col];
            for k in col..n {
                r[k] -= f * pr[k];
            }
            b[row] -= f * b[col];
        }
    }
    for row in (0..n).rev() {
        let r = h[row].as_mut();
        let s: f64 = (row + 1..n).map(|k| r[k] * b[k]).sum();
        b[row] = (b[row] - s) / r[row];
    }
    true
}

/// H eliminated once, as [`solve_rows`] eliminates it, for many right-hand sides: each
/// [`Eliminated::solve`] does to b the operations `solve_rows` does, in its order, so x is the
/// same bit for bit (a power iteration solves with one H sixty times).
pub struct Eliminated {
    /// The upper triangle, by rows, after the row swaps.
    rows: Vec<Vec<f64>>,
    /// The row swapped into place at each column.
    pivots: Vec<usize>,
    /// The multiplier of each row below the pivot, per column.
    factors: Vec<Vec<f64>>,
}

impl Eliminated {
    /// H eliminated; `None` where [`solve_rows`] finds it singular.
    pub fn new(h: &[Vec<f64>]) -> Option<Eliminated> {
        let mut h = h.to_vec();
        let n = h.len();
        let (mut pivots, mut factors) = (Vec::with_capacity(n), Vec::with_capacity(n));
        for col in 0..n {
            let piv = (col..n).max_by(|&i, &j| h[i][col].abs().total_cmp(&h[j][col].abs()))?;
            let p = h[piv][col];
            if p.abs() < 1e-300 || p.is_nan() {
                return None;
            }
            h.swap(col, piv);
            pivots.push(piv);
            let mut fs = Vec::with_capacity(n - col);
            for row in col + 1..n {
                let (upper, lower) = h.split_at_mut(row);
                let (pr, r) = (&upper[col], &mut lower[0]);
                let f = r[col] / pr[col];
                for k in col..n {
                    r[k] -= f * pr[k];
                }
                fs.push(f);
            }
            factors.push(fs);
        }
        Some(Eliminated {
            rows: h,
            pivots,
            factors,
        })
    }

    /// b becomes x with H x = b.
    pub fn solve(&self, b: &mut [f64]) {
        let n = b.len();
        for col in 0..n {
            b.swap(col, self.pivots[col]);
            for (row, f) in (col + 1..n).zip(&self.factors[col]) {
                b[row] -= f * b[col];
            }
        }
        for row in (0..n).rev() {
            let r = &self.rows[row];
            let s: f64 = (row + 1..n).map(|k| r[k] * b[k]).sum();
            b[row] = (b[row] - s) / r[row];
        }
    }
}

/// q̈ of the model for a torque τ.
pub fn acceleration<M: Manipulator<N>, const N: usize>(
    q: &[f64; N],
    dq: &[f64; N],
    tau: &[f64; N],
    theta: &M::Params,
) -> [f64; N] {
    let h = M::inertia(q, theta);
    let c = M::coriolis(q, dq, theta);
    let g = M::gravity(q, theta);
    let f = M::friction(q, dq, theta);
    let rhs: [f64; N] = std::array::from_fn(|i| {
        tau[i] - (0..N).map(|k| c[i][k] * dq[k]).sum::<f64>() - g[i] - f[i]
    });
    solve(h, rhs).unwrap_or([f64::NAN; N])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_point_mass_adds_its_own_parameters_in_the_documented_order() {
        let (m, c) = (2.0, [0.1, -0.2, 0.3]);
        let mut theta = [0.0; 23];
        theta[3] = 1.0; // the body's own mass; entries outside it must not move
        add_point_mass(&mut theta, 3, m, c).unwrap();
        // m·S(c)ᵀS(c) written out: [[y²+z², −xy, −xz], [−xy, x²+z², −yz], [−xz, −yz, x²+y²]].
        let want = [
            1.0 + m,
            m * 0.1,
            m * -0.2,
            m * 0.3,
            m * (0.04 + 0.09),
            m * 0.02,
            m * (0.01 + 0.09),
            m * -0.03,
            m * 0.06,
            m * (0.01 + 0.04),
        ];
        for (k, w) in want.iter().enumerate() {
            assert!(
                (theta[3 + k] - w).abs() < 1e-15,
                "π[{k}] = {}",
                theta[3 + k]
            );
        }
        assert!(theta[..3].iter().chain(&theta[13..]).all(|&v| v == 0.0));
    }

    #[test]
    fn a_bad_point_mass_is_an_error_and_leaves_theta_unchanged() {
        let mut theta = [1.0; 20];
        let before = theta;
        for (first, m, c) in [
            (11, 1.0, [0.0; 3]),
            (usize::MAX, 1.0, [0.0; 3]),
            (0, f64::NAN, [0.0; 3]),
            (0, 1.0, [0.0, f64::INFINITY, 0.0]),
            (10, -1.0, [0.0; 3]),
            (0, 1e300, [1e10, 0.0, 0.0]),
        ] {
            assert!(add_point_mass(&mut theta, first, m, c).is_err());
            assert_eq!(theta, before);
        }
        // Taking away less than the body has is fine.
        add_point_mass(&mut theta, 10, -0.5, [0.0; 3]).unwrap();
        assert_eq!(theta[10], 0.5);
    }

    /// A unit mass with no friction: q̈ = τ.
    struct Unit;
    impl Plant<2> for Unit {
        fn acceleration(&self, _: &[f64; 2], _: &[f64; 2], tau: &[f64; 2]) -> [f64; 2] {
            *tau
        }
    }

    #[test]
    fn extra_friction_opposes_the_motion_and_bad_coefficients_are_errors() {
        let p = ExtraFriction::new(Unit, [0.5, 0.0], [1.0, 2.0], [0.01, 0.1]).unwrap();
        let a = p.acceleration(&[0.0; 2], &[0.2, -1.0], &[0.0; 2]);
        // −(b q̇ + F tanh(q̇/v)): tanh(20) and tanh(−10) are 1 and −1 to 1e-8.
        assert!((a[0] + 0.1 + 1.0).abs() < 1e-8, "{a:?}");
        assert!((a[1] - 2.0).abs() < 1e-8, "{a:?}");
        assert_eq!(
            p.acceleration(&[0.0; 2], &[0.0; 2], &[3.0, 4.0]),
            [3.0, 4.0]
        );
        for (b, f, v) in [
            ([-0.1, 0.0], [0.0; 2], [1.0; 2]),
            ([0.0; 2], [0.0, f64::NAN], [1.0; 2]),
            ([0.0; 2], [0.0; 2], [1.0, 0.0]),
            ([0.0; 2], [0.0; 2], [f64::INFINITY, 1.0]),
        ] {
            assert!(ExtraFriction::new(Unit, b, f, v).is_err());
        }
    }

    #[test]
    fn eliminating_once_solves_as_solve_rows_does_bit_for_bit() {
        let mut rng = crate::rng::Rng::new(7);
        for n in 1..8 {
            for _ in 0..20 {
                let h: Vec<Vec<f64>> = (0..n)
                    .map(|_| (0..n).map(|_| rng.uniform(-3.0, 3.0)).collect())
                    .collect();
                let e = Eliminated::new(&h).expect("a random matrix is regular");
                for _ in 0..3 {
                    let b: Vec<f64> = (0..n).map(|_| rng.uniform(-1.0, 1.0)).collect();
                    let (mut want, mut hw) = (b.clone(), h.clone());
                    assert!(solve_rows(&mut hw, &mut want));
                    let mut got = b;
                    e.solve(&mut got);
                    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                    assert_eq!(bits(&got), bits(&want), "n = {n}");
                }
            }
        }
        let singular = vec![vec![1.0, 2.0], vec![2.0, 4.0]];
        assert!(Eliminated::new(&singular).is_none());
        assert!(!solve_rows(&mut singular.clone(), &mut [1.0, 1.0]));
    }
}
