//! The typed model of a spec (the "lower" stage): names resolved, expressions in the IR, numbers
//! checked. Simple mistakes are reported here, cross-cutting ones in [`crate::model::check`].

pub mod auto;
pub mod check;
pub mod plant;
pub mod range;

use std::collections::{BTreeMap, BTreeSet};

use proc_macro2::Span;
use syn::Ident;

use crate::diag::{Ctxt, suggest};
use crate::ir::eval::{Env, eval};
use crate::ir::{Fun, Graph, Id, Node, Var};
use crate::model::range::{End, Range};
use crate::syntax::ast::{self, BinOp, BoundMap, Expr, Item, TermKind};
use crate::syntax::symbol as kw;

/// A controller's model: ė = −k·e + φ₀(x, e) + Σ f_i(x, θ) + u.
pub struct Model {
    /// The controller's name.
    pub name: Ident,
    /// Doc comments of the spec.
    pub doc: Vec<String>,
    /// Visibility of the emitted items.
    pub vis: syn::Visibility,
    /// Measured signals x.
    pub signals: Vec<Ident>,
    /// Declared domains lo ≤ x_i ≤ hi (`signals v in [lo, hi]`), where the bounds must hold;
    /// `None`: all of ℝ. The f64 ends inside the real domain (lo rounded up, hi down): every
    /// point here is in it, for sampling and for counterexamples.
    pub domains: Vec<Option<(f64, f64)>>,
    /// The same domains with f64 ends outside the real ones (lo rounded down, hi up): the box
    /// interval proofs must cover.
    pub domains_outer: Vec<Option<(f64, f64)>>,
    /// The domains' ends as nodes of the graph, exact for z3.
    pub domain_ends: Vec<Option<(Id, Id)>>,
    /// The error variable e.
    pub error: Ident,
    /// The rate k > 0 of eq. (33).
    pub rate: f64,
    /// The known part φ₀(x, e).
    pub known: Id,
    /// The known input gain b(x) of ė = … + b(x)·u (`input b(x)`), with its place in the
    /// spec; `None`: b = 1. [`crate::model::check`] proves nothing but requires it free of θ and e
    /// and of one sign at sample points; lac-verify proves the sign.
    pub input: Option<(Id, Span)>,
    /// Unknown parameters θ.
    pub params: Vec<Param>,
    /// θ₀_j per parameter, the reference point the laws compare f(x, θ) with.
    pub references: Vec<Reference>,
    /// Uncertainty terms; f is their sum.
    pub terms: Vec<Term>,
    /// `law sign` or `law smooth(eps = …)`.
    pub law: LawKind,
    /// `estimator full` or `estimator scalar`.
    pub estimator: EstimatorKind,
    /// The floating-point type of the emitted code.
    pub real: Real,
    /// `limit u in [lo, hi]`: the actuator's range (f64 ends inside the real ones). `step`
    /// clips u to it and freezes adaptation on the samples where it clips (anti-windup).
    pub limit: Option<(f64, f64)>,
    /// Every expression of the spec.
    pub graph: Graph,
    /// The plant block, if the spec has one.
    pub plant: Option<crate::model::plant::Plant>,
}

/// An unknown parameter θ_j.
#[derive(Clone)]
pub struct Param {
    /// Its name.
    pub name: Ident,
    /// Its declared range Θ_j ([`Range::nonneg`]: θ_j ≥ 0, eq. 5; otherwise of unknown sign,
    /// Theorem 3).
    pub range: Range,
    /// Initial value of its own estimate (linear terms, full estimators).
    pub init: f64,
    /// Adaptation gain of its own estimate.
    pub gain: f64,
}

impl Param {
    /// θ_j ≥ 0 (eq. 5); otherwise of unknown sign (Theorem 3).
    pub fn nonneg(&self) -> bool {
        self.range.nonneg()
    }

    /// Θ⁰_j of each parameter, the hull of its range and 0 ([`Range::with_zero`]): where a
    /// robot's bounds must hold (a controller's: [`claim_ranges`], about θ₀); the ends are
    /// added to `graph`.
    pub fn hulls(params: &[Param], graph: &mut Graph) -> Vec<Range> {
        params.iter().map(|p| p.range.with_zero(graph)).collect()
    }
}

/// A parameter's reference point θ₀_j: the laws compare f(x, θ) with f(x, θ₀), the estimates
/// track δ_j = θ_j − θ₀_j, and the claims range over Θ_j itself. θ₀_j is 0 where 0 lies in
/// Θ_j's closure (the paper's case, eq. 5 and Theorem 3), otherwise the end of Θ_j nearest 0, or
/// the declared `ref θ₀`.
#[derive(Clone, Copy, Debug)]
pub struct Reference {
    /// θ₀_j, a constant node (the exact 0 in the paper's case).
    pub id: Id,
    /// Its f64 value.
    pub value: f64,
    /// δ_j ≥ 0 throughout Θ_j (θ₀_j is its lower end, or 0 with θ_j ≥ 0): the estimates track
    /// δ_j (Theorem 1); otherwise |δ_j| (Theorem 3).
    pub nonneg: bool,
    /// θ₀_j = 0: the laws and claims are the paper's, unchanged.
    pub zero: bool,
}

