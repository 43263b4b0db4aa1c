//! Claims to z3 (the system libz3 through the `z3` crate 0.20, thread-local context).
//!
//! Polynomials are exact (powers by square-and-multiply over shared subterms, up to
//! [`MAX_DEGREE`]; constants as the decimal rationals the spec wrote), abs, sgn, sat, min and
//! max are if-then-else, and exp, ln, sqrt, sin, cos, tanh are fresh constants with the
//! axiom schemas of [`crate::prove::axioms`] (each application, and each ordered pair of
//! applications). unsat of the negated claim is a proof; a model is only a candidate
//! counterexample, checked numerically by the caller.
//!
//! Resource bounds: each claim runs on a thread of its own (a fresh z3 context) with a
//! deterministic `rlimit` and a deadline. z3's own `timeout` parameter is not used: with the
//! system libz3 4.8.12 its timer can deadlock inside `Z3_solver_check` (the thread-pool timer
//! of 4.8.10–4.8.12). Instead a watchdog interrupts the check at the deadline
//! (`Z3_interrupt`); and since some of z3's computations (polynomial arithmetic of high
//! degree, e.g. x¹⁰⁰⁰) do not poll for interruption, the caller stops waiting shortly after
//! the deadline and answers [`Answer::Unknown`], leaving the thread to finish (or to spin)
//! on its own.

use std::collections::HashMap;
use std::sync::mpsc::{self, RecvTimeoutError};
use std::thread;
use std::time::Duration;

use lac_generator::ir::{Fun, Graph, Id, Node, Var};
use z3::ast::{Bool, Real};
use z3::{Params, SatResult, Solver};

use crate::claim::{Claim, ParamDomain, Problem};
use crate::prove::axioms::{AngleSum, Arith, DoubleAngle, PAIRWISE, UNARY};
use crate::prove::falsify::Point;

/// The largest polynomial degree of a power the translator builds (|n| for x^n, and
/// deg(a)·|n| for a^n): z3 4.8's nonlinear arithmetic stops answering interruptions at a few
/// hundred (x⁵¹² takes seconds to stop, x¹⁰⁰⁰ does not stop at all), and already above 128
/// it runs into its timeout on claims it decides in under a second at 128 (|a·x²⁵⁵| ≤ |a|
/// on [−1, 1] timed out at 10 s; `a * x^128` is proved in 0.6 s), so larger powers are
/// refused at once with [`Answer::Unknown`] ("exponent too large for z3") and left to the
/// intervals.
pub const MAX_DEGREE: u32 = 128;

/// z3's deterministic resource limit per claim (its `rlimit` parameter), besides the
/// deadline, so that a claim's answer does not depend on the machine's speed or load. The
/// costliest claim of the specs in `generated/` uses about 61 000 units; z3 spends roughly
/// 10⁶ a second, so this is of the order of the default 10 s timeout.
pub const RLIMIT: u32 = 10_000_000;

/// How long after the deadline the caller still waits for an interrupted z3.
pub const GRACE: Duration = Duration::from_millis(500);

/// Applications of transcendental functions that get the pairwise axioms (the first ones in
/// translation order): the pairs grow quadratically.
const MAX_PAIRED: usize = 24;

/// What bounds one z3 check.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Limits {
    /// The deadline in milliseconds; 0 is refused (it is not "no deadline").
    pub timeout_ms: u32,
    /// z3's `rlimit`.
    pub rlimit: u32,
    /// The largest degree of a power (see [`MAX_DEGREE`]).
    pub max_degree: u32,
}

impl Limits {
    /// A deadline of `timeout_ms` with the default [`RLIMIT`] and [`MAX_DEGREE`].
    pub fn with_timeout(timeout_ms: u32) -> Self {
        Limits {
            timeout_ms,
            rlimit: RLIMIT,
            max_degree: MAX_DEGREE,
        }
    }
}

/// What z3 said.
#[derive(Debug)]
pub enum Answer {
    /// The negated claim is unsatisfiable.
    Proved,
    /// A model of the negated claim: a candidate counterexample.
    Candidate(Point),
    /// z3 gave up (incompleteness, its resource limit) or the claim could not be translated.
    Unknown(String),
    /// z3 ran out of time: a larger timeout may decide the claim.
    TimedOut(String),
}

