//! Lowering a robot spec: joint variables, the three parameter groups (a, α, θ), H, C, g, Zα,
//! f_N, gains; the regressor Y(q, q̇, q̇_r, q̈_r) = ∂(H q̈_r + C q̇_r + g)/∂a and Z = ∂(Zα)/∂α are
//! derived symbolically, and a model that is not linear in a (or α) is rejected at its span.
//! Every item's expressions may name only what the item may depend on (`depends`: H(q)
//! no q̇, C and g no α or θ, …), each error at the offending name; q_d(t) is differentiated here,
//! and ε checked against the constants of c(s), so what is emitted later can compile.
//!
//! Variables: q_i = Signal(i), q̇_i = Signal(n+i), q_d,i = Signal(2n+i), q̇_d,i = Signal(3n+i),
//! q̈_d,i = Signal(4n+i), and while deriving Y, q̇_r,i = Signal(5n+i), q̈_r,i = Signal(6n+i).
//! Parameters: a_j = Param(j), α_j = Param(n_a + j), θ_j = Param(n_a + n_α + j).

// Matrices are indexed by joint and parameter, as the paper writes them.
#![allow(clippy::needless_range_loop)]

use std::collections::BTreeMap;

use proc_macro2::Span;
use syn::Ident;

use super::arc::Arc;
use super::base;
use super::depends::{self, Layout, Rule};
use super::from_urdf;
use super::rnea;
use super::syntax::{LawArg, RobotItem, RobotSpec, UrdfDecl};
use crate::diag::Ctxt;
use crate::ir::diff::derivative;
use crate::ir::eval::{Env, eval};
use crate::ir::{Graph, Id, Var};
use crate::law::Nonlinear;
use crate::model::auto;
use crate::model::{
    Bound, EstimatorKind, Param, Resolved, Scope, bound_map, expr, number, positive,
};
use crate::syntax::ast::{Expr, ParamDecl, Product};

/// The law family of a robot spec.
#[derive(Clone, Debug, PartialEq)]
pub enum RobotLawKind {
    /// (97): τ = −K_D s + Y â + Z α̂, gradient updates; no nonlinear-friction compensation.
    Lp,
    /// (72)/(76): sgn(s_i) switching.
    Sign,
    /// (78)–(86): s_ε, c(s), sat_ε with ε_i per joint.
    Smooth(Vec<f64>),
    /// The dynamic boundary layer (beyond the paper; [`crate::robot::law`]'s module docs):
    /// s̄ = s − u with a controller state u per joint.
    Layer(Layer),
}

/// The dynamic boundary layer's constants, per joint: u̇_i = γ_i·(s_i − u_i) − γ_h,i·z_i(u_i),
/// z_i(u) = u − c_i(u)/√3 the s_ε map (78)–(79) of ε_i applied to u.
#[derive(Clone, Debug, PartialEq)]
pub struct Layer {
    /// ε_i of z_i.
    pub eps: Vec<f64>,
    /// γ_i: how fast u_i follows s_i.
    pub gamma: Vec<f64>,
    /// γ_h,i: how fast u_i returns to |u_i| ≤ ε_i/√3 once outside.
    pub gamma_h: Vec<f64>,
}

impl RobotLawKind {
    /// ε per joint for the continuous laws ((85)/(86), (89) and the layer).
    pub fn eps(&self) -> Option<&[f64]> {
        match self {
            RobotLawKind::Smooth(eps) | RobotLawKind::Layer(Layer { eps, .. }) => Some(eps),
            RobotLawKind::Lp | RobotLawKind::Sign => None,
        }
    }

    /// The same law with ε replaced (for a continuous law; others are returned unchanged).
    pub fn with_eps(&self, eps: &[f64]) -> RobotLawKind {
        match self {
            RobotLawKind::Smooth(_) => RobotLawKind::Smooth(eps.to_vec()),
            RobotLawKind::Layer(l) => RobotLawKind::Layer(Layer {
                eps: eps.to_vec(),
                ..l.clone()
            }),
            other => other.clone(),
        }
    }
}

/// The arguments each law takes, in the order the spec writes them.
const LAW_ARGS: [(&str, &[&str]); 4] = [
    ("lp", &[]),
    ("sign", &[]),
    ("smooth", &["eps"]),
    ("layer", &["eps", "gamma", "gamma_h"]),
];

/// A lowered manipulator.
#[derive(Clone)]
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
    /// `limit tau in [[lo, hi], …]`: each joint's torque range, containing 0 (for an arm from
    /// a URDF without the item, ±`effort` of each joint's `<limit>`). `step` clips τ to it and
    /// holds every estimate on a sample where some τ_i is clipped (anti-windup).
    pub limits: Option<Vec<(f64, f64)>>,
    /// Each joint's position range [lo, hi] (`limit q in …`, else a URDF revolute or prismatic
    /// joint's `lower`/`upper`; `None`: unbounded, as a continuous joint).
    pub ranges: Vec<Option<(f64, f64)>>,
    /// Each joint's largest speed |q̇_i| (a URDF's `velocity`; `None`: not given).
    pub speeds: Vec<Option<f64>>,
    /// `startup T;`: the start-up blend's duration in seconds (`robot::startup`); `None`: no
    /// blend.
    pub startup: Option<f64>,
    /// True values of all parameters (NaN where not given).
    pub truth: Vec<f64>,
    /// q_d,i(t), q̇_d,i(t) and q̈_d,i(t) per joint in Var::Time (all 0 where not given).
    pub desired: [Vec<Id>; 3],
    /// The URDF file H, C, g and Y were derived from, as the spec names it (`None`: written).
    pub urdf: Option<String>,
    /// Its kinematic chain, from which the law computes Y·â and Yᵀs̄ in O(n) (`None`: written).
    pub chain: Option<super::urdf::Chain>,
    /// `params base`: a are the chain's base parameters β, Y's columns those of their leading
    /// standard parameters (`None`: the standard parameters, or written).
    pub base: Option<super::base::BaseSet>,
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
) -> Vec<Param> {
    decls
        .iter()
        .map(|p| {
            if let Some(r) = &p.reference {
                cx.error(
                    r.span(),
                    "a robot's laws compare with θ = 0, so it takes no reference point: `ref` is for controllers; remove it",
                );
            }
            let range = crate::model::range::lower(graph, scope, &p.range, &p.name, cx);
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
                range,
                init,
                gain,
            }
        })
        .collect()
}

/// Whether a parameter named `name` would give its estimate or gain the name of a field the
/// emitted struct has anyway: `beta{i}_{k}_hat` (friction estimates) or `layer_u{i}` with
/// `gamma_layer_u{i}` (the layer's states).
fn names_a_field(name: &str) -> bool {
    let digits = |s: &str| !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit());
    let beta = name
        .strip_prefix("beta")
        .and_then(|r| r.split_once('_'))
        .is_some_and(|(i, k)| digits(i) && digits(k));
    let layer = name.strip_prefix("layer_u").is_some_and(digits);
    beta || layer
}