impl Reference {
    /// θ₀_j of parameter `p` with range `range`: its declared `ref` where it has one (an error
    /// at it unless it lies certainly in Θ_j's closure), else 0 or the end of Θ_j nearest 0.
    pub(crate) fn lower(
        graph: &mut Graph,
        scope: &Scope,
        p: &ast::ParamDecl,
        range: &Range,
        cx: &mut Ctxt,
    ) -> Reference {
        let at_zero = Reference {
            id: graph.constant(0.0),
            value: 0.0,
            nonneg: range.nonneg(),
            zero: true,
        };
        let of_end = |e: End, nonneg: bool| Reference {
            id: e.id,
            value: e.nearest(),
            nonneg,
            zero: false,
        };
        let Some(decl) = &p.reference else {
            return match (range.lo, range.hi) {
                (Some(lo), _) if lo.below > 0.0 => of_end(lo, true),
                (_, Some(hi)) if hi.above < 0.0 => of_end(hi, false),
                _ => at_zero,
            };
        };
        let Some(r) = End::lower(graph, scope, decl, false, cx, "a reference point") else {
            return at_zero;
        };
        let above_lo = range.lo.is_none_or(|lo| lo.above <= r.below);
        let below_hi = range.hi.is_none_or(|hi| r.above <= hi.below);
        if !(above_lo && below_hi) {
            cx.error(
                decl.span(),
                format!(
                    "the reference point {} must lie in the range {} (its ends included)",
                    r.nearest(),
                    range.describe(&p.name.to_string())
                ),
            );
            return at_zero;
        }
        if graph.exact(r.id).is_some_and(num_traits::Zero::is_zero) {
            return at_zero;
        }
        // δ = θ − θ₀ ≥ 0 only where θ₀ is the lower end itself.
        let at_lo = range.lo.is_some_and(|lo| r.above <= lo.below);
        of_end(r, at_lo)
    }
}

/// f(x, θ₀): the expression with each parameter θ_j at its reference point; with every θ₀_j = 0
/// exactly [`Graph::at_theta_zero`].
pub fn at_reference(graph: &mut Graph, id: Id, references: &[Reference]) -> Id {
    if references.iter().all(|r| r.zero) {
        return graph.at_theta_zero(id);
    }
    graph.substitute(id, &mut |g, v| match v {
        Var::Param(j) => Some(
            references
                .get(usize::from(j))
                .map_or_else(|| g.constant(0.0), |r| r.id),
        ),
        _ => None,
    })
}

/// The reference points that are not 0, as `(name, θ₀_j)` in declaration order: what
/// `lipgen check` lists (none in the paper's case).
pub fn reference_listing(model: &Model) -> Vec<(String, f64)> {
    model
        .params
        .iter()
        .zip(&model.references)
        .filter(|(_, r)| !r.zero)
        .map(|(p, r)| (p.name.to_string(), r.value))
        .collect()
}

/// Where the bounds of a controller must hold, per parameter: the hull of Θ_j and θ₀_j, closed
/// ([`Range::with_zero`] where θ₀_j = 0, else Θ_j's closure, which holds θ₀_j).
pub fn claim_ranges(params: &[Param], references: &[Reference], graph: &mut Graph) -> Vec<Range> {
    params
        .iter()
        .zip(references)
        .map(|(p, r)| {
            if r.zero {
                p.range.with_zero(graph)
            } else {
                p.range.closure()
            }
        })
        .collect()
}

/// One uncertainty term f_i.
pub struct Term {
    /// The label: field names of its estimates start with it.
    pub label: String,
    /// Whether the label was written in the spec.
    pub labeled: bool,
    /// The label's token when written, else the term's keyword, for errors about it.
    pub label_span: Span,
    /// The term's keyword, for errors.
    pub span: Span,
    /// The start of the term's expression (f, or g's bracket), for errors about it.
    pub expr_span: Span,
    /// Adaptation gain of the term's own estimates (scalar θ̂, α̂).
    pub gain: f64,
    /// What kind of term, with its expressions.
    pub kind: TermModel,
}

/// A declared (or derived) bound L_j(x) for parameter θ_j.
#[derive(Clone, Copy, Debug)]
pub struct Bound {
    /// The parameter's index.
    pub param: u16,
    /// L_j(x).
    pub expr: Id,
    /// Where it was declared (the parameter's name in the map), or the term for a derived one.
    pub span: Span,
    /// Derived by [`crate::model::auto`] (or as |∂f/∂θ_j| of a linear f) rather than declared.
    pub derived: bool,
}

/// The forms of a term.
pub enum TermModel {
    /// θᵀφ(x), gradient law; φ_j = ∂f/∂θ_j is filled in by [`crate::model::check`].
    Linear {
        /// f as written.
        f: Id,
        /// φ_j per parameter.
        phi: Vec<(u16, Id)>,
    },
    /// f(x, θ) with |f(x, θ̄) − f(x, θ)| ≤ Σ L_j |θ̄_j − θ_j| (Assumption 2, eq. 3).
    Lipschitz {
        /// f.
        f: Id,
        /// Declared bounds, or derived ones when `derived`.
        bounds: Vec<Bound>,
        /// Whether the bounds were left to derivation: as |∂f/∂θ_j| where f is linear in every
        /// θ_j (Theorem 4), else by [`crate::model::auto`]; [`crate::model::check`] sets it to the former.
        derived: bool,
        /// The span of the term's expression.
        f_span: Span,
    },
    /// g(x, θ)·h(x, θ) (Assumption 3, eq. 36–37).
    Product {
        /// Components of g.
        g: Vec<Id>,
        /// Components of h.
        h: Vec<Id>,
        /// Per component of g, per parameter.
        g_bounds: Vec<Vec<Bound>>,
        /// Per component of h, per parameter.
        h_bounds: Vec<Vec<Bound>>,
        /// The span of each declared bound map of g, then of h (none when derived): where a
        /// missing bound is reported.
        map_spans: [Vec<Span>; 2],
        /// Remark 2's ḡ(x) ≥ ‖g(x, 0)‖₁.
        gbar: Option<Id>,
        /// Remark 2's h̄(x) ≥ ‖h(x, 0)‖∞.
        hbar: Option<Id>,
        /// The component bounds were left to [`crate::model::auto`] ([`crate::model::check`] fills them in).
        derived: bool,
    },
}

/// The control law's switching function σ(e).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LawKind {
    /// σ = sgn(e), ē = e: eq. (9)–(10).
    Sign,
    /// σ = sat(e/ε), ē = e − ε·sat(e/ε): eq. (12)–(15).
    Smooth {
        /// The boundary-layer width ε > 0.
        eps: f64,
    },
}

/// How many estimates a Lipschitz term gets.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EstimatorKind {
    /// One per parameter: Theorem 1.
    Full,
    /// One per term, with L̄ = max_j L_j: Theorem 2, eq. (19).
    Scalar,
}

/// The emitted floating-point type.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Real {
    /// f64.
    F64,
    /// f32, with f32 literals and functions throughout.
    F32,
}

