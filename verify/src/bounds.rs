//! The bounds table of `lipgen bounds`: per term, component and parameter, ∂f/∂θ_j, the bound
//! (derived or declared), its verdict and its tightness ([`crate::tightness`]).

use std::fmt;

use lac_generator::Compiled;
use lac_generator::ir::diff::derivative;
use lac_generator::ir::print::{Printer, Style};
use lac_generator::ir::{Graph, Id, Var};
use lac_generator::model::{Bound, TermModel};

use crate::claim::claims;
use crate::prove::{Budget, Verdict, check};
use crate::tightness::{Measure, Tightness, measure};

/// One row: a bound of one parameter in one term (or product component).
pub struct Row {
    /// `term.param` or `term.h[k].param`, the claim's name.
    pub name: String,
    /// Derived rather than declared.
    pub derived: bool,
    /// ∂f/∂θ_j in the spec's notation, where f is smooth in θ_j.
    pub derivative: Option<String>,
    /// L_j(x) in the spec's notation.
    pub bound: String,
    /// The prover's verdict on the bound.
    pub verdict: Verdict,
    /// Its tightness, where measurable.
    pub tightness: Option<Tightness>,
}

/// Every bound of a compiled controller, proved and measured.
pub fn rows(compiled: &Compiled, budget: Budget) -> Vec<Row> {
    let model = &compiled.model;
    let pb = claims(compiled);
    let mut graph = model.graph.clone();
    let ranges = lac_generator::model::claim_ranges(&model.params, &model.references, &mut graph);
    let names = names(compiled);
    let mut out = Vec::new();
    for term in &model.terms {
        let label = &term.label;
        let mut add = |graph: &mut Graph, f: Id, b: &Bound, name: String| {
            let Some(claim) = pb.claims.iter().find(|c| c.name == name) else {
                return;
            };
            let text = |g: &Graph, id: Id| Printer::new(g, Style::Math, &names).expr(id);
            let d = derivative(graph, f, Var::Param(b.param)).ok();
            out.push(Row {
                derived: b.derived,
                derivative: d.map(|d| text(graph, d)),
                bound: text(graph, b.expr),
                verdict: check(&pb, claim, budget),
                tightness: measure(&Measure {
                    graph,
                    f,
                    bound: b.expr,
                    param: b.param,
                    ranges: &ranges,
                    domains: &model.domains,
                }),
                name,
            });
        };
        let pname = |b: &Bound| model.params[usize::from(b.param)].name.to_string();
        match &term.kind {
            TermModel::Linear { .. } => {}
            TermModel::Lipschitz { f, bounds, .. } => {
                for b in bounds {
                    add(&mut graph, *f, b, format!("{label}.{}", pname(b)));
                }
            }
            TermModel::Product {
                g,
                h,
                g_bounds,
                h_bounds,
                ..
            } => {
                for (which, comps, maps) in [("g", g, g_bounds), ("h", h, h_bounds)] {
                    for (k, (c, m)) in comps.iter().zip(maps).enumerate() {
                        for b in m {
                            let name = format!("{label}.{which}[{k}].{}", pname(b));
                            add(&mut graph, *c, b, name);
                        }
                    }
                }
            }
        }
    }
    out
}

/// The spec's names for printing.
fn names(compiled: &Compiled) -> impl Fn(Var) -> String + '_ {
    let model = &compiled.model;
    move |v| match v {
        Var::Signal(i) => model.signals[usize::from(i)].to_string(),
        Var::Param(j) => model.params[usize::from(j)].name.to_string(),
        Var::Error => model.error.to_string(),
        _ => "?".into(),
    }
}

impl fmt::Display for Row {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let origin = if self.derived { "derived" } else { "declared" };
        let verdict = match &self.verdict.outcome {
            crate::prove::Outcome::Proved { by } => format!("proved ({by})"),
            crate::prove::Outcome::Refuted(_) => "REFUTED".into(),
            crate::prove::Outcome::Unknown { .. } => "unknown".into(),
        };
        // A tightness says how far above sup|∂f/∂θ| a true bound lies: only a proved one has it.
        let proved = matches!(self.verdict.outcome, crate::prove::Outcome::Proved { .. });
        let tight = match self.tightness {
            Some(t) if proved => format!("{:.2} (≤ {:.2})", t.median, t.worst),
            Some(_) => "not given (the bound is not proved)".into(),
            None => "-".into(),
        };
        writeln!(f, "{}  [{origin}]", self.name)?;
        if let Some(d) = &self.derivative {
            writeln!(f, "    ∂f/∂θ = {d}")?;
        }
        writeln!(f, "    L     = {}", self.bound)?;
        write!(
            f,
            "    {verdict} in {:.1} ms; tightness {tight}",
            self.verdict.time.as_secs_f64() * 1e3
        )
    }
}
