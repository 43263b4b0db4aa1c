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
        let x = eval_node(graph, *node, &vals, env);
        vals.push(x);
    }
    roots.iter().map(|r| vals[r.0 as usize]).collect()
}

/// Evaluates one expression.
pub fn eval(graph: &Graph, root: Id, env: &Env) -> f64 {
    eval_many(graph, &[root], env)[0]
}

#[inline]
fn eval_node(graph: &Graph, node: Node, vals: &[f64], env: &Env) -> f64 {
    let v = |id: Id| vals[id.0 as usize];
    match node {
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
        Node::Select(c, a, b) => {
            if v(c) <= 0.0 {
                v(a)
            } else {
                v(b)
            }
        }
    }
}

/// The nodes some roots need, in arena order: [`eval_many`] for loops that evaluate the same
/// roots many times (simulations), skipping the rest of a large arena (a robot's graph holds
/// its regressor's derivation and every claim besides the law). Same values as [`eval_many`].
#[derive(Clone, Debug)]
pub struct Tape {
    /// The needed nodes in arena order, their children renumbered to positions in this list,
    /// and a constant's index renumbered to its place in `values`.
    nodes: Vec<Node>,
    /// The constants' f64 values, read without a look-up in the graph's table.
    values: Vec<f64>,
    /// The roots' positions in `nodes`.
    roots: Vec<usize>,
}

impl Tape {
    /// The tape of `roots`.
    pub fn new(graph: &Graph, roots: &[Id]) -> Tape {
        let live = graph.reachable_from(roots);
        let mut slot = vec![u32::MAX; live.len()];
        let (mut nodes, mut values) = (Vec::new(), Vec::new());
        let at = |slot: &[u32], c: Id| Id(slot[c.0 as usize]);
        for (i, _) in live.iter().enumerate().filter(|(_, l)| **l) {
            let node = match graph.nodes()[i] {
                Node::Const(k) => {
                    values.push(graph.constant_at(k).value);
                    Node::Const(values.len() as u32 - 1)
                }
                n @ Node::Var(_) => n,
                Node::Add(a, b) => Node::Add(at(&slot, a), at(&slot, b)),
                Node::Mul(a, b) => Node::Mul(at(&slot, a), at(&slot, b)),
                Node::Div(a, b) => Node::Div(at(&slot, a), at(&slot, b)),
                Node::Min(a, b) => Node::Min(at(&slot, a), at(&slot, b)),
                Node::Max(a, b) => Node::Max(at(&slot, a), at(&slot, b)),
                Node::Neg(a) => Node::Neg(at(&slot, a)),
                Node::Powi(a, n) => Node::Powi(at(&slot, a), n),
                Node::Call(f, a) => Node::Call(f, at(&slot, a)),
                Node::Select(c, a, b) => Node::Select(at(&slot, c), at(&slot, a), at(&slot, b)),
            };
            slot[i] = nodes.len() as u32;
            nodes.push(node);
        }
        Tape {
            roots: roots.iter().map(|r| slot[r.0 as usize] as usize).collect(),
            nodes,
            values,
        }
    }

    /// The roots' values at `env`, in the order they were given; `scratch` is reused storage.
    pub fn eval(&self, graph: &Graph, env: &Env, scratch: &mut Vec<f64>) -> Vec<f64> {
        let mut out = vec![0.0; self.roots.len()];
        self.eval_to(graph, env, scratch, &mut out);
        out
    }

    /// How many roots the tape gives.
    pub fn len(&self) -> usize {
        self.roots.len()
    }

    /// Whether the tape has no roots.
    pub fn is_empty(&self) -> bool {
        self.roots.is_empty()
    }

    /// [`Tape::eval`] into `out` (one slot per root), allocating nothing once `scratch` has
    /// grown: for the loops that evaluate a tape at every sample.
    pub fn eval_to(&self, graph: &Graph, env: &Env, scratch: &mut Vec<f64>, out: &mut [f64]) {
        scratch.clear();
        scratch.reserve(self.nodes.len());
        for &node in &self.nodes {
            let x = match node {
                Node::Const(k) => self.values[k as usize],
                n => eval_node(graph, n, scratch, env),
            };
            scratch.push(x);
        }
        for (o, &r) in out.iter_mut().zip(&self.roots) {
            *o = scratch[r];
        }
    }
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

    #[test]
    fn a_tape_gives_eval_manys_values_and_skips_what_its_roots_do_not_need() {
        let mut g = Graph::new();
        let x = g.var(Var::Signal(0));
        let y = g.var(Var::Signal(1));
        g.call(Fun::Ln, y); // NaN at y < 0: would poison nothing, but is skipped
        let x2 = g.powi(x, 3);
        let s = g.call(Fun::Sin, x);
        let r1 = g.add(x2, s);
        let r2 = g.mul(r1, y);
        let env = Env {
            signals: &[0.7, -2.0],
            ..Env::default()
        };
        let tape = Tape::new(&g, &[r2, r1]);
        let mut scratch = Vec::new();
        assert_eq!(
            tape.eval(&g, &env, &mut scratch),
            eval_many(&g, &[r2, r1], &env)
        );
        assert_eq!(
            tape.nodes.len(),
            6,
            "x, y, x³, sin x, their sum and the product"
        );
        assert!(
            !tape
                .nodes
                .iter()
                .any(|n| matches!(n, Node::Call(Fun::Ln, _))),
            "ln y is not needed"
        );
    }

    #[test]
    fn a_tape_reads_its_constants_as_the_graph_holds_them() {
        let mut g = Graph::new();
        let x = g.var(Var::Signal(0));
        let skipped = g.constant(7.25);
        g.mul(skipped, x); // not a root's: its constant is not on the tape
        let a = g.constant(0.1);
        let b = g.constant(-3.5);
        let ax = g.mul(a, x);
        let r = g.add(ax, b);
        let env = Env {
            signals: &[2.0],
            ..Env::default()
        };
        let tape = Tape::new(&g, &[r, a]);
        assert_eq!(tape.values, [0.1, -3.5]);
        let got = tape.eval(&g, &env, &mut Vec::new());
        assert_eq!(got, eval_many(&g, &[r, a], &env));
        assert_eq!(got, [0.1 * 2.0 - 3.5, 0.1]);
    }
}
