//! Design warnings: the spec compiles and its law is sound, but something in it is unlikely to
//! be what the user meant. Each is located at the term it concerns, never silent:
//!
//! - an estimate whose update law is identically 0 (it never moves);
//! - a parameter every bound of which is identically 0 (no term can identify it);
//! - a declared bound much looser than the derived one (its estimate adapts harder than the
//!   law needs: the ratio at sampled x exceeds [`LOOSE`]).

use proc_macro2::Span;

use crate::ir::eval::{Env, eval};
use crate::law::Law;
use crate::model::auto;
use crate::model::{Bound, Model, TermModel};

/// A declared bound this many times the derived one (median over sampled x) is warned of.
pub const LOOSE: f64 = 10.0;

/// One warning, at the term it concerns.
pub struct Warning {
    /// Where.
    pub span: Span,
    /// What, and what would be better.
    pub message: String,
}

impl Warning {
    /// `file:line:col: warning: …`.
    pub fn render(&self, file: &str) -> String {
        let s = self.span.start();
        format!(
            "{file}:{}:{}: warning: {}",
            s.line.max(1),
            s.column + 1,
            self.message
        )
    }
}

/// Every design warning of a compiled controller, in spec order.
pub fn warnings(model: &Model, law: &Law) -> Vec<Warning> {
    let mut out = still_estimates(model, law);
    out.extend(unidentifiable(model));
    out.extend(loose_bounds(model));
    out.extend(missing_truth(model));
    out.sort_by_key(|w| (w.span.start().line, w.span.start().column));
    out
}

/// A plant block that leaves some true θ_j out: `lipgen simulate` then needs it on the command
/// line, which is better said when the spec is checked than when it is simulated.
fn missing_truth(model: &Model) -> Vec<Warning> {
    let Some(plant) = &model.plant else {
        return Vec::new();
    };
    let missing: Vec<String> = model
        .params
        .iter()
        .zip(&plant.theta)
        .filter(|(_, v)| v.is_nan())
        .map(|(p, _)| format!("`{}`", p.name))
        .collect();
    if missing.is_empty() {
        return Vec::new();
    }
    vec![Warning {
        span: plant.span,
        message: format!(
            "the plant gives no true value for {}: add it to the plant's `theta` item, or give it to `lipgen simulate --theta {}=…`",
            missing.join(", "),
            missing[0].trim_matches('`')
        ),
    }]
}

/// Estimates whose θ̂' is the constant 0.
fn still_estimates(model: &Model, law: &Law) -> Vec<Warning> {
    law.estimates
        .iter()
        .zip(&law.rates)
        .filter(|&(_, &r)| identically_zero(&model.graph, r))
        .map(|(est, _)| {
            let term = &model.terms[est.term];
            let why = match term.kind {
                TermModel::Product { .. } => {
                    " (for a product g·h, w₂ = h̄·L + ḡ·ℓ is 0 when h(x, 0) and g(x, 0) vanish, \
                     Remark 2; then only α̂ is needed, and this estimate and its part of u drop out)"
                }
                _ => " (its bound is 0 wherever it is evaluated)",
            };
            Warning {
                span: term.expr_span,
                message: format!(
                    "the estimate {} of term `{}` never moves: its update law is identically 0{why}",
                    est.symbol, term.label
                ),
            }
        })
        .collect()
}

/// Whether a node is 0 by its structure: the constant 0, or a product (quotient, negation) of
/// it, such as γ·0.
fn identically_zero(g: &crate::ir::Graph, id: crate::ir::Id) -> bool {
    use crate::ir::Node;
    match g.node(id) {
        Node::Const(_) => g.is_zero(id),
        Node::Mul(a, b) => identically_zero(g, a) || identically_zero(g, b),
        Node::Div(a, _) | Node::Neg(a) => identically_zero(g, a),
        _ => false,
    }
}

/// Parameters whose every bound is the constant 0.
fn unidentifiable(model: &Model) -> Vec<Warning> {
    let mut bounds: Vec<Vec<&Bound>> = vec![Vec::new(); model.params.len()];
    for term in &model.terms {
        for b in term_bounds(&term.kind) {
            bounds[usize::from(b.param)].push(b);
        }
    }
    bounds
        .iter()
        .enumerate()
        .filter(|(_, bs)| !bs.is_empty() && bs.iter().all(|b| model.graph.is_zero(b.expr)))
        .map(|(j, bs)| Warning {
            span: bs[0].span,
            message: format!(
                "no term can identify `{}`: every bound of it is 0, so f does not depend on it \
                 where the law looks; remove it or check the term",
                model.params[j].name
            ),
        })
        .collect()
}

