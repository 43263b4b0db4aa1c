//! The derived law in readable math, as `lipgen generate` prints it and doc comments show it:
//! `u = −e − v + fv̂·v − sat(e/0.05)·(v²·α̂ + θ̂)`, with the spec's gains and ε filled in.

use std::fmt::Write;

use crate::ir::Var;
use crate::ir::print::{Printer, Style};
use crate::law::Law;
use crate::model::{LawKind, Model};

/// The control law and update laws, one per line.
pub fn law_text(model: &Model, law: &Law) -> String {
    let mut g = model.graph.clone();
    let eps = match model.law {
        LawKind::Smooth { eps } => eps,
        LawKind::Sign => f64::NAN,
    };
    let fill = |g: &mut crate::ir::Graph, id| {
        g.substitute(id, &mut |g, v| match v {
            Var::Gain(k) => Some(g.constant(law.estimates[usize::from(k)].gain)),
            Var::Eps => Some(g.constant(eps)),
            _ => None,
        })
    };
    let u = fill(&mut g, law.control);
    let rates: Vec<_> = law.rates.iter().map(|&r| fill(&mut g, r)).collect();
    let ebar = fill(&mut g, law.ebar);
    let names = |v: Var| match v {
        Var::Signal(i) => model.signals[usize::from(i)].to_string(),
        Var::Error => model.error.to_string(),
        Var::Param(j) => model.params[usize::from(j)].name.to_string(),
        Var::Estimate(k) => law.estimates[usize::from(k)].symbol.clone(),
        Var::Gain(k) => format!("γ[{}]", law.estimates[usize::from(k)].field),
        Var::Eps => "ε".into(),
        Var::State(i) => model
            .plant
            .as_ref()
            .map_or_else(|| format!("s{i}"), |p| p.states[usize::from(i)].to_string()),
        Var::Input => "u".into(),
        Var::Time => "t".into(),
        Var::Knob(k, i) => format!("{}[{i}]", k.field()),
    };
    let mut pr = Printer::new(&g, Style::Math, &names);
    let mut s = String::new();
    let smooth = matches!(model.law, LawKind::Smooth { .. });
    let ebar_text = pr.expr(ebar);
    if smooth {
        pr.bind(ebar, "e_ε");
    }
    let _ = writeln!(s, "u = {}", pr.expr(u));
    for (est, r) in law.estimates.iter().zip(rates) {
        let _ = writeln!(s, "{}' = {}", est.symbol, pr.expr(r));
    }
    if smooth {
        let _ = writeln!(s, "where e_ε = {ebar_text}");
    }
    s
}