/// `eps = […]`, `gamma = […]` as a list for a message.
fn arg_list(keys: &[&str]) -> String {
    let each: Vec<String> = keys.iter().map(|k| format!("`{k} = […]`")).collect();
    each.join(", ")
}

/// A matrix item: its outer bracket and its rows, each with its bracket.
type MatrixDecl = (Span, Vec<(Span, Vec<Expr>)>);

/// The law item: its name and its `key = […]` arguments.
type LawDecl = (Ident, Vec<LawArg>);

/// The items of a robot spec, gathered by kind.
#[derive(Default)]
struct Decls {
    joints: Option<syn::LitInt>,
    urdf: Option<Box<UrdfDecl>>,
    /// `params standard`: the keyword, and `within P%`.
    standard: Option<(Ident, Option<(f64, Span)>)>,
    groups: [Vec<ParamDecl>; 3],
    matrices: BTreeMap<String, MatrixDecl>,
    vectors: BTreeMap<String, (Span, Vec<Expr>)>,
    nonlinear: Vec<(syn::LitInt, Box<Product>)>,
    gains: Vec<(Ident, Span, Vec<Expr>)>,
    law: Option<LawDecl>,
    /// `None` for the default, full estimators.
    estimator: Option<EstimatorKind>,
    truth: Vec<(Ident, Expr)>,
    desired: Vec<(Ident, Expr)>,
    /// `startup T;`
    startup: Option<(Ident, Expr)>,
}

impl Decls {
    /// Sorts the items by kind; an item that may appear once and appears again is an error.
    fn gather(items: Vec<RobotItem>, cx: &mut Ctxt) -> Decls {
        let mut d = Decls::default();
        for item in items {
            match item {
                RobotItem::Joints(kw, lit) => {
                    if d.joints.replace(lit).is_some() {
                        twice(cx, &kw);
                    }
                }
                RobotItem::Urdf(u) => {
                    if let Some(old) = d.urdf.replace(u) {
                        twice(cx, &old.kw);
                    }
                }
                RobotItem::Standard(kw, within) => {
                    if d.standard.replace((kw.clone(), within)).is_some() {
                        twice(cx, &kw);
                    }
                }
                RobotItem::Params(kw, ps) => {
                    let k = ["params", "alpha", "theta"]
                        .iter()
                        .position(|w| kw == w)
                        .unwrap_or(0);
                    d.groups[k].extend(ps);
                }
                RobotItem::Matrix(kw, span, rows) => {
                    if d.matrices.insert(kw.to_string(), (span, rows)).is_some() {
                        twice(cx, &kw);
                    }
                }
                RobotItem::Vector(kw, span, v) => {
                    if d.vectors.insert(kw.to_string(), (span, v)).is_some() {
                        twice(cx, &kw);
                    }
                }
                RobotItem::Nonlinear(_, joint, p) => d.nonlinear.push((joint, p)),
                RobotItem::Gains(_, g) => d.gains.extend(g),
                RobotItem::Law(kw, kind, args) => {
                    if d.law.replace((kind, args)).is_some() {
                        twice(cx, &kw);
                    }
                }
                RobotItem::Estimator(_, k) => match k.to_string().as_str() {
                    "full" => d.estimator = Some(EstimatorKind::Full),
                    "scalar" => d.estimator = Some(EstimatorKind::Scalar),
                    other => cx.error(
                        k.span(),
                        format!("unknown estimator `{other}`; expected `full` or `scalar`"),
                    ),
                },
                RobotItem::Startup(kw, e) => {
                    if d.startup.replace((kw.clone(), e)).is_some() {
                        twice(cx, &kw);
                    }
                }
                RobotItem::Assign(kw, list) => {
                    if kw == "truth" {
                        d.truth.extend(list);
                    } else {
                        d.desired.extend(list);
                    }
                }
            }
        }
        d
    }

    /// n of a chain of `n` joints read from a URDF: `joints n;` may confirm it; H, C, g, Y and
    /// `params` are derived from the file and so are errors here.
    fn urdf_items(&self, n: usize, cx: &mut Ctxt) -> Option<usize> {
        let before = cx.error_count();
        if let Some(lit) = &self.joints
            && lit.base10_parse::<usize>().ok() != Some(n)
        {
            cx.error(
                    lit.span(),
                    format!("the URDF's chain has {n} joints, not {lit}: write `joints {n};` or leave the item out"),
                );
        }
        for key in ["inertia", "coriolis", "regressor"] {
            if let Some((span, _)) = self.matrices.get(key) {
                cx.error(
                    *span,
                    format!("`{key}` is derived from the URDF: remove this item"),
                );
            }
        }
        if let Some((span, _)) = self.vectors.get("gravity") {
            cx.error(*span, "`gravity` is derived from the URDF (g₀ = 9.81 m/s² along −z of its root link): remove this item");
        }
        if let Some(p) = self.groups[0].first() {
            cx.error(
                p.name.span(),
                "with `urdf`, the dynamic parameters are the links' standard parameters: write `params standard;` (or `params standard within 50%;`) instead of naming them",
            );
        }
        (cx.error_count() == before).then_some(n)
    }

    /// n from `joints n;`, 1 to [`super::MAX_JOINTS`].
    fn joints(&self, name: &Ident, cx: &mut Ctxt) -> Option<usize> {
        let Some(lit) = &self.joints else {
            cx.error(name.span(), "missing `joints n;`");
            return None;
        };
        let n = lit
            .base10_parse::<usize>()
            .ok()
            .filter(|k| (1..=super::MAX_JOINTS).contains(k));
        if n.is_none() {
            cx.error(
                lit.span(),
                format!(
                    "joints must be a whole number from 1 to {}",
                    super::MAX_JOINTS
                ),
            );
        }
        n
    }
}

fn twice(cx: &mut Ctxt, kw: &Ident) {
    let item = kw.to_string().replace('_', " ");
    cx.error(
        kw.span(),
        format!("`{item}` is given twice; a robot spec has one"),
    );
}

