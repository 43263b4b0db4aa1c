//! The claims a chain's design rests on (docs/backstepping.md, "What will be proved"): each
//! level's bound |∂fᵢ/∂θⱼ| ≤ Lᵢⱼ(x̄ᵢ) on the hull of Θⱼ and θ₀ⱼ, fᵢ defined at θ₀, and
//! b(x) ≠ 0 where b is not a constant (lowering refuses b = 0 itself).
//!
//! The states are the problem's signals; the claims hold on all of ℝⁿ.

use lac_generator::backstep::CompiledChain;
use lac_generator::model::claim_ranges;

use crate::claim::{ParamDomain, Problem, coordinate, defined_at_zero, input_sign, location};

/// Every claim of a compiled chain, level by level, named `{state}.{param}`.
pub fn chain_claims(c: &CompiledChain) -> Problem {
    let chain = &c.chain;
    let mut graph = chain.graph.clone();
    let ranges = claim_ranges(&chain.params, &chain.references, &mut graph);
    let params = chain
        .params
        .iter()
        .zip(ranges)
        .zip(&chain.references)
        .map(|((p, range), r)| ParamDomain {
            name: p.name.to_string(),
            range,
            declared: p.range,
            reference: *r,
        })
        .collect();
    let n = chain.states.len();
    let mut pb = Problem {
        graph,
        signals: chain.states.iter().map(|s| s.to_string()).collect(),
        domains: vec![None; n],
        domains_outer: vec![None; n],
        domain_ends: vec![None; n],
        error: "e".into(),
        params,
        claims: Vec::new(),
    };
    for (i, level) in chain.levels.iter().enumerate() {
        let state = chain.states[i].to_string();
        for b in &level.bounds {
            let name = format!("{state}.{}", pb.params[usize::from(b.param)].name);
            let claim = coordinate(&mut pb, level.f, b, name, &format!("f{}", i + 1));
            pb.claims.push(claim);
        }
        let defined = defined_at_zero(&mut pb, level.f, &state, location(level.rhs_span));
        pb.claims.extend(defined);
    }
    if pb.graph.as_const(chain.input_gain).is_none() {
        let claim = input_sign(&mut pb, chain.input_gain, location(chain.input_span));
        pb.claims.push(claim);
    }
    pb
}
