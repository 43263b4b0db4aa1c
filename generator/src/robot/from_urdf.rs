//! The `urdf` item of a robot spec: the chain read from the file ([`super::urdf`]), its
//! standard parameters as the dynamic parameters a (`params standard`), and H, C, g and the
//! Slotine–Li regressor Y derived by the recursion of [`super::rnea`] (docs/urdf.md).
//!
//! Mistakes are reported where the spec writes them: an unreadable file or a URDF error at the
//! file's string (with the URDF's own `line:column`), a joint the URDF lacks at its name.

use std::path::Path;

use proc_macro2::Span;
use syn::Ident;

use super::base::BaseSet;
use super::rnea::{self, GRAVITY, Kinematics, PER_BODY, Rates};
use super::syntax::UrdfDecl;
use super::urdf::{Chain, Urdf};
use crate::diag::Ctxt;
use crate::ir::{Graph, Id, Var};
use crate::model::Param;
use crate::model::range::{End, Range};

/// Where a spec's relative `urdf` path is resolved when the spec has no file of its own (the
/// proc macro): the crate being compiled (`CARGO_MANIFEST_DIR`), else the working directory.
pub fn default_base() -> std::path::PathBuf {
    std::env::var_os("CARGO_MANIFEST_DIR").map_or_else(|| ".".into(), Into::into)
}

/// The chain of a `urdf` item, its file resolved against `base`.
pub(super) fn read(decl: &UrdfDecl, base: &Path, cx: &mut Ctxt) -> Option<Chain> {
    let at = decl.path.span();
    let name = decl.path.value();
    let path = base.join(&name);
    let text = match std::fs::read_to_string(&path) {
        Ok(t) => t,
        Err(e) => {
            cx.error(
                at,
                format!(
                    "cannot read the URDF `{name}` ({}; the path is relative to the spec's file): {e}",
                    path.display()
                ),
            );
            return None;
        }
    };
    let urdf = match Urdf::parse(&text) {
        Ok(u) => u,
        Err(e) => {
            cx.error(at, format!("`{name}`:{e}"));
            return None;
        }
    };
    let known = |list: &[(String, Span)], cx: &mut Ctxt| {
        let before = cx.error_count();
        for (joint, span) in list {
            if !urdf.joints.iter().any(|j| j.name == *joint) {
                let hint =
                    super::urdf::did_you_mean(joint, urdf.joints.iter().map(|j| j.name.as_str()));
                cx.error(
                    *span,
                    format!("`{name}` has no joint named `{joint}`{hint}"),
                );
            }
        }
        cx.error_count() == before
    };
    let chosen = decl.joints.as_ref().map(|(_, j)| j.as_slice());
    let (ok_chosen, ok_locked) = (known(chosen.unwrap_or(&[]), cx), known(&decl.lock, cx));
    if !ok_chosen || !ok_locked {
        return None;
    }
    let names: Option<Vec<&str>> = chosen.map(|j| j.iter().map(|(s, _)| s.as_str()).collect());
    let locked: Vec<&str> = decl.lock.iter().map(|(s, _)| s.as_str()).collect();
    match urdf.chain(names.as_deref(), &locked) {
        Ok(chain) if chain.joints.is_empty() => {
            cx.error(at, format!("`{name}` has no movable joint to control"));
            None
        }
        Ok(chain) if chain.joints.len() > super::MAX_JOINTS => {
            cx.error(
                at,
                format!(
                    "`{name}` gives a chain of {} joints; at most {} are supported",
                    chain.joints.len(),
                    super::MAX_JOINTS
                ),
            );
            None
        }
        Ok(chain) => Some(chain),
        Err(e) => {
            cx.error(at, format!("`{name}`:{e}"));
            None
        }
    }
}

/// The 10 standard parameters of each body as the dynamic parameters a, named `m_k`, `hx_k`,
/// …, `izz_k` for joint k (docs/urdf.md notation), with their URDF values as the truth; with
/// `within P%`, each ranges over [v − P|v| − δ, v + P|v| + δ], δ = [`SLACK`]·P (so a parameter
/// the URDF has at 0 gets a range too).
pub(super) fn standard(
    chain: &Chain,
    within: Option<f64>,
    span: Span,
    graph: &mut Graph,
) -> (Vec<Param>, Vec<f64>) {
    let mut params = Vec::new();
    let mut truth = Vec::new();
    for (k, joint) in chain.joints.iter().enumerate() {
        for (j, &v) in joint.parameters.iter().enumerate() {
            let range = match within {
                Some(p) => {
                    let w = p / 100.0 * v.abs() + SLACK * p / 100.0;
                    let mut end = |x: f64| End::exact(graph, x);
                    Range {
                        lo: Some(end(v - w)),
                        hi: Some(end(v + w)),
                    }
                }
                None => Range::default(),
            };
            // Estimates start at 0, or at the end of the range nearest 0.
            let (lo, hi) = range.inner();
            let init = 0.0f64.clamp(lo, hi);
            params.push(Param {
                name: Ident::new(&rnea::standard_name(PER_BODY * k + j), span),
                range,
                init,
                gain: 1.0,
            });
            truth.push(v);
        }
    }
    (params, truth)
}

/// δ/P of [`standard`]'s ranges, in SI units (kg, kg·m, kg·m²).
pub const SLACK: f64 = 1e-2;

