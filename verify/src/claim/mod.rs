//! What is checked: each declared bound as a claim lhs ≤ rhs over the signals, e and θ (and a
//! second copy θ̄ for two-point forms), built in the spec's own IR; a claim marked
//! [`Claim::strict`] states lhs < rhs instead, and every decider honours the mark.
//!
//! In the claims' graph, parameter j is `Param(j)` (θ_j) and `Param(P + j)` (θ̄_j), P the
//! number of parameters.

pub mod backstep;
pub mod robot;
pub mod side;

use lac_generator::Compiled;
use lac_generator::ir::diff::derivative;
use lac_generator::ir::{Fun, Graph, Id, Var};
use lac_generator::model::range::Range;
use lac_generator::model::{Bound, Model, Param, Reference, TermModel, claim_ranges};

pub use crate::claim::robot::robot_claims;

/// 1-based line and column of a bound in its spec text.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Location {
    /// Line.
    pub line: usize,
    /// Column.
    pub column: usize,
}

/// How a claim is stated for the prover.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Form {
    /// ∀x, ξ ∈ Θ: |∂f/∂θ_j(x, ξ)| ≤ L_j(x), which implies the two-point bound on convex Θ.
    Derivative,
    /// The inequality itself, with θ and θ̄.
    TwoPoint,
}

/// One inequality to prove or refute.
#[derive(Clone, Debug)]
pub struct Claim {
    /// `term.param`, `term.g[k].param`, `term: θ = 0`, `term: (62)`, ….
    pub name: String,
    /// The inequality in words, as checked.
    pub what: String,
    /// Where the bound was declared.
    pub at: Location,
    /// The form given to the prover.
    pub form: Form,
    /// Prove lhs ≤ rhs …
    pub lhs: Id,
    /// … everywhere in the domain.
    pub rhs: Id,
    /// The two-point statement of the same claim, for the falsifier and for re-checking a
    /// prover's counterexample.
    pub falsify: (Id, Id),
    /// The parameter a coordinate claim moves (θ̄ differs from θ there only).
    pub param: Option<u16>,
    /// Parameters that have a θ̄ copy in `falsify` (all of them for whole-term claims).
    pub moved: Vec<u16>,
    /// For the derivative form: the conditions (each lhs ≤ rhs) under which f is continuous in
    /// θ_j, which must be proved before the form may stand for the two-point bound
    /// ([`crate::claim::side`]); otherwise the prover takes `falsify`.
    pub side: Vec<(Id, Id)>,
    /// Whether the claim is strict, lhs < rhs (for `falsify` too), rather than lhs ≤ rhs: z3
    /// refutes lhs ≥ rhs, intervals discharge a box only with lhs.hi < rhs.lo, and a
    /// counterexample needs lhs ≥ rhs for the exact reals. False for every bound.
    pub strict: bool,
}

impl Claim {
    /// The claim's relation, `<` or `≤`.
    pub fn relation(&self) -> &'static str {
        if self.strict { "<" } else { "≤" }
    }

    /// What a counterexample shows, the negated relation: `≥` or `>`.
    pub fn violation(&self) -> &'static str {
        if self.strict { "≥" } else { ">" }
    }
}

/// A parameter of the claims: its name and Θ⁰_j, the closed hull of its declared range and its
/// reference point θ₀_j ([`Range::with_zero`] where θ₀_j = 0, else Θ_j's closure), where both
/// θ_j and θ̄_j range.
#[derive(Clone, Debug)]
pub struct ParamDomain {
    /// The parameter's name.
    pub name: String,
    /// Θ⁰_j.
    pub range: Range,
    /// Θ_j as declared.
    pub declared: Range,
    /// θ₀_j, the point the laws compare f with.
    pub reference: Reference,
}

impl ParamDomain {
    /// Θ⁰_j of a declared range about θ₀_j = 0, its ends added to `graph`.
    pub fn new(name: String, declared: &Range, graph: &mut Graph) -> ParamDomain {
        let reference = Reference {
            id: graph.constant(0.0),
            value: 0.0,
            nonneg: declared.nonneg(),
            zero: true,
        };
        ParamDomain {
            name,
            range: declared.with_zero(graph),
            declared: *declared,
            reference,
        }
    }

    /// Θ⁰ of each parameter about θ₀ = 0, their ends added to `graph` (a robot's parameters).
    pub fn of(params: &[Param], graph: &mut Graph) -> Vec<ParamDomain> {
        params
            .iter()
            .map(|p| ParamDomain::new(p.name.to_string(), &p.range, graph))
            .collect()
    }

