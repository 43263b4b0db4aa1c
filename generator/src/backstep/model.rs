//! The typed model of a chain (the "lower" stage of §3): the states, parameters and bounds
//! lowered into one IR graph like a controller's, and the chain's shape checked — every level
//! i < n must read ẋᵢ = xᵢ₊₁ + fᵢ(x̄ᵢ, θ) (coefficient 1, no later state), the last
//! ẋₙ = b(x)·u + fₙ(x, θ) with a known b ≠ 0. Each mistake is an error at its token.

use std::collections::BTreeMap;

use proc_macro2::Span;
use syn::Ident;

use crate::backstep::syntax::{ChainItem, ChainSpec, DerDecl};
use crate::diag::Ctxt;
use crate::ir::{Graph, Id, Var};
use crate::model::{Bound, Param, Real, Reference, Resolved, Scope};
use crate::syntax::ast::{Expr, ParamDecl};

/// The longest chain a spec may declare (the design's expressions grow with each level).
pub const MAX_LEVELS: usize = 4;

/// A strict-feedback chain: ẋᵢ = xᵢ₊₁ + fᵢ(x̄ᵢ, θ), ẋₙ = b(x)·u + fₙ(x, θ), y = x₁ → y_d(t).
pub struct Chain {
    /// The controller's name.
    pub name: Ident,
    /// Doc comments of the spec.
    pub doc: Vec<String>,
    /// Visibility of the emitted items.
    pub vis: syn::Visibility,
    /// The states x₁ … xₙ (`Var::Signal(i)`).
    pub states: Vec<Ident>,
    /// The unknown parameters θ (`Var::Param(j)`).
    pub params: Vec<Param>,
    /// θ₀ⱼ per parameter: the design compares fᵢ(θ) with fᵢ(θ₀), βⱼ = |θⱼ − θ₀ⱼ|.
    pub references: Vec<Reference>,
    /// The levels, one per state, in the chain's order.
    pub levels: Vec<Level>,
    /// b(x) of ẋₙ = b(x)·u + fₙ.
    pub input_gain: Id,
    /// Where ẋₙ was written, for the claim b ≠ 0.
    pub input_span: Span,
    /// y_d(t), in `Var::Time`.
    pub track: Id,
    /// k₁ … kₙ > 0.
    pub rates: Vec<f64>,
    /// ε > 0 of every level's robust term z·M·tanh(z·M/ε).
    pub eps: f64,
    /// σ ≥ 0 of the update β̂̇ = γ(τ − σβ̂).
    pub leakage: f64,
    /// The emitted code's float type (`real`, else f64).
    pub real: Real,
    /// Every expression of the spec.
    pub graph: Graph,
}

/// Level i: fᵢ(x̄ᵢ, θ) and its declared bounds |∂fᵢ/∂θⱼ| ≤ Lᵢⱼ(x̄ᵢ).
pub struct Level {
    /// ẋᵢ as written.
    pub rhs: Id,
    /// fᵢ = ẋᵢ − xᵢ₊₁ (or − b·u at the last level).
    pub f: Id,
    /// Lᵢⱼ per parameter that has one.
    pub bounds: Vec<Bound>,
    /// The `der` keyword.
    pub span: Span,
    /// The start of the right-hand side.
    pub rhs_span: Span,
}

impl Chain {
    /// Lᵢⱼ, or 0 where level i declares none for θⱼ.
    pub fn bound(&mut self, i: usize, j: u16) -> Id {
        match self.levels[i].bounds.iter().find(|b| b.param == j) {
            Some(b) => b.expr,
            None => self.graph.constant(0.0),
        }
    }
}

/// The items of a chain spec, gathered by kind.
#[derive(Default)]
struct Decls {
    states: Option<(Ident, Vec<Ident>)>,
    params: Vec<ParamDecl>,
    ders: Vec<DerDecl>,
    track: Option<Expr>,
    rates: Option<(Ident, Vec<Expr>)>,
    eps: Option<Expr>,
    leakage: Option<Expr>,
    real: Option<Ident>,
}

