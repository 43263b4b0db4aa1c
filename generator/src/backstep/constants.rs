//! The constants a chain's emitted code holds, checked against its float type before either
//! back end prints (as [`crate::plan::constants`] checks a controller's): each must be finite in
//! it, and a non-zero one must not round to 0. The spec's numbers are finite in f64 when
//! lowered; this catches what `real f32` cannot hold, and what the design derives beyond f64.

use crate::backstep::CompiledChain;
use crate::ir::{Id, Node};
use crate::plan::constants::{approx, fits, range_text};

/// The error at the chain's name for the first constant the emitted code cannot hold.
pub fn check(c: &CompiledChain) -> Result<(), syn::Error> {
    let (chain, d) = (&c.chain, &c.design);
    let real = chain.real;
    let fail = |what: &str, shown: String| {
        Err(syn::Error::new(
            chain.name.span(),
            format!(
                "{what} needs the constant {shown}, which emitted code cannot hold: the spec's numbers, and what the design makes of them, must stay within {}",
                range_text(real)
            ),
        ))
    };
    let rhs: Vec<Id> = chain.levels.iter().map(|l| l.rhs).collect();
    let roots: [(&str, Vec<Id>); 4] = [
        ("the errors z", d.z.clone()),
        ("the control law", vec![d.u]),
        ("the update laws", d.rates.clone()),
        ("the chain's dynamics", rhs),
    ];
    for (what, roots) in roots {
        let live = chain.graph.reachable_from(&roots);
        for (node, _) in chain.graph.nodes().iter().zip(&live).filter(|(_, l)| **l) {
            if let Node::Const(k) = node {
                let constant = chain.graph.constant_at(*k);
                if !fits(real, constant.value) {
                    return fail(what, approx(constant));
                }
            }
        }
    }
    let mut scalars = vec![("ε", chain.eps), ("the leakage σ", chain.leakage)];
    scalars.extend(chain.rates.iter().map(|&k| ("a rate k", k)));
    for (q, r) in chain.params.iter().zip(&chain.references) {
        scalars.extend([
            ("an adaptation gain", q.gain),
            ("an initial estimate", q.init),
            ("a reference point θ₀", r.value),
        ]);
    }
    match scalars.into_iter().find(|&(_, x)| !fits(real, x)) {
        Some((what, x)) => fail(what, format!("{x:e}")),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use crate::Options;
    use crate::model::Real;

    const SPEC: &str = "pub chain C { states x1, x2; params a in [0, 1];
        der x1 = x2 + a * sin(x1) bounds {a: 1}; der x2 = u; track 0; rates 1e39, 1;
        law smooth(eps = 0.5); }";

    #[test]
    fn a_constant_beyond_f32_is_refused_under_real_f32_only() {
        let f32 = Options {
            real: Some(Real::F32),
            ..Options::default()
        };
        assert!(crate::generate_with("c.lac", SPEC, Options::default()).is_ok());
        assert!(crate::generate_c("c.lac", SPEC, Options::default(), "").is_ok());
        for e in [
            crate::generate_with("c.lac", SPEC, f32).err(),
            crate::generate_c("c.lac", SPEC, f32, "").err(),
        ] {
            let text = e.expect("refused in f32").to_string();
            assert!(text.contains("1e39") && text.contains("f32::MAX"), "{text}");
        }
        let spec = SPEC.replace("law smooth", "real f32; law smooth");
        assert!(crate::generate_with("c.lac", &spec, Options::default()).is_err());
    }
}