    /// Θ⁰ of each parameter of a controller about its reference point θ₀_j.
    pub fn of_model(model: &Model, graph: &mut Graph) -> Vec<ParamDomain> {
        let ranges = claim_ranges(&model.params, &model.references, graph);
        model
            .params
            .iter()
            .zip(ranges)
            .zip(&model.references)
            .map(|((p, range), r)| ParamDomain {
                name: p.name.to_string(),
                range,
                declared: p.range,
                reference: *r,
            })
            .collect()
    }

    /// δ_j = θ_j − θ₀_j ≥ 0 throughout (θ_j ≥ 0 where θ₀_j = 0).
    pub fn nonneg(&self) -> bool {
        self.reference.nonneg
    }

    /// `t` brought into Θ⁰_j ([`Range::fold`]).
    pub fn fold(&self, t: f64) -> f64 {
        self.range.fold(t)
    }

    /// Θ⁰_j's f64 ends inside it, when both are finite.
    pub fn bounded(&self) -> Option<(f64, f64)> {
        self.range.bounded()
    }

    /// Whether the f64 `t` lies in Θ⁰_j.
    pub fn admits(&self, t: f64) -> bool {
        self.range.admits(t)
    }
}

/// The claims of one spec, with the graph they live in.
pub struct Problem {
    /// The spec's graph, extended with the claims.
    pub graph: Graph,
    /// Signal names.
    pub signals: Vec<String>,
    /// Declared signal domains [lo, hi] (`None`: all of ℝ), where the claims must hold, with
    /// f64 ends inside the real ones: where the falsifier samples and counterexamples lie.
    pub domains: Vec<Option<(f64, f64)>>,
    /// The same with f64 ends outside the real ones: what interval proofs cover.
    pub domains_outer: Vec<Option<(f64, f64)>>,
    /// The ends as nodes of `graph` (exact for z3), where the spec wrote them.
    pub domain_ends: Vec<Option<(Id, Id)>>,
    /// The error's name.
    pub error: String,
    /// Each parameter with the range the claims cover.
    pub params: Vec<ParamDomain>,
    /// Every claim, declared bounds first.
    pub claims: Vec<Claim>,
}

impl Problem {
    /// The number of parameters P (the graph has 2P parameter variables).
    pub fn p(&self) -> u16 {
        self.params.len() as u16
    }

    /// θ̄_j.
    pub fn bar(&self, j: u16) -> Var {
        Var::Param(self.p() + j)
    }
}

pub(crate) fn location(span: proc_macro2::Span) -> Location {
    let s = span.start();
    Location {
        line: s.line,
        column: s.column + 1,
    }
}

/// Builds every claim of a compiled spec: each declared (or derived) bound per parameter and
/// component; per Lipschitz term the bound at θ = 0 that the Lyapunov proof uses; per product
/// term Lemma 4/5's (62) with the law's own weights.
pub fn claims(compiled: &Compiled) -> Problem {
    let model = &compiled.model;
    let mut graph = model.graph.clone();
    let params = ParamDomain::of_model(model, &mut graph);
    let mut pb = Problem {
        graph,
        signals: model.signals.iter().map(|s| s.to_string()).collect(),
        domains: model.domains.clone(),
        domains_outer: model.domains_outer.clone(),
        domain_ends: model.domain_ends.clone(),
        error: model.error.to_string(),
        params,
        claims: Vec::new(),
    };
    for (t, term) in model.terms.iter().enumerate() {
        let label = &term.label;
        match &term.kind {
            TermModel::Linear { .. } => {}
            TermModel::Lipschitz { f, bounds, .. } => {
                for b in bounds {
                    let name = format!("{label}.{}", pb.params[b.param as usize].name);
                    let claim = coordinate(&mut pb, *f, b, name, "f");
                    pb.claims.push(claim);
                }
                let at = location(term.expr_span);
                let defined = defined_at_zero(&mut pb, *f, label, at);
                pb.claims.extend(defined);
                let claim = at_zero(&mut pb, *f, bounds, label, at);
                pb.claims.push(claim);
            }
            TermModel::Product {
                g,
                h,
                g_bounds,
                h_bounds,
                gbar,
                hbar,
                ..
            } => {
                for (which, comps, maps) in [("g", g, g_bounds), ("h", h, h_bounds)] {
                    for (k, (c, m)) in comps.iter().zip(maps).enumerate() {
                        for b in m {
                            let name = format!(
                                "{label}.{which}[{k}].{}",
                                pb.params[b.param as usize].name
                            );
                            let claim = coordinate(&mut pb, *c, b, name, &format!("{which}[{k}]"));
                            pb.claims.push(claim);
                        }
                    }
                }
                let at = location(term.expr_span);
                let f = product_f(&mut pb.graph, g, h);
                let defined = defined_at_zero(&mut pb, f, label, at);
                pb.claims.extend(defined);
                // Remark 2's bounds are of g(x, θ₀) and h(x, θ₀): the components at θ₀.
                let (g0, h0): (Vec<Id>, Vec<Id>) = (
                    g.iter().map(|&c| at_reference(&mut pb, c)).collect(),
                    h.iter().map(|&c| at_reference(&mut pb, c)).collect(),
                );
                let bars = crate::claim::robot::remark2(&mut pb, &g0, &h0, *gbar, *hbar, label, at);
                pb.claims.extend(bars);
                if let Some(w) = compiled.law.products.iter().find(|w| w.term == t) {
                    let claim = lemma5(&mut pb, f, w.w1, w.w2, label, location(term.expr_span));
                    pb.claims.push(claim);
                }
            }
        }
    }
    if let Some((b, span)) = model.input {
        let claim = input_sign(&mut pb, b, location(span));
        pb.claims.push(claim);
    }
    pb
}

