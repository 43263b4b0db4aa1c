//! Lowering a robot spec: joint variables, the three parameter groups (a, α, θ), H, C, g, Zα,
//! f_N, gains; the regressor Y(q, q̇, q̇_r, q̈_r) = ∂(H q̈_r + C q̇_r + g)/∂a and Z = ∂(Zα)/∂α are
//! derived symbolically, and a model that is not linear in a (or α) is rejected at its span.
//!
//! Variables: q_i = Signal(i), q̇_i = Signal(n+i), q_d,i = Signal(2n+i), q̇_d,i = Signal(3n+i),
//! q̈_d,i = Signal(4n+i), and while deriving Y, q̇_r,i = Signal(5n+i), q̈_r,i = Signal(6n+i).
//! Parameters: a_j = Param(j), α_j = Param(n_a + j), θ_j = Param(n_a + n_α + j).

// Matrices are indexed by joint and parameter, as the paper writes them.
#![allow(clippy::needless_range_loop)]

use std::collections::BTreeMap;

use proc_macro2::Span;
use syn::Ident;

use super::syntax::{RobotItem, RobotSpec};
use crate::ast::{Expr, ParamDecl};
use crate::diag::Ctxt;
use crate::diff::derivative;
use crate::eval::{Env, eval};
use crate::ir::{Graph, Id, Var};
use crate::model::{
    Bound, EstimatorKind, Param, Resolved, Scope, bound_map, expr, number, positive,
};

/// The law family of a robot spec.
#[derive(Clone, Debug, PartialEq)]
pub enum RobotLawKind {
    /// (97): τ = −K_D s + Y â + Z α̂, gradient updates; no nonlinear-friction compensation.
    Lp,
    /// (72)/(76): sgn(s_i) switching.
    Sign,
    /// (78)–(86): s_ε, c(s), sat_ε with ε_i per joint.
    Smooth(Vec<f64>),
}

/// A joint's nonlinear friction f_N,i = g_i·h_i with per-component bounds.
#[derive(Clone, Debug)]
pub struct Nonlinear {
    /// Components of g_i.
    pub g: Vec<Id>,
    /// Components of h_i.
    pub h: Vec<Id>,
    /// Bounds per component of g_i.
    pub g_bounds: Vec<Vec<Bound>>,
    /// Bounds per component of h_i.
    pub h_bounds: Vec<Vec<Bound>>,
    /// Remark 2's ḡ.
    pub gbar: Option<Id>,
    /// Remark 2's h̄.
    pub hbar: Option<Id>,
}

/// A lowered manipulator.
pub struct Robot {
    /// Name.
    pub name: Ident,
    /// Doc comments.
    pub doc: Vec<String>,
    /// Visibility.
    pub vis: syn::Visibility,
    /// Number of joints n.
    pub n: usize,
    /// a, α, θ in one list (see the module docs for the order).
    pub params: Vec<Param>,
    /// n_a: how many of `params` are dynamic parameters a.
    pub n_a: usize,
    /// n_α: how many are linear friction parameters α.
    pub n_alpha: usize,
    /// H(q, a), row-major.
    pub inertia: Vec<Vec<Id>>,
    /// C(q, q̇, a).
    pub coriolis: Vec<Vec<Id>>,
    /// g(q, a).
    pub gravity: Vec<Id>,
    /// (Zα)_i.
    pub friction: Vec<Id>,
    /// f_N,i per joint, if any.
    pub nonlinear: Vec<Option<Nonlinear>>,
    /// Y_ij in q, q̇, q̇_r, q̈_r (placeholders Signal(5n+i), Signal(6n+i)).
    pub regressor: Vec<Vec<Id>>,
    /// Z_ij in q, q̇.
    pub z: Vec<Vec<Id>>,
    /// Λ.
    pub lambda: Vec<f64>,
    /// K_D.
    pub kd: Vec<f64>,
    /// Γ_a, Γ_α, Γ_β diagonals (Γ_β per joint pair [β_i1, β_i2]); scalar estimators use the first.
    pub gains: [Vec<f64>; 3],
    /// The law.
    pub law: RobotLawKind,
    /// Full or scalar estimators.
    pub estimator: EstimatorKind,
    /// True values of all parameters (NaN where not given).
    pub truth: Vec<f64>,
    /// q_d,i(t) in Var::Time, if given.
    pub desired: Vec<Id>,
    /// Every expression.
    pub graph: Graph,
}