struct Translator<'g> {
    graph: &'g Graph,
    vars: HashMap<Var, Real>,
    memo: HashMap<Id, Real>,
    degrees: HashMap<Id, u64>,
    max_degree: u32,
    apps: Vec<(Fun, Real, Real)>,
    /// Facts about fresh constants (enclosures of inexact constants).
    facts: Vec<Bool>,
    untranslatable: Option<String>,
    /// π, one constant for the whole query (between the rationals of `PI` and the next f64).
    pi: Option<Real>,
    /// The fresh constant of each application f(u), by f and the node u.
    applied: HashMap<(Fun, Id), Real>,
}

/// A z3 numeral for an exact rational.
fn exact_real(q: &num_rational::BigRational) -> Real {
    Real::from_rational_str(&q.numer().to_string(), &q.denom().to_string())
        .expect("a rational is a numeral")
}

/// a^n for n ≥ 1 by square-and-multiply: O(log n) terms, each square shared.
fn power(a: &Real, n: u32) -> Real {
    let mut result: Option<Real> = None;
    let mut square = a.clone();
    let mut k = n;
    loop {
        if k & 1 == 1 {
            result = Some(match result {
                None => square.clone(),
                Some(r) => r.times(&square),
            });
        }
        k >>= 1;
        if k == 0 {
            break;
        }
        square = square.times(&square);
    }
    result.unwrap_or_else(|| Translator::int(1))
}

/// A decimal rational for a finite f64, from its shortest round-trip representation.
fn rational(x: f64) -> Option<Real> {
    if !x.is_finite() {
        return None;
    }
    let s = format!("{x:e}"); // like "-1.5e-3"
    let (mant, exp) = s.split_once('e')?;
    let exp: i32 = exp.parse().ok()?;
    let neg = mant.starts_with('-');
    let mant = mant.trim_start_matches('-');
    let (int, frac) = mant.split_once('.').unwrap_or((mant, ""));
    let digits = format!("{int}{frac}");
    let shift = exp - frac.len() as i32;
    let (num, den) = if shift >= 0 {
        (
            format!("{digits}{}", "0".repeat(shift as usize)),
            "1".to_string(),
        )
    } else {
        (digits, format!("1{}", "0".repeat((-shift) as usize)))
    };
    let num = if neg { format!("-{num}") } else { num };
    Real::from_rational_str(&num, &den)
}