/// The input gain keeps its sign: b(x) > 0 (or < 0, as at the domains' midpoints), strictly,
/// everywhere — u divides by it, and ė = … + b(x)·u needs it nonzero.
pub(crate) fn input_sign(pb: &mut Problem, b: Id, at: Location) -> Claim {
    let mid: Vec<f64> = pb
        .domains
        .iter()
        .map(|d| d.map_or(0.0, |(lo, hi)| lo + (hi - lo) / 2.0))
        .collect();
    let env = lac_generator::ir::eval::Env {
        signals: &mid,
        ..Default::default()
    };
    let zero = pb.graph.constant(0.0);
    if lac_generator::ir::eval::eval(&pb.graph, b, &env) < 0.0 {
        plain_strict("input: b(x) < 0".into(), "b(x) < 0".into(), at, b, zero)
    } else {
        plain_strict("input: b(x) > 0".into(), "0 < b(x)".into(), at, zero, b)
    }
}

fn product_f(g: &mut Graph, gs: &[Id], hs: &[Id]) -> Id {
    let prods: Vec<Id> = gs.iter().zip(hs).map(|(&a, &b)| g.mul(a, b)).collect();
    g.sum(prods)
}

/// |f(x, θ̄) − f(x, θ)| ≤ L(x)·|θ̄_j − θ_j| for θ̄ = θ + Δ·e_j (Assumption 2 per parameter).
pub fn coordinate(pb: &mut Problem, f: Id, b: &Bound, name: String, fname: &str) -> Claim {
    let j = b.param;
    let bar = pb.bar(j);
    let g = &mut pb.graph;
    let fbar = g.substitute(f, &mut |g, v| (v == Var::Param(j)).then(|| g.var(bar)));
    let diff = g.sub(fbar, f);
    let two_lhs = g.call(Fun::Abs, diff);
    let th = g.var(Var::Param(j));
    let thb = g.var(bar);
    let dth = g.sub(thb, th);
    let adth = g.call(Fun::Abs, dth);
    let two_rhs = g.mul(b.expr, adth);
    let pname = pb.params[j as usize].name.clone();
    let (form, lhs, rhs, what, side) = match derivative(&mut pb.graph, f, Var::Param(j)) {
        Ok(d) => {
            let ad = pb.graph.call(Fun::Abs, d);
            let side = side::conditions(&mut pb.graph, f, Some(Var::Param(j)))
                .into_iter()
                .map(|(kind, c)| {
                    let cond = side::condition(&mut pb.graph, kind, c);
                    (cond.lhs, cond.rhs)
                })
                .collect();
            let what = format!("|∂{fname}/∂{pname}| ≤ L");
            (Form::Derivative, ad, b.expr, what, side)
        }
        Err(_) => {
            let what = format!("|Δ{fname}| ≤ L·|Δ{pname}|");
            (Form::TwoPoint, two_lhs, two_rhs, what, Vec::new())
        }
    };
    Claim {
        name,
        what,
        at: location(b.span),
        form,
        lhs,
        rhs,
        falsify: (two_lhs, two_rhs),
        param: Some(j),
        moved: vec![j],
        side,
        strict: false,
    }
}