impl Robot {
    /// q_i.
    pub fn q(&self, i: usize) -> Var {
        Var::Signal(i as u16)
    }
    /// q̇_i.
    pub fn dq(&self, i: usize) -> Var {
        Var::Signal((self.n + i) as u16)
    }
    /// q_d,i, q̇_d,i, q̈_d,i for k = 0, 1, 2.
    pub fn desired_var(&self, k: usize, i: usize) -> Var {
        Var::Signal(((2 + k) * self.n + i) as u16)
    }
    /// The names of the controller's inputs, in Signal order.
    pub fn input_names(&self) -> Vec<String> {
        let mut out = Vec::new();
        for prefix in ["q", "dq", "qd", "dqd", "ddqd"] {
            for i in 1..=self.n {
                out.push(format!("{prefix}{i}"));
            }
        }
        out
    }
}

fn joint_scope(n: usize) -> Scope {
    let mut names = BTreeMap::new();
    names.insert("pi".into(), Resolved::Pi);
    for i in 0..n {
        names.insert(format!("q{}", i + 1), Resolved::Var(Var::Signal(i as u16)));
        names.insert(
            format!("dq{}", i + 1),
            Resolved::Var(Var::Signal((n + i) as u16)),
        );
    }
    Scope { names }
}

fn lower_params(
    decls: &[ParamDecl],
    graph: &mut Graph,
    scope: &Scope,
    cx: &mut Ctxt,
    nonneg_ok: bool,
) -> Vec<Param> {
    decls
        .iter()
        .map(|p| {
            if p.nonneg.is_some() && !nonneg_ok {
                cx.error(
                    p.name.span(),
                    "only the nonlinear-friction parameters θ take `>= 0`; a and α have any sign",
                );
            }
            let init = p
                .init
                .as_ref()
                .and_then(|e| number(graph, scope, e, cx, "an initial estimate"))
                .unwrap_or(0.0);
            let gain = p
                .gain
                .as_ref()
                .map_or(1.0, |e| positive(graph, scope, e, cx, "a gain"));
            Param {
                name: p.name.clone(),
                nonneg: p.nonneg.is_some(),
                init,
                gain,
            }
        })
        .collect()
}

