//! Base (identifiable) parameters of a URDF chain (docs/urdf.md §6, Gautier 1991): the columns
//! of the regressor Y that are linearly independent, found numerically, and how the other
//! standard parameters group into them.
//!
//! Y is stacked at [`STATES`] random states into W; its columns are taken in the standard
//! order (body by body, [m, h_x, h_y, h_z, I_xx, I_xy, I_yy, I_xz, I_yz, I_zz]) and kept when
//! what is left of them after projecting out the kept ones (Gram–Schmidt, twice) is more than
//! [`TOLERANCE`] of their norm. For every dropped column d, Y_d = Y_b k_d with Y_b the kept
//! columns, so
//!
//! > Y π = Y_b β,  β_j = π_{kept j} + Σ_d k_{d,j} π_d,
//!
//! the base regressor is a subset of Y's columns and β comes from the URDF's π. The relative
//! residuals of the columns fall into two groups many orders apart ([`BaseSet::gap`] reports
//! the largest dropped and the smallest kept); a chain whose gap straddles the tolerance is
//! refused rather than guessed.

use super::rnea::{self, Kinematics, PER_BODY, Rates};
use super::urdf::Chain;
use crate::ir::Graph;
use crate::ir::eval::{Env, eval_many, unit_samples};

/// How many random states W stacks: n rows each, well above the 10 n columns.
pub const STATES: usize = 40;

/// A column is dependent when its residual is below this fraction of its norm.
pub const TOLERANCE: f64 = 1e-8;

/// A column whose norm is below this fraction of the largest column's is identically 0.
const ZERO: f64 = 1e-12;

/// Coefficients k_{d,j} below this are taken as 0: the rounding of the least-squares solve,
/// not geometry.
const NEGLIGIBLE: f64 = 1e-10;

/// The base parameters of a chain.
#[derive(Clone, Debug, PartialEq)]
pub struct BaseSet {
    /// The standard parameters kept, in order: β_j's leading parameter is `kept[j]`.
    pub kept: Vec<usize>,
    /// Per β_j, the dropped standard parameters grouped into it: (d, k_{d,j}).
    pub grouped: Vec<Vec<(usize, f64)>>,
    /// The largest relative residual of a dropped column (0 for columns that are identically
    /// 0) and the smallest of a kept one.
    pub gap: (f64, f64),
}

impl BaseSet {
    /// β = P₁ᵀπ + K P₂ᵀπ of the standard parameters `pi`.
    pub fn beta(&self, pi: &[f64]) -> Vec<f64> {
        self.kept
            .iter()
            .zip(&self.grouped)
            .map(|(&k, group)| pi[k] + group.iter().map(|&(d, c)| c * pi[d]).sum::<f64>())
            .collect()
    }
}