/// The claim's two-point form: what stands when the derivative form's side conditions are not
/// all proved.
pub fn two_point(claim: &Claim) -> Claim {
    let mut c = claim.clone();
    if c.form == Form::Derivative {
        c.form = Form::TwoPoint;
        (c.lhs, c.rhs) = c.falsify;
        c.side.clear();
        c.what = two_point_words(&c.what);
    }
    c
}

/// `|∂f/∂a| ≤ L` (as [`coordinate`] words a derivative claim) in its two-point form,
/// `|Δf| ≤ L·|Δa|`.
fn two_point_words(what: &str) -> String {
    let parts = what
        .strip_prefix("|∂")
        .and_then(|w| w.strip_suffix("| ≤ L"))
        .and_then(|w| w.split_once("/∂"));
    match parts {
        Some((f, param)) => format!("|Δ{f}| ≤ L·|Δ{param}|"),
        None => what.to_string(),
    }
}

/// That f(x, θ₀) is defined wherever the law evaluates it (at θ = θ₀ every denominator is
/// non-zero, every ln argument positive and every sqrt argument non-negative): u contains
/// −f(x, θ₀), so `ln a` with a ≥ 0 and θ₀ = 0 would make it infinite. One claim per condition.
pub fn defined_at_zero(pb: &mut Problem, f: Id, label: &str, at: Location) -> Vec<Claim> {
    let f0 = at_reference(pb, f);
    let (point, zero) = if at_zero_reference(pb) {
        ("0", "θ = 0")
    } else {
        ("θ₀", "θ = θ₀")
    };
    side::conditions(&mut pb.graph, f0, None)
        .into_iter()
        .enumerate()
        .map(|(k, (kind, c))| {
            let cond = side::condition(&mut pb.graph, kind, c);
            let name = format!("{label}: f(x,{point}) defined [{k}]");
            let what = format!("at {zero}: {}", kind.words());
            plain(name, what, at, cond.lhs, cond.rhs)
        })
        .collect()
}

/// Whether every parameter's reference point is 0 (the paper's case: claims named as before).
fn at_zero_reference(pb: &Problem) -> bool {
    pb.params.iter().all(|d| d.reference.zero)
}

/// f(x, θ₀) in the claims' graph.
fn at_reference(pb: &mut Problem, f: Id) -> Id {
    let refs: Vec<Reference> = pb.params.iter().map(|d| d.reference).collect();
    lac_generator::model::at_reference(&mut pb.graph, f, &refs)
}

/// A claim lhs ≤ rhs with no θ̄ copy: the falsifier and the provers see the same inequality.
pub fn plain(name: String, what: String, at: Location, lhs: Id, rhs: Id) -> Claim {
    Claim {
        name,
        what,
        at,
        form: Form::TwoPoint,
        lhs,
        rhs,
        falsify: (lhs, rhs),
        param: None,
        moved: Vec::new(),
        side: Vec::new(),
        strict: false,
    }
}

/// A strict claim lhs < rhs with no θ̄ copy ([`plain`] with [`Claim::strict`] set).
pub fn plain_strict(name: String, what: String, at: Location, lhs: Id, rhs: Id) -> Claim {
    Claim {
        strict: true,
        ..plain(name, what, at, lhs, rhs)
    }
}

/// δ*_j: δ_j = θ_j − θ₀_j (θ_j where θ₀_j = 0), or |δ_j| where δ_j may be negative.
fn star(pb: &mut Problem, j: u16) -> Id {
    let th = pb.graph.var(Var::Param(j));
    let r = pb.params[j as usize].reference;
    let d = if r.zero { th } else { pb.graph.sub(th, r.id) };
    if r.nonneg {
        d
    } else {
        pb.graph.call(Fun::Abs, d)
    }
}

/// |f(x, θ) − f(x, θ₀)| ≤ Σ_j L_j(x)·|θ_j − θ₀_j|: the bound the Lyapunov proof of Theorems
/// 1–3 uses (θ₀ = 0 in the paper).
pub fn at_zero(pb: &mut Problem, f: Id, bounds: &[Bound], label: &str, at: Location) -> Claim {
    let f0 = at_reference(pb, f);
    let diff = pb.graph.sub(f, f0);
    let lhs = pb.graph.call(Fun::Abs, diff);
    let parts: Vec<Id> = bounds
        .iter()
        .map(|b| {
            let s = star(pb, b.param);
            let a = pb.graph.call(Fun::Abs, s);
            pb.graph.mul(b.expr, a)
        })
        .collect();
    let rhs = pb.graph.sum(parts);
    let (name, what) = if at_zero_reference(pb) {
        ("θ = 0", "|f(θ) − f(0)| ≤ Σ L_j·|θ_j|")
    } else {
        ("θ = θ₀", "|f(θ) − f(θ₀)| ≤ Σ L_j·|θ_j − θ₀_j|")
    };
    plain(format!("{label}: {name}"), what.into(), at, lhs, rhs)
}