impl Decls {
    fn gather(items: Vec<ChainItem>, cx: &mut Ctxt) -> Decls {
        let mut d = Decls::default();
        for item in items {
            let span = crate::backstep::syntax::item_span(&item);
            let repeated = match item {
                ChainItem::States(k, names) => d.states.replace((k, names)).is_some(),
                ChainItem::Params(_, ps) => {
                    d.params.extend(ps);
                    false
                }
                ChainItem::Der(der) => {
                    d.ders.push(*der);
                    false
                }
                ChainItem::Track(_, e) => d.track.replace(e).is_some(),
                ChainItem::Rates(k, ks) => d.rates.replace((k, ks)).is_some(),
                ChainItem::Law(_, e) => d.eps.replace(e).is_some(),
                ChainItem::Leakage(_, e) => d.leakage.replace(e).is_some(),
                ChainItem::Real(_, ty) => d.real.replace(ty).is_some(),
            };
            if repeated {
                cx.error(span, "this item is given twice: keep one");
            }
        }
        d
    }
}

/// Lowers a parsed chain, reporting every mistake; `None` when the chain's shape is wrong
/// (no states, too many, a level missing), so that no design is derived from it.
pub fn lower(spec: ChainSpec, cx: &mut Ctxt) -> Option<Chain> {
    let d = Decls::gather(spec.items, cx);
    let Some((states_kw, states)) = d.states else {
        cx.error(
            spec.name.span(),
            "missing `states x1, x2, …;`: the chain's states in order",
        );
        return None;
    };
    if states.len() > MAX_LEVELS {
        cx.error(
            states[MAX_LEVELS].span(),
            format!(
                "a chain has at most {MAX_LEVELS} states, this one {}: the design differentiates \
                 each virtual control once per later level",
                states.len()
            ),
        );
        return None;
    }
    let mut graph = Graph::new();
    let scope = scope(&states, &d.params);
    let (params, references) = params(&mut graph, &scope, &d.params, cx);
    let n = states.len();
    let ders = order_levels(&states, &states_kw, d.ders, cx)?;
    let mut levels = Vec::new();
    let mut input = None;
    for (i, der) in ders.iter().enumerate() {
        let rhs = crate::model::expr(&mut graph, &scope, &der.rhs, cx);
        let (f, b) = split_level(&mut graph, i, n, rhs, der, &states, cx);
        if i + 1 == n {
            input = b;
        }
        let bounds = level_bounds(&mut graph, &scope, der, f, i, &params, cx);
        levels.push(Level {
            rhs,
            f,
            bounds,
            span: der.kw.span(),
            rhs_span: der.rhs.span(),
        });
    }
    let track = track(&mut graph, &scope, d.track.as_ref(), cx);
    let rates = rates(&mut graph, &scope, d.rates, n, &spec.name, cx);
    let eps = match &d.eps {
        Some(e) => crate::model::positive(&mut graph, &scope, e, cx, "ε"),
        None => {
            cx.error(spec.name.span(), "missing `law smooth(eps = ε);`");
            1.0
        }
    };
    let leakage = d
        .leakage
        .as_ref()
        .map_or(0.0, |e| nonnegative(&mut graph, &scope, e, cx));
    let real = d
        .real
        .as_ref()
        .map_or(Real::F64, |t| crate::model::real_type(t, cx));
    let input_gain = input.unwrap_or_else(|| graph.constant(1.0));
    Some(Chain {
        name: spec.name,
        doc: spec.doc,
        vis: spec.vis,
        states,
        params,
        references,
        input_span: levels.last().map_or(states_kw.span(), |l| l.rhs_span),
        levels,
        input_gain,
        track,
        rates,
        eps,
        leakage,
        real,
        graph,
    })
}

/// π, the states, the parameters, the time `t` and the input `u`.
fn scope(states: &[Ident], params: &[ParamDecl]) -> Scope {
    let mut names = BTreeMap::new();
    names.insert("pi".into(), Resolved::Pi);
    names.insert("t".into(), Resolved::Var(Var::Time));
    names.insert("u".into(), Resolved::Var(Var::Input));
    for (i, s) in states.iter().enumerate() {
        names.insert(s.to_string(), Resolved::Var(Var::Signal(i as u16)));
    }
    for (j, p) in params.iter().enumerate() {
        names.insert(p.name.to_string(), Resolved::Var(Var::Param(j as u16)));
    }
    Scope { names }
}