impl Model {
    /// The term's f as one expression: Σ g_k·h_k for products.
    pub fn term_f(&mut self, t: usize) -> Id {
        match &self.terms[t].kind {
            TermModel::Linear { f, .. } | TermModel::Lipschitz { f, .. } => *f,
            TermModel::Product { g, h, .. } => {
                let pairs: Vec<_> = g.iter().copied().zip(h.iter().copied()).collect();
                let prods: Vec<_> = pairs
                    .into_iter()
                    .map(|(a, b)| self.graph.mul(a, b))
                    .collect();
                self.graph.sum(prods)
            }
        }
    }

    /// f(x, θ) = Σ_i f_i(x, θ).
    pub fn f(&mut self) -> Id {
        let fs: Vec<_> = (0..self.terms.len()).map(|t| self.term_f(t)).collect();
        self.graph.sum(fs)
    }

    /// The parameters a term's f mentions, in declaration order.
    pub fn term_params(&self, t: usize) -> Vec<u16> {
        let parts: Vec<Id> = match &self.terms[t].kind {
            TermModel::Linear { f, .. } | TermModel::Lipschitz { f, .. } => vec![*f],
            TermModel::Product { g, h, .. } => g.iter().chain(h).copied().collect(),
        };
        let live = self.graph.reachable_from(&parts);
        (0..self.params.len() as u16)
            .filter(|&j| {
                self.graph
                    .nodes()
                    .iter()
                    .zip(&live)
                    .any(|(n, &l)| l && *n == crate::ir::Node::Var(Var::Param(j)))
            })
            .collect()
    }
}

/// Names in scope while lowering expressions.
#[derive(Clone)]
pub(crate) struct Scope {
    pub(crate) names: BTreeMap<String, Resolved>,
}

/// What a name stands for.
#[derive(Clone, Copy)]
pub(crate) enum Resolved {
    Var(Var),
    /// π, known by an enclosure.
    Pi,
    /// A `const`, by its node.
    Const(Id),
}

/// Lowers a parsed spec to a model, reporting every simple mistake. The items are gathered by
/// kind (`Decls::gather`), then lowered stage by stage in this order (which is the order of the
/// errors): the signals and parameters into scope, the constants, the error item, the
/// parameters, the law, the estimator, the real type, the terms, the plant, the domains.
pub fn lower(spec: ast::Spec, cx: &mut Ctxt) -> Option<Model> {
    let d = Decls::gather(spec.items, cx);
    let mut lw = Lowering::new(cx);
    lw.variables(&d.signals, &d.params);
    lw.consts(&d.consts);
    let (error, rate, known, input) = lw.error_item(&spec.name, d.error)?;
    let (params, references) = lw.params(&d.params);
    let law = lw.law(&spec.name, d.law.as_ref());
    let estimator = d
        .estimator
        .as_ref()
        .and_then(|k| estimator_kind(k, lw.cx))
        .unwrap_or(EstimatorKind::Full);
    let real = d.real.as_ref().map_or(Real::F64, |t| real_type(t, lw.cx));
    let limit = d.limit.as_ref().and_then(|l| lw.limit(l));
    let terms = lw.terms(&d.terms, &spec.name);
    let plant = d.plant.map(|p| lw.plant(&p, &d.signals, &params));
    let ends = lw.domains(&d.domains);
    Some(Model {
        plant,
        domains: map_ends(&ends, |lo, hi| (lo.above, hi.below)),
        domains_outer: map_ends(&ends, |lo, hi| (lo.below, hi.above)),
        domain_ends: map_ends(&ends, |lo, hi| (lo.id, hi.id)),
        name: spec.name,
        doc: spec.doc,
        vis: spec.vis,
        signals: d.signals,
        error,
        rate,
        known,
        input,
        params,
        references,
        terms,
        law,
        estimator,
        real,
        limit,
        graph: lw.graph,
    })
}

/// A signal's declared domain `in [lo, hi]`: the brackets' span and the two ends.
type DomainDecl = (Span, Expr, Expr);

/// The error item: the error variable e, the rate k, the known part φ₀ and the input gain b.
type ErrorDecl = (Ident, Expr, Option<Expr>, Option<Expr>);

/// The lowered error item: e, k, φ₀ and b(x) with its place.
type ErrorItem = (Ident, f64, Id, Option<(Id, Span)>);

/// The law item: `sign` or `smooth`, with ε.
type LawDecl = (Ident, Option<Expr>);

/// The items of a controller spec, gathered by kind, in source order.
#[derive(Default)]
struct Decls {
    /// The measured signals x, each declared once.
    signals: Vec<Ident>,
    /// Per signal, its declared domain, if any.
    domains: Vec<Option<DomainDecl>>,
    /// The last error item.
    error: Option<ErrorDecl>,
    /// The parameters θ, each declared once.
    params: Vec<ast::ParamDecl>,
    /// The `const`s, by name and value.
    consts: Vec<(Ident, Expr)>,
    /// The uncertainty terms f_i.
    terms: Vec<ast::TermDecl>,
    /// The last law item.
    law: Option<LawDecl>,
    /// The last estimator item's kind, `full` or `scalar`.
    estimator: Option<Ident>,
    /// The last real item's type, `f32` or `f64`.
    real: Option<Ident>,
    /// The last `limit u in [lo, hi]`.
    limit: Option<DomainDecl>,
    /// The last plant block.
    plant: Option<Box<ast::PlantDecl>>,
    /// Every name declared so far: signals, the error, parameters and constants.
    names: BTreeSet<String>,
}

impl Decls {
    /// Sorts the items by kind. A name declared twice (or reserved) and a second `error`,
    /// `law`, `estimator`, `real` or `plant` item are errors, reported in source order.
    fn gather(items: Vec<Item>, cx: &mut Ctxt) -> Decls {
        let mut d = Decls::default();
        for item in items {
            d.item(item, cx);
        }
        d
    }