/// Lemma 4/5, eq. (62): |g·h(θ) − g·h(θ₀)| ≤ w₁·S² + w₂·S with S = Σ_j δ*_j over the term
/// (θ₀ = 0 and S = Σ_j θ*_j in the paper).
pub fn lemma5(pb: &mut Problem, f: Id, w1: Id, w2: Id, label: &str, at: Location) -> Claim {
    let f0 = at_reference(pb, f);
    let diff = pb.graph.sub(f, f0);
    let lhs = pb.graph.call(Fun::Abs, diff);
    let used: Vec<u16> = (0..pb.p())
        .filter(|&j| pb.graph.depends_on(f, |v| v == Var::Param(j)))
        .collect();
    let stars: Vec<Id> = used.iter().map(|&j| star(pb, j)).collect();
    let g = &mut pb.graph;
    let s = g.sum(stars);
    let s2 = g.powi(s, 2);
    let a = g.mul(w1, s2);
    let b = g.mul(w2, s);
    let rhs = g.add(a, b);
    let what = if at_zero_reference(pb) {
        "|gh(θ) − gh(0)| ≤ w₁S² + w₂S"
    } else {
        "|gh(θ) − gh(θ₀)| ≤ w₁S² + w₂S"
    };
    plain(format!("{label}: (62)"), what.into(), at, lhs, rhs)
}

/// The norm of a vector claim.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Norm {
    /// Σ_k |v_k|.
    One,
    /// (Σ_k v_k²)^½.
    Two,
    /// max_k |v_k|.
    Inf,
}

/// ‖h(x, θ̄) − h(x, θ)‖ ≤ ℓ(x)·|θ̄_j − θ_j| for a vector h moved in parameter j: how the paper
/// states Assumption 3 (eq. 37) with one norm for the whole vector.
pub fn vector(pb: &mut Problem, comps: &[Id], j: u16, ell: Id, norm: Norm, name: &str) -> Claim {
    let bar = pb.bar(j);
    let g = &mut pb.graph;
    let deltas: Vec<Id> = comps
        .iter()
        .map(|&c| {
            let cb = g.substitute(c, &mut |g, v| (v == Var::Param(j)).then(|| g.var(bar)));
            g.sub(cb, c)
        })
        .collect();
    let lhs = match norm {
        Norm::One => {
            let abs: Vec<Id> = deltas.iter().map(|&d| g.call(Fun::Abs, d)).collect();
            g.sum(abs)
        }
        Norm::Inf => {
            let abs: Vec<Id> = deltas.iter().map(|&d| g.call(Fun::Abs, d)).collect();
            g.max_of(abs)
        }
        Norm::Two => {
            let sq: Vec<Id> = deltas.iter().map(|&d| g.powi(d, 2)).collect();
            let s = g.sum(sq);
            g.call(Fun::Sqrt, s)
        }
    };
    let th = g.var(Var::Param(j));
    let thb = g.var(bar);
    let dth = g.sub(thb, th);
    let adth = g.call(Fun::Abs, dth);
    let rhs = g.mul(ell, adth);
    Claim {
        name: name.into(),
        what: format!(
            "‖Δh‖{} ≤ ℓ·|Δθ|",
            match norm {
                Norm::One => "₁",
                Norm::Two => "₂",
                Norm::Inf => "∞",
            }
        ),
        at: Location::default(),
        form: Form::TwoPoint,
        lhs,
        rhs,
        falsify: (lhs, rhs),
        param: Some(j),
        moved: vec![j],
        side: Vec::new(),
        strict: false,
    }
}

#[cfg(test)]
mod tests {
    use super::two_point_words;

    #[test]
    fn a_derivative_claim_reads_as_its_two_point_form() {
        assert_eq!(two_point_words("|∂f/∂a| ≤ L"), "|Δf| ≤ L·|Δa|");
        assert_eq!(two_point_words("|∂h[0]/∂w1| ≤ L"), "|Δh[0]| ≤ L·|Δw1|");
        assert_eq!(two_point_words("b(x) < 0"), "b(x) < 0");
    }
}