impl Translator<'_> {
    fn var(&mut self, v: Var) -> Real {
        self.vars
            .entry(v)
            .or_insert_with(|| {
                let name = match v {
                    Var::Signal(i) => format!("x{i}"),
                    Var::Error => "e".into(),
                    Var::Param(j) => format!("p{j}"),
                    Var::Estimate(k) => format!("est{k}"),
                    Var::Gain(k) => format!("gain{k}"),
                    Var::Eps => "eps".into(),
                    Var::State(i) => format!("s{i}"),
                    Var::Input => "u".into(),
                    Var::Time => "t".into(),
                    Var::Knob(k, i) => format!("{}{i}", k.field()),
                };
                Real::new_const(name)
            })
            .clone()
    }

    /// An integer constant. (Through `Z3_mk_numeral`: `Real::from_rational` needs
    /// `Z3_mk_real_int64`, which the system libz3 4.8 lacks.)
    fn int(n: i32) -> Real {
        Real::from_rational_str(&n.to_string(), "1").expect("an integer is a numeral")
    }

    /// A constant: its exact rational, or a fresh constant between the rational ends of its
    /// enclosure (π).
    fn constant(&mut self, k: u32) -> Real {
        let c = self.graph.constant_at(k);
        if let Some(q) = &c.exact {
            return exact_real(q);
        }
        if let Some(m) = &c.pi {
            let pi = self.pi();
            let b_pi = Real::mul(&[exact_real(&m.b), pi]);
            return Real::add(&[exact_real(&m.a), b_pi]);
        }
        match (rational(c.lo), rational(c.hi)) {
            (Some(lo), Some(hi)) => {
                let y = Real::fresh_const("c");
                self.facts.push(y.ge(&lo));
                self.facts.push(y.le(&hi));
                y
            }
            _ => {
                self.untranslatable = Some(format!("constant {} is not finite", c.value));
                Self::int(0)
            }
        }
    }

    /// The query's π.
    fn pi(&mut self) -> Real {
        if let Some(pi) = &self.pi {
            return pi.clone();
        }
        use std::f64::consts::PI;
        let pi = Real::fresh_const("pi");
        let ends = rational(PI).zip(rational(PI.next_up()));
        let (lo, hi) = ends.expect("the f64s around π are finite");
        self.facts.push(pi.gt(&lo));
        self.facts.push(pi.lt(&hi));
        self.pi = Some(pi.clone());
        pi
    }

    fn term(&mut self, id: Id) -> Real {
        if let Some(r) = self.memo.get(&id) {
            return r.clone();
        }
        let r = match self.graph.node(id) {
            Node::Const(k) => self.constant(k),
            Node::Var(v) => self.var(v),
            Node::Add(a, b) => {
                let (a, b) = (self.term(a), self.term(b));
                Real::add(&[a, b])
            }
            Node::Mul(a, b) => {
                let (a, b) = (self.term(a), self.term(b));
                Real::mul(&[a, b])
            }
            Node::Div(a, b) => {
                let (a, b) = (self.term(a), self.term(b));
                a.div(&b)
            }
            Node::Neg(a) => self.term(a).unary_minus(),
            Node::Powi(a, n) => self.powi(a, n),
            Node::Min(a, b) => {
                let (a, b) = (self.term(a), self.term(b));
                a.le(&b).ite(&a, &b)
            }
            Node::Max(a, b) => {
                let (a, b) = (self.term(a), self.term(b));
                a.ge(&b).ite(&a, &b)
            }
            Node::Select(c, a, b) => {
                let (c, a, b) = (self.term(c), self.term(a), self.term(b));
                c.le(Self::int(0)).ite(&a, &b)
            }
            Node::Call(f, arg) => {
                let a = self.term(arg);
                let (zero, one) = (Self::int(0), Self::int(1));
                match f {
                    Fun::Abs => a.ge(&zero).ite(&a, &a.unary_minus()),
                    Fun::Sgn => a
                        .gt(&zero)
                        .ite(&one, &a.lt(&zero).ite(&one.unary_minus(), &zero)),
                    Fun::Sat => a
                        .gt(&one)
                        .ite(&one, &a.lt(one.unary_minus()).ite(&one.unary_minus(), &a)),
                    _ => self.trig(f, arg),
                }
            }
        };
        self.memo.insert(id, r.clone());
        r
    }

    /// y = f(u) for the node u: a fresh constant the axioms speak of, one per (f, u).
    fn application(&mut self, f: Fun, u: Id) -> Real {
        if let Some(y) = self.applied.get(&(f, u)) {
            return y.clone();
        }
        let arg = self.term(u);
        let y = Real::fresh_const(f.name());
        self.apps.push((f, arg, y.clone()));
        self.applied.insert((f, u), y.clone());
        y
    }

    /// For sin or cos of 2·u (the exact constant 2 times u): the identity and u.
    fn halved(&self, f: Fun, arg: Id) -> Option<(DoubleAngle, Id)> {
        let rule = DoubleAngle::of(f)?;
        match self.graph.node(arg) {
            Node::Mul(k, u) if self.graph.is_int(k, 2) => Some((rule, u)),
            _ => None,
        }
    }

    /// For sin or cos of a + b with neither a constant: the identity and a, b. (With a
    /// constant part, sin(u + k) stays one application: z3 would know nothing of sin k.)
    fn split(&self, f: Fun, arg: Id) -> Option<(AngleSum, Id, Id)> {
        let rule = AngleSum::of(f)?;
        match self.graph.node(arg) {
            Node::Add(a, b) if !self.graph.is_const(a) && !self.graph.is_const(b) => {
                Some((rule, a, b))
            }
            _ => None,
        }
    }

    /// f(u) for a transcendental f: sin and cos of 2·v and of v + w rewritten by the
    /// double-angle and angle-sum identities (down to their smallest arguments), the rest
    /// one application.
    fn trig(&mut self, f: Fun, u: Id) -> Real {
        if let Some((rule, v)) = self.halved(f, u) {
            let (s, c) = (self.trig(Fun::Sin, v), self.trig(Fun::Cos, v));
            return rule.expand(&s, &c);
        }
        if let Some((rule, a, b)) = self.split(f, u) {
            let (sa, ca) = (self.trig(Fun::Sin, a), self.trig(Fun::Cos, a));
            let (sb, cb) = (self.trig(Fun::Sin, b), self.trig(Fun::Cos, b));
            return rule.expand((&sa, &ca), (&sb, &cb));
        }
        self.application(f, u)
    }

    /// The polynomial degree of [`Translator::trig`]'s term for f(u).
    fn trig_degree(&self, f: Fun, u: Id) -> u64 {
        if let Some((_, v)) = self.halved(f, u) {
            return 2 * self.trig_degree(Fun::Sin, v);
        }
        if let Some((_, a, b)) = self.split(f, u) {
            return self.trig_degree(Fun::Sin, a) + self.trig_degree(Fun::Sin, b);
        }
        1
    }

    /// An upper bound of the polynomial degree of `id` (a transcendental application counts
    /// as a variable, a double angle as a product of two).
    fn degree(&mut self, id: Id) -> u64 {
        if let Some(d) = self.degrees.get(&id) {
            return *d;
        }
        let d = match self.graph.node(id) {
            Node::Const(_) => 0,
            Node::Var(_) => 1,
            Node::Add(a, b) | Node::Min(a, b) | Node::Max(a, b) => {
                self.degree(a).max(self.degree(b))
            }
            Node::Select(c, a, b) => self.degree(c).max(self.degree(a)).max(self.degree(b)),
            Node::Mul(a, b) | Node::Div(a, b) => self.degree(a).saturating_add(self.degree(b)),
            Node::Neg(a) => self.degree(a),
            Node::Powi(a, n) => self.degree(a).saturating_mul(u64::from(n.unsigned_abs())),
            Node::Call(Fun::Abs | Fun::Sgn | Fun::Sat, a) => self.degree(a),
            Node::Call(f, u) => self.trig_degree(f, u),
        };
        self.degrees.insert(id, d);
        d
    }

    /// a^n, unless its degree exceeds the limit.
    fn powi(&mut self, a: Id, n: i32) -> Real {
        let m = n.unsigned_abs();
        let degree = self.degree(a).saturating_mul(u64::from(m));
        if m > self.max_degree || degree > u64::from(self.max_degree) {
            self.untranslatable = Some(format!(
                "exponent too large for z3 (a power of degree {} > {})",
                degree.max(u64::from(m)),
                self.max_degree
            ));
            return Self::int(0);
        }
        if m == 0 {
            return Self::int(1);
        }
        let p = power(&self.term(a), m);
        if n < 0 { Self::int(1).div(&p) } else { p }
    }

    /// The axiom schemas of [`crate::prove::axioms`] for the transcendental applications: the unary
    /// ones for each, the pairwise ones for each ordered pair of the first [`MAX_PAIRED`].
    fn axioms(&self) -> Vec<Bool> {
        let mut out = Vec::new();
        for (f, u, y) in &self.apps {
            for s in UNARY.iter().filter(|s| s.fun() == *f) {
                out.push(s.holds(u, y));
            }
        }
        let paired = &self.apps[..self.apps.len().min(MAX_PAIRED)];
        for (i, (f, u1, y1)) in paired.iter().enumerate() {
            for (k, (g, u2, y2)) in paired.iter().enumerate() {
                if i == k {
                    continue;
                }
                for s in PAIRWISE {
                    if s.funs() == (*f, *g) && (!s.same_argument() || u1.ast_eq(u2)) {
                        out.push(s.holds((u1, y1), (u2, y2)));
                    }
                }
            }
        }
        out
    }
}