/// Every size of the spec against n joints (and n_a, n_α parameters): matrices n×n (the
/// regressor n×n_a), vectors of n entries, product components and bound maps that agree, gains
/// of the right length. Each mistake is reported where it is, with the size that would be right;
/// `false` when any was found: lowering stops there, so no later stage sees a wrong size.
fn check_shapes(d: &Decls, name: &Ident, n: usize, n_a: usize, cx: &mut Ctxt) -> bool {
    let before = cx.error_count();
    let n_alpha = d.groups[1].len();
    match d.matrices.get("inertia") {
        Some(m) => matrix_shape(cx, "inertia", m, n, n, "joint"),
        None if d.urdf.is_none() => cx.error(name.span(), "missing `inertia [[…], …];`"),
        None => {}
    }
    if let Some(m) = d.matrices.get("coriolis") {
        matrix_shape(cx, "coriolis", m, n, n, "joint");
    }
    if let Some(m) = d.matrices.get("regressor") {
        matrix_shape(cx, "regressor", m, n, n_a, "dynamic parameter");
    }
    if let Some(m) = d.matrices.get("limit") {
        matrix_shape(cx, "limit", m, n, 2, "end of [lo, hi]");
    }
    if let Some(m) = d.matrices.get("limit_q") {
        matrix_shape(cx, "limit q", m, n, 2, "end of [lo, hi]");
    }
    for (key, (span, v)) in &d.vectors {
        if v.len() != n {
            cx.error(
                *span,
                format!(
                    "`{key}` needs {n} entries, one per joint, found {}",
                    v.len()
                ),
            );
        }
    }
    for (key, span, v) in d.law.iter().flat_map(|(_, args)| args) {
        if v.len() != n {
            cx.error(
                *span,
                format!(
                    "{} needs {n} entries, one per joint, found {}",
                    match key.to_string().as_str() {
                        "eps" => "ε".to_owned(),
                        "gamma" => "γ".to_owned(),
                        "gamma_h" => "γ_h".to_owned(),
                        other => format!("`{other}`"),
                    },
                    v.len()
                ),
            );
        }
    }
    gain_shapes(cx, &d.gains, [n_a, n_alpha, 2 * n]);
    nonlinear_shapes(cx, &d.nonlinear, n);
    cx.error_count() == before
}

/// A matrix of `rows`×`cols`: a missing row is reported at the matrix, an extra one or a row of
/// the wrong length at that row.
fn matrix_shape(
    cx: &mut Ctxt,
    key: &str,
    (span, m): &MatrixDecl,
    rows: usize,
    cols: usize,
    col_what: &str,
) {
    let shape = format!("`{key}` must be {rows}×{cols}");
    if m.len() < rows {
        cx.error(
            *span,
            format!(
                "{shape}: it has {} row{}, one per joint is needed",
                m.len(),
                plural(m.len())
            ),
        );
    }
    for (i, (row_span, row)) in m.iter().enumerate() {
        if i >= rows {
            cx.error(
                *row_span,
                format!("{shape}: row {} is one too many ({rows} joints)", i + 1),
            );
        } else if row.len() != cols {
            cx.error(
                *row_span,
                format!(
                    "{shape}: row {} has {} entr{}, one per {col_what} is needed",
                    i + 1,
                    row.len(),
                    if row.len() == 1 { "y" } else { "ies" }
                ),
            );
        }
    }
}

fn plural(k: usize) -> &'static str {
    if k == 1 { "" } else { "s" }
}

/// `gains a […], alpha […], beta […]`: n_a, n_α and 2n entries, or one for all.
fn gain_shapes(cx: &mut Ctxt, gains: &[(Ident, Span, Vec<Expr>)], wanted: [usize; 3]) {
    for (which, span, v) in gains {
        let Some(k) = ["a", "alpha", "beta"].iter().position(|w| which == w) else {
            cx.error(
                which.span(),
                format!("unknown gain `{which}`; expected a, alpha or beta"),
            );
            continue;
        };
        if v.len() != wanted[k] && v.len() != 1 {
            cx.error(
                *span,
                format!(
                    "`{which}` gains need {} entries (or 1 for all), found {}",
                    wanted[k],
                    v.len()
                ),
            );
        }
    }
}

/// Each `nonlinear i: [g…] * [h…] bounds g: […], h: […]`: a joint 1…n given once, g and h of
/// one non-zero length, one bound map per component.
fn nonlinear_shapes(cx: &mut Ctxt, decls: &[(syn::LitInt, Box<Product>)], n: usize) {
    let mut seen = vec![false; n];
    for (joint, p) in decls {
        match joint
            .base10_parse::<usize>()
            .ok()
            .filter(|i| (1..=n).contains(i))
        {
            Some(i) if seen[i - 1] => cx.error(
                joint.span(),
                format!("joint {i} has two `nonlinear` items; give its f_N as one product"),
            ),
            Some(i) => seen[i - 1] = true,
            None => cx.error(joint.span(), format!("joint must be 1…{n}")),
        }
        if p.g.is_empty() || p.h.is_empty() {
            cx.error(p.g_span, "g and h need at least one component each");
        } else if p.g.len() != p.h.len() {
            cx.error(
                p.h_span,
                format!(
                    "g has {} components and h has {}: g·h needs vectors of one length",
                    p.g.len(),
                    p.h.len()
                ),
            );
        }
        let declared = [("g", &p.g_bounds, p.g.len()), ("h", &p.h_bounds, p.h.len())];
        for (which, (span, maps), k) in declared
            .into_iter()
            .filter_map(|(w, b, k)| b.as_ref().map(|b| (w, b, k)))
        {
            if maps.len() != k {
                cx.error(
                    *span,
                    format!(
                        "{which} has {k} component{} but {} bound map{} given: one `{{θ_j: L_kj(x)}}` per component",
                        plural(k),
                        maps.len(),
                        if maps.len() == 1 { " is" } else { "s are" }
                    ),
                );
            }
        }
    }
}

/// The state of lowering one robot: its graph, its names, where errors go.
struct Lowering<'a> {
    graph: Graph,
    /// Joint variables and parameters.
    scope: Scope,
    /// Joint variables only (numbers: gains, Λ, K_D, ε, true values).
    base: Scope,
    cx: &'a mut Ctxt,
    n: usize,
    /// How the variables are numbered, for what each item may depend on.
    layout: Layout,
    zero: Id,
}