    /// Files one item under its kind.
    fn item(&mut self, item: Item, cx: &mut Ctxt) {
        match item {
            Item::Signals(_, names) => {
                for ast::SignalDecl { name, domain } in names {
                    if self.declare(&name, cx) {
                        self.signals.push(name);
                        self.domains.push(domain);
                    }
                }
            }
            Item::Error {
                kw,
                name,
                rate,
                known,
                input,
            } => {
                once(cx, &kw, self.error.is_some());
                self.declare(&name, cx);
                self.error = Some((name, rate, known, input));
            }
            Item::Params(_, ps) => {
                for p in ps {
                    if self.declare(&p.name, cx) {
                        self.params.push(p);
                    }
                }
            }
            Item::Const(name, value) => {
                self.declare(&name, cx);
                self.consts.push((name, value));
            }
            Item::Term(t) => self.terms.push(*t),
            Item::Law { kw, kind, eps } => {
                once(cx, &kw, self.law.is_some());
                self.law = Some((kind, eps));
            }
            Item::Estimator(kw, kind) => {
                once(cx, &kw, self.estimator.is_some());
                self.estimator = Some(kind);
            }
            Item::Real(kw, ty) => {
                once(cx, &kw, self.real.is_some());
                self.real = Some(ty);
            }
            Item::Limit(kw, range) => {
                once(cx, &kw, self.limit.is_some());
                self.limit = Some(range);
            }
            Item::Plant(p) => {
                once(cx, &p.kw, self.plant.is_some());
                self.plant = Some(p);
            }
        }
    }

    /// Declares a name; a reserved one and one declared before are errors. `false` for the
    /// latter, which is then left out.
    fn declare(&mut self, id: &Ident, cx: &mut Ctxt) -> bool {
        let name = id.to_string();
        let fresh = !self.names.contains(&name);
        if kw::is_reserved(&name) {
            cx.error(id.span(), format!("`{name}` is reserved (a function, a constant or a name the generated code uses)\nhelp: call it `{name}_` or another name"));
        } else if !fresh {
            cx.error(id.span(), format!("`{name}` is declared twice; names of signals, the error, parameters and constants must be unique"));
        }
        self.names.insert(name);
        fresh
    }
}

/// Reports an item a controller has once (`error`, `law`, `estimator`, `real`, `plant`) when
/// one was `seen` before.
fn once(cx: &mut Ctxt, kw: &Ident, seen: bool) {
    if seen {
        cx.error(
            kw.span(),
            format!("a second `{kw}` item; a controller has one"),
        );
    }
}

/// The state of lowering one controller: its graph, the names in scope, where errors go.
struct Lowering<'a> {
    graph: Graph,
    /// π, then the signals x, the parameters θ, the constants and the error e.
    scope: Scope,
    cx: &'a mut Ctxt,
}

impl<'a> Lowering<'a> {
    /// An empty graph, with π in scope.
    fn new(cx: &'a mut Ctxt) -> Self {
        let mut names = BTreeMap::new();
        names.insert("pi".into(), Resolved::Pi);
        Lowering {
            graph: Graph::new(),
            scope: Scope { names },
            cx,
        }
    }

    fn expr(&mut self, e: &Expr) -> Id {
        expr(&mut self.graph, &self.scope, e, self.cx)
    }

    fn positive(&mut self, e: &Expr, what: &str) -> f64 {
        positive(&mut self.graph, &self.scope, e, self.cx, what)
    }

    /// Brings the signals x_i and the parameters θ_j into scope, as Signal(i) and Param(j).
    fn variables(&mut self, signals: &[Ident], params: &[ast::ParamDecl]) {
        for (i, s) in signals.iter().enumerate() {
            let v = Resolved::Var(Var::Signal(i as u16));
            self.scope.names.insert(s.to_string(), v);
        }
        for (j, p) in params.iter().enumerate() {
            let v = Resolved::Var(Var::Param(j as u16));
            self.scope.names.insert(p.name.to_string(), v);
        }
    }

    /// The `const`s, each a number in scope for the ones after it (a wrong one as the stand-in,
    /// [`poison`]).
    fn consts(&mut self, consts: &[(Ident, Expr)]) {
        for (name, value) in consts {
            let id = match number_node(&mut self.graph, &self.scope, value, self.cx, "a constant") {
                Some((id, _)) => id,
                None => poison(&mut self.graph),
            };
            self.scope
                .names
                .insert(name.to_string(), Resolved::Const(id));
        }
    }

    /// The error item of ė = −k·e + φ₀(x, e) + f + u: e in scope, the rate k > 0 of eq. (33)
    /// and the known part φ₀ (0 when not given). Without one lowering stops: `None`.
    fn error_item(&mut self, name: &Ident, decl: Option<ErrorDecl>) -> Option<ErrorItem> {
        let Some((error, rate, known, input)) = decl else {
            self.cx.error(
                name.span(),
                "missing `error e: rate k, known φ₀;`: the error variable of ė = −k·e + φ₀ + f + u",
            );
            return None;
        };
        self.scope
            .names
            .insert(error.to_string(), Resolved::Var(Var::Error));
        let rate = self.positive(&rate, "the rate k");
        let known = match &known {
            Some(k) => self.expr(k),
            None => self.graph.constant(0.0),
        };
        let input = input.map(|b| (self.expr(&b), b.span()));
        Some((error, rate, known, input))
    }

    /// The parameters θ_j, each with its range Θ_j ([`crate::model::range::lower`]) and its
    /// reference point θ₀_j ([`Reference::lower`]).
    fn params(&mut self, decls: &[ast::ParamDecl]) -> (Vec<Param>, Vec<Reference>) {
        decls
            .iter()
            .map(|p| {
                let (graph, scope) = (&mut self.graph, &self.scope);
                let range = crate::model::range::lower(graph, scope, &p.range, &p.name, self.cx);
                let reference = Reference::lower(graph, scope, p, &range, self.cx);
                (param(graph, scope, p, range, self.cx), reference)
            })
            .unzip()
    }