/// Asks z3 for a point of the domain where `lhs > rhs`; `timeout_ms` bounds the search
/// (with the default [`Limits`] otherwise).
pub fn refute(pb: &Problem, lhs: Id, rhs: Id, timeout_ms: u32) -> Answer {
    refute_within(pb, lhs, rhs, Limits::with_timeout(timeout_ms))
}

/// Asks z3 for a point of the domain where the claim fails: lhs > rhs, or lhs ≥ rhs for a
/// [`Claim::strict`] claim (whose proof is then lhs < rhs everywhere).
pub fn refute_claim(pb: &Problem, claim: &Claim, timeout_ms: u32) -> Answer {
    let limits = Limits::with_timeout(timeout_ms);
    negation_within(pb, claim.lhs, claim.rhs, claim.strict, limits)
}

/// What a z3 thread needs of a [`Problem`] (owned: the thread may outlive the call).
struct Query {
    graph: Graph,
    signals: u16,
    params: Vec<ParamDomain>,
    domains: Vec<Option<(f64, f64)>>,
    domain_ends: Vec<Option<(Id, Id)>>,
    lhs: Id,
    rhs: Id,
    /// The claim is lhs < rhs: its negation is lhs ≥ rhs.
    strict: bool,
}

/// [`refute`] within `limits`: on a thread of its own, answered by the deadline (plus
/// [`GRACE`]) whatever z3 does.
pub fn refute_within(pb: &Problem, lhs: Id, rhs: Id, limits: Limits) -> Answer {
    negation_within(pb, lhs, rhs, false, limits)
}