impl Lowering<'_> {
    fn expr(&mut self, e: &Expr) -> Id {
        expr(&mut self.graph, &self.scope, e, self.cx)
    }

    fn exprs(&mut self, v: &[Expr]) -> Vec<Id> {
        v.iter().map(|e| self.expr(e)).collect()
    }

    /// An expression of an item that may depend on what `rule` allows only: a name out of place
    /// is reported at its token ([`depends::check`]), then the expression is lowered.
    fn restricted(&mut self, e: &Expr, rule: &Rule) -> Id {
        let wrong = depends::check(e, &self.scope, self.layout, rule, self.cx);
        if let (false, Some(item)) = (wrong, rule.smooth_in_q) {
            depends::smooth_in_q(e, &self.scope, self.layout, item, self.cx);
        }
        self.expr(e)
    }

    fn positive(&mut self, e: &Expr, what: &str) -> f64 {
        positive(&mut self.graph, &self.base, e, self.cx, what)
    }

    /// Declares every parameter in `scope`, as Param(j) in order.
    fn declare(&mut self, params: &[Param]) {
        for (j, p) in params.iter().enumerate() {
            let name = p.name.to_string();
            crate::plan::names::check_spellable(self.cx, &name, p.name.span(), "a parameter");
            if names_a_field(&name) {
                self.cx.error(
                    p.name.span(),
                    format!("`{name}` is the name of a field the generated controller has for its own states (`beta{{i}}_{{k}}_hat`, `layer_u{{i}}` and their gains); choose another name"),
                );
            }
            if self
                .scope
                .names
                .insert(name.clone(), Resolved::Var(Var::Param(j as u16)))
                .is_some()
            {
                self.cx.error(
                    p.name.span(),
                    format!("`{name}` is declared twice or clashes with a joint variable"),
                );
            }
        }
    }

    /// An n×n matrix of the spec (its shape checked) whose entries depend on what `rule`
    /// allows, or zeros.
    fn matrix(&mut self, m: Option<&MatrixDecl>, rule: &Rule) -> Vec<Vec<Id>> {
        match m {
            Some((_, rows)) => rows
                .iter()
                .map(|(_, r)| r.iter().map(|e| self.restricted(e, rule)).collect())
                .collect(),
            None => vec![vec![self.zero; self.n]; self.n],
        }
    }

    /// An n-vector of the spec (its length checked) whose entries depend on what `rule` allows,
    /// or zeros.
    fn vector(&mut self, v: Option<&(Span, Vec<Expr>)>, rule: &Rule) -> Vec<Id> {
        match v {
            Some((_, v)) => v.iter().map(|e| self.restricted(e, rule)).collect(),
            None => vec![self.zero; self.n],
        }
    }

    /// Positive numbers per joint (Λ, K_D), `default` for each when absent.
    fn numbers(&mut self, v: Option<&(Span, Vec<Expr>)>, key: &str, default: f64) -> Vec<f64> {
        match v {
            Some((_, v)) => v.iter().map(|e| self.positive(e, key)).collect(),
            None => vec![default; self.n],
        }
    }

    /// Each joint's torque range [lo, hi] (shape checked): numbers with lo ≤ 0 ≤ hi and lo < hi,
    /// each mistake at its row.
    fn limits(&mut self, (_, rows): &MatrixDecl) -> Vec<(f64, f64)> {
        let mut out = Vec::new();
        for (i, (span, row)) in rows.iter().enumerate() {
            let what = "a torque limit";
            let lo = number(&mut self.graph, &self.base, &row[0], self.cx, what);
            let hi = number(&mut self.graph, &self.base, &row[1], self.cx, what);
            let (lo, hi) = (lo.unwrap_or(f64::NAN), hi.unwrap_or(f64::NAN));
            if lo.is_finite() && hi.is_finite() && !(lo <= 0.0 && 0.0 <= hi && lo < hi) {
                self.cx.error(
                    *span,
                    format!(
                        "joint {}'s torque range [{lo}, {hi}] must contain τ = 0 and have lo < hi (the law's τ is 0 where nothing is to be done)",
                        i + 1
                    ),
                );
            }
            out.push((lo, hi));
        }
        out
    }

    /// Each joint's position range [lo, hi] (shape checked): numbers with lo < hi, each mistake at
    /// its row.
    fn ranges(&mut self, (_, rows): &MatrixDecl) -> Vec<Option<(f64, f64)>> {
        let mut out = Vec::new();
        for (i, (span, row)) in rows.iter().enumerate() {
            let what = "a joint position limit";
            let lo = number(&mut self.graph, &self.base, &row[0], self.cx, what);
            let hi = number(&mut self.graph, &self.base, &row[1], self.cx, what);
            let (lo, hi) = (lo.unwrap_or(f64::NAN), hi.unwrap_or(f64::NAN));
            if lo.is_finite() && hi.is_finite() && lo >= hi {
                self.cx.error(
                    *span,
                    format!(
                        "joint {}'s position range [{lo}, {hi}] needs lo < hi",
                        i + 1
                    ),
                );
            }
            out.push(Some((lo, hi)));
        }
        out
    }

    /// f_N,i per joint (shapes checked).
    fn nonlinear(
        &mut self,
        decls: &[(syn::LitInt, Box<Product>)],
        params: &[Param],
    ) -> Vec<Option<Nonlinear>> {
        let mut out: Vec<Option<Nonlinear>> = vec![None; self.n];
        for (joint, p) in decls {
            let Ok(i) = joint.base10_parse::<usize>() else {
                continue;
            };
            let mut g = self.exprs(&p.g);
            if p.minus.is_some() {
                g = g.into_iter().map(|c| self.graph.neg(c)).collect();
            }
            let h = self.exprs(&p.h);
            let (g_bounds, h_bounds) = match (&p.g_bounds, &p.h_bounds) {
                (Some(gb), Some(hb)) => (self.bound_maps(&gb.1), self.bound_maps(&hb.1)),
                _ => (
                    self.derived_bounds(&g, p.g_span, params),
                    self.derived_bounds(&h, p.h_span, params),
                ),
            };
            let gbar = p.gbar.as_ref().map(|e| self.restricted(e, &depends::BAR));
            let hbar = p.hbar.as_ref().map(|e| self.restricted(e, &depends::BAR));
            out[i - 1] = Some(Nonlinear {
                g,
                h,
                g_bounds,
                h_bounds,
                gbar,
                hbar,
            });
        }
        out
    }

    /// Declared bound maps `{θ_j: L_kj(x)}`, one per component, each L_kj a function of q and q̇.
    fn bound_maps(&mut self, list: &[crate::syntax::ast::BoundMap]) -> Vec<Vec<Bound>> {
        list.iter()
            .map(|b| {
                for (_, e) in &b.entries {
                    depends::check(e, &self.scope, self.layout, &depends::BOUND, self.cx);
                }
                bound_map(&mut self.graph, &self.scope, b, self.cx)
            })
            .collect()
    }

    /// A joint friction's component bounds, derived ([`crate::model::auto`]) over the parameters'
    /// ranges with 0; q and q̇ have no domains.
    fn derived_bounds(&mut self, comps: &[Id], span: Span, params: &[Param]) -> Vec<Vec<Bound>> {
        let ranges = Param::hulls(params, &mut self.graph);
        let names: Vec<String> = params.iter().map(|p| p.name.to_string()).collect();
        let signals: Vec<String> = (0..2 * self.n)
            .map(|k| {
                let (prefix, i) = if k < self.n {
                    ("q", k)
                } else {
                    ("dq", k - self.n)
                };
                format!("{prefix}{}", i + 1)
            })
            .collect();
        let domains = vec![None; 2 * self.n];
        let cx = auto::Context {
            ranges: &ranges,
            domains: &domains,
            params: &names,
            signals: &signals,
        };
        let (maps, failed) = auto::component_bounds(&mut self.graph, comps, span, &cx);
        for (j, why) in failed {
            self.cx.error(
                span,
                format!(
                    "cannot derive a bound for `{}`: {why}; or declare the bounds",
                    names[j as usize]
                ),
            );
        }
        maps
    }

    /// Γ_a, Γ_α, Γ_β diagonals (lengths checked), 1 where not given.
    fn gains(
        &mut self,
        decls: &[(Ident, Span, Vec<Expr>)],
        n_a: usize,
        n_alpha: usize,
    ) -> [Vec<f64>; 3] {
        let mut gains = [vec![1.0; n_a], vec![1.0; n_alpha], vec![1.0; 2 * self.n]];
        for (which, _, v) in decls {
            if let Some(k) = ["a", "alpha", "beta"].iter().position(|w| which == w) {
                let given: Vec<f64> = v.iter().map(|e| self.positive(e, "a gain")).collect();
                // One gain is for all of the set (`gain_shapes`).
                gains[k] = match given.as_slice() {
                    [one] => vec![*one; gains[k].len()],
                    _ => given,
                };
            }
        }
        gains
    }

    /// One joint's ε of the smooth law: positive, and small and large enough that every
    /// constant derived from it (c(s) of eq. 79, [`Arc`]) is a normal f64.
    fn eps(&mut self, e: &Expr) -> f64 {
        let eps = self.positive(e, "ε");
        let arc = Arc::new(eps);
        if !arc.fits() {
            let (lo, hi) = Arc::eps_range();
            let (flows, limit) = if eps > hi {
                (
                    "overflows",
                    format!("at most {}", four_digits(hi, f64::floor)),
                )
            } else {
                (
                    "underflows",
                    format!("at least {}", four_digits(lo, f64::ceil)),
                )
            };
            self.cx.error(
                e.span(),
                format!(
                    "a derived constant {flows} f64: ε must be {limit}, since c(s) of eq. (79) needs ((√3−1)ε)², which is {} for ε = {eps:e}",
                    if arc.r2 == 0.0 { "0".to_owned() } else { format!("{:e}", arc.r2) }
                ),
            );
        }
        eps
    }

    /// The law item (each argument's length checked): its name known, its arguments exactly the
    /// law's, each once.
    fn law(&mut self, name: &Ident, decl: Option<&LawDecl>) -> RobotLawKind {
        const EXPECTED: &str = "`lp`, `sign`, `smooth(eps = [ε₁, …])` or `layer(eps = […], gamma = […], gamma_h = […])`";
        let Some((kind, args)) = decl else {
            self.cx.error(
                name.span(),
                format!("missing `law …;`: expected {EXPECTED}"),
            );
            return RobotLawKind::Lp;
        };
        let kind_name = kind.to_string();
        let Some(&(_, wanted)) = LAW_ARGS.iter().find(|(k, _)| *k == kind_name) else {
            self.cx.error(
                kind.span(),
                format!("unknown law `{kind_name}`; expected {EXPECTED}"),
            );
            return RobotLawKind::Lp;
        };
        let mut given: BTreeMap<&str, &[Expr]> = BTreeMap::new();
        for (key, _, v) in args {
            let key_name = key.to_string();
            match wanted.iter().find(|w| **w == key_name) {
                None if wanted.is_empty() => self.cx.error(
                    key.span(),
                    format!("`law {kind_name}` takes no arguments: write `law {kind_name};`"),
                ),
                None => self.cx.error(
                    key.span(),
                    format!(
                        "`law {kind_name}` takes no `{key_name}`; its arguments are {}",
                        arg_list(wanted)
                    ),
                ),
                Some(w) => {
                    if given.insert(w, v).is_some() {
                        self.cx
                            .error(key.span(), format!("`{key_name}` is given twice"));
                    }
                }
            }
        }
        let missing: Vec<&str> = wanted
            .iter()
            .copied()
            .filter(|w| !given.contains_key(w))
            .collect();
        if !missing.is_empty() {
            self.cx.error(
                kind.span(),
                format!(
                    "`law {kind_name}` needs {}, one entry per joint",
                    arg_list(&missing)
                ),
            );
            return RobotLawKind::Lp;
        }
        let arg = |lw: &mut Self, key: &str, what: &str| -> Vec<f64> {
            given[key]
                .iter()
                .map(|e| {
                    if key == "eps" {
                        lw.eps(e)
                    } else {
                        lw.positive(e, what)
                    }
                })
                .collect()
        };
        match kind_name.as_str() {
            "lp" => RobotLawKind::Lp,
            "sign" => RobotLawKind::Sign,
            "smooth" => RobotLawKind::Smooth(arg(self, "eps", "ε")),
            _ => RobotLawKind::Layer(Layer {
                eps: arg(self, "eps", "ε"),
                gamma: arg(self, "gamma", "γ"),
                gamma_h: arg(self, "gamma_h", "γ_h"),
            }),
        }
    }

    /// Y = ∂E/∂a for E = H q̈_r + C q̇_r + g in the placeholders, each row checked linear in a;
    /// returns Y and the rows of E.
    fn regressor(
        &mut self,
        parts: [&[Vec<Id>]; 2],
        gravity: &[Id],
        params: &[Param],
        n_a: usize,
        span: Span,
    ) -> (Vec<Vec<Id>>, Vec<Id>) {
        let n = self.n;
        let [inertia, coriolis] = parts;
        let is_a = |v: Var| matches!(v, Var::Param(j) if usize::from(j) < n_a);
        let (mut regressor, mut sums) = (Vec::new(), Vec::new());
        for i in 0..n {
            let g = &mut self.graph;
            let mut terms = Vec::new();
            for k in 0..n {
                let (a, b) = (
                    g.var(Var::Signal((6 * n + k) as u16)),
                    g.var(Var::Signal((5 * n + k) as u16)),
                );
                terms.push(g.mul(inertia[i][k], a));
                terms.push(g.mul(coriolis[i][k], b));
            }
            terms.push(gravity[i]);
            let e = g.sum(terms);
            let mut row = Vec::new();
            for j in 0..n_a {
                match derivative(g, e, Var::Param(j as u16)) {
                    Ok(d) if !g.depends_on(d, is_a) => row.push(d),
                    _ => {
                        self.cx.error(span, format!("H, C and g must be linear in the dynamic parameters a; row {} is not linear in `{}`", i + 1, params[j].name));
                        row.push(self.zero);
                    }
                }
            }
            if !linear_remainder_zero(&mut self.graph, e, &row, 0, self.layout) {
                self.cx.error(span, format!("row {} of H q̈_r + C q̇_r + g has a part free of a: every entry must be a combination of the parameters a", i + 1));
            }
            regressor.push(row);
            sums.push(e);
        }
        (regressor, sums)
    }

    /// Y given directly (its shape checked): used as written, after checking
    /// Y·a = H q̈_r + C q̇_r + g row by row.
    fn given_regressor(&mut self, (span, rows): &MatrixDecl, sums: &[Id]) -> Vec<Vec<Id>> {
        let n = self.n;
        let mut yscope = self.scope.clone();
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
        let mut given = Vec::new();
        for (i, (_, r)) in rows.iter().enumerate() {
            let before = self.cx.error_count();
            let row: Vec<Id> = r
                .iter()
                .map(|e| {
                    depends::check(e, &yscope, self.layout, &depends::REGRESSOR, self.cx);
                    expr(&mut self.graph, &yscope, e, self.cx)
                })
                .collect();
            if self.cx.error_count() == before
                && !linear_remainder_zero(&mut self.graph, sums[i], &row, 0, self.layout)
            {
                self.cx.error(*span, format!("row {} of the regressor does not give H q̈_r + C q̇_r + g: Y·a differs from the model", i + 1));
            }
            given.push(row);
        }
        given
    }

    /// Z = ∂(Zα)/∂α, each joint checked linear in α with no part free of α; errors at the
    /// joint's entry (`spans`).
    fn friction_regressor(
        &mut self,
        friction: &[Id],
        params: &[Param],
        [n_a, n_alpha]: [usize; 2],
        spans: &[Span],
    ) -> Vec<Vec<Id>> {
        let is_alpha =
            |v: Var| matches!(v, Var::Param(j) if (n_a..n_a + n_alpha).contains(&usize::from(j)));
        let mut z = Vec::new();
        for (i, (&f, &span)) in friction.iter().zip(spans).enumerate() {
            let before = self.cx.error_count();
            let mut row = Vec::new();
            for j in 0..n_alpha {
                match derivative(&mut self.graph, f, Var::Param((n_a + j) as u16)) {
                    Ok(d) if !self.graph.depends_on(d, is_alpha) => row.push(d),
                    _ => {
                        self.cx.error(
                            span,
                            format!(
                                "the friction Zα must be linear in α; joint {} is not linear in `{}`",
                                i + 1,
                                params[n_a + j].name
                            ),
                        );
                        row.push(self.zero);
                    }
                }
            }
            if self.cx.error_count() == before
                && !linear_remainder_zero(&mut self.graph, f, &row, n_a, self.layout)
            {
                self.cx.error(
                    span,
                    format!(
                        "joint {} of the friction Zα has a part free of α: every term must be a combination of the parameters α, as in `fc1 * sgn(dq1) + fv1 * dq1`",
                        i + 1
                    ),
                );
            }
            z.push(row);
        }
        z
    }

    /// The true value of every parameter given in `truth` (NaN for the others).
    fn truth(&mut self, decls: &[(Ident, Expr)], params: &[Param]) -> Vec<f64> {
        let mut truth = vec![f64::NAN; params.len()];
        for (name, e) in decls {
            let v =
                number(&mut self.graph, &self.base, e, self.cx, "a true value").unwrap_or(f64::NAN);
            match params.iter().position(|p| p.name == *name) {
                Some(j) => {
                    truth[j] = v;
                    let r = params[j].range;
                    if (r.lo.is_some() || r.hi.is_some()) && v.is_finite() && !r.admits(v) {
                        let (lo, hi) = r.inner();
                        self.cx.error(
                            e.span(),
                            format!("the true `{name}` = {v} is outside its declared range [{lo}, {hi}]: the estimates are projected into that range, so the law could never reach it"),
                        );
                    }
                }
                None => self
                    .cx
                    .error(name.span(), format!("`{name}` is not a parameter")),
            }
        }
        truth
    }

    /// q_d,i(t) per joint from `desired` (0 where not given), with q̇_d,i and q̈_d,i derived
    /// symbolically: each a function of t alone, twice differentiable, with every constant its
    /// derivatives need within f64.
    fn desired(&mut self, decls: &[(Ident, Expr)]) -> [Vec<Id>; 3] {
        let n = self.n;
        // Every name of the robot and t, so a joint variable or a parameter out of place is
        // reported as that, not as an unknown name.
        let mut time_scope = self.scope.clone();
        time_scope
            .names
            .insert("t".into(), Resolved::Var(Var::Time));
        let mut desired = [vec![self.zero; n], vec![self.zero; n], vec![self.zero; n]];
        for (name, e) in decls {
            let before = self.cx.error_count();
            depends::check(e, &time_scope, self.layout, &depends::DESIRED, self.cx);
            let id = expr(&mut self.graph, &time_scope, e, self.cx);
            let clean = self.cx.error_count() == before;
            match name
                .to_string()
                .strip_prefix('q')
                .and_then(|k| k.parse::<usize>().ok())
                .filter(|&k| (1..=n).contains(&k))
            {
                // Its error is reported; its derivatives would only repeat it.
                Some(k) if !clean => desired[0][k - 1] = id,
                Some(k) => {
                    if let Some([d1, d2]) = self.time_derivatives(id, e) {
                        desired[0][k - 1] = id;
                        desired[1][k - 1] = d1;
                        desired[2][k - 1] = d2;
                    }
                }
                None => self.cx.error(
                    name.span(),
                    format!("`{name}` is not a joint: desired positions are q1…q{n}"),
                ),
            }
        }
        desired
    }

    /// q̇_d and q̈_d of the trajectory `id` (written as `e`), or the error at `e` when the law
    /// could not have them: q_d not twice differentiable, or a derivative holding a constant
    /// beyond f64 (`cos(1e300 * t)`: q̈_d holds −1e600).
    fn time_derivatives(&mut self, id: Id, e: &Expr) -> Option<[Id; 2]> {
        let g = &mut self.graph;
        let Ok(d1) = derivative(g, id, Var::Time) else {
            return self.not_twice_differentiable(e);
        };
        let Ok(d2) = derivative(g, d1, Var::Time) else {
            return self.not_twice_differentiable(e);
        };
        for (which, d) in [("q̇_d", d1), ("q̈_d", d2)] {
            if let Some(c) = super::unfit_constant(&self.graph, &[d]) {
                self.cx.error(
                    e.span(),
                    format!(
                        "a derived constant overflows f64: {which}(t) of this trajectory holds {c}; q_d(t) and its first two derivatives must stay within ±1.7976931348623157e308 (f64::MAX)"
                    ),
                );
                return None;
            }
        }
        Some([d1, d2])
    }

    fn not_twice_differentiable(&mut self, e: &Expr) -> Option<[Id; 2]> {
        self.cx.error(
            e.span(),
            "q_d(t) must be twice differentiable in t: the law needs q̇_d and q̈_d, derived from it, and abs, sgn, min and max of an expression in t have none at their kinks",
        );
        None
    }
}