    /// The law item: σ = sgn(e) (`sign`, eq. 9–10) or σ = sat(e/ε) with the boundary layer
    /// ε > 0 (`smooth(eps = ε)`, eq. 12–15). A controller needs one.
    fn law(&mut self, name: &Ident, decl: Option<&LawDecl>) -> LawKind {
        let Some((kind, eps)) = decl else {
            self.cx
                .error(name.span(), "missing `law sign;` or `law smooth(eps = …);`");
            return LawKind::Sign;
        };
        match (kind.to_string().as_str(), eps) {
            (kw::SIGN, None) => LawKind::Sign,
            (kw::SIGN, Some(e)) => {
                self.cx.error(
                    e.span(),
                    "the sign law has no ε; write `law smooth(eps = …)` for a boundary layer",
                );
                LawKind::Sign
            }
            (kw::SMOOTH, Some(e)) => LawKind::Smooth {
                eps: self.positive(e, "ε"),
            },
            (kw::SMOOTH, None) => {
                self.cx.error(
                    kind.span(),
                    "the smooth law needs its boundary layer: `smooth(eps = 0.05)`",
                );
                LawKind::Smooth { eps: 1.0 }
            }
            (other, _) => {
                self.cx.error(
                    kind.span(),
                    format!(
                        "unknown law `{other}`; expected `sign` or `smooth(eps = …)`{}",
                        crate::diag::suggest(other, [kw::SIGN, kw::SMOOTH])
                            .map(|n| format!("; did you mean `{n}`?"))
                            .unwrap_or_default()
                    ),
                );
                LawKind::Sign
            }
        }
    }

    /// The uncertainty terms f_i, whose sum is f; a controller needs at least one.
    fn terms(&mut self, decls: &[ast::TermDecl], name: &Ident) -> Vec<Term> {
        let mut labels = BTreeSet::new();
        let terms: Vec<Term> = decls
            .iter()
            .enumerate()
            .map(|(i, t)| self.term(i, t, &mut labels))
            .collect();
        if terms.is_empty() {
            self.cx.error(
                name.span(),
                "no uncertainty term: add `linear …;`, `lipschitz …;` or `product …;`",
            );
        }
        terms
    }

    /// The `i`-th term: its label ([`label`]), the gain of its own estimates, its expressions
    /// by kind.
    fn term(&mut self, i: usize, t: &ast::TermDecl, labels: &mut BTreeSet<String>) -> Term {
        let label = label(t, i, labels, self.cx);
        let gain = gain(&mut self.graph, &self.scope, t.gain.as_ref(), self.cx);
        let expr_span = match &t.kind {
            TermKind::Linear(f) | TermKind::Lipschitz(f, _) => f.span(),
            TermKind::Product(p) => p.g_span,
        };
        let kind = match &t.kind {
            TermKind::Linear(f) => self.linear(f),
            TermKind::Lipschitz(f, bounds) => self.lipschitz(f, bounds.as_ref()),
            TermKind::Product(p) => self.product(p),
        };
        Term {
            label,
            labeled: t.label.is_some(),
            label_span: t.label.as_ref().map_or(t.kw.span(), |l| l.span()),
            span: t.kw.span(),
            expr_span,
            gain,
            kind,
        }
    }

    /// A linear term θᵀφ(x) as its f; [`crate::model::check`] finds φ_j = ∂f/∂θ_j.
    fn linear(&mut self, f: &Expr) -> TermModel {
        TermModel::Linear {
            f: self.expr(f),
            phi: Vec::new(),
        }
    }

    /// A Lipschitz term f(x, θ) (Assumption 2, eq. 3) with its bound map {θ_j: L_j(x)}, or
    /// none: the bounds are then derived.
    fn lipschitz(&mut self, f: &Expr, bounds: Option<&BoundMap>) -> TermModel {
        let fid = self.expr(f);
        let bounds = bounds.map(|b| bound_map(&mut self.graph, &self.scope, b, self.cx));
        TermModel::Lipschitz {
            f: fid,
            derived: bounds.is_none(),
            bounds: bounds.unwrap_or_default(),
            f_span: f.span(),
        }
    }

    /// A product term g(x, θ)·h(x, θ) (Assumption 3, eq. 36–37): g and h of one length, one
    /// bound map per component (or none: [`crate::model::check`] derives them), Remark 2's ḡ and h̄.
    fn product(&mut self, p: &ast::Product) -> TermModel {
        let (g, h) = product_components(&mut self.graph, &self.scope, p, self.cx);
        product_lengths(p, self.cx);
        let derived = p.g_bounds.is_none();
        let (g_bounds, h_bounds) = match (&p.g_bounds, &p.h_bounds) {
            (Some(gb), Some(hb)) => (
                self.component_bounds(gb, g.len(), "g"),
                self.component_bounds(hb, h.len(), "h"),
            ),
            _ => (vec![Vec::new(); g.len()], vec![Vec::new(); h.len()]),
        };
        let gbar = p.gbar.as_ref().map(|e| self.expr(e));
        let hbar = p.hbar.as_ref().map(|e| self.expr(e));
        let spans = |b: &Option<(Span, Vec<BoundMap>)>| {
            b.as_ref()
                .map_or_else(Vec::new, |(_, l)| l.iter().map(|m| m.span).collect())
        };
        TermModel::Product {
            g,
            h,
            g_bounds,
            h_bounds,
            map_spans: [spans(&p.g_bounds), spans(&p.h_bounds)],
            gbar,
            hbar,
            derived,
        }
    }

    /// The declared bounds L_kj(x) of g's (or h's) `n` components: one map per component.
    fn component_bounds(
        &mut self,
        (span, list): &(Span, Vec<BoundMap>),
        n: usize,
        which: &str,
    ) -> Vec<Vec<Bound>> {
        if list.len() != n && n > 0 {
            self.cx.error(*span, format!("{which} has {n} components but {} bound maps are given: one `{{θ_j: L_kj(x)}}` per component", list.len()));
        }
        bound_maps(&mut self.graph, &self.scope, list, self.cx)
    }

    /// The plant block, to simulate and to check the error dynamics against.
    fn plant(
        &mut self,
        p: &ast::PlantDecl,
        signals: &[Ident],
        params: &[Param],
    ) -> crate::model::plant::Plant {
        crate::model::plant::lower(p, &self.scope, signals, params, &mut self.graph, self.cx)
    }

