//! Symbolic ∂/∂v of IR expressions, for derived bounds (L_j = |∂f/∂θ_j| where that is free of
//! θ), the linear-term regressor φ_j = ∂f/∂θ_j, and the verifier's derivative form.

use std::collections::HashMap;

use crate::ir::{Fun, Graph, Id, Node, Var};

/// Why a derivative does not exist everywhere.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NotSmooth {
    /// sgn or sat of an expression in the variable: a jump, no Lipschitz bound in general.
    Jump(Id),
    /// abs, min or max of an expression in the variable: Lipschitz but not differentiable.
    Kink(Id),
}

/// ∂root/∂var, or where the expression is not differentiable in `var`.
pub fn derivative(graph: &mut Graph, root: Id, var: Var) -> Result<Id, NotSmooth> {
    let mut memo = HashMap::new();
    d(graph, root, var, &mut memo)
}

fn d(g: &mut Graph, id: Id, var: Var, memo: &mut HashMap<Id, Id>) -> Result<Id, NotSmooth> {
    if let Some(&r) = memo.get(&id) {
        return Ok(r);
    }
    if !g.depends_on(id, |v| v == var) {
        let z = g.constant(0.0);
        memo.insert(id, z);
        return Ok(z);
    }
    let out = match g.node(id) {
        Node::Const(_) => g.constant(0.0),
        Node::Var(v) => g.constant(if v == var { 1.0 } else { 0.0 }),
        Node::Add(a, b) => {
            let (da, db) = (d(g, a, var, memo)?, d(g, b, var, memo)?);
            g.add(da, db)
        }
        Node::Mul(a, b) => {
            let (da, db) = (d(g, a, var, memo)?, d(g, b, var, memo)?);
            let l = g.mul(da, b);
            let r = g.mul(a, db);
            g.add(l, r)
        }
        Node::Div(a, b) => {
            // (a/b)' = a'/b − a·b'/b²
            let (da, db) = (d(g, a, var, memo)?, d(g, b, var, memo)?);
            let l = g.div(da, b);
            let ab = g.mul(a, db);
            let b2 = g.powi(b, 2);
            let r = g.div(ab, b2);
            g.sub(l, r)
        }
        Node::Neg(a) => {
            let da = d(g, a, var, memo)?;
            g.neg(da)
        }
        Node::Powi(a, n) => {
            let da = d(g, a, var, memo)?;
            let k = g.constant(f64::from(n));
            // aⁿ⁻¹, as aⁿ / a where n − 1 is below i32's range.
            let p = match n.checked_sub(1) {
                Some(m) => g.powi(a, m),
                None => {
                    let an = g.powi(a, n);
                    g.div(an, a)
                }
            };
            let kp = g.mul(k, p);
            g.mul(kp, da)
        }
        Node::Call(f, a) => {
            let da = d(g, a, var, memo)?;
            let outer = outer_derivative(g, id, f, a)?;
            g.mul(outer, da)
        }
        Node::Min(..) | Node::Max(..) => return Err(NotSmooth::Kink(id)),
        // Piecewise: exact where the condition does not move with `var`; otherwise the
        // expression may switch branches, a jump.
        Node::Select(c, ..) if g.depends_on(c, |v| v == var) => return Err(NotSmooth::Jump(id)),
        Node::Select(c, a, b) => {
            let (da, db) = (d(g, a, var, memo)?, d(g, b, var, memo)?);
            g.select(c, da, db)
        }
    };
    memo.insert(id, out);
    Ok(out)
}

/// f′(a) of the call `id` = f(a), in terms of a and of `id` itself (exp′ = exp, tanh′ = 1 −
/// tanh²); where f has a kink or a jump, that.
fn outer_derivative(g: &mut Graph, id: Id, f: Fun, a: Id) -> Result<Id, NotSmooth> {
    let outer = match f {
        Fun::Exp => id,
        Fun::Ln => {
            let one = g.constant(1.0);
            g.div(one, a)
        }
        Fun::Sqrt => {
            let two = g.constant(2.0);
            let den = g.mul(two, id);
            let one = g.constant(1.0);
            g.div(one, den)
        }
        Fun::Sin => g.call(Fun::Cos, a),
        Fun::Cos => {
            let s = g.call(Fun::Sin, a);
            g.neg(s)
        }
        Fun::Tanh => {
            let one = g.constant(1.0);
            let t2 = g.powi(id, 2);
            g.sub(one, t2)
        }
        Fun::Abs => return Err(NotSmooth::Kink(id)),
        Fun::Sgn | Fun::Sat => return Err(NotSmooth::Jump(id)),
    };
    Ok(outer)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ir::eval::{Env, eval};

    #[test]
    fn derivative_of_stribeck_h2_in_w() {
        // h2 = sgn(v)·exp(−v²w), ∂h2/∂w = −v²·sgn(v)·exp(−v²w)
        let mut g = Graph::new();
        let v = g.var(Var::Signal(0));
        let w = g.var(Var::Param(0));
        let v2 = g.powi(v, 2);
        let p = g.mul(v2, w);
        let np = g.neg(p);
        let e = g.call(Fun::Exp, np);
        let s = g.call(Fun::Sgn, v);
        let h = g.mul(s, e);
        let dh = derivative(&mut g, h, Var::Param(0)).unwrap();
        for (vv, ww) in [(0.3, 2.0), (-1.5, 0.1), (2.0, 0.0)] {
            let env = Env {
                signals: &[vv],
                params: &[ww],
                ..Env::default()
            };
            let want = -vv * vv * vv.signum() * (-vv * vv * ww).exp();
            assert!((eval(&g, dh, &env) - want).abs() <= 1e-15 * want.abs().max(1.0));
        }
    }

    #[test]
    fn sgn_of_theta_has_no_derivative() {
        let mut g = Graph::new();
        let x = g.var(Var::Signal(0));
        let t = g.var(Var::Param(0));
        let tx = g.mul(t, x);
        let s = g.call(Fun::Sgn, tx);
        assert!(matches!(
            derivative(&mut g, s, Var::Param(0)),
            Err(NotSmooth::Jump(_))
        ));
        let sx = g.call(Fun::Sgn, x);
        let f = g.mul(t, sx);
        let df = derivative(&mut g, f, Var::Param(0)).unwrap();
        assert_eq!(df, sx);
    }
}
