//! Cross-cutting checks of a lowered model: what a bound may depend on, which parameters each
//! term needs bounds for, linearity of `linear` terms, jumps in θ, and bounds that can be seen
//! to be negative. Also fills in what the spec leaves to derivation: φ_j of linear terms and
//! L_j = |∂f/∂θ_j| of Lipschitz terms that are linear in θ (Theorem 4), and bounds by
//! [`crate::model::auto`] for the others.

use proc_macro2::Span;

use crate::diag::Ctxt;
use crate::ir::diff::derivative;
use crate::ir::eval::{Env, eval};
use crate::ir::{Fun, Graph, Id, Node, Var};
use crate::model::auto;
use crate::model::range::Range;
use crate::model::{Bound, Model, TermModel};

/// Runs every check, recording each mistake in `cx`.
pub fn check(model: &mut Model, cx: &mut Ctxt) {
    let is_param = |v: Var| matches!(v, Var::Param(_));
    if model.graph.depends_on(model.known, is_param) {
        cx.error(
            model.error.span(),
            "the known part φ₀ depends on a parameter; move that part into a term",
        );
    }
    if let Some((b, span)) = model.input {
        check_input(model, b, span, cx);
    }
    let mut used = vec![false; model.params.len()];
    for t in 0..model.terms.len() {
        let params = model.term_params(t);
        for &j in &params {
            used[j as usize] = true;
        }
        let span = model.terms[t].expr_span;
        let f = model.term_f(t);
        if poisoned(&model.graph, f) {
            continue; // an error inside it was already reported
        }
        if params.is_empty() {
            cx.error(
                span,
                "this term depends on no parameter; move it into `known`",
            );
            continue;
        }
        if let Some(j) = jump_in_theta(&model.graph, f, model.params.len()) {
            let name = &model.params[j as usize].name;
            cx.error(
                span,
                format!("`{name}` appears inside sgn: f jumps in `{name}` and no Lipschitz bound can hold; keep parameters outside sgn, as in `{name} * sgn(v)`"),
            );
            continue;
        }
        check_term(model, t, &params, cx);
    }
    for (j, p) in model.params.iter().enumerate() {
        if !used[j] {
            cx.error(
                p.name.span(),
                format!("parameter `{}` is declared but no term uses it", p.name),
            );
        }
    }
}

fn check_term(model: &mut Model, t: usize, params: &[u16], cx: &mut Ctxt) {
    let span = model.terms[t].expr_span;
    let params_names: Vec<String> = model.params.iter().map(|p| p.name.to_string()).collect();
    let signals: Vec<String> = model.signals.iter().map(|s| s.to_string()).collect();
    let error = model.error.to_string();
    let domains = model.domains.clone();
    let ranges = crate::model::claim_ranges(&model.params, &model.references, &mut model.graph);
    let all = Names {
        params: &params_names,
        signals: &signals,
        domains: &domains,
        error: &error,
    };
    let names = &params_names;
    let graph = &mut model.graph;
    match &mut model.terms[t].kind {
        TermModel::Linear { f, phi } => linear_phi(graph, *f, phi, params, names, span, cx),
        TermModel::Lipschitz {
            f,
            bounds,
            derived,
            f_span,
        } => {
            if *derived {
                let dcx = derive_cx(&ranges, &all);
                // Theorem 4's scalar law is for f linear in θ; otherwise Theorem 2's.
                *derived = derive_lipschitz(graph, *f, *f_span, params, bounds, &dcx, cx);
            } else {
                check_map(graph, *f, bounds, span, &all, cx, "");
            }
        }
        TermModel::Product {
            g,
            h,
            g_bounds,
            h_bounds,
            map_spans,
            gbar,
            hbar,
            derived,
        } => {
            if *derived {
                let dcx = derive_cx(&ranges, &all);
                for (comps, maps) in [(&*g, &mut *g_bounds), (&*h, &mut *h_bounds)] {
                    let (derived_maps, failed) = auto::component_bounds(graph, comps, span, &dcx);
                    *maps = derived_maps;
                    for (j, why) in failed {
                        cx.error(
                            span,
                            format!(
                                "cannot derive a bound for `{0}`: {why}; or declare the bounds, as in `bounds g: [{{…}}], h: [{{{0}: …}}]`",
                                names[j as usize]
                            ),
                        );
                    }
                }
            }
            let [g_spans, h_spans] = &*map_spans;
            for (which, comps, maps, spans) in [
                ("g", &*g, &*g_bounds, g_spans),
                ("h", &*h, &*h_bounds, h_spans),
            ] {
                for (k, (c, m)) in comps.iter().zip(maps).enumerate() {
                    // At the component's own map when it was declared, else at the term.
                    let at = spans.get(k).copied().unwrap_or(span);
                    check_map(graph, *c, m, at, &all, cx, &format!(" of {which}[{k}]"));
                }
            }
            for (name, bar) in [("gbar", gbar), ("hbar", hbar)] {
                if let Some(b) = bar
                    && graph.depends_on(*b, |v| matches!(v, Var::Param(_)))
                {
                    cx.error(span, format!("`{name}` depends on a parameter; Remark 2's bound must be a function of x alone"));
                }
            }
        }
    }
}