    /// The signals' declared domains; `None`: all of ℝ (none declared, or a wrong one).
    fn domains(&mut self, decls: &[Option<DomainDecl>]) -> Vec<Option<(End, End)>> {
        decls.iter().map(|d| self.domain(d.as_ref()?)).collect()
    }

    /// A domain lo ≤ x_i ≤ hi, each end enclosed by f64s ([`End`]); an empty one is an error.
    fn domain(&mut self, (span, lo, hi): &DomainDecl) -> Option<(End, End)> {
        let lo = self.domain_end(lo)?;
        let hi = self.domain_end(hi)?;
        if lo.above < hi.below {
            return Some((lo, hi));
        }
        self.cx.error(
            *span,
            format!(
                "an empty domain [{}, {}]: the lower end must be below the upper",
                lo.below, hi.above
            ),
        );
        None
    }

    /// `limit u in [lo, hi]`: an actuator range, its f64 ends inside the real ones (the
    /// actuator must be able to give every clipped u), containing 0.
    fn limit(&mut self, decl: &DomainDecl) -> Option<(f64, f64)> {
        let (lo, hi) = self.domain(decl)?;
        if lo.above > 0.0 || hi.below < 0.0 {
            self.cx.error(
                decl.0,
                "the actuator range must contain u = 0 (the law's u is 0 where nothing is to be done)",
            );
            return None;
        }
        Some((lo.above, hi.below))
    }

    fn domain_end(&mut self, e: &Expr) -> Option<End> {
        End::lower(
            &mut self.graph,
            &self.scope,
            e,
            false,
            self.cx,
            "a domain end",
        )
    }
}

/// A term's label: as written (two terms with one label are an error), else the first three
/// letters of its keyword and its index, such as `lin0` or `pro2`.
fn label(t: &ast::TermDecl, i: usize, labels: &mut BTreeSet<String>, cx: &mut Ctxt) -> String {
    let label = t.label.as_ref().map_or_else(
        || format!("{}{i}", &t.kw.to_string()[..3]),
        |l| l.to_string(),
    );
    if let Some(l) = &t.label
        && !labels.insert(label.clone())
    {
        cx.error(
            l.span(),
            format!("the label `{label}` names two terms; labels must be unique"),
        );
    }
    label
}

/// The real item's type: f64 or f32 for the emitted code.
pub(crate) fn real_type(t: &Ident, cx: &mut Ctxt) -> Real {
    match t.to_string().as_str() {
        "f64" => Real::F64,
        "f32" => Real::F32,
        other => {
            cx.error(
                t.span(),
                format!("unknown real type `{other}`; expected `f32` or `f64`"),
            );
            Real::F64
        }
    }
}

/// One part of every declared domain's ends, such as their nodes.
fn map_ends<T>(ends: &[Option<(End, End)>], part: impl Fn(End, End) -> T) -> Vec<Option<T>> {
    ends.iter()
        .map(|d| d.map(|(lo, hi)| part(lo, hi)))
        .collect()
}

/// The estimator item's kind: one estimate per parameter (`full`, Theorem 1) or one per term
/// (`scalar`, Theorem 2); `None` (reported) for another word.
pub(crate) fn estimator_kind(k: &Ident, cx: &mut Ctxt) -> Option<EstimatorKind> {
    match k.to_string().as_str() {
        kw::FULL => Some(EstimatorKind::Full),
        kw::SCALAR => Some(EstimatorKind::Scalar),
        other => {
            cx.error(
                k.span(),
                format!("unknown estimator `{other}`; expected `full` or `scalar`"),
            );
            None
        }
    }
}

/// A parameter θ_j with its range Θ_j (lowered by the caller), the initial value of its own
/// estimate (0 when not given) and its adaptation gain.
pub(crate) fn param(
    graph: &mut Graph,
    scope: &Scope,
    p: &ast::ParamDecl,
    range: Range,
    cx: &mut Ctxt,
) -> Param {
    let init = p
        .init
        .as_ref()
        .and_then(|e| number(graph, scope, e, cx, "an initial estimate"))
        .unwrap_or(0.0);
    Param {
        name: p.name.clone(),
        range,
        init,
        gain: gain(graph, scope, p.gain.as_ref(), cx),
    }
}

/// An adaptation gain: a number > 0, 1 when not given.
pub(crate) fn gain(graph: &mut Graph, scope: &Scope, e: Option<&Expr>, cx: &mut Ctxt) -> f64 {
    e.map_or(1.0, |e| positive(graph, scope, e, cx, "a gain"))
}

/// A product's components g (negated for `-[…] * […]`) and h, as written.
pub(crate) fn product_components(
    graph: &mut Graph,
    scope: &Scope,
    p: &ast::Product,
    cx: &mut Ctxt,
) -> (Vec<Id>, Vec<Id>) {
    let mut g: Vec<Id> = p.g.iter().map(|e| expr(graph, scope, e, cx)).collect();
    if p.minus.is_some() {
        g = g.into_iter().map(|c| graph.neg(c)).collect();
    }
    let h = p.h.iter().map(|e| expr(graph, scope, e, cx)).collect();
    (g, h)
}

/// Reports a product whose g and h are empty or of different lengths.
pub(crate) fn product_lengths(p: &ast::Product, cx: &mut Ctxt) {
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
}

/// The bounds of each of a list of bound maps (see [`bound_map`]).
pub(crate) fn bound_maps(
    graph: &mut Graph,
    scope: &Scope,
    list: &[BoundMap],
    cx: &mut Ctxt,
) -> Vec<Vec<Bound>> {
    list.iter()
        .map(|b| bound_map(graph, scope, b, cx))
        .collect()
}