/// [`refute_within`] of lhs ≤ rhs, or of lhs < rhs when `strict`.
fn negation_within(pb: &Problem, lhs: Id, rhs: Id, strict: bool, limits: Limits) -> Answer {
    if limits.timeout_ms == 0 {
        return Answer::TimedOut("a timeout of 0 ms leaves z3 no time".into());
    }
    let query = Query {
        graph: pb.graph.clone(),
        signals: pb.signals.len() as u16,
        params: pb.params.clone(),
        domains: pb.domains_outer.clone(),
        domain_ends: pb.domain_ends.clone(),
        lhs,
        rhs,
        strict,
    };
    let (answer, wait) = mpsc::channel();
    let spawned = thread::Builder::new()
        .name("z3".into())
        .spawn(move || answer.send(solve(&query, limits)));
    if let Err(e) = spawned {
        return Answer::Unknown(format!("no thread for z3: {e}"));
    }
    let deadline = Duration::from_millis(u64::from(limits.timeout_ms));
    match wait.recv_timeout(deadline + GRACE) {
        Ok(a) => a,
        Err(RecvTimeoutError::Timeout) => Answer::TimedOut(format!(
            "z3 did not stop at its deadline of {} ms (abandoned)",
            limits.timeout_ms
        )),
        Err(RecvTimeoutError::Disconnected) => Answer::Unknown("z3's thread failed".into()),
    }
}

/// `solver.check()`, interrupted at `deadline` by a watchdog thread; whether it was.
fn check_until(solver: &Solver, deadline: Duration) -> (SatResult, bool) {
    let handle = solver.get_context().handle();
    let (done, wait) = mpsc::channel::<()>();
    thread::scope(|s| {
        let watchdog = s.spawn(move || {
            let fired = matches!(wait.recv_timeout(deadline), Err(RecvTimeoutError::Timeout));
            if fired {
                handle.interrupt();
            }
            fired
        });
        let result = solver.check();
        drop(done);
        (result, watchdog.join().unwrap_or(false))
    })
}

