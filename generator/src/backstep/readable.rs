//! The law of a chain as `lipgen check` prints it: level by level, the partials of the virtual
//! control before it, zᵢ, the bounds Mᵢⱼ and the virtual control αᵢ, each later line naming the
//! earlier ones, then u and the update laws.

use crate::backstep::CompiledChain;
use crate::backstep::model::Chain;
use crate::ir::diff::derivative;
use crate::ir::print::{Printer, Style};
use crate::ir::{Graph, Id, Var};

/// `z1 = …`, `M1[θ] = …`, `α1 = …` per level, then `u = …` and `β̂_θ' = …`; every line
/// after the first refers to the names before it rather than repeating their expressions, the
/// partials ∂αᵢ₋₁/∂xₖ, ∂αᵢ₋₁/∂t and ∂αᵢ₋₁/∂β̂ⱼ that level i's Mᵢⱼ and αᵢ contain included
/// (taken again on a copy of the graph: its nodes are hash-consed, so they are the design's).
pub fn law_text(c: &CompiledChain) -> String {
    let (chain, d) = (&c.chain, &c.design);
    let mut graph = chain.graph.clone();
    let partials: Vec<Vec<(String, Id)>> = (1..d.z.len())
        .map(|i| partials_of(&mut graph, d.alpha[i - 1], i, chain))
        .collect();
    let names = |v: Var| match v {
        Var::Signal(i) => chain.states[usize::from(i)].to_string(),
        Var::Estimate(j) => format!("β̂_{}", chain.params[usize::from(j)].name),
        Var::Time => "t".into(),
        other => format!("{other:?}"),
    };
    let mut pr = Printer::new(&graph, Style::Math, &names);
    let mut out = String::new();
    // `name = …`, then the node shown as `shown` (else as `name`) in the lines after.
    let mut line_as = |pr: &mut Printer, name: String, id: Id, shown: Option<String>| {
        out.push_str(&format!("{name} = {}\n", pr.expr(id)));
        if !graph.is_const(id) {
            pr.bind(id, shown.unwrap_or(name));
        }
    };
    for i in 0..d.z.len() {
        for (name, p) in i.checked_sub(1).map_or(&[][..], |prev| &partials[prev]) {
            // Named in parentheses where it is used: (∂α1/∂x1)², not ∂α1/∂x1².
            line_as(&mut pr, name.clone(), *p, Some(format!("({name})")));
        }
        line_as(&mut pr, format!("z{}", i + 1), d.z[i], None);
        for (j, &m) in d.m[i].iter().enumerate() {
            if !chain.graph.is_zero(m) {
                line_as(
                    &mut pr,
                    format!("M{}[{}]", i + 1, chain.params[j].name),
                    m,
                    None,
                );
            }
        }
        line_as(&mut pr, format!("α{}", i + 1), d.alpha[i], None);
    }
    line_as(&mut pr, "u".into(), d.u, None);
    for (j, &r) in d.rates.iter().enumerate() {
        line_as(&mut pr, format!("β̂_{}'", chain.params[j].name), r, None);
    }
    out
}

/// The partials of α_level (1-based `level`, so αᵢ with i = level) that the next level uses,
/// named, zeros left out: ∂αᵢ/∂xₖ for k ≤ i, ∂αᵢ/∂t, ∂αᵢ/∂β̂ⱼ.
fn partials_of(g: &mut Graph, alpha: Id, level: usize, chain: &Chain) -> Vec<(String, Id)> {
    let mut vars: Vec<(String, Var)> = (0..level)
        .map(|k| {
            (
                format!("∂α{level}/∂{}", chain.states[k]),
                Var::Signal(k as u16),
            )
        })
        .collect();
    vars.push((format!("∂α{level}/∂t"), Var::Time));
    vars.extend(
        chain
            .params
            .iter()
            .enumerate()
            .map(|(j, p)| (format!("∂α{level}/∂β̂_{}", p.name), Var::Estimate(j as u16))),
    );
    vars.into_iter()
        .filter_map(|(name, v)| {
            let p = derivative(g, alpha, v).ok()?;
            (!g.is_zero(p)).then_some((name, p))
        })
        .collect()
}