fn params(
    graph: &mut Graph,
    scope: &Scope,
    decls: &[ParamDecl],
    cx: &mut Ctxt,
) -> (Vec<Param>, Vec<Reference>) {
    decls
        .iter()
        .map(|p| {
            let range = crate::model::range::lower(graph, scope, &p.range, &p.name, cx);
            let reference = Reference::lower(graph, scope, p, &range, cx);
            (crate::model::param(graph, scope, p, range, cx), reference)
        })
        .unzip()
}

/// The `der` items in the states' order: one per state, none for an unknown name.
fn order_levels(
    states: &[Ident],
    states_kw: &Ident,
    ders: Vec<DerDecl>,
    cx: &mut Ctxt,
) -> Option<Vec<DerDecl>> {
    let mut slots: Vec<Option<DerDecl>> = states.iter().map(|_| None).collect();
    for der in ders {
        match states.iter().position(|s| *s == der.state) {
            Some(i) if slots[i].is_some() => cx.error(
                der.state.span(),
                format!("`der {}` is given twice: keep one", der.state),
            ),
            Some(i) => slots[i] = Some(der),
            None => cx.error(
                der.state.span(),
                format!(
                    "`{}` is not a state: `der` takes one of the `states`",
                    der.state
                ),
            ),
        }
    }
    let missing: Vec<String> = states
        .iter()
        .zip(&slots)
        .filter(|(_, s)| s.is_none())
        .map(|(s, _)| format!("`der {s} = …;`"))
        .collect();
    if !missing.is_empty() {
        cx.error(
            states_kw.span(),
            format!(
                "missing {}: every state needs its level",
                missing.join(", ")
            ),
        );
        return None;
    }
    Some(slots.into_iter().flatten().collect())
}

/// fᵢ of level i, and b at the last level, checking the chain's shape at the level's text.
fn split_level(
    g: &mut Graph,
    i: usize,
    n: usize,
    rhs: Id,
    der: &DerDecl,
    states: &[Ident],
    cx: &mut Ctxt,
) -> (Id, Option<Id>) {
    let at = der.rhs.span();
    let name = &states[i];
    if let Some(k) = (i + 2..n).find(|&k| g.depends_on(rhs, |v| v == Var::Signal(k as u16))) {
        cx.error(
            at,
            format!(
                "`der {name}` mentions `{}`, which skips a level: in a strict-feedback chain ẋ{} \
                 depends on x₁ … x{} only (write the states in the chain's order)",
                states[k],
                i + 1,
                i + 2
            ),
        );
    }
    if g.depends_on(rhs, |v| v == Var::Time) {
        cx.error(at, format!("`der {name}` depends on the time `t`: the chain's levels are autonomous; t enters through `track` only"));
    }
    if i + 1 < n {
        if g.depends_on(rhs, |v| v == Var::Input) {
            cx.error(
                at,
                format!(
                    "`der {name}` mentions the input `u`: only the last level, `der {}`, takes u",
                    states[n - 1]
                ),
            );
        }
        let next = Var::Signal(i as u16 + 1);
        let f = without(g, rhs, next);
        let one =
            crate::ir::diff::derivative(g, rhs, next).is_ok_and(|d| g.as_const(d) == Some(1.0));
        if !one {
            cx.error(
                at,
                format!(
                    "`der {name}` must read `{} + f(…)`: the next state enters ẋ{} affinely with \
                     coefficient 1, and f may not depend on it",
                    states[i + 1],
                    i + 1
                ),
            );
        }
        return (f, None);
    }
    let u = g.var(Var::Input);
    let b = crate::ir::diff::derivative(g, rhs, Var::Input).unwrap_or(u);
    let f = without(g, rhs, Var::Input);
    let theta = |v| matches!(v, Var::Param(_) | Var::Input);
    if !g.depends_on(rhs, |v| v == Var::Input) {
        cx.error(
            at,
            format!(
                "`der {name}` must take the input: ẋ{} = b(x)·u + f(x, θ)",
                i + 1
            ),
        );
    } else if g.depends_on(b, theta) {
        cx.error(
            at,
            format!("`der {name}` must read `b(x) * u + f(x, θ)`: u enters affinely, with a gain b free of θ"),
        );
    } else if g.as_const(b) == Some(0.0) {
        cx.error(at, "the input gain b is 0: u must act on the last level");
    }
    (f, Some(b))
}

