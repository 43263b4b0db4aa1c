//! f64 evaluation of the IR: the reference semantics that emitted code must reproduce.

use crate::ir::{Graph, Id, Node, Var};

/// Values of the variables an expression may mention.
#[derive(Clone, Copy, Debug, Default)]
pub struct Env<'a> {
    /// Measured signals x, by declaration order.
    pub signals: &'a [f64],
    /// The error e.
    pub error: f64,
    /// The true parameters θ, by declaration order.
    pub params: &'a [f64],
    /// The estimates, by their index in the law.
    pub estimates: &'a [f64],
    /// The adaptation gains, by estimate index.
    pub gains: &'a [f64],
    /// The boundary-layer width ε.
    pub eps: f64,
    /// Plant states.
    pub states: &'a [f64],
    /// The plant's input u.
    pub input: f64,
    /// Time t.
    pub time: f64,
}

impl Env<'_> {
    fn var(&self, v: Var) -> f64 {
        let at = |xs: &[f64], i: u16| xs.get(usize::from(i)).copied().unwrap_or(f64::NAN);
        match v {
            Var::Signal(i) => at(self.signals, i),
            Var::Error => self.error,
            Var::Param(i) => at(self.params, i),
            Var::Estimate(i) => at(self.estimates, i),
            Var::Gain(i) => at(self.gains, i),
            Var::Eps => self.eps,
            Var::State(i) => at(self.states, i),
            Var::Input => self.input,
            Var::Time => self.time,
        }
    }
}

/// Deterministic pseudo-random numbers in [0, 1) (xorshift64) for the numeric identity checks
/// of plants and regressors at sample points.
pub fn unit_samples(mut state: u64) -> impl FnMut() -> f64 {
    move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// Evaluates the given roots in one pass over the arena, sharing common subexpressions.
pub fn eval_many(graph: &Graph, roots: &[Id], env: &Env) -> Vec<f64> {
    let Some(top) = roots.iter().map(|r| r.0).max() else {
        return Vec::new();
    };
    let mut vals: Vec<f64> = Vec::with_capacity(top as usize + 1);
    for node in &graph.nodes()[..=top as usize] {
        let v = |id: Id| vals[id.0 as usize];
        let x = match *node {
            Node::Const(k) => graph.constant_at(k).value,
            Node::Var(var) => env.var(var),
            Node::Add(a, b) => v(a) + v(b),
            Node::Mul(a, b) => v(a) * v(b),
            Node::Div(a, b) => v(a) / v(b),
            Node::Neg(a) => -v(a),
            Node::Powi(a, n) => v(a).powi(n),
            Node::Call(f, a) => f.apply(v(a)),
            Node::Min(a, b) => v(a).min(v(b)),
            Node::Max(a, b) => v(a).max(v(b)),
        };
        vals.push(x);
    }
    roots.iter().map(|r| vals[r.0 as usize]).collect()
}

/// Evaluates one expression.
pub fn eval(graph: &Graph, root: Id, env: &Env) -> f64 {
    eval_many(graph, &[root], env)[0]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ir::Fun;

    #[test]
    fn evaluates_stribeck_h2() {
        let mut g = Graph::new();
        let v = g.var(Var::Signal(0));
        let w = g.var(Var::Param(0));
        let v2 = g.powi(v, 2);
        let p = g.mul(v2, w);
        let np = g.neg(p);
        let e = g.call(Fun::Exp, np);
        let s = g.call(Fun::Sgn, v);
        let h = g.mul(s, e);
        let env = Env {
            signals: &[-0.5],
            params: &[4.0],
            ..Env::default()
        };
        assert_eq!(eval(&g, h, &env), -(-1.0f64).exp());
    }
}