/// The bounds of one map {θ_j: L_j(x), …}: a name that is not a parameter, or a parameter
/// given twice, is an error.
pub(crate) fn bound_map(
    graph: &mut Graph,
    scope: &Scope,
    map: &ast::BoundMap,
    cx: &mut Ctxt,
) -> Vec<Bound> {
    let mut out: Vec<Bound> = Vec::new();
    for (name, e) in &map.entries {
        let id = expr(graph, scope, e, cx);
        match scope.names.get(&name.to_string()) {
            Some(Resolved::Var(Var::Param(j))) => {
                if out.iter().any(|b| b.param == *j) {
                    cx.error(name.span(), format!("two bounds for `{name}` in one map"));
                }
                out.push(Bound { param: *j, expr: id, span: name.span(), derived: false });
            }
            Some(_) => cx.error(
                name.span(),
                format!("`{name}` is not a parameter; a bound map gives L_j(x) per parameter θ_j, like `{{fc: 1}}`"),
            ),
            None => {
                unknown_name(scope, name, cx, "parameter");
                // Take the likely intended parameter, so its bound is not also reported missing.
                let guess = suggest(&name.to_string(), scope.names.keys().map(String::as_str));
                if let Some(Resolved::Var(Var::Param(j))) = guess.and_then(|g| scope.names.get(g)) {
                    out.push(Bound { param: *j, expr: id, span: name.span(), derived: false });
                }
            }
        }
    }
    out
}

fn unknown_name(scope: &Scope, name: &Ident, cx: &mut Ctxt, what: &str) {
    let n = name.to_string();
    if n == "t" || n == "u" {
        let (which, how) = if n == "t" {
            (
                "the time t",
                "a reference r(t) enters the controller as a signal: write `signal rd = …(t);` in the plant block and list `rd` in `signals`",
            )
        } else {
            (
                "the input u",
                "the law is what computes u; the error dynamics take it through `input b(x)`",
            )
        };
        cx.error(
            name.span(),
            format!("unknown {what} `{n}`: {which} is a name of the plant block only\nhelp: {how}"),
        );
        return;
    }
    let hint = suggest(&n, scope.names.keys().map(String::as_str))
        .map(|s| format!("; did you mean `{s}`?"))
        .unwrap_or_else(|| {
            let mut known: Vec<_> = scope
                .names
                .keys()
                .filter(|k| *k != "pi")
                .map(String::as_str)
                .collect();
            known.sort();
            format!("; declared names are: {}", known.join(", "))
        });
    cx.error(name.span(), format!("unknown {what} `{n}`{hint}"));
}

pub(crate) fn number(
    graph: &mut Graph,
    scope: &Scope,
    e: &Expr,
    cx: &mut Ctxt,
    what: &str,
) -> Option<f64> {
    number_node(graph, scope, e, cx, what).map(|(_, v)| v)
}

/// A number, with the node it lowered to (a folded constant, or an expression of constants
/// such as `exp(1)`), or an error at `e`.
pub(crate) fn number_node(
    graph: &mut Graph,
    scope: &Scope,
    e: &Expr,
    cx: &mut Ctxt,
    what: &str,
) -> Option<(Id, f64)> {
    let before = cx.error_count();
    let id = expr(graph, scope, e, cx);
    match constant_value(graph, id) {
        Some(v) if v.is_finite() => Some((id, v)),
        // The expression's own error (a non-finite constant, an unknown name) says it.
        _ if cx.error_count() > before => None,
        _ => {
            cx.error(
                e.span(),
                format!("{what} must be a number (literals and constants only)"),
            );
            None
        }
    }
}

pub(crate) fn positive(
    graph: &mut Graph,
    scope: &Scope,
    e: &Expr,
    cx: &mut Ctxt,
    what: &str,
) -> f64 {
    match number(graph, scope, e, cx, what) {
        Some(v) if v > 0.0 => v,
        Some(v) => {
            cx.error(e.span(), format!("{what} must be > 0, found {v}"));
            1.0
        }
        None => 1.0,
    }
}

/// The f64 value of an expression free of variables (a literal, a `const`, `pi / 6`).
fn constant_value(graph: &Graph, id: Id) -> Option<f64> {
    (!graph.depends_on(id, |_| true)).then(|| eval(graph, id, &Env::default()))
}

/// The spec's functions: one argument for [`Fun`]s, two for min and max.
enum Callee {
    Unary(Fun),
    Min,
    Max,
}

const FUNCTIONS: [&str; 10] = [
    "exp", "ln", "sqrt", "sin", "cos", "tanh", "abs", "sgn", "min", "max",
];

fn call(graph: &mut Graph, name: &Ident, ids: Vec<Id>, cx: &mut Ctxt) -> Id {
    let fname = name.to_string();
    let callee = match fname.as_str() {
        "min" => Some(Callee::Min),
        "max" => Some(Callee::Max),
        other => Fun::from_name(other).map(Callee::Unary),
    };
    let Some(callee) = callee else {
        let hint = suggest(&fname, FUNCTIONS)
            .map(|s| format!("did you mean `{s}`? "))
            .unwrap_or_default();
        cx.error(
            name.span(),
            format!(
                "unknown function `{fname}`; {hint}functions are {}",
                FUNCTIONS.join(", ")
            ),
        );
        return ids
            .into_iter()
            .fold(poison(graph), |acc, a| graph.mul(acc, a));
    };
    let arity = if matches!(callee, Callee::Unary(_)) {
        1
    } else {
        2
    };
    if ids.len() != arity {
        let plural = if arity == 1 { "" } else { "s" };
        cx.error(
            name.span(),
            format!(
                "`{fname}` takes {arity} argument{plural}, found {}",
                ids.len()
            ),
        );
        return ids
            .into_iter()
            .fold(poison(graph), |acc, a| graph.mul(acc, a));
    }
    match callee {
        Callee::Unary(f) => graph.call(f, ids[0]),
        Callee::Min => graph.min(ids[0], ids[1]),
        Callee::Max => graph.max(ids[0], ids[1]),
    }
}

/// The stand-in for an expression already reported as wrong: NaN, which no simplification
/// removes, so the parameters around it still count as used and no second error follows.
fn poison(graph: &mut Graph) -> Id {
    graph.constant(f64::NAN)
}

pub(crate) fn expr(graph: &mut Graph, scope: &Scope, e: &Expr, cx: &mut Ctxt) -> Id {
    let id = lower_expr(graph, scope, e, cx);
    finite_constant(graph, id, e, cx)
}

