//! Claims to z3 (the system libz3 through the `z3` crate 0.20, thread-local context).
//!
//! Polynomials are exact (powers as products, constants as the decimal rationals the spec
//! wrote), abs, sgn, sat, min and max are if-then-else, and exp, ln, sqrt, sin, cos, tanh are
//! fresh constants with sound axioms: exp > 0, exp(u) ≥ 1 + u, u ≤ 0 ⇒ exp(u) ≤ 1, monotone and
//! mean-value bounds between any two uses; |sin|, |cos| ≤ 1, |sin u| ≤ |u|, sin² + cos² = 1,
//! 1-Lipschitz; |tanh| < 1, tanh(u)·u ≥ 0, |tanh u| ≤ |u|; sqrt ≥ 0 with sqrt² = u; ln by its
//! tangent and secant bounds. unsat of the negated claim is a proof; a model is only a candidate
//! counterexample, checked numerically by the caller.

use std::collections::HashMap;

use lac_generator::ir::{Fun, Graph, Id, Node, Var};
use z3::ast::{Bool, Real};
use z3::{Params, SatResult, Solver};

use crate::claim::Problem;
use crate::falsify::Point;

/// What z3 said.
pub enum Answer {
    /// The negated claim is unsatisfiable.
    Proved,
    /// A model of the negated claim: a candidate counterexample.
    Candidate(Point),
    /// z3 gave up (timeout, incompleteness) or the claim could not be translated.
    Unknown(String),
}

struct Translator<'g> {
    graph: &'g Graph,
    vars: HashMap<Var, Real>,
    memo: HashMap<Id, Real>,
    apps: Vec<(Fun, Real, Real)>,
    /// Facts about fresh constants (enclosures of inexact constants).
    facts: Vec<Bool>,
    untranslatable: Option<String>,
}

/// A z3 numeral for an exact rational.
fn exact_real(q: &num_rational::BigRational) -> Real {
    Real::from_rational_str(&q.numer().to_string(), &q.denom().to_string())
        .expect("a rational is a numeral")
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
            Node::Powi(a, n) => {
                let a = self.term(a);
                let p = Real::mul(&vec![a; n.unsigned_abs() as usize]);
                if n < 0 { Self::int(1).div(&p) } else { p }
            }
            Node::Min(a, b) => {
                let (a, b) = (self.term(a), self.term(b));
                a.le(&b).ite(&a, &b)
            }
            Node::Max(a, b) => {
                let (a, b) = (self.term(a), self.term(b));
                a.ge(&b).ite(&a, &b)
            }
            Node::Call(f, a) => {
                let a = self.term(a);
                let (zero, one) = (Self::int(0), Self::int(1));
                match f {
                    Fun::Abs => a.ge(&zero).ite(&a, &a.unary_minus()),
                    Fun::Sgn => a
                        .gt(&zero)
                        .ite(&one, &a.lt(&zero).ite(&one.unary_minus(), &zero)),
                    Fun::Sat => a
                        .gt(&one)
                        .ite(&one, &a.lt(one.unary_minus()).ite(&one.unary_minus(), &a)),
                    _ => {
                        let y = Real::fresh_const(f.name());
                        self.apps.push((f, a, y.clone()));
                        y
                    }
                }
            }
        };
        self.memo.insert(id, r.clone());
        r
    }

    /// Sound facts about the transcendental applications.
    fn axioms(&self) -> Vec<Bool> {
        let (zero, one) = (Self::int(0), Self::int(1));
        let abs = |r: &Real| r.ge(&zero).ite(r, &r.unary_minus());
        let sq = |r: &Real| Real::mul(&[r.clone(), r.clone()]);
        let mut out = Vec::new();
        for (f, u, y) in &self.apps {
            match f {
                Fun::Exp => {
                    out.push(y.gt(&zero));
                    out.push(y.ge(Real::add(&[one.clone(), u.clone()])));
                    out.push(u.le(&zero).implies(y.le(&one)));
                    out.push(u.ge(&zero).implies(y.ge(&one)));
                    // e^u ≤ 1/(1 − u) for u < 1
                    let one_minus = Real::sub(&[one.clone(), u.clone()]);
                    out.push(
                        u.lt(&one)
                            .implies(Real::mul(&[y.clone(), one_minus]).le(&one)),
                    );
                }
                Fun::Sin | Fun::Cos => {
                    out.push(y.le(&one));
                    out.push(y.ge(one.unary_minus()));
                    if *f == Fun::Sin {
                        out.push(sq(y).le(sq(u)));
                    } else {
                        let half = Real::from_rational_str("1", "2").expect("a numeral");
                        out.push(y.ge(Real::sub(&[one.clone(), Real::mul(&[half, sq(u)])])));
                    }
                }
                Fun::Tanh => {
                    out.push(y.lt(&one));
                    out.push(y.gt(one.unary_minus()));
                    out.push(Real::mul(&[y.clone(), u.clone()]).ge(&zero));
                    out.push(sq(y).le(sq(u)));
                }
                Fun::Sqrt => {
                    out.push(y.ge(&zero));
                    out.push(u.ge(&zero).implies(sq(y).eq(u)));
                }
                Fun::Ln => {
                    out.push(
                        u.gt(&zero)
                            .implies(y.le(Real::sub(&[u.clone(), one.clone()]))),
                    );
                    out.push(u.gt(&zero).implies(
                        Real::mul(&[y.clone(), u.clone()]).ge(Real::sub(&[u.clone(), one.clone()])),
                    ));
                }
                Fun::Abs | Fun::Sgn | Fun::Sat => {}
            }
        }
        // Between any two applications of the same function.
        let limit = self.apps.len().min(24);
        for i in 0..limit {
            for k in i + 1..limit {
                let (f, u1, y1) = &self.apps[i];
                let (g, u2, y2) = &self.apps[k];
                if f == g {
                    if matches!(f, Fun::Exp | Fun::Tanh | Fun::Sqrt | Fun::Ln) {
                        out.push(u1.le(u2).implies(y1.le(y2)));
                        out.push(u2.le(u1).implies(y2.le(y1)));
                    }
                    let du = Real::sub(&[u2.clone(), u1.clone()]);
                    let dy = Real::sub(&[y2.clone(), y1.clone()]);
                    match f {
                        Fun::Exp => {
                            // mean value: e^{u1}(u2 − u1) ≤ e^{u2} − e^{u1} ≤ e^{u2}(u2 − u1) for u1 ≤ u2
                            let lo = Real::mul(&[y1.clone(), du.clone()]);
                            let hi = Real::mul(&[y2.clone(), du.clone()]);
                            out.push(u1.le(u2).implies(Bool::and(&[lo.le(&dy), dy.le(&hi)])));
                            out.push(u2.le(u1).implies(Bool::and(&[hi.le(&dy), dy.le(&lo)])));
                        }
                        Fun::Sin | Fun::Cos | Fun::Tanh => out.push(abs(&dy).le(abs(&du))),
                        _ => {}
                    }
                } else if matches!((f, g), (Fun::Sin, Fun::Cos) | (Fun::Cos, Fun::Sin))
                    && u1.ast_eq(u2)
                {
                    out.push(Real::add(&[sq(y1), sq(y2)]).eq(&one));
                }
            }
        }
        out
    }
}