/// Lowers a robot spec, reporting every mistake found; `None` (with the errors in `cx`) at a
/// structural mistake — a size, a length or a count that disagrees with `joints` — before any
/// expression is lowered, so nothing downstream indexes past a short matrix or vector.
pub fn lower(spec: RobotSpec, cx: &mut Ctxt, base: &std::path::Path) -> Option<Robot> {
    let d = Decls::gather(spec.items, cx);
    // Where a mistake without a token of its own is reported: the robot's name.
    let at = spec.name.span();
    let Shape {
        chain,
        base_params,
        layout,
    } = shape(&d, &spec.name, base, cx)?;
    let (n, n_a, n_alpha) = (layout.n, layout.n_a, layout.n_alpha);
    let mut lw = Lowering::new(cx, layout);
    let (params, urdf_truth) = lw.parameters(&d, chain.as_ref(), base_params.as_ref(), at);
    lw.declare(&params);
    let derived = chain
        .as_ref()
        .map(|c| from_urdf::derive(c, base_params.as_ref(), &mut lw.graph));
    let (inertia, coriolis, gravity) = match &derived {
        Some(dv) => (dv.inertia.clone(), dv.coriolis.clone(), dv.gravity.clone()),
        None => (
            lw.matrix(d.matrices.get("inertia"), &depends::INERTIA),
            lw.matrix(d.matrices.get("coriolis"), &depends::CORIOLIS),
            lw.vector(d.vectors.get("gravity"), &depends::GRAVITY),
        ),
    };
    let friction = lw.vector(d.vectors.get("friction"), &depends::FRICTION);
    let lambda = lw.numbers(d.vectors.get("lambda"), "lambda", 1.0);
    let kd = lw.numbers(d.vectors.get("kd"), "kd", 1.0);
    let nonlinear = lw.nonlinear(&d.nonlinear, &params);
    let gains = lw.gains(&d.gains, n_a, n_alpha);
    let law = lw.law(&spec.name, d.law.as_ref());
    let regressor = match derived {
        Some(dv) => dv.regressor,
        None => lw.written_regressor(&d, [&inertia, &coriolis], &gravity, &params, at),
    };
    let z = lw.friction_z(&d, &friction, &params, at);
    let JointLimits {
        limits,
        ranges,
        speeds,
    } = lw.joint_limits(&d, chain.as_ref());
    let startup = d
        .startup
        .as_ref()
        .map(|(_, e)| lw.positive(e, "the start-up blend's duration"));
    let truth = lw.truth_or_urdf(&d.truth, &params, urdf_truth);
    let desired = lw.desired(&d.desired);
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
        estimator: d.estimator.unwrap_or(EstimatorKind::Full),
        limits,
        ranges,
        speeds,
        startup,
        truth,
        desired,
        urdf: d.urdf.as_ref().map(|u| u.path.value()),
        chain,
        base: base_params,
        graph: lw.graph,
    })
}

