//! Side conditions: where an expression is defined, and continuous in a variable.
//!
//! The derivative form ∀ξ: |∂f/∂θ_j(x, ξ)| ≤ L_j(x) implies the two-point bound only where
//! f(x, ·) is continuous on every segment of Θ (and differentiable off a countable set, which
//! holds for the smooth functions the derivative form admits: [`lac_generator::ir::diff`] refuses
//! abs, min, max, sgn and sat of θ). f is continuous in θ_j wherever every θ_j-dependent
//! denominator is non-zero, every θ_j-dependent ln argument is positive and every θ_j-dependent
//! sqrt argument is non-negative; `x·(a−c)³/((a−c)²·|a−c|)` is x·sgn(a − c), a jump through
//! a 0/0 that the derivative (0 off a = c) would hide.
//!
//! Each condition is written as a claim lhs ≤ rhs in the IR, so the same provers decide it:
//! c ≥ 0 as −c ≤ 0, c > 0 as −sgn(c) ≤ −1, c ≠ 0 as −|sgn(c)| ≤ −1 (sgn is exact in z3 and in
//! interval arithmetic, so no rounding blurs the strict inequalities).

use lac_generator::ir::{Fun, Graph, Id, Node, Var};

use crate::interval::Interval;

/// What a condition requires of its expression c.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// c ≠ 0: a denominator, or the base of a negative power.
    NonZero,
    /// c > 0: an argument of ln.
    Positive,
    /// c ≥ 0: an argument of sqrt.
    NonNegative,
}

/// One condition, as lhs ≤ rhs over the claim's domain.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Condition {
    /// What it requires.
    pub kind: Kind,
    /// The expression it constrains.
    pub expr: Id,
    /// Left side of the equivalent inequality.
    pub lhs: Id,
    /// Right side.
    pub rhs: Id,
}

impl Kind {
    /// The condition in words.
    pub fn words(self) -> &'static str {
        match self {
            Kind::NonZero => "denominator ≠ 0",
            Kind::Positive => "ln argument > 0",
            Kind::NonNegative => "sqrt argument ≥ 0",
        }
    }
}

/// The condition of `kind` on c, as an inequality lhs ≤ rhs.
pub fn condition(g: &mut Graph, kind: Kind, c: Id) -> Condition {
    let (lhs, rhs) = match kind {
        Kind::NonNegative => (g.neg(c), g.constant(0.0)),
        Kind::Positive => {
            let s = g.call(Fun::Sgn, c);
            (g.neg(s), g.constant(-1.0))
        }
        Kind::NonZero => {
            let s = g.call(Fun::Sgn, c);
            let a = g.call(Fun::Abs, s);
            (g.neg(a), g.constant(-1.0))
        }
    };
    Condition {
        kind,
        expr: c,
        lhs,
        rhs,
    }
}

/// The conditions under which `root` is defined: for every node it uses (only those that
/// depend on `var`, when given) a denominator or negative power's base non-zero, an ln
/// argument positive, a sqrt argument non-negative. In node order, without repeats.
pub fn conditions(g: &mut Graph, root: Id, var: Option<Var>) -> Vec<(Kind, Id)> {
    let live = g.reachable(root);
    let mut out: Vec<(Kind, Id)> = Vec::new();
    for (i, &l) in live.iter().enumerate() {
        if !l {
            continue;
        }
        let need = match g.node(Id(i as u32)) {
            Node::Div(_, b) => Some((Kind::NonZero, b)),
            Node::Powi(a, n) if n < 0 => Some((Kind::NonZero, a)),
            Node::Call(Fun::Ln, a) => Some((Kind::Positive, a)),
            Node::Call(Fun::Sqrt, a) => Some((Kind::NonNegative, a)),
            _ => None,
        };
        let Some((kind, c)) = need else { continue };
        if var.is_some_and(|v| !g.depends_on(c, |w| w == v)) || out.contains(&(kind, c)) {
            continue;
        }
        out.push((kind, c));
    }
    out
}

/// Whether everything the roots use is certainly defined where `vals` (enclosures of every
/// node, see [`crate::interval::eval_nodes`]) were taken: no denominator may be 0, no ln
/// argument ≤ 0, no sqrt argument < 0. A counterexample must be a point where the claim means
/// something.
pub fn defined_at(g: &Graph, roots: &[Id], vals: &[Interval]) -> bool {
    let live = g.reachable_from(roots);
    let nonzero = |i: Interval| i.lo > 0.0 || i.hi < 0.0;
    live.iter().enumerate().filter(|&(_, &l)| l).all(|(i, _)| {
        let v = |id: Id| vals[id.0 as usize];
        match g.node(Id(i as u32)) {
            Node::Div(_, b) => nonzero(v(b)),
            Node::Powi(a, n) if n < 0 => nonzero(v(a)),
            Node::Call(Fun::Ln, a) => v(a).lo > 0.0,
            Node::Call(Fun::Sqrt, a) => v(a).lo >= 0.0,
            _ => true,
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use lac_generator::ir::eval::{Env, eval};

    fn holds(g: &Graph, c: &Condition, x: f64) -> bool {
        let env = Env {
            signals: &[x],
            ..Env::default()
        };
        eval(g, c.lhs, &env) <= eval(g, c.rhs, &env)
    }

    /// Each encoding is true exactly where its condition is.
    #[test]
    fn encodings_mean_their_conditions() {
        let mut g = Graph::new();
        let x = g.var(Var::Signal(0));
        for (kind, truth) in [
            (Kind::NonZero, (|x| x != 0.0) as fn(f64) -> bool),
            (Kind::Positive, |x| x > 0.0),
            (Kind::NonNegative, |x| x >= 0.0),
        ] {
            let c = condition(&mut g, kind, x);
            for v in [-2.0, -1e-300, 0.0, 1e-300, 3.0] {
                assert_eq!(holds(&g, &c, v), truth(v), "{kind:?} at {v}");
            }
        }
    }

    #[test]
    fn only_conditions_in_the_variable_when_asked() {
        let mut g = Graph::new();
        let x = g.var(Var::Signal(0));
        let a = g.var(Var::Param(0));
        let xa = g.add(x, a);
        let num = g.call(Fun::Ln, x);
        let f = g.div(num, xa);
        let all = conditions(&mut g, f, None);
        assert_eq!(all, vec![(Kind::Positive, x), (Kind::NonZero, xa)]);
        let in_a = conditions(&mut g, f, Some(Var::Param(0)));
        assert_eq!(in_a, vec![(Kind::NonZero, xa)]);
    }
}