/// Asks z3 for a point of the domain where `lhs > rhs`; `timeout_ms` bounds the search.
pub fn refute(pb: &Problem, lhs: Id, rhs: Id, timeout_ms: u32) -> Answer {
    let mut tr = Translator {
        graph: &pb.graph,
        vars: HashMap::new(),
        memo: HashMap::new(),
        apps: Vec::new(),
        facts: Vec::new(),
        untranslatable: None,
    };
    let l = tr.term(lhs);
    let r = tr.term(rhs);
    if let Some(why) = tr.untranslatable.take() {
        return Answer::Unknown(why);
    }
    let solver = Solver::new();
    let mut params = Params::new();
    params.set_u32("timeout", timeout_ms);
    solver.set_params(&params);
    let p = pb.params.len() as u16;
    let vars: Vec<(Var, Real)> = tr.vars.iter().map(|(v, r)| (*v, r.clone())).collect();
    for (v, r) in &vars {
        match v {
            Var::Param(j) if pb.params[usize::from(j % p)].1 => {
                solver.assert(r.ge(Translator::int(0)))
            }
            Var::Signal(i) => {
                if let Some((lo, hi)) = pb.domains.get(usize::from(*i)).copied().flatten() {
                    match (rational(lo), rational(hi)) {
                        (Some(l), Some(h)) => {
                            solver.assert(r.ge(&l));
                            solver.assert(r.le(&h));
                        }
                        _ => return Answer::Unknown("a domain end has no rational value".into()),
                    }
                }
            }
            _ => {}
        }
    }
    for a in tr.axioms().iter().chain(&tr.facts) {
        solver.assert(a);
    }
    solver.assert(l.gt(&r));
    match solver.check() {
        SatResult::Unsat => Answer::Proved,
        SatResult::Unknown => Answer::Unknown(
            solver
                .get_reason_unknown()
                .unwrap_or_else(|| "unknown".into()),
        ),
        SatResult::Sat => {
            let Some(model) = solver.get_model() else {
                return Answer::Unknown("sat without a model".into());
            };
            let value = |v: Var| -> f64 {
                vars.iter()
                    .find(|(w, _)| *w == v)
                    .and_then(|(_, r)| model.eval(r, true))
                    .and_then(|x| x.approx(20).trim_end_matches('?').parse().ok())
                    .unwrap_or(0.0)
            };
            let point = Point {
                signals: (0..pb.signals.len() as u16)
                    .map(|i| value(Var::Signal(i)))
                    .collect(),
                error: value(Var::Error),
                params: (0..2 * p).map(|j| value(Var::Param(j))).collect(),
            };
            Answer::Candidate(point)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decimal_rationals_are_exact() {
        let r = rational(0.05).unwrap();
        assert_eq!(r.as_rational(), Some((1, 20)));
        assert_eq!(rational(-1.5e-3).unwrap().as_rational(), Some((-3, 2000)));
        assert_eq!(rational(28.0).unwrap().as_rational(), Some((28, 1)));
        assert!(rational(f64::NAN).is_none());
    }
}