/// A robot's sizes, settled before any expression is lowered.
struct Shape {
    /// The URDF's chain, for a `urdf` spec.
    chain: Option<super::urdf::Chain>,
    /// `params base`: the identifiable combinations of the standard parameters.
    base_params: Option<base::BaseSet>,
    /// The joints and the parameters a, α and θ, counted.
    layout: Layout,
}

/// The URDF's chain (read relative to `base`), the joint count n, the base parameter set and
/// the parameter counts, checked against the items' sizes ([`check_shapes`]); `None` at a
/// structural mistake (reported in `cx`).
fn shape(d: &Decls, name: &Ident, base: &std::path::Path, cx: &mut Ctxt) -> Option<Shape> {
    let chain = match d.urdf.as_deref() {
        Some(u) => Some(from_urdf::read(u, base, cx)?),
        None => None,
    };
    let n = match &chain {
        Some(c) => d.urdf_items(c.joints.len(), cx)?,
        None => {
            if let Some((kw, _)) = &d.standard {
                cx.error(
                    kw.span(),
                    format!(
                        "`params {kw}` names the {} parameters of a URDF's links: add `urdf \"file\";`",
                        if kw == "base" { "base" } else { "standard" }
                    ),
                );
            }
            d.joints(name, cx)?
        }
    };
    // `params base`: the identifiable combinations of the standard parameters.
    let base_params = match (&chain, &d.standard) {
        (Some(c), Some((kw, _))) if kw == "base" => match base::base_set(c) {
            Ok(set) => Some(set),
            Err(e) => {
                cx.error(kw.span(), format!("`params base`: {e}"));
                return None;
            }
        },
        _ => None,
    };
    let n_a = match (&chain, &base_params) {
        (Some(_), Some(set)) => set.kept.len(),
        (Some(_), None) => rnea::PER_BODY * n,
        (None, _) => d.groups[0].len(),
    };
    if !check_shapes(d, name, n, n_a, cx) {
        return None;
    }
    Some(Shape {
        chain,
        base_params,
        layout: Layout {
            n,
            n_a,
            n_alpha: d.groups[1].len(),
            n_theta: d.groups[2].len(),
        },
    })
}