/// φ_j = ∂f/∂θ_j of a linear term f (at `span`) for each of its parameters `params` into
/// `phi`; a part of f free of θ, or a parameter f is not linear in, is an error.
fn linear_phi(
    graph: &mut Graph,
    f: Id,
    phi: &mut Vec<(u16, Id)>,
    params: &[u16],
    names: &[String],
    span: Span,
    cx: &mut Ctxt,
) {
    let f0 = graph.at_theta_zero(f);
    if !graph.is_zero(f0) {
        cx.error(
            span,
            "a linear term must be θᵀφ(x) with no part free of θ; move that part into `known`",
        );
    }
    for &j in params {
        match theta_free_derivative(graph, f, j) {
            Some(d) => phi.push((j, d)),
            None => cx.error(
                span,
                format!(
                    "this term is not linear in `{}`; use `lipschitz … bounds {{…}}` for it",
                    names[j as usize]
                ),
            ),
        }
    }
}

/// The derived bounds of a `lipschitz` term f (at `f_span`) for each of its parameters
/// `params` into `bounds`: |∂f/∂θ_j| where that is free of θ, else [`auto::lipschitz_bound`];
/// a bound that cannot be derived is an error. Whether f is linear in every θ_j.
fn derive_lipschitz(
    graph: &mut Graph,
    f: Id,
    f_span: Span,
    params: &[u16],
    bounds: &mut Vec<Bound>,
    dcx: &auto::Context,
    cx: &mut Ctxt,
) -> bool {
    let mut linear = true;
    for &j in params {
        let l = match theta_free_derivative(graph, f, j) {
            Some(d) => Ok(graph.call(Fun::Abs, d)),
            None => {
                linear = false;
                auto::lipschitz_bound(graph, f, j, dcx)
            }
        };
        match l {
            Ok(l) => bounds.push(Bound { param: j, expr: l, span: f_span, derived: true }),
            Err(why) => cx.error(
                f_span,
                format!(
                    "cannot derive a bound for `{0}`: {why}; or declare it, as in `bounds {{{0}: …}}`",
                    dcx.params[j as usize]
                ),
            ),
        }
    }
    linear
}