/// Lowers a robot spec, reporting every mistake found.
pub fn lower(spec: RobotSpec, cx: &mut Ctxt) -> Option<Robot> {
    let mut graph = Graph::new();
    let mut n = None;
    let mut groups: [Vec<ParamDecl>; 3] = Default::default();
    let mut matrices: BTreeMap<String, (Span, Vec<Vec<Expr>>)> = BTreeMap::new();
    let mut vectors: BTreeMap<String, (Span, Vec<Expr>)> = BTreeMap::new();
    let mut nonlinear_decl = Vec::new();
    let mut gains_decl = Vec::new();
    let mut law_decl = None;
    let mut estimator = EstimatorKind::Full;
    let mut truth_decl = Vec::new();
    let mut desired_decl = Vec::new();
    for item in spec.items {
        match item {
            RobotItem::Joints(_, lit) => {
                n = lit
                    .base10_parse::<usize>()
                    .ok()
                    .filter(|&k| (1..=16).contains(&k))
                    .or_else(|| {
                        cx.error(lit.span(), "joints must be a whole number from 1 to 16");
                        None
                    })
            }
            RobotItem::Params(kw, ps) => {
                let k = ["params", "alpha", "theta"]
                    .iter()
                    .position(|w| kw == w)
                    .unwrap_or(0);
                groups[k].extend(ps);
            }
            RobotItem::Matrix(kw, span, rows) => {
                matrices.insert(kw.to_string(), (span, rows));
            }
            RobotItem::Vector(kw, span, v) => {
                vectors.insert(kw.to_string(), (span, v));
            }
            RobotItem::Nonlinear(_, joint, p) => nonlinear_decl.push((joint, p)),
            RobotItem::Gains(_, g) => gains_decl.extend(g),
            RobotItem::Law(_, kind, eps) => law_decl = Some((kind, eps)),
            RobotItem::Estimator(_, k) => match k.to_string().as_str() {
                "full" => estimator = EstimatorKind::Full,
                "scalar" => estimator = EstimatorKind::Scalar,
                other => cx.error(
                    k.span(),
                    format!("unknown estimator `{other}`; expected `full` or `scalar`"),
                ),
            },
            RobotItem::Assign(kw, list) => {
                if kw == "truth" {
                    truth_decl.extend(list);
                } else {
                    desired_decl.extend(list);
                }
            }
        }
    }
    let Some(n) = n else {
        cx.error(spec.name.span(), "missing `joints n;`");
        return None;
    };
    let mut scope = joint_scope(n);
    let base = scope.clone();
    let mut params = Vec::new();
    for (k, group) in groups.iter().enumerate() {
        params.extend(lower_params(group, &mut graph, &base, cx, k == 2));
    }
    let (n_a, n_alpha) = (groups[0].len(), groups[1].len());
    for (j, p) in params.iter().enumerate() {
        let name = p.name.to_string();
        if scope
            .names
            .insert(name.clone(), Resolved::Var(Var::Param(j as u16)))
            .is_some()
        {
            cx.error(
                p.name.span(),
                format!("`{name}` is declared twice or clashes with a joint variable"),
            );
        }
    }
    let matrix = |graph: &mut Graph, cx: &mut Ctxt, key: &str, required: bool| -> Vec<Vec<Id>> {
        match matrices.get(key) {
            Some((span, rows)) => {
                if rows.len() != n || rows.iter().any(|r| r.len() != n) {
                    cx.error(*span, format!("`{key}` must be {n}×{n} for {n} joints"));
                }
                rows.iter()
                    .map(|r| r.iter().map(|e| expr(graph, &scope, e, cx)).collect())
                    .collect()
            }
            None => {
                if required {
                    cx.error(spec.name.span(), format!("missing `{key} [[…], …];`"));
                }
                vec![vec![graph.constant(0.0); n]; n]
            }
        }
    };
    let inertia = matrix(&mut graph, cx, "inertia", true);
    let coriolis = matrix(&mut graph, cx, "coriolis", false);
    let vector = |graph: &mut Graph, cx: &mut Ctxt, key: &str| -> Option<(Span, Vec<Id>)> {
        vectors.get(key).map(|(span, v)| {
            if v.len() != n {
                cx.error(
                    *span,
                    format!(
                        "`{key}` needs {n} entries, one per joint, found {}",
                        v.len()
                    ),
                );
            }
            (
                *span,
                v.iter().map(|e| expr(graph, &scope, e, cx)).collect(),
            )
        })
    };
    let zero = graph.constant(0.0);
    let gravity = vector(&mut graph, cx, "gravity").map_or(vec![zero; n], |v| v.1);
    let friction_decl = vector(&mut graph, cx, "friction");
    let friction = friction_decl
        .as_ref()
        .map_or(vec![zero; n], |v| v.1.clone());
    let numbers = |graph: &mut Graph, cx: &mut Ctxt, key: &str, default: f64| -> Vec<f64> {
        match vectors.get(key) {
            Some((_, v)) => v
                .iter()
                .map(|e| positive(graph, &base, e, cx, key))
                .collect(),
            None => vec![default; n],
        }
    };
    let lambda = numbers(&mut graph, cx, "lambda", 1.0);
    let kd = numbers(&mut graph, cx, "kd", 1.0);

    // Nonlinear friction per joint.
    let mut nonlinear: Vec<Option<Nonlinear>> = vec![None; n];
    for (joint, p) in nonlinear_decl {
        let Some(i) = joint
            .base10_parse::<usize>()
            .ok()
            .filter(|&i| (1..=n).contains(&i))
        else {
            cx.error(joint.span(), format!("joint must be 1…{n}"));
            continue;
        };
        let mut g: Vec<Id> =
            p.g.iter()
                .map(|e| expr(&mut graph, &scope, e, cx))
                .collect();
        if p.minus.is_some() {
            g = g.into_iter().map(|c| graph.neg(c)).collect();
        }
        let h: Vec<Id> =
            p.h.iter()
                .map(|e| expr(&mut graph, &scope, e, cx))
                .collect();
        if g.len() != h.len() {
            cx.error(
                p.h_span,
                format!("g has {} components and h has {}", g.len(), h.len()),
            );
        }
        let g_bounds = p
            .g_bounds
            .1
            .iter()
            .map(|b| bound_map(&mut graph, &scope, b, cx))
            .collect();
        let h_bounds = p
            .h_bounds
            .1
            .iter()
            .map(|b| bound_map(&mut graph, &scope, b, cx))
            .collect();
        let gbar = p.gbar.as_ref().map(|e| expr(&mut graph, &scope, e, cx));
        let hbar = p.hbar.as_ref().map(|e| expr(&mut graph, &scope, e, cx));
        nonlinear[i - 1] = Some(Nonlinear {
            g,
            h,
            g_bounds,
            h_bounds,
            gbar,
            hbar,
        });
    }

    // Gains.
    let mut gains = [vec![1.0; n_a], vec![1.0; n_alpha], vec![1.0; 2 * n]];
    for (which, span, v) in gains_decl {
        let k = match which.to_string().as_str() {
            "a" => 0,
            "alpha" => 1,
            "beta" => 2,
            other => {
                cx.error(
                    which.span(),
                    format!("unknown gain `{other}`; expected a, alpha or beta"),
                );
                continue;
            }
        };
        let values: Vec<f64> = v
            .iter()
            .map(|e| positive(&mut graph, &base, e, cx, "a gain"))
            .collect();
        if values.len() != gains[k].len() && values.len() != 1 {
            cx.error(
                span,
                format!(
                    "`{which}` gains need {} entries (or 1 for a scalar estimator), found {}",
                    gains[k].len(),
                    values.len()
                ),
            );
        }
        gains[k] = values;
    }
    let law = match law_decl {
        None => {
            cx.error(
                spec.name.span(),
                "missing `law lp;`, `law sign;` or `law smooth(eps = […]);`",
            );
            RobotLawKind::Lp
        }
        Some((kind, eps)) => match (kind.to_string().as_str(), eps) {
            ("lp", None) => RobotLawKind::Lp,
            ("sign", None) => RobotLawKind::Sign,
            ("smooth", Some((span, v))) => {
                if v.len() != n {
                    cx.error(span, format!("ε needs one entry per joint ({n})"));
                }
                RobotLawKind::Smooth(
                    v.iter()
                        .map(|e| positive(&mut graph, &base, e, cx, "ε"))
                        .collect(),
                )
            }
            (other, _) => {
                cx.error(kind.span(), format!("unknown or malformed law `{other}`; expected `lp`, `sign` or `smooth(eps = [ε₁, …])`"));
                RobotLawKind::Lp
            }
        },
    };

    // The regressor: E = H q̈_r + C q̇_r + g in placeholders, Y = ∂E/∂a.
    let qrd = |g: &mut Graph, k: usize| g.var(Var::Signal((5 * n + k) as u16));
    let qrdd = |g: &mut Graph, k: usize| g.var(Var::Signal((6 * n + k) as u16));
    let mut regressor = Vec::new();
    let mut sums = Vec::new();
    let is_a = |v: Var| matches!(v, Var::Param(j) if usize::from(j) < n_a);
    let is_alpha =
        |v: Var| matches!(v, Var::Param(j) if (n_a..n_a + n_alpha).contains(&usize::from(j)));
    let inertia_span = matrices.get("inertia").map_or(spec.name.span(), |m| m.0);
    for i in 0..n {
        let mut terms = Vec::new();
        for k in 0..n {
            let (a, b) = (qrdd(&mut graph, k), qrd(&mut graph, k));
            terms.push(graph.mul(inertia[i][k], a));
            terms.push(graph.mul(coriolis[i][k], b));
        }
        terms.push(gravity[i]);
        let e = graph.sum(terms);
        let mut row = Vec::new();
        for j in 0..n_a {
            match derivative(&mut graph, e, Var::Param(j as u16)) {
                Ok(d) if !graph.depends_on(d, is_a) => row.push(d),
                _ => {
                    cx.error(inertia_span, format!("H, C and g must be linear in the dynamic parameters a; row {} is not linear in `{}`", i + 1, params[j].name));
                    row.push(zero);
                }
            }
        }
        if !linear_remainder_zero(&mut graph, e, &row, n_a) {
            cx.error(inertia_span, format!("row {} of H q̈_r + C q̇_r + g has a part free of a: every entry must be a combination of the parameters a", i + 1));
        }
        regressor.push(row);
        sums.push(e);
    }
    // Y given directly: used as written, after checking Y·a = H q̈_r + C q̇_r + g.
    if let Some((span, rows)) = matrices.get("regressor") {
        let mut yscope = scope.clone();
        for k in 0..n {
            yscope.names.insert(
                format!("dqr{}", k + 1),
                Resolved::Var(Var::Signal((5 * n + k) as u16)),
            );
            yscope.names.insert(
                format!("ddqr{}", k + 1),
                Resolved::Var(Var::Signal((6 * n + k) as u16)),
            );
        }
        if rows.len() != n || rows.iter().any(|r| r.len() != n_a) {
            cx.error(*span, format!("`regressor` must be {n}×{n_a}: one row per joint, one column per dynamic parameter"));
        } else {
            let given: Vec<Vec<Id>> = rows
                .iter()
                .map(|r| r.iter().map(|e| expr(&mut graph, &yscope, e, cx)).collect())
                .collect();
            for (i, row) in given.iter().enumerate() {
                if row.iter().any(|&y| graph.depends_on(y, is_a)) {
                    cx.error(*span, format!("row {} of the regressor depends on a; Y must be free of the parameters it multiplies", i + 1));
                } else if !linear_remainder_zero(&mut graph, sums[i], row, n_a) {
                    cx.error(*span, format!("row {} of the regressor does not give H q̈_r + C q̇_r + g: Y·a differs from the model", i + 1));
                }
            }
            regressor = given;
        }
    }
    let friction_span = friction_decl.as_ref().map_or(spec.name.span(), |v| v.0);
    let mut z = Vec::new();
    for (i, &f) in friction.iter().enumerate() {
        let mut row = Vec::new();
        for j in 0..n_alpha {
            match derivative(&mut graph, f, Var::Param((n_a + j) as u16)) {
                Ok(d) if !graph.depends_on(d, is_alpha) => row.push(d),
                _ => {
                    cx.error(
                        friction_span,
                        format!(
                            "the friction Zα must be linear in α; joint {} is not linear in `{}`",
                            i + 1,
                            params[n_a + j].name
                        ),
                    );
                    row.push(zero);
                }
            }
        }
        z.push(row);
    }

    let mut truth = vec![f64::NAN; params.len()];
    for (name, e) in &truth_decl {
        let v = number(&mut graph, &base, e, cx, "a true value").unwrap_or(f64::NAN);
        match params.iter().position(|p| p.name == *name) {
            Some(j) => truth[j] = v,
            None => cx.error(name.span(), format!("`{name}` is not a parameter")),
        }
    }
    let mut time_scope = base.clone();
    time_scope
        .names
        .insert("t".into(), Resolved::Var(Var::Time));
    let mut desired = vec![zero; n];
    for (name, e) in &desired_decl {
        let id = expr(&mut graph, &time_scope, e, cx);
        match name
            .to_string()
            .strip_prefix('q')
            .and_then(|k| k.parse::<usize>().ok())
            .filter(|&k| (1..=n).contains(&k))
        {
            Some(k) => desired[k - 1] = id,
            None => cx.error(
                name.span(),
                format!("`{name}` is not a joint: desired positions are q1…q{n}"),
            ),
        }
    }
    Some(Robot {
        name: spec.name,
        doc: spec.doc,
        vis: spec.vis,
        n,
        params,
        n_a,
        n_alpha,
        inertia,
        coriolis,
        gravity,
        friction,
        nonlinear,
        regressor,
        z,
        lambda,
        kd,
        gains,
        law,
        estimator,
        truth,
        desired,
        graph,
    })
}

/// Whether E − Σ_j Y_j a_j vanishes at sample points (E is linear in a, with no part free of a).
fn linear_remainder_zero(graph: &mut Graph, e: Id, row: &[Id], n_a: usize) -> bool {
    let parts: Vec<Id> = row
        .iter()
        .enumerate()
        .map(|(j, &y)| {
            let a = graph.var(Var::Param(j as u16));
            graph.mul(y, a)
        })
        .collect();
    let ya = graph.sum(parts);
    let rest = graph.sub(e, ya);
    let mut unit = crate::eval::unit_samples(0x9E37_79B9_7F4A_7C15);
    let mut next = || unit() * 4.0 - 2.0;
    (0..64).all(|_| {
        let signals: Vec<f64> = (0..64).map(|_| next()).collect();
        let params: Vec<f64> = (0..n_a.max(1) + 64).map(|_| next()).collect();
        let env = Env {
            signals: &signals,
            params: &params,
            ..Env::default()
        };
        let (r, s) = (eval(graph, rest, &env), eval(graph, e, &env));
        r.abs() <= 1e-9 * (1.0 + s.abs())
    })
}