/// The claim's negation with its domain and axioms, checked by z3 (in this thread's context).
fn solve(q: &Query, limits: Limits) -> Answer {
    let mut tr = Translator {
        graph: &q.graph,
        vars: HashMap::new(),
        memo: HashMap::new(),
        degrees: HashMap::new(),
        max_degree: limits.max_degree,
        apps: Vec::new(),
        facts: Vec::new(),
        untranslatable: None,
        pi: None,
        applied: HashMap::new(),
    };
    let l = tr.term(q.lhs);
    let r = tr.term(q.rhs);
    if let Some(why) = tr.untranslatable.take() {
        return Answer::Unknown(why);
    }
    let solver = Solver::new();
    let mut params = Params::new();
    params.set_u32("rlimit", limits.rlimit);
    solver.set_params(&params);
    let vars: Vec<(Var, Real)> = tr.vars.iter().map(|(v, r)| (*v, r.clone())).collect();
    if let Err(why) = assert_domains(&mut tr, &solver, q, &vars) {
        return Answer::Unknown(why);
    }
    for a in tr.axioms().iter().chain(&tr.facts) {
        solver.assert(a);
    }
    // The negated claim: lhs > rhs, or lhs ≥ rhs for a strict claim.
    solver.assert(if q.strict { l.ge(&r) } else { l.gt(&r) });
    let deadline = Duration::from_millis(u64::from(limits.timeout_ms));
    match check_until(&solver, deadline) {
        (SatResult::Unsat, _) => Answer::Proved,
        (SatResult::Unknown, true) => {
            Answer::TimedOut(format!("timed out after {} ms", limits.timeout_ms))
        }
        (SatResult::Unknown, false) => Answer::Unknown(
            solver
                .get_reason_unknown()
                .unwrap_or_else(|| "unknown".into()),
        ),
        (SatResult::Sat, _) => {
            let Some(model) = solver.get_model() else {
                return Answer::Unknown("sat without a model".into());
            };
            Answer::Candidate(counterexample(q, &model, &vars))
        }
    }
}

/// The ranges of the parameters and the domains of the signals that occur, asserted; `Err`
/// when a domain end has no rational value.
fn assert_domains(
    tr: &mut Translator,
    solver: &Solver,
    q: &Query,
    vars: &[(Var, Real)],
) -> Result<(), String> {
    let p = q.params.len() as u16;
    for (v, r) in vars {
        match v {
            Var::Param(j) => {
                let range = q.params[usize::from(j % p)].range;
                if let Some(lo) = range.lo {
                    let l = tr.term(lo.id);
                    solver.assert(r.ge(&l));
                }
                if let Some(hi) = range.hi {
                    let h = tr.term(hi.id);
                    solver.assert(r.le(&h));
                }
            }
            Var::Signal(i) => {
                if let Some((lo, hi)) = q.domain_ends.get(usize::from(*i)).copied().flatten() {
                    let (l, h) = (tr.term(lo), tr.term(hi));
                    solver.assert(r.ge(&l));
                    solver.assert(r.le(&h));
                } else if let Some((lo, hi)) = q.domains.get(usize::from(*i)).copied().flatten() {
                    match (rational(lo), rational(hi)) {
                        (Some(l), Some(h)) => {
                            solver.assert(r.ge(&l));
                            solver.assert(r.le(&h));
                        }
                        _ => return Err("a domain end has no rational value".into()),
                    }
                }
            }
            _ => {}
        }
    }
    Ok(())
}

/// z3's model as a point: the prover checks it in f64 before it counts as a counterexample.
fn counterexample(q: &Query, model: &z3::Model, vars: &[(Var, Real)]) -> Point {
    let p = q.params.len() as u16;
    let value = |v: Var| -> f64 {
        vars.iter()
            .find(|(w, _)| *w == v)
            .and_then(|(_, r)| model.eval(r, true))
            .and_then(|x| x.approx(20).trim_end_matches('?').parse().ok())
            .unwrap_or(0.0)
    };
    Point {
        signals: (0..q.signals).map(|i| value(Var::Signal(i))).collect(),
        error: value(Var::Error),
        params: (0..2 * p).map(|j| value(Var::Param(j))).collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use z3::ast::Ast;

    #[test]
    fn decimal_rationals_are_exact() {
        let r = rational(0.05).unwrap();
        assert_eq!(r.as_rational(), Some((1, 20)));
        assert_eq!(rational(-1.5e-3).unwrap().as_rational(), Some((-3, 2000)));
        assert_eq!(rational(28.0).unwrap().as_rational(), Some((28, 1)));
        assert!(rational(f64::NAN).is_none());
    }

    #[test]
    fn square_and_multiply_is_the_power() {
        let three = Translator::int(3);
        for n in 1..=39u32 {
            let p = power(&three, n).simplify();
            assert_eq!(p.as_rational(), Some((3i64.pow(n), 1)), "3^{n}");
        }
    }
}