/// The input gain b(x) of ė = … + b(x)·u: a function of the signals alone, of one sign and
/// away from 0 at sample points of their domains (lac-verify proves the sign everywhere), since
/// u divides by it.
fn check_input(model: &Model, b: Id, span: Span, cx: &mut Ctxt) {
    let g = &model.graph;
    if g.depends_on(b, |v| !matches!(v, Var::Signal(_))) {
        cx.error(
            span,
            "the input gain b(x) may depend on the signals only, not on e or a parameter: u divides by it",
        );
        return;
    }
    let mut next = crate::ir::eval::unit_samples(0xB0B);
    let mut first: Option<(f64, String)> = None;
    for k in 0..512 {
        let x: Vec<f64> = model
            .domains
            .iter()
            .map(|d| match (d, k) {
                (Some((lo, _)), 0) => *lo,
                (Some((_, hi)), 1) => *hi,
                (Some((lo, hi)), _) => lo + (hi - lo) * next(),
                (None, _) => 20.0 * next() - 10.0,
            })
            .collect();
        let env = Env {
            signals: &x,
            ..Env::default()
        };
        let v = eval(g, b, &env);
        let at: Vec<String> = model
            .signals
            .iter()
            .zip(&x)
            .map(|(n, v)| format!("{n} = {v}"))
            .collect();
        let here = format!("{v} at {}", at.join(", "));
        let why = match &first {
            _ if !v.is_finite() || v == 0.0 => Some(format!("the input gain b(x) is {here}")),
            Some((w, there)) if (*w > 0.0) != (v > 0.0) => {
                Some(format!("the input gain b(x) changes sign: {there}, {here}"))
            }
            _ => None,
        };
        if let Some(why) = why {
            cx.error(
                span,
                format!("{why}; it must keep one sign and stay away from 0 on the signals' domains (give them domains where it does)"),
            );
            return;
        }
        first.get_or_insert((v, here));
    }
}

/// What [`auto`] needs to know of the spec.
fn derive_cx<'a>(ranges: &'a [Range], names: &'a Names) -> auto::Context<'a> {
    auto::Context {
        ranges,
        domains: names.domains,
        params: names.params,
        signals: names.signals,
    }
}

/// ∂f/∂θ_j when it exists everywhere and does not depend on θ.
fn theta_free_derivative(graph: &mut Graph, f: Id, j: u16) -> Option<Id> {
    let d = derivative(graph, f, Var::Param(j)).ok()?;
    (!graph.depends_on(d, |v| matches!(v, Var::Param(_)))).then_some(d)
}

struct Names<'a> {
    params: &'a [String],
    signals: &'a [String],
    /// Each signal's declared domain, where its bounds must hold (`None`: all of ℝ).
    domains: &'a [Option<(f64, f64)>],
    error: &'a str,
}

fn check_map(
    graph: &mut Graph,
    f: Id,
    bounds: &[Bound],
    span: Span,
    names: &Names,
    cx: &mut Ctxt,
    of: &str,
) {
    let (all, names) = (names, names.params);
    for (j, name) in names.iter().enumerate() {
        let uses = graph.depends_on(f, |v| v == Var::Param(j as u16));
        let bound = bounds.iter().find(|b| b.param as usize == j);
        match (uses, bound) {
            (true, None) => cx.error(
                span,
                format!("missing bound for `{name}`{of}, which the term uses: add `{name}: L(x)`"),
            ),
            (false, Some(b)) => cx.error(
                b.span,
                format!("a bound for `{name}`{of}, which does not depend on it; remove it"),
            ),
            _ => {}
        }
    }
    for b in bounds {
        let name = &names[b.param as usize];
        if let Some(k) = first_param(graph, b.expr, names.len()) {
            cx.error(
                b.span,
                format!("the bound for `{name}`{of} depends on the parameter `{}`; L_j must be a function of the signals alone", names[k as usize]),
            );
        } else if let Some((at, value)) = negative_somewhere(graph, b.expr, all) {
            cx.error(
                b.span,
                format!("the bound for `{name}`{of} is {value} at {at}; a Lipschitz bound must be ≥ 0 everywhere (wrap it in abs(…)?)"),
            );
        }
    }
}

/// Whether an expression contains the NaN stand-in of an expression reported as wrong.
fn poisoned(graph: &Graph, id: Id) -> bool {
    let live = graph.reachable(id);
    graph
        .nodes()
        .iter()
        .zip(live)
        .any(|(n, l)| l && matches!(*n, Node::Const(k) if graph.constant_at(k).value.is_nan()))
}