/// The base set of `chain`, or why the rank is not clear.
pub fn base_set(chain: &Chain) -> Result<BaseSet, String> {
    let n = chain.joints.len();
    let columns = PER_BODY * n;
    let w = stacked(chain);
    let rows = w.len() / columns;
    let col = |c: usize| -> Vec<f64> { (0..rows).map(|r| w[r * columns + c]).collect() };
    // Orthonormal basis of the kept columns, and R of their QR (column j: its coefficients).
    let mut basis: Vec<Vec<f64>> = Vec::new();
    let mut r: Vec<Vec<f64>> = Vec::new();
    let (mut kept, mut dropped) = (Vec::new(), Vec::new());
    let (mut worst_dropped, mut least_kept) = (0.0f64, f64::INFINITY);
    let largest = (0..columns)
        .map(|c| dot(&col(c), &col(c)).sqrt())
        .fold(0.0f64, f64::max);
    for c in 0..columns {
        let mut v = col(c);
        let norm = dot(&v, &v).sqrt();
        // A column of rounding alone (an entry such as x·cos(π/2) − x·cos(π/2)) is 0.
        if norm <= ZERO * largest {
            dropped.push(c);
            continue;
        }
        let mut coef = vec![0.0; basis.len()];
        for _ in 0..2 {
            for (b, k) in basis.iter().zip(coef.iter_mut()) {
                let p = dot(b, &v);
                *k += p;
                for (x, y) in v.iter_mut().zip(b) {
                    *x -= p * y;
                }
            }
        }
        let rest = dot(&v, &v).sqrt();
        let ratio = rest / norm;
        if ratio > TOLERANCE {
            least_kept = least_kept.min(ratio);
            coef.push(rest);
            r.push(coef);
            basis.push(v.iter().map(|x| x / rest).collect());
            kept.push(c);
        } else {
            worst_dropped = worst_dropped.max(ratio);
            dropped.push(c);
        }
    }
    if worst_dropped > TOLERANCE * 1e-3 || least_kept < TOLERANCE * 1e3 {
        return Err(format!(
            "the regressor's rank is not clear: a dependent column keeps {worst_dropped:.1e} of its norm, an independent one {least_kept:.1e} (the tolerance is {TOLERANCE:e})"
        ));
    }
    let mut grouped = vec![Vec::new(); kept.len()];
    for d in dropped {
        let y = col(d);
        // Y_d = Q c with c = Qᵀ Y_d; then R k = c by back substitution.
        let c: Vec<f64> = basis.iter().map(|b| dot(b, &y)).collect();
        let mut k = vec![0.0; kept.len()];
        for j in (0..kept.len()).rev() {
            let s: f64 = (j + 1..kept.len()).map(|i| r[i][j] * k[i]).sum();
            k[j] = (c[j] - s) / r[j][j];
        }
        for (j, &kj) in k.iter().enumerate() {
            if kj.abs() > NEGLIGIBLE {
                grouped[j].push((d, tidy(kj)));
            }
        }
    }
    Ok(BaseSet {
        kept,
        grouped,
        gap: (worst_dropped, least_kept),
    })
}

/// W: Y(q, q̇, q̇, q̈) at [`STATES`] random states, row-major (n rows of 10 n per state). Its
/// column space is that of the Slotine–Li Y: both give H q̈_r + C q̇_r + g, linear in π.
fn stacked(chain: &Chain) -> Vec<f64> {
    let n = chain.joints.len();
    let mut g = Graph::new();
    let (q, dq, ddq) = (
        rnea::signals(&mut g, n, 0),
        rnea::signals(&mut g, n, 1),
        rnea::signals(&mut g, n, 2),
    );
    let k = Kinematics::new(&mut g, chain, &q);
    let y = rnea::regressor(
        &mut g,
        &k,
        &Rates {
            dq: &dq,
            dqr: &dq,
            ddqr: &ddq,
            gravity: rnea::GRAVITY,
        },
    )
    .concat();
    let mut unit = unit_samples(0xBA5E_0013);
    let mut out = Vec::with_capacity(STATES * y.len());
    for _ in 0..STATES {
        let signals: Vec<f64> = (0..3 * n)
            .map(|i| {
                let span = if i < n { std::f64::consts::PI } else { 2.0 };
                span * (2.0 * unit() - 1.0)
            })
            .collect();
        let env = Env {
            signals: &signals,
            ..Env::default()
        };
        out.extend(eval_many(&g, &y, &env));
    }
    out
}

/// k_{d,j} with the solve's rounding taken off: the nearest number of 12 decimals where it
/// is within 1e-13 (relative) of one. The coefficients are sums of products of the URDF's
/// lengths and masses (0.316² = 0.099856 for the Panda's third link), short decimals that
/// the solve reproduces to ~1e-15; a coefficient that is not stays as solved.
fn tidy(k: f64) -> f64 {
    let r = (k * 1e12).round() / 1e12;
    if (k - r).abs() <= 1e-13 * k.abs().max(1.0) {
        r
    } else {
        k
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}