/// Each joint's limits, as [`Robot`] holds them.
struct JointLimits {
    /// The torque ranges, for every joint or none.
    limits: Option<Vec<(f64, f64)>>,
    /// The position ranges.
    ranges: Vec<Option<(f64, f64)>>,
    /// The speed limits.
    speeds: Vec<Option<f64>>,
}

impl<'a> Lowering<'a> {
    /// A fresh lowering of a robot numbered by `layout`: the graph with its 0, the joint
    /// variables' scope.
    fn new(cx: &'a mut Ctxt, layout: Layout) -> Lowering<'a> {
        let mut graph = Graph::new();
        let zero = graph.constant(0.0);
        let base = joint_scope(layout.n);
        Lowering {
            graph,
            scope: base.clone(),
            base,
            cx,
            n: layout.n,
            layout,
            zero,
        }
    }
}

impl Lowering<'_> {
    /// The parameters a, α and θ in that order, and the URDF's true a (empty without a URDF):
    /// with `urdf`, a is the chain's standard parameters (`params standard within P%`), or
    /// their base set; else the spec's `params`. `name` stands for a missing keyword.
    fn parameters(
        &mut self,
        d: &Decls,
        chain: Option<&super::urdf::Chain>,
        base_params: Option<&base::BaseSet>,
        name: Span,
    ) -> (Vec<Param>, Vec<f64>) {
        let mut params = Vec::new();
        let mut urdf_truth = Vec::new();
        match chain {
            Some(c) => {
                let (span, within) = match &d.standard {
                    Some((kw, Some((p, at)))) if !(p.is_finite() && (0.0..=1e6).contains(p)) => {
                        self.cx.error(
                            *at,
                            format!(
                                "`within {p}%`: the percentage must be a finite number from 0 to 1e6"
                            ),
                        );
                        (kw.span(), None)
                    }
                    Some((kw, within)) => (kw.span(), within.map(|w| w.0)),
                    None => (d.urdf.as_ref().map_or(name, |u| u.kw.span()), None),
                };
                let (standard, truth) = from_urdf::standard(c, within, span, &mut self.graph);
                let (a, truth) = match base_params {
                    Some(set) => from_urdf::base(set, &standard, &truth, span, &mut self.graph),
                    None => (standard, truth),
                };
                params.extend(a);
                urdf_truth = truth;
            }
            None => params.extend(lower_params(
                &d.groups[0],
                &mut self.graph,
                &self.base,
                self.cx,
            )),
        }
        for group in &d.groups[1..] {
            params.extend(lower_params(group, &mut self.graph, &self.base, self.cx));
        }
        (params, urdf_truth)
    }