fn first_param(graph: &Graph, id: Id, n: usize) -> Option<u16> {
    (0..n as u16).find(|&j| graph.depends_on(id, |v| v == Var::Param(j)))
}

/// A parameter that appears inside sgn (or sat), where f is discontinuous in it.
fn jump_in_theta(graph: &Graph, f: Id, n: usize) -> Option<u16> {
    let live = graph.reachable(f);
    graph
        .nodes()
        .iter()
        .zip(live)
        .filter(|(_, l)| *l)
        .find_map(|(node, _)| match *node {
            Node::Call(Fun::Sgn | Fun::Sat, a) => first_param(graph, a, n),
            _ => None,
        })
}

/// A sample point where the bound is negative: each signal on a grid over several decades
/// inside its declared domain (with the domain's ends and inner points), e on the grid.
fn negative_somewhere(graph: &Graph, id: Id, all: &Names) -> Option<(String, f64)> {
    let (names, domains, error) = (all.signals, all.domains, all.error);
    /// At most this many points (9⁴, four dimensions of the plain grid).
    const MAX_POINTS: usize = 6561;
    let signals: Vec<u16> = (0..names.len() as u16)
        .filter(|&i| graph.depends_on(id, |v| v == Var::Signal(i)))
        .collect();
    let uses_e = graph.depends_on(id, |v| v == Var::Error);
    let mut axes: Vec<Vec<f64>> = signals
        .iter()
        .map(|&i| samples(domains.get(usize::from(i)).copied().flatten()))
        .collect();
    if uses_e {
        axes.push(samples(None));
    }
    let count = axes
        .iter()
        .try_fold(1usize, |n, a| n.checked_mul(a.len()))
        .map_or(MAX_POINTS, |n| n.min(MAX_POINTS));
    let top = signals
        .iter()
        .map(|&i| usize::from(i) + 1)
        .max()
        .unwrap_or(0);
    for n in 0..count {
        let coords = grid_point(&axes, n);
        let mut xs = vec![0.0; top];
        for (&i, &v) in signals.iter().zip(&coords) {
            xs[usize::from(i)] = v;
        }
        let e = if uses_e { coords[signals.len()] } else { 0.0 };
        let env = Env {
            signals: &xs,
            error: e,
            ..Env::default()
        };
        let value = eval(graph, id, &env);
        if value < 0.0 {
            let mut at: Vec<String> = signals
                .iter()
                .map(|&i| format!("{} = {}", names[usize::from(i)], xs[usize::from(i)]))
                .collect();
            if uses_e {
                at.push(format!("{error} = {e}"));
            }
            let at = at.join(", ");
            return Some((if at.is_empty() { "every x".into() } else { at }, value));
        }
    }
    None
}

/// The `n`-th point of the product of `axes` (the first axis varying fastest).
fn grid_point(axes: &[Vec<f64>], mut n: usize) -> Vec<f64> {
    axes.iter()
        .map(|axis| {
            let v = axis[n % axis.len()];
            n /= axis.len();
            v
        })
        .collect()
}

/// A signal's sample values: the grid over several decades of both signs, kept to the
/// declared domain [lo, hi] if any, with lo, hi and three inner points added.
fn samples(domain: Option<(f64, f64)>) -> Vec<f64> {
    const GRID: [f64; 9] = [-10.0, -2.0, -1.0, -0.1, 0.0, 0.1, 1.0, 2.0, 10.0];
    let Some((lo, hi)) = domain else {
        return GRID.to_vec();
    };
    let inner = [0.25, 0.5, 0.75].map(|t| lo + t * (hi - lo));
    let mut values: Vec<f64> = GRID.into_iter().filter(|v| (lo..=hi).contains(v)).collect();
    values.extend([lo, hi]);
    values.extend(inner.into_iter().filter(|v| (lo..=hi).contains(v)));
    values.sort_by(f64::total_cmp);
    values.dedup();
    values
}