fn term_bounds(kind: &TermModel) -> Vec<&Bound> {
    match kind {
        TermModel::Linear { .. } => Vec::new(),
        TermModel::Lipschitz { bounds, .. } => bounds.iter().collect(),
        TermModel::Product {
            g_bounds, h_bounds, ..
        } => g_bounds.iter().chain(h_bounds).flatten().collect(),
    }
}

/// Declared Lipschitz bounds more than [`LOOSE`] times the derived ones at sampled x.
fn loose_bounds(model: &Model) -> Vec<Warning> {
    let mut g = model.graph.clone();
    let ranges = crate::model::claim_ranges(&model.params, &model.references, &mut g);
    let params: Vec<String> = model.params.iter().map(|p| p.name.to_string()).collect();
    let signals: Vec<String> = model.signals.iter().map(|s| s.to_string()).collect();
    let cx = auto::Context {
        ranges: &ranges,
        domains: &model.domains,
        params: &params,
        signals: &signals,
    };
    let mut out = Vec::new();
    for term in &model.terms {
        let TermModel::Lipschitz { f, bounds, .. } = &term.kind else {
            continue;
        };
        for b in bounds.iter().filter(|b| !b.derived) {
            let Ok(derived) = auto::lipschitz_bound(&mut g, *f, b.param, &cx) else {
                continue;
            };
            let Some(ratio) = median_ratio(&g, b.expr, derived, &model.domains) else {
                continue;
            };
            if ratio > LOOSE {
                let name = &params[usize::from(b.param)];
                out.push(Warning {
                    span: b.span,
                    message: format!(
                        "the declared bound for `{name}` is {ratio:.0}× the derived one at sampled x: \
                         its estimate adapts harder than the law needs; `bounds auto` derives a \
                         tighter one (see `lipgen bounds`)"
                    ),
                });
            }
        }
    }
    out
}

/// The median of declared / derived over sampled x where both are finite and positive.
fn median_ratio(
    g: &crate::ir::Graph,
    declared: crate::ir::Id,
    derived: crate::ir::Id,
    domains: &[Option<(f64, f64)>],
) -> Option<f64> {
    let mut next = crate::ir::eval::unit_samples(0x10_05E);
    let mut ratios = Vec::new();
    for _ in 0..64 {
        let x: Vec<f64> = domains
            .iter()
            .map(|d| match d {
                Some((lo, hi)) => lo + (hi - lo) * next(),
                None => 4.0 * next() - 2.0,
            })
            .collect();
        let env = Env {
            signals: &x,
            ..Env::default()
        };
        let (a, b) = (eval(g, declared, &env), eval(g, derived, &env));
        if a.is_finite() && b.is_finite() && a > 0.0 && b > 0.0 {
            ratios.push(a / b);
        }
    }
    ratios.sort_by(f64::total_cmp);
    ratios.get(ratios.len() / 2).copied()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn messages(spec: &str) -> Vec<String> {
        let c = crate::compile_str("SPEC", spec).unwrap_or_else(|d| panic!("{d}"));
        warnings(&c.model, &c.law)
            .iter()
            .map(|w| w.render("SPEC"))
            .collect()
    }

    #[test]
    fn a_product_with_h_zero_at_theta_zero_has_a_still_estimate() {
        let w = messages(
            "pub controller C { signals v; error e: rate 1; params a in [0, 2], b in [0, 50];
                product pre: [a] * [tanh(b * v)]; law sign; }",
        );
        assert_eq!(w.len(), 1, "{w:?}");
        assert!(
            w[0].starts_with("SPEC:2:30: warning: the estimate θ̂_pre of term `pre` never moves"),
            "{w:?}"
        );
    }

    #[test]
    fn a_bound_far_looser_than_the_derived_one_is_warned_of() {
        let spec = |l: &str| {
            format!(
                "pub controller C {{ signals v in [-1, 1]; error e: rate 1; params a >= 0;
                    lipschitz nl: a * sin(v) bounds {{a: {l}}}; law sign; }}"
            )
        };
        let w = messages(&spec("100"));
        assert_eq!(w.len(), 1, "{w:?}");
        assert!(
            w[0].contains("the declared bound for `a` is") && w[0].contains("SPEC:2:54"),
            "{w:?}"
        );
        // The derived |sin(v)| is below 1 on [−1, 1]: a bound of 1 is not far looser.
        assert!(messages(&spec("1")).is_empty());
    }

    #[test]
    fn a_parameter_with_only_zero_bounds_is_unidentifiable() {
        let w = messages(
            "pub controller C { signals v; error e: rate 1; params a >= 0;
                lipschitz nl: a * sin(v) bounds {a: 0}; law sign; }",
        );
        assert!(
            w.iter().any(|m| m.contains("no term can identify `a`")),
            "{w:?}"
        );
    }
}