/// The f64 value of a node whose operands are all constants (a constant the IR could not fold
/// exactly, such as exp(800) or 0/0), if it is one.
fn constant_node_value(graph: &Graph, id: Id) -> Option<f64> {
    let node = graph.node(id);
    if let Node::Const(k) = node {
        return Some(graph.constant_at(k).value);
    }
    let mut operands = node.children().peekable();
    operands.peek()?;
    // An evaluation: the question is what emitted f64 code would compute.
    let vals: Option<Vec<f64>> = operands.map(|c| graph.as_const(c)).collect();
    let v = vals?;
    Some(match node {
        Node::Add(..) => v[0] + v[1],
        Node::Mul(..) => v[0] * v[1],
        Node::Div(..) => v[0] / v[1],
        Node::Min(..) => v[0].min(v[1]),
        Node::Max(..) => v[0].max(v[1]),
        Node::Select(..) => {
            if v[0] <= 0.0 {
                v[1]
            } else {
                v[2]
            }
        }
        Node::Neg(_) => -v[0],
        Node::Powi(_, n) => v[0].powi(n),
        Node::Call(f, _) => f.apply(v[0]),
        Node::Const(_) | Node::Var(_) => return None,
    })
}

/// Reports a constant expression whose f64 value is not finite (1e200 * 1e200, exp(800),
/// 0/0) at its token: emitted code could not hold it. The reported part becomes the stand-in,
/// so the enclosing expression is not reported again.
fn finite_constant(graph: &mut Graph, id: Id, e: &Expr, cx: &mut Ctxt) -> Id {
    // An operand already reported (an unknown name, a constant out of range) is not reported
    // again through every expression around it.
    if graph.node(id).children().any(|c| graph.is_poison(c)) {
        return id;
    }
    match constant_node_value(graph, id) {
        Some(v) if v.is_nan() && matches!(graph.node(id), Node::Const(_)) => id,
        Some(v) if !v.is_finite() => {
            cx.error(
                e.span(),
                format!("this constant expression is {v} in f64: emitted code cannot hold it; numbers and their combinations must stay within ±1.7976931348623157e308 and be defined"),
            );
            poison(graph)
        }
        _ => id,
    }
}

/// Chains longer than this are lowered without recursion and built by [`Graph::sum`] or
/// [`Graph::product`] as balanced trees; shorter ones keep the grouping of the text.
const LONG_CHAIN: usize = crate::ir::BALANCE_ABOVE;

/// The operands of a left-nested chain of one kind (`a + b − c`: additive, `a * b / c`:
/// multiplicative), first to last, each with whether it is subtracted (or divided by). Found by
/// a loop down the left spine, so a chain of any length costs no recursion.
fn chain(e: &Expr) -> Vec<(bool, &Expr)> {
    let additive = matches!(e, Expr::Bin(BinOp::Add | BinOp::Sub, ..));
    let mut out = Vec::new();
    let mut cur = e;
    loop {
        match cur {
            Expr::Bin(op @ (BinOp::Add | BinOp::Sub), _, a, b) if additive => {
                out.push((*op == BinOp::Sub, &**b));
                cur = a;
            }
            Expr::Bin(op @ (BinOp::Mul | BinOp::Div), _, a, b) if !additive => {
                out.push((*op == BinOp::Div, &**b));
                cur = a;
            }
            _ => {
                out.push((false, cur));
                break;
            }
        }
    }
    out.reverse();
    out
}

/// A long chain as a balanced sum or product of its lowered operands; a product with divisors,
/// `a * b / c / d`, as the balanced product of the factors over that of the divisors.
fn lower_chain(graph: &mut Graph, scope: &Scope, e: &Expr, cx: &mut Ctxt) -> Id {
    let additive = matches!(e, Expr::Bin(BinOp::Add | BinOp::Sub, ..));
    if additive {
        let ids: Vec<Id> = chain(e)
            .into_iter()
            .map(|(minus, x)| {
                let id = expr(graph, scope, x, cx);
                if minus { graph.neg(id) } else { id }
            })
            .collect();
        return graph.sum(ids);
    }
    let (mut factors, mut divisors) = (Vec::new(), Vec::new());
    for (divided, x) in chain(e) {
        let id = expr(graph, scope, x, cx);
        if divided { &mut divisors } else { &mut factors }.push(id);
    }
    let num = graph.product(factors);
    if divisors.is_empty() {
        return num;
    }
    let den = graph.product(divisors);
    // Over a constant, a product by its reciprocal, so constants still fold together.
    let one = graph.constant(1.0);
    let inverse = graph.div(one, den);
    if graph.is_const(inverse) {
        graph.mul(num, inverse)
    } else {
        graph.div(num, den)
    }
}

fn lower_expr(graph: &mut Graph, scope: &Scope, e: &Expr, cx: &mut Ctxt) -> Id {
    match e {
        Expr::Num(q, _) => graph.rational((**q).clone()),
        Expr::Name(id) => match scope.names.get(&id.to_string()) {
            Some(Resolved::Var(v)) => graph.var(*v),
            Some(Resolved::Pi) => graph.pi(),
            Some(Resolved::Const(c)) => *c,
            None => {
                unknown_name(scope, id, cx, "name");
                poison(graph)
            }
        },
        Expr::Neg(_, a) => {
            let a = expr(graph, scope, a, cx);
            graph.neg(a)
        }
        Expr::Bin(..) if chain(e).len() > LONG_CHAIN => lower_chain(graph, scope, e, cx),
        Expr::Bin(op, _, a, b) => {
            let (a, b) = (expr(graph, scope, a, cx), expr(graph, scope, b, cx));
            match op {
                BinOp::Add => graph.add(a, b),
                BinOp::Sub => graph.sub(a, b),
                BinOp::Mul => graph.mul(a, b),
                BinOp::Div => graph.div(a, b),
            }
        }
        Expr::Pow(a, n, _) => {
            let a = expr(graph, scope, a, cx);
            graph.powi(a, *n)
        }
        Expr::Call(name, args) => {
            let ids: Vec<Id> = args.iter().map(|a| expr(graph, scope, a, cx)).collect();
            call(graph, name, ids, cx)
        }
    }
}
