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
    /// A robot's Λ, K_D and ε per joint ([`Var::Knob`]), in the order of [`crate::ir::Knob::ALL`].
    pub knobs: [&'a [f64]; 3],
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
            Var::Knob(k, i) => at(self.knobs[k as usize], i),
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

/// The nodes some roots need: [`eval_many`] for loops that evaluate the same roots many times
/// (simulations), skipping the rest of a large arena (a robot's graph holds its regressor's
/// derivation and every claim besides the law). Same values as [`eval_many`], bit for bit.
///
/// It is compiled to a flat program over one array of value slots: the constants first (copied
/// in at once), then the variables (read from the environment once each), then one operation per
/// remaining node in arena order, each reading earlier slots by position. An evaluation is one
/// pass of a single `match` per operation, with nothing looked up in the graph.
#[derive(Clone, Debug)]
pub struct Tape {
    /// The constants' f64 values: slots `0..values.len()`.
    values: Vec<f64>,
    /// The variables, in the slots after the constants.
    vars: Vec<Var>,
    /// The operations, in the slots after the variables, in arena order.
    ops: Vec<Op>,
    /// The roots' slots.
    roots: Vec<usize>,
    /// This tape's number, unique in the process: which tape a [`Slots`] holds the constants of.
    id: u64,
}

/// Value slots bound to one [`Tape`] at a time: [`Tape::eval_slots`] writes a tape's constants
/// into them once and afterwards only its variables and operations, for the loops that evaluate
/// the same tape at every step. Any tape may use any `Slots`: one that held another tape's
/// constants is refilled.
#[derive(Clone, Debug, Default)]
pub struct Slots {
    /// The tape whose constants `vals` starts with (`None`: none yet).
    tape: Option<u64>,
    vals: Vec<f64>,
}

/// A tape operation: [`Node`] with its children as slots (`Square` is `Powi(a, 2)`, which
/// `powi` computes as a · a).
#[derive(Clone, Copy, Debug)]
enum Op {
    Add(u32, u32),
    Mul(u32, u32),
    Div(u32, u32),
    Neg(u32),
    Square(u32),
    Powi(u32, i32),
    Call(crate::ir::Fun, u32),
    Min(u32, u32),
    Max(u32, u32),
    Select(u32, u32, u32),
}

impl Tape {
    /// The tape of `roots`.
    pub fn new(graph: &Graph, roots: &[Id]) -> Tape {
        let live = graph.reachable_from(roots);
        let needed = || {
            live.iter()
                .enumerate()
                .filter(|(_, l)| **l)
                .map(|(i, _)| (i, graph.nodes()[i]))
        };
        let mut slot = vec![u32::MAX; live.len()];
        let (mut values, mut vars) = (Vec::new(), Vec::new());
        for (i, node) in needed() {
            if let Node::Const(k) = node {
                slot[i] = values.len() as u32;
                values.push(graph.constant_at(k).value);
            }
        }
        for (i, node) in needed() {
            if let Node::Var(v) = node {
                slot[i] = (values.len() + vars.len()) as u32;
                vars.push(v);
            }
        }
        let mut ops = Vec::new();
        for (i, node) in needed() {
            let at = |c: Id| slot[c.0 as usize];
            let op = match node {
                Node::Const(_) | Node::Var(_) => continue,
                Node::Add(a, b) => Op::Add(at(a), at(b)),
                Node::Mul(a, b) => Op::Mul(at(a), at(b)),
                Node::Div(a, b) => Op::Div(at(a), at(b)),
                Node::Min(a, b) => Op::Min(at(a), at(b)),
                Node::Max(a, b) => Op::Max(at(a), at(b)),
                Node::Neg(a) => Op::Neg(at(a)),
                Node::Powi(a, 2) => Op::Square(at(a)),
                Node::Powi(a, n) => Op::Powi(at(a), n),
                Node::Call(f, a) => Op::Call(f, at(a)),
                Node::Select(c, a, b) => Op::Select(at(c), at(a), at(b)),
            };
            slot[i] = (values.len() + vars.len() + ops.len()) as u32;
            ops.push(op);
        }
        static NEXT: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
        Tape {
            roots: roots.iter().map(|r| slot[r.0 as usize] as usize).collect(),
            values,
            vars,
            ops,
            id: NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed),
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

    /// How many nodes the tape evaluates: its constants, variables and operations.
    pub fn nodes(&self) -> usize {
        self.values.len() + self.vars.len() + self.ops.len()
    }

    /// [`Tape::eval`] into `out` (one slot per root), allocating nothing once `scratch` has
    /// grown: for the loops that evaluate a tape at every sample. `_graph` is the arena the
    /// tape was built from (the tape holds all it needs of it).
    pub fn eval_to(&self, _graph: &Graph, env: &Env, scratch: &mut Vec<f64>, out: &mut [f64]) {
        scratch.clear();
        scratch.reserve(self.nodes());
        scratch.extend_from_slice(&self.values);
        self.run(env, scratch, out);
    }

    /// [`Tape::eval_to`] in slots bound to this tape: the constants are written the first time
    /// only. The same values, bit for bit.
    pub fn eval_slots(&self, env: &Env, slots: &mut Slots, out: &mut [f64]) {
        if slots.tape == Some(self.id) {
            slots.vals.truncate(self.values.len());
        } else {
            slots.vals.clear();
            slots.vals.reserve(self.nodes());
            slots.vals.extend_from_slice(&self.values);
            slots.tape = Some(self.id);
        }
        self.run(env, &mut slots.vals, out);
    }

    /// The variables and operations after the constants already in `vals`, then the roots into
    /// `out`.
    fn run(&self, env: &Env, vals: &mut Vec<f64>, out: &mut [f64]) {
        vals.extend(self.vars.iter().map(|&v| env.var(v)));
        for &op in &self.ops {
            let x = {
                let v = |i: u32| vals[i as usize];
                match op {
                    Op::Add(a, b) => v(a) + v(b),
                    Op::Mul(a, b) => v(a) * v(b),
                    Op::Div(a, b) => v(a) / v(b),
                    Op::Neg(a) => -v(a),
                    Op::Square(a) => v(a) * v(a),
                    Op::Powi(a, n) => v(a).powi(n),
                    Op::Call(f, a) => f.apply(v(a)),
                    Op::Min(a, b) => v(a).min(v(b)),
                    Op::Max(a, b) => v(a).max(v(b)),
                    Op::Select(c, a, b) => {
                        if v(c) <= 0.0 {
                            v(a)
                        } else {
                            v(b)
                        }
                    }
                }
            };
            vals.push(x);
        }
        for (o, &r) in out.iter_mut().zip(&self.roots) {
            *o = vals[r];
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
            tape.nodes(),
            6,
            "x, y, x³, sin x, their sum and the product"
        );
        assert!(
            !tape.ops.iter().any(|n| matches!(n, Op::Call(Fun::Ln, _))),
            "ln y is not needed"
        );
    }

    #[test]
    fn slots_keep_a_tapes_constants_and_are_refilled_for_another_tape() {
        let mut g = Graph::new();
        let x = g.var(Var::Signal(0));
        let (two, three) = (g.constant(2.0), g.constant(3.0));
        let a = g.mul(two, x);
        let sum = g.add(x, three);
        let b = g.div(sum, two);
        let (ta, tb) = (Tape::new(&g, &[a]), Tape::new(&g, &[b]));
        let mut slots = Slots::default();
        let mut out = [0.0];
        for (tape, root, x) in [(&ta, a, 1.5), (&ta, a, -4.0), (&tb, b, 1.5), (&ta, a, 7.0)] {
            let env = Env {
                signals: &[x],
                ..Env::default()
            };
            tape.eval_slots(&env, &mut slots, &mut out);
            assert_eq!(out[0].to_bits(), eval(&g, root, &env).to_bits(), "x = {x}");
        }
        assert_eq!(
            out[0], 14.0,
            "the first tape's constants again after the second's"
        );
    }

    #[test]
    fn a_tapes_square_is_powi_2_bit_for_bit() {
        let mut g = Graph::new();
        let x = g.var(Var::Signal(0));
        let roots: Vec<Id> = [2, 3, -2].iter().map(|&n| g.powi(x, n)).collect();
        let tape = Tape::new(&g, &roots);
        assert!(matches!(tape.ops[0], Op::Square(_)));
        let mut scratch = Vec::new();
        for x in [0.1, -1.7e-3, 3.0f64.sqrt(), 1e200, -0.0, f64::NAN] {
            let env = Env {
                signals: &[x],
                ..Env::default()
            };
            let got = tape.eval(&g, &env, &mut scratch);
            let want = eval_many(&g, &roots, &env);
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&got), bits(&want), "at {x}");
        }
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