/// The bounds of level i: a map entry per parameter fᵢ depends on, each free of θ, u and t.
fn level_bounds(
    g: &mut Graph,
    scope: &Scope,
    der: &DerDecl,
    f: Id,
    i: usize,
    params: &[Param],
    cx: &mut Ctxt,
) -> Vec<Bound> {
    let bounds = der
        .bounds
        .as_ref()
        .map_or_else(Vec::new, |m| crate::model::bound_map(g, scope, m, cx));
    for b in &bounds {
        let later = |v| matches!(v, Var::Signal(k) if usize::from(k) > i);
        if g.depends_on(b.expr, |v| {
            matches!(v, Var::Param(_) | Var::Input | Var::Time) || later(v)
        }) {
            cx.error(
                b.span,
                format!(
                    "the bound for `{}` may depend on x₁ … x{} only (no θ, u or t)",
                    params[usize::from(b.param)].name,
                    i + 1
                ),
            );
        }
    }
    for (j, p) in params.iter().enumerate() {
        let uses = g.depends_on(f, |v| v == Var::Param(j as u16));
        if uses && !bounds.iter().any(|b| usize::from(b.param) == j) {
            cx.error(
                der.rhs.span(),
                format!(
                    "`der {}` depends on `{}` but declares no bound for it: add `bounds {{{}: L(x)}}` with |∂f/∂{}| ≤ L",
                    der.state, p.name, p.name, p.name
                ),
            );
        }
    }
    bounds
}

fn track(g: &mut Graph, scope: &Scope, e: Option<&Expr>, cx: &mut Ctxt) -> Id {
    let Some(e) = e else { return g.constant(0.0) };
    let id = crate::model::expr(g, scope, e, cx);
    if g.depends_on(id, |v| v != Var::Time) {
        cx.error(
            e.span(),
            "the reference y_d may depend on the time `t` only",
        );
    } else if crate::ir::diff::derivative(g, id, Var::Time).is_err() {
        cx.error(e.span(), "the reference y_d must be smooth in t (no abs, sgn, min or max): the design uses its derivatives");
    }
    id
}

fn rates(
    g: &mut Graph,
    scope: &Scope,
    decl: Option<(Ident, Vec<Expr>)>,
    n: usize,
    name: &Ident,
    cx: &mut Ctxt,
) -> Vec<f64> {
    let Some((kw, ks)) = decl else {
        cx.error(
            name.span(),
            format!("missing `rates k1, …;`: one rate kᵢ > 0 per state ({n})"),
        );
        return vec![1.0; n];
    };
    if ks.len() != n {
        cx.error(
            kw.span(),
            format!(
                "`rates` gives {} rates for {n} states: one kᵢ > 0 per level",
                ks.len()
            ),
        );
    }
    let mut out: Vec<f64> = ks
        .iter()
        .map(|k| crate::model::positive(g, scope, k, cx, "a rate"))
        .collect();
    out.resize(n, 1.0);
    out
}

fn nonnegative(g: &mut Graph, scope: &Scope, e: &Expr, cx: &mut Ctxt) -> f64 {
    match crate::model::number(g, scope, e, cx, "the leakage σ") {
        Some(v) if v >= 0.0 => v,
        Some(v) => {
            cx.error(e.span(), format!("the leakage σ must be ≥ 0, found {v}"));
            0.0
        }
        None => 0.0,
    }
}

/// `e` with `v` set to 0: fᵢ once the affine part in `v` is known to be `v` (or b·u).
fn without(g: &mut Graph, e: Id, v: Var) -> Id {
    g.substitute(e, &mut |g, w| (w == v).then(|| g.constant(0.0)))
}