    /// Y derived from the written H, C and g ([`Self::regressor`]; a mistake at `inertia`, or
    /// at `name`, the robot's, without it), or the spec's own `regressor`, checked against it
    /// ([`Self::given_regressor`]).
    fn written_regressor(
        &mut self,
        d: &Decls,
        parts: [&[Vec<Id>]; 2],
        gravity: &[Id],
        params: &[Param],
        name: Span,
    ) -> Vec<Vec<Id>> {
        let span = d.matrices.get("inertia").map_or(name, |m| m.0);
        let (regressor, sums) = self.regressor(parts, gravity, params, self.layout.n_a, span);
        match d.matrices.get("regressor") {
            Some(m) => self.given_regressor(m, &sums),
            None => regressor,
        }
    }

    /// Z = ∂(Zα)/∂α of the lowered `friction`, each row's mistakes reported at its entry (at
    /// `name`, the robot's, without a `friction` item).
    fn friction_z(
        &mut self,
        d: &Decls,
        friction: &[Id],
        params: &[Param],
        name: Span,
    ) -> Vec<Vec<Id>> {
        let Layout {
            n, n_a, n_alpha, ..
        } = self.layout;
        let friction_spans: Vec<Span> = match d.vectors.get("friction") {
            Some((_, v)) => v.iter().map(Expr::span).collect(),
            None => vec![name; n],
        };
        self.friction_regressor(friction, params, [n_a, n_alpha], &friction_spans)
    }

    /// Each joint's torque range (`limit tau`, else the URDF's efforts), position range
    /// (`limit q`, else the URDF's) and speed limit (the URDF's `velocity`).
    fn joint_limits(&mut self, d: &Decls, chain: Option<&super::urdf::Chain>) -> JointLimits {
        let n = self.n;
        let limits = match d.matrices.get("limit") {
            Some(m) => Some(self.limits(m)),
            None => chain.and_then(effort_limits),
        };
        let ranges = match d.matrices.get("limit_q") {
            Some(m) => self.ranges(m),
            None => chain.map_or_else(|| vec![None; n], position_ranges),
        };
        let speeds = chain.map_or_else(
            || vec![None; n],
            |c| {
                c.joints
                    .iter()
                    .map(|j| {
                        j.limits
                            .map(|l| l.velocity)
                            .filter(|v| *v > 0.0 && v.is_finite())
                    })
                    .collect()
            },
        );
        JointLimits {
            limits,
            ranges,
            speeds,
        }
    }

    /// The true parameters of `truth a1 = …`, each one not given taken from the URDF's
    /// `urdf` (when it has them).
    fn truth_or_urdf(
        &mut self,
        decls: &[(Ident, Expr)],
        params: &[Param],
        urdf: Vec<f64>,
    ) -> Vec<f64> {
        let mut truth = self.truth(decls, params);
        for (t, u) in truth.iter_mut().zip(urdf) {
            if t.is_nan() {
                *t = u;
            }
        }
        truth
    }
}

/// The URDF's torque range of every joint, ±`effort`, when each joint gives a positive one: the
/// robot's own limits, which `step` clips τ to unless the spec writes `limit tau`.
fn effort_limits(chain: &super::urdf::Chain) -> Option<Vec<(f64, f64)>> {
    chain
        .joints
        .iter()
        .map(|j| {
            let effort = j.limits?.effort;
            (effort > 0.0 && effort.is_finite()).then_some((-effort, effort))
        })
        .collect()
}

/// The URDF's position range of every joint: `lower`/`upper` of a revolute or prismatic joint
/// with lower < upper; a continuous joint (or one without a usable range) has none.
fn position_ranges(chain: &super::urdf::Chain) -> Vec<Option<(f64, f64)>> {
    use super::urdf::JointKind;
    chain
        .joints
        .iter()
        .map(|j| match (j.kind, j.limits) {
            (JointKind::Revolute | JointKind::Prismatic, Some(l))
                if l.lower < l.upper && l.lower.is_finite() && l.upper.is_finite() =>
            {
                Some((l.lower, l.upper))
            }
            _ => None,
        })
        .collect()
}

/// x > 0 to four significant digits, rounded by `round` (floor or ceil), so a limit shown is
/// itself within the limit: `1.831e154`.
fn four_digits(x: f64, round: fn(f64) -> f64) -> String {
    let exp = x.log10().floor();
    let mantissa = round(x / 10f64.powf(exp) * 1000.0) / 1000.0;
    format!("{mantissa:.3}e{exp}")
}

/// Whether E − Σ_j Y_j p_j vanishes at sample points, p_j the parameters from `first` on (E is
/// linear in them, with no part free of them): Y·a for H q̈_r + C q̇_r + g (`first` = 0), Zα for
/// the friction (`first` = n_a). Every variable of the robot gets a sample value.
fn linear_remainder_zero(graph: &mut Graph, e: Id, row: &[Id], first: usize, at: Layout) -> bool {
    let parts: Vec<Id> = row
        .iter()
        .enumerate()
        .map(|(j, &y)| {
            let p = graph.var(Var::Param((first + j) as u16));
            graph.mul(y, p)
        })
        .collect();
    let ya = graph.sum(parts);
    let rest = graph.sub(e, ya);
    let mut unit = crate::ir::eval::unit_samples(0x9E37_79B9_7F4A_7C15);
    let mut next = || unit() * 4.0 - 2.0;
    (0..64).all(|_| {
        let signals: Vec<f64> = (0..7 * at.n).map(|_| next()).collect();
        let params: Vec<f64> = (0..at.params()).map(|_| next()).collect();
        let env = Env {
            signals: &signals,
            params: &params,
            ..Env::default()
        };
        let (r, s) = (eval(graph, rest, &env), eval(graph, e, &env));
        r.abs() <= 1e-9 * (1.0 + s.abs())
    })
}
