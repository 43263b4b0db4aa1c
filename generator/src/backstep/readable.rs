//! The law of a chain as `lipgen check` prints it: level by level, zᵢ, the bounds Mᵢⱼ and the
//! virtual control αᵢ, each later line naming the earlier ones, then u and the update laws.

use crate::backstep::CompiledChain;
use crate::ir::print::{Printer, Style};
use crate::ir::{Id, Var};

/// `z1 = …`, `M1[θ] = …`, `α1 = …` per level, then `u = …` and `β̂_θ' = …`; every line
/// after the first refers to the names before it rather than repeating their expressions (the
/// partials ∂αᵢ₋₁/∂xₖ inside αᵢ and Mᵢⱼ are printed expanded).
pub fn law_text(c: &CompiledChain) -> String {
    let (chain, d) = (&c.chain, &c.design);
    let names = |v: Var| match v {
        Var::Signal(i) => chain.states[usize::from(i)].to_string(),
        Var::Estimate(j) => format!("β̂_{}", chain.params[usize::from(j)].name),
        Var::Time => "t".into(),
        other => format!("{other:?}"),
    };
    let mut pr = Printer::new(&chain.graph, Style::Math, &names);
    let mut out = String::new();
    let mut line = |pr: &mut Printer, name: String, id: Id| {
        out.push_str(&format!("{name} = {}\n", pr.expr(id)));
        if !chain.graph.is_const(id) {
            pr.bind(id, name);
        }
    };
    for i in 0..d.z.len() {
        line(&mut pr, format!("z{}", i + 1), d.z[i]);
        for (j, &m) in d.m[i].iter().enumerate() {
            if !chain.graph.is_zero(m) {
                line(&mut pr, format!("M{}[{}]", i + 1, chain.params[j].name), m);
            }
        }
        line(&mut pr, format!("α{}", i + 1), d.alpha[i]);
    }
    line(&mut pr, "u".into(), d.u);
    for (j, &r) in d.rates.iter().enumerate() {
        line(&mut pr, format!("β̂_{}'", chain.params[j].name), r);
    }
    out
}