/// H(q, a), C(q, q̇, a), g(q, a) and Y(q, q̇, q̇_r, q̈_r) of the chain in the robot's variables
/// (q_i = Signal(i), q̇_i = Signal(n+i), the placeholders q̇_r,i = Signal(5n+i) and
/// q̈_r,i = Signal(6n+i), a = Param(0 … 10n − 1)).
pub(super) struct Derived {
    pub inertia: Vec<Vec<Id>>,
    pub coriolis: Vec<Vec<Id>>,
    pub gravity: Vec<Id>,
    pub regressor: Vec<Vec<Id>>,
}

pub(super) fn derive(chain: &Chain, base: Option<&BaseSet>, graph: &mut Graph) -> Derived {
    let n = chain.joints.len();
    let (q, dq, dqr, ddqr) = (
        rnea::signals(graph, n, 0),
        rnea::signals(graph, n, 1),
        rnea::signals(graph, n, 5),
        rnea::signals(graph, n, 6),
    );
    let k = Kinematics::new(graph, chain, &q);
    let regressor = rnea::regressor(
        graph,
        &k,
        &Rates {
            dq: &dq,
            dqr: &dqr,
            ddqr: &ddqr,
            gravity: GRAVITY,
        },
    );
    debug_assert!(regressor.iter().all(|row| row.len() == PER_BODY * n));
    let pi = standard_in(graph, n, base);
    let d = rnea::dynamics(graph, &k, &dq, GRAVITY, &pi);
    let regressor = match base {
        Some(b) => regressor
            .iter()
            .map(|row| b.kept.iter().map(|&c| row[c]).collect())
            .collect(),
        None => regressor,
    };
    Derived {
        inertia: d.inertia,
        coriolis: d.coriolis,
        gravity: d.gravity,
        regressor,
    }
}

/// C(q, q̇)q̇ + g(q) of the chain in the robot's variables (as [`Derived`]), by one pass of
/// the recursion ([`rnea::times`] with q̇_r = q̇, q̈_r = 0): the bias a simulation needs beside
/// H, in O(n) nodes where C alone takes n passes. Equal to Σ_k C_ik q̇_k + g_i up to rounding.
pub fn bias(chain: &Chain, base: Option<&BaseSet>, graph: &mut Graph) -> Vec<Id> {
    let n = chain.joints.len();
    let (q, dq) = (rnea::signals(graph, n, 0), rnea::signals(graph, n, 1));
    let still = vec![graph.constant(0.0); n];
    let k = Kinematics::new(graph, chain, &q);
    let pi = standard_in(graph, n, base);
    let rates = Rates {
        dq: &dq,
        dqr: &dq,
        ddqr: &still,
        gravity: GRAVITY,
    };
    rnea::times(graph, &k, &rates, &pi)
}

/// The standard parameters π of a chain of `n` bodies as the robot's a: `Param(p)` each, or
/// with base parameters `Param(j)` at β_j's leading parameter and 0 at the others — H, C, g
/// and Y·π are the same functions of β then, since Y π = Y_b β (docs/urdf.md §6).
pub(super) fn standard_in(graph: &mut Graph, n: usize, base: Option<&BaseSet>) -> Vec<Id> {
    match base {
        Some(b) => {
            let mut pi = vec![graph.constant(0.0); PER_BODY * n];
            for (j, &c) in b.kept.iter().enumerate() {
                pi[c] = graph.var(Var::Param(j as u16));
            }
            pi
        }
        None => (0..PER_BODY * n)
            .map(|p| graph.var(Var::Param(p as u16)))
            .collect(),
    }
}

/// The base parameters β of `set` as the dynamic parameters a, from the standard ones
/// `standard` with their `truth`: β_j is named `b_` and its leading parameter's name, its
/// truth is β(π) and its range, where every standard parameter has one, the interval sum
/// of π_kept + Σ k_d π_d over their ranges.
pub(super) fn base(
    set: &BaseSet,
    standard: &[Param],
    truth: &[f64],
    span: Span,
    graph: &mut Graph,
) -> (Vec<Param>, Vec<f64>) {
    let params = set
        .kept
        .iter()
        .zip(&set.grouped)
        .map(|(&k, group)| {
            let ends = |p: &Param| p.range.lo.zip(p.range.hi).map(|_| p.range.outer());
            let mut range = Range::default();
            let parts: Option<Vec<(f64, f64)>> = std::iter::once((k, 1.0))
                .chain(group.iter().copied())
                .map(|(p, c)| {
                    ends(&standard[p]).map(|(lo, hi)| {
                        let (a, b) = (c * lo, c * hi);
                        (a.min(b), a.max(b))
                    })
                })
                .collect();
            if let Some(parts) = parts {
                let (lo, hi) = parts
                    .iter()
                    .fold((0.0, 0.0), |(l, h), &(a, b)| (l + a, h + b));
                // Outward by the rounding of the sums.
                let slack = 1e-12 * lo.abs().max(hi.abs()).max(1e-300);
                range = Range {
                    lo: Some(End::exact(graph, lo - slack)),
                    hi: Some(End::exact(graph, hi + slack)),
                };
            }
            let (lo, hi) = range.inner();
            Param {
                name: Ident::new(&format!("b_{}", standard[k].name), span),
                range,
                init: 0.0f64.clamp(lo, hi),
                gain: 1.0,
            }
        })
        .collect();
    (params, set.beta(truth))
}
