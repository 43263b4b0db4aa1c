//! Derived bounds (`bounds auto`, or no `bounds` at all): for a term f(x, θ) and a parameter
//! θ_j, a θ-free L_j(x) with |f(x, θ̄) − f(x, θ)| ≤ L_j(x)·|θ̄_j − θ_j| whenever θ̄ and θ differ
//! in θ_j only, both in Θ⁰ (each parameter's range with its reference point θ₀_j,
//! [`crate::model::claim_ranges`]) — Assumption 2's
//! bound, built by a calculus of Lipschitz constants over the IR:
//!
//! - sums add, products take L(a)·|b| + |a|·L(b) (a factor free of θ_j contributes |a| only),
//!   quotients and powers the chain rule with a lower bound of the denominator;
//! - exp, ln and sqrt are bounded by monotonicity over the argument's range;
//! - sin, cos, tanh, abs, sat, min and max are 1-Lipschitz, and |sin|, |cos|, |tanh|, |sgn|,
//!   |sat| ≤ 1 where their argument moves with θ;
//! - a θ-free factor is kept as written (|v²| = v², |sgn(v)| ≤ 1), so the paper's hand bounds
//!   come out as the paper writes them (v², |x|, 1).
//!
//! - inf and sup over Θ⁰ follow monotonicity: odd powers, exp, ln, sqrt, tanh, sgn, sat rise
//!   with their argument, an odd negative power falls on each side of 0 (so its sup is at the
//!   base's inf), even powers and |·| are ≥ 0.
//!
//! Where a rule needs an end that Θ⁰ does not have (θ·x·exp(θx) over θ ≥ 0), or a denominator
//! whose least magnitude over Θ⁰ is not above 0 everywhere on the signals' domains (a pole of
//! L, as s/s² at s = 0), derivation stops with the reason, located by the caller. Every rule
//! has a property test (`auto/tests.rs`) against sampled values over random boxes. The result is a
//! proposal, not a proof: it becomes a claim like a declared bound, proved or refuted by
//! lac-verify before the law may rest on it.

use std::collections::HashMap;

use num_traits::Zero;

use crate::ir::print::{Printer, Style};
use crate::ir::{Fun, Graph, Id, Node, Var};
use crate::model::Bound;
use crate::model::range::Range;

/// Why no bound was derived: a sentence naming the sub-expression and the missing fact.
pub type Why = String;

/// What derivation knows of a spec's variables.
pub struct Context<'a> {
    /// Θ⁰ per parameter.
    pub ranges: &'a [Range],
    /// Each signal's declared domain (inner f64 ends), for the signs of θ-free factors.
    pub domains: &'a [Option<(f64, f64)>],
    /// Parameter names, for the reasons.
    pub params: &'a [String],
    /// Signal names, for the reasons.
    pub signals: &'a [String],
}

/// L_j(x) for f and θ_j, or why there is none.
pub fn lipschitz_bound(graph: &mut Graph, f: Id, j: u16, cx: &Context) -> Result<Id, Why> {
    let mut b = Bounder::new(graph, cx, j);
    b.lip(f)
}

/// Derived bounds of each component (a product's g or h, or a term's f alone): one per
/// parameter the component depends on, marked at `span`; the parameters no bound was derived
/// for, each with why.
pub fn component_bounds(
    graph: &mut Graph,
    comps: &[Id],
    span: proc_macro2::Span,
    cx: &Context,
) -> (Vec<Vec<Bound>>, Vec<(u16, Why)>) {
    let mut failed = Vec::new();
    let maps = comps
        .iter()
        .map(|&c| {
            let mut out = Vec::new();
            for j in 0..cx.params.len() as u16 {
                if !graph.depends_on(c, |v| v == Var::Param(j)) {
                    continue;
                }
                match lipschitz_bound(graph, c, j, cx) {
                    Ok(expr) => out.push(Bound {
                        param: j,
                        expr,
                        span,
                        derived: true,
                    }),
                    Err(why) => failed.push((j, why)),
                }
            }
            out
        })
        .collect();
    (maps, failed)
}

/// Which of the three quantities a memo entry holds.
#[derive(Clone, Copy, PartialEq, Eq, Hash)]
enum Kind {
    /// Lipschitz constant in θ_j.
    Lip,
    /// sup |n| over Θ⁰.
    Mag,
    /// sup n over Θ⁰.
    Upper,
    /// inf n over Θ⁰.
    Lower,
}

struct Bounder<'a> {
    g: &'a mut Graph,
    cx: &'a Context<'a>,
    j: u16,
    memo: HashMap<(Kind, Id), Result<Id, Why>>,
}

impl<'a> Bounder<'a> {
    /// A bounder of Lipschitz constants in θ_j (`j`) and of values over Θ⁰.
    fn new(g: &'a mut Graph, cx: &'a Context<'a>, j: u16) -> Self {
        Bounder {
            g,
            cx,
            j,
            memo: HashMap::new(),
        }
    }

    fn param(&self, k: u16) -> String {
        self.cx.params[usize::from(k)].clone()
    }

    /// n in the spec's notation.
    fn text(&self, n: Id) -> String {
        let names = |v: Var| match v {
            Var::Signal(i) => self.cx.signals[usize::from(i)].clone(),
            Var::Param(k) => self.param(k),
            _ => "e".into(),
        };
        Printer::new(self.g, Style::Math, &names).expr(n)
    }

    fn uses_theta(&self, n: Id) -> bool {
        self.g.depends_on(n, |v| matches!(v, Var::Param(_)))
    }

    fn uses_j(&self, n: Id) -> bool {
        let j = self.j;
        self.g.depends_on(n, |v| v == Var::Param(j))
    }

    /// a·b, with |x|·|y| = |x·y| (so |v|·|v| is v²).
    fn mul(&mut self, a: Id, b: Id) -> Id {
        if let (Node::Call(Fun::Abs, x), Node::Call(Fun::Abs, y)) = (self.g.node(a), self.g.node(b))
        {
            let p = self.g.mul(x, y);
            return self.g.call(Fun::Abs, p);
        }
        self.g.mul(a, b)
    }

    fn zero(&mut self) -> Id {
        self.g.constant(0.0)
    }

    fn one(&mut self) -> Id {
        self.g.constant(1.0)
    }

    /// Whether n is the exact constant 0 (an inexact constant near 0 is not).
    fn is_zero(&self, n: Id) -> bool {
        self.g.exact(n).is_some_and(|q| q.is_zero())
    }

    /// Whether n ≥ 0 wherever x lies in its domains, for any θ: syntactically, with the signs
    /// of the signals' declared domains.
    fn nonneg(&self, n: Id) -> bool {
        match self.g.node(n) {
            Node::Const(_) => self.g.constant_of(n).is_some_and(|c| c.lo >= 0.0),
            Node::Var(Var::Signal(i)) => self.domain(i).is_some_and(|(lo, _)| lo >= 0.0),
            Node::Var(Var::Param(k)) => self
                .cx
                .ranges
                .get(usize::from(k))
                .is_some_and(Range::nonneg),
            Node::Var(_) => false,
            Node::Add(a, b) | Node::Mul(a, b) | Node::Div(a, b) | Node::Min(a, b) => {
                self.nonneg(a) && self.nonneg(b)
            }
            Node::Max(a, b) => self.nonneg(a) || self.nonneg(b),
            Node::Select(_, a, b) => self.nonneg(a) && self.nonneg(b),
            Node::Neg(a) => self.nonpos(a),
            Node::Powi(a, k) => k % 2 == 0 || self.nonneg(a),
            Node::Call(Fun::Abs | Fun::Exp | Fun::Sqrt, _) => true,
            Node::Call(Fun::Tanh | Fun::Sgn | Fun::Sat, a) => self.nonneg(a),
            Node::Call(..) => false,
        }
    }

    fn nonpos(&self, n: Id) -> bool {
        match self.g.node(n) {
            Node::Const(_) => self.g.constant_of(n).is_some_and(|c| c.hi <= 0.0),
            Node::Neg(a) => self.nonneg(a),
            _ => false,
        }
    }

    /// Whether n > 0 wherever x lies in its domains, for any θ: syntactically, as
    /// [`Self::nonneg`], with an end of a domain or a range above 0 where a variable must be.
    /// What a quotient may divide by: a bound with 1/n has no pole on the domains.
    fn positive(&self, n: Id) -> bool {
        match self.g.node(n) {
            Node::Const(_) => self.g.constant_of(n).is_some_and(|c| c.lo > 0.0),
            Node::Var(Var::Signal(i)) => self.domain(i).is_some_and(|(lo, _)| lo > 0.0),
            Node::Var(Var::Param(k)) => self
                .cx
                .ranges
                .get(usize::from(k))
                .and_then(|r| r.lo)
                .is_some_and(|e| e.below > 0.0),
            Node::Var(_) => false,
            Node::Add(a, b) => {
                (self.positive(a) && self.nonneg(b)) || (self.nonneg(a) && self.positive(b))
            }
            Node::Mul(a, b) | Node::Div(a, b) | Node::Min(a, b) => {
                self.positive(a) && self.positive(b)
            }
            Node::Max(a, b) => self.positive(a) || self.positive(b),
            Node::Select(_, a, b) => self.positive(a) && self.positive(b),
            Node::Neg(a) => self.negative(a),
            Node::Powi(a, _) => self.positive(a),
            Node::Call(Fun::Exp, _) => true,
            Node::Call(Fun::Abs, a) => self.positive(a) || self.negative(a),
            Node::Call(Fun::Sqrt | Fun::Tanh | Fun::Sgn | Fun::Sat, a) => self.positive(a),
            Node::Call(..) => false,
        }
    }

    /// Whether n < 0 wherever x lies in its domains, for any θ (syntactically, as
    /// [`Self::positive`]).
    fn negative(&self, n: Id) -> bool {
        match self.g.node(n) {
            Node::Const(_) => self.g.constant_of(n).is_some_and(|c| c.hi < 0.0),
            Node::Var(Var::Signal(i)) => self.domain(i).is_some_and(|(_, hi)| hi < 0.0),
            Node::Var(Var::Param(k)) => self
                .cx
                .ranges
                .get(usize::from(k))
                .and_then(|r| r.hi)
                .is_some_and(|e| e.above < 0.0),
            Node::Add(a, b) => {
                (self.negative(a) && self.nonpos(b)) || (self.nonpos(a) && self.negative(b))
            }
            Node::Neg(a) => self.positive(a),
            Node::Powi(a, k) => k % 2 != 0 && self.negative(a),
            _ => false,
        }
    }

    /// Signal i's declared domain (inner f64 ends), if it has one.
    fn domain(&self, i: u16) -> Option<(f64, f64)> {
        self.cx.domains.get(usize::from(i)).copied().flatten()
    }

    fn memo(
        &mut self,
        kind: Kind,
        n: Id,
        f: impl FnOnce(&mut Self) -> Result<Id, Why>,
    ) -> Result<Id, Why> {
        if let Some(r) = self.memo.get(&(kind, n)) {
            return r.clone();
        }
        let r = f(self);
        self.memo.insert((kind, n), r.clone());
        r
    }

    /// A Lipschitz constant of n in θ_j over Θ⁰, free of θ.
    fn lip(&mut self, n: Id) -> Result<Id, Why> {
        if !self.uses_j(n) {
            return Ok(self.zero());
        }
        self.memo(Kind::Lip, n, |s| s.lip_node(n))
    }

    fn lip_node(&mut self, n: Id) -> Result<Id, Why> {
        match self.g.node(n) {
            Node::Const(_) => Ok(self.zero()),
            Node::Var(_) => Ok(self.one()),
            Node::Add(a, b) => {
                let (la, lb) = (self.lip(a)?, self.lip(b)?);
                Ok(self.g.add(la, lb))
            }
            Node::Mul(a, b) => {
                let left = self.scaled(a, b)?;
                let right = self.scaled(b, a)?;
                Ok(self.g.add(left, right))
            }
            Node::Div(a, b) => {
                // L(a/b) ≤ L(a)/m(b) + |a|·L(b)/m(b)², m(b) = inf |b|.
                let m = self.floor(b)?;
                let l = if self.uses_j(a) {
                    let la = self.lip(a)?;
                    self.g.div(la, m)
                } else {
                    self.zero()
                };
                let r = if self.uses_j(b) {
                    let (ma, lb) = (self.mag(a)?, self.lip(b)?);
                    let m2 = self.g.powi(m, 2);
                    let num = self.g.mul(ma, lb);
                    self.g.div(num, m2)
                } else {
                    self.zero()
                };
                Ok(self.g.add(l, r))
            }
            Node::Neg(a) => self.lip(a),
            Node::Powi(a, k) => {
                let la = self.lip(a)?;
                let kk = self.g.constant(f64::from(k.unsigned_abs()));
                let factor = if k > 0 {
                    let ma = self.mag(a)?;
                    self.g.powi(ma, k - 1)
                } else {
                    let m = self.floor(a)?;
                    let one = self.one();
                    let p = self.g.powi(m, k.unsigned_abs() as i32 + 1);
                    self.g.div(one, p)
                };
                let kf = self.g.mul(kk, factor);
                Ok(self.g.mul(kf, la))
            }
            Node::Call(f, a) => self.lip_call(f, a),
            Node::Min(a, b) | Node::Max(a, b) => {
                let (la, lb) = (self.lip(a)?, self.lip(b)?);
                Ok(self.g.max(la, lb))
            }
            // A condition that moves with θ_j can switch branches: a jump, no bound.
            Node::Select(c, ..) if self.uses_j(c) => Err(format!(
                "`{}` switches branches as `{}` moves, so it can jump",
                self.text(n),
                self.param(self.j)
            )),
            Node::Select(_, a, b) => {
                let (la, lb) = (self.lip(a)?, self.lip(b)?);
                Ok(self.g.max(la, lb))
            }
        }
    }

    /// L(a)·|b|: the part of L(a·b) that a moves, with |b| only where a moves with θ_j.
    fn scaled(&mut self, a: Id, b: Id) -> Result<Id, Why> {
        if !self.uses_j(a) {
            return Ok(self.zero());
        }
        let la = self.lip(a)?;
        if self.is_zero(la) {
            return Ok(la);
        }
        let mb = self.mag(b)?;
        Ok(self.mul(la, mb))
    }

    fn lip_call(&mut self, f: Fun, a: Id) -> Result<Id, Why> {
        let la = self.lip(a)?;
        let outer = match f {
            Fun::Sin | Fun::Cos | Fun::Tanh | Fun::Abs | Fun::Sat => return Ok(la),
            Fun::Exp => {
                let u = self.upper(a)?;
                self.g.call(Fun::Exp, u)
            }
            Fun::Ln => {
                let m = self.floor(a)?;
                let one = self.one();
                self.g.div(one, m)
            }
            Fun::Sqrt => {
                let m = self.floor(a)?;
                let r = self.g.call(Fun::Sqrt, m);
                let two = self.g.constant(2.0);
                let den = self.g.mul(two, r);
                let one = self.one();
                self.g.div(one, den)
            }
            Fun::Sgn => {
                let name = self.param(self.j);
                return Err(format!(
                    "f jumps where `{}` changes sign as `{name}` moves, so no Lipschitz bound in `{name}` exists",
                    self.text(a)
                ));
            }
        };
        Ok(self.mul(outer, la))
    }

    /// sup |n| over Θ⁰.
    fn mag(&mut self, n: Id) -> Result<Id, Why> {
        if !self.uses_theta(n) {
            return Ok(self.free_mag(n));
        }
        self.memo(Kind::Mag, n, |s| s.mag_node(n))
    }

    /// |n| for a θ-free n, split through products so the paper's forms come out: |v²| = v²,
    /// |sgn(v)| ≤ 1 (an upper bound of |n|, not |n| itself: see [`Self::free_abs`]).
    fn free_mag(&mut self, n: Id) -> Id {
        self.free_abs_or_mag(n, true)
    }

    /// |n| itself for a θ-free n, split through products as [`Self::free_mag`] (but keeping
    /// |sgn(v)|, which is 0 at v = 0): what a quotient's floor may be.
    fn free_abs(&mut self, n: Id) -> Id {
        self.free_abs_or_mag(n, false)
    }

    fn free_abs_or_mag(&mut self, n: Id, sgn_at_most_one: bool) -> Id {
        match self.g.node(n) {
            Node::Mul(a, b) => {
                let ma = self.free_abs_or_mag(a, sgn_at_most_one);
                let mb = self.free_abs_or_mag(b, sgn_at_most_one);
                self.mul(ma, mb)
            }
            Node::Neg(a) => self.free_abs_or_mag(a, sgn_at_most_one),
            Node::Call(Fun::Sgn, _) if sgn_at_most_one => self.one(),
            _ if self.nonneg(n) => n,
            _ => self.g.call(Fun::Abs, n),
        }
    }

    fn mag_node(&mut self, n: Id) -> Result<Id, Why> {
        match self.g.node(n) {
            Node::Var(Var::Param(k)) => {
                let (lo, hi) = self.ends(k)?;
                if self.nonneg(lo) {
                    Ok(hi)
                } else {
                    let (al, ah) = (self.g.call(Fun::Abs, lo), self.g.call(Fun::Abs, hi));
                    Ok(self.g.max(al, ah))
                }
            }
            Node::Add(a, b) => {
                // Constant value bounds when both ends fold (1 − tanh² ∈ [0, 1]), else the sum.
                if let (Ok(lo), Ok(hi)) = (self.lower(n), self.upper(n)) {
                    // From the constants' enclosures, so an inexact end is not rounded inward.
                    if let (Some(l), Some(h)) = (self.g.constant_of(lo), self.g.constant_of(hi)) {
                        let ends = [l.lo, l.hi, h.lo, h.hi];
                        if ends.iter().all(|v| v.is_finite()) {
                            let m = ends.into_iter().fold(0.0, |m: f64, v| m.max(v.abs()));
                            return Ok(self.g.constant(m));
                        }
                    }
                }
                let (ma, mb) = (self.mag(a)?, self.mag(b)?);
                Ok(self.g.add(ma, mb))
            }
            Node::Mul(a, b) => {
                let (ma, mb) = (self.mag(a)?, self.mag(b)?);
                Ok(self.mul(ma, mb))
            }
            Node::Div(a, b) => {
                let (ma, m) = (self.mag(a)?, self.floor(b)?);
                Ok(self.g.div(ma, m))
            }
            Node::Neg(a) => self.mag(a),
            Node::Powi(a, k) if k > 0 => {
                let ma = self.mag(a)?;
                Ok(self.g.powi(ma, k))
            }
            Node::Powi(a, k) => {
                let m = self.floor(a)?;
                let one = self.one();
                let p = self.g.powi(m, -k);
                Ok(self.g.div(one, p))
            }
            Node::Call(Fun::Sin | Fun::Cos | Fun::Tanh | Fun::Sgn | Fun::Sat, _) => Ok(self.one()),
            Node::Call(Fun::Abs, a) => self.mag(a),
            Node::Call(Fun::Exp | Fun::Sqrt, _) => self.upper(n),
            Node::Call(Fun::Ln, _) => {
                let (lo, hi) = (self.lower(n)?, self.upper(n)?);
                let (al, ah) = (self.g.call(Fun::Abs, lo), self.g.call(Fun::Abs, hi));
                Ok(self.g.max(al, ah))
            }
            Node::Min(a, b) | Node::Max(a, b) | Node::Select(_, a, b) => {
                let (ma, mb) = (self.mag(a)?, self.mag(b)?);
                Ok(self.g.max(ma, mb))
            }
            Node::Const(_) | Node::Var(_) => Ok(self.free_mag(n)),
        }
    }

    /// inf |n| over Θ⁰, which must be > 0 on the signals' domains: what a quotient or a
    /// negative power divides by. A floor that reaches 0 at a point of the domains (`s` for
    /// `ks + s` with ks ≥ 0 and s ≥ 0) would put a pole in the bound, so it is refused.
    fn floor(&mut self, n: Id) -> Result<Id, Why> {
        let m = if !self.uses_theta(n) {
            self.free_abs(n)
        } else if self.nonneg(n) || self.lower(n).is_ok_and(|l| self.nonneg(l)) {
            self.lower(n)?
        } else {
            let u = self.upper(n)?;
            self.g.neg(u)
        };
        if self.positive(m) {
            Ok(m)
        } else {
            Err(self.vanishes(n, m))
        }
    }

    /// Why `n` cannot be divided by: its floor `m` over the parameters' ranges is not above 0
    /// everywhere on the signals' domains, with a point where it is 0 when one is found.
    fn vanishes(&self, n: Id, m: Id) -> Why {
        let n_text = self.text(n);
        if self.g.constant_of(m).is_some() || !self.g.depends_on(m, |v| matches!(v, Var::Signal(_)))
        {
            return format!(
                "`{n_text}` may come arbitrarily close to 0 over the parameters' ranges, so the quotient has no bound"
            );
        }
        let at = match self.zero_of(m) {
            Some(point) => format!(", which is 0 at {point}"),
            None => ", which is not bounded away from 0 there".into(),
        };
        format!(
            "the bound would divide by the least |{n_text}| over the parameters' ranges, `{}`{at}: \
             it is unbounded on the signals' domains; narrow a domain or a range so that `{n_text}` stays away from 0",
            self.text(m)
        )
    }

    /// A point of the signals' domains, among their ends and 0, where the θ-free `m` is ≤ 0
    /// or undefined, in the spec's notation (`s = 0`).
    fn zero_of(&self, m: Id) -> Option<String> {
        let used: Vec<u16> = (0..self.cx.signals.len() as u16)
            .filter(|&i| self.g.depends_on(m, |v| v == Var::Signal(i)))
            .collect();
        let candidates: Vec<Vec<f64>> = used
            .iter()
            .map(|&i| {
                let (lo, hi) = self.domain(i).unwrap_or((f64::NEG_INFINITY, f64::INFINITY));
                let mut c: Vec<f64> = [0.0, lo, hi, -1.0, 1.0]
                    .into_iter()
                    .filter(|v| v.is_finite() && lo <= *v && *v <= hi)
                    .collect();
                c.dedup();
                c
            })
            .collect();
        let count: usize = candidates.iter().map(Vec::len).product();
        let mut signals = vec![0.0; self.cx.signals.len()];
        for k in 0..count.min(4096) {
            let mut rest = k;
            for (&i, c) in used.iter().zip(&candidates) {
                signals[usize::from(i)] = c[rest % c.len()];
                rest /= c.len();
            }
            let env = crate::ir::eval::Env {
                signals: &signals,
                ..Default::default()
            };
            let v = crate::ir::eval::eval(self.g, m, &env);
            if v.is_nan() || v <= 0.0 {
                let point: Vec<String> = used
                    .iter()
                    .map(|&i| {
                        format!(
                            "{} = {}",
                            self.cx.signals[usize::from(i)],
                            signals[usize::from(i)]
                        )
                    })
                    .collect();
                return Some(point.join(", "));
            }
        }
        None
    }

    /// Θ⁰_k's ends as nodes, or why a rule needs one Θ⁰_k lacks.
    fn ends(&mut self, k: u16) -> Result<(Id, Id), Why> {
        let r = self.cx.ranges[usize::from(k)];
        match (r.lo, r.hi) {
            (Some(lo), Some(hi)) => Ok((lo.id, hi.id)),
            _ => Err(self.unbounded(k)),
        }
    }

    fn unbounded(&self, k: u16) -> Why {
        let name = self.param(k);
        let missing = if self.cx.ranges[usize::from(k)].hi.is_none() {
            "above"
        } else {
            "below"
        };
        format!(
            "the bound grows without limit as `{name}` does (`{name}` is unbounded {missing}); \
             give it a range, as in `params {name} in [0, {name}_max]`, or the signals a domain"
        )
    }

    /// sup n over Θ⁰.
    fn upper(&mut self, n: Id) -> Result<Id, Why> {
        if !self.uses_theta(n) {
            return Ok(n);
        }
        self.memo(Kind::Upper, n, |s| s.extreme(n, true))
    }

    /// inf n over Θ⁰.
    fn lower(&mut self, n: Id) -> Result<Id, Why> {
        if !self.uses_theta(n) {
            return Ok(n);
        }
        self.memo(Kind::Lower, n, |s| s.extreme(n, false))
    }

    /// sup (`up`) or inf of n over Θ⁰.
    fn extreme(&mut self, n: Id, up: bool) -> Result<Id, Why> {
        let same = |s: &mut Self, a: Id| if up { s.upper(a) } else { s.lower(a) };
        let other = |s: &mut Self, a: Id| if up { s.lower(a) } else { s.upper(a) };
        match self.g.node(n) {
            Node::Var(Var::Param(k)) => {
                let r = self.cx.ranges[usize::from(k)];
                let end = if up { r.hi } else { r.lo };
                end.map(|e| e.id).ok_or_else(|| self.unbounded(k))
            }
            Node::Add(a, b) => {
                let (x, y) = (same(self, a)?, same(self, b)?);
                Ok(self.g.add(x, y))
            }
            Node::Neg(a) => {
                let x = other(self, a)?;
                Ok(self.g.neg(x))
            }
            Node::Mul(a, b) => self.extreme_product(a, b, up),
            // An odd positive power rises with its base.
            Node::Powi(a, k) if k % 2 != 0 && k > 0 => {
                let x = same(self, a)?;
                Ok(self.g.powi(x, k))
            }
            // An odd negative power falls on each side of 0, so over a base of one sign away
            // from 0 (the floor checks it) its sup is at the base's inf and its inf at the sup.
            Node::Powi(a, k) if k % 2 != 0 => {
                self.floor(a)?;
                let x = other(self, a)?;
                Ok(self.g.powi(x, k))
            }
            // Even powers and |·| are ≥ 0.
            Node::Powi(..) | Node::Call(Fun::Abs, _) if !up => Ok(self.zero()),
            Node::Call(f, a) => self.extreme_call(n, f, a, up),
            Node::Min(a, b) | Node::Max(a, b) => {
                let (x, y) = (same(self, a)?, same(self, b)?);
                Ok(if matches!(self.g.node(n), Node::Min(..)) {
                    self.g.min(x, y)
                } else {
                    self.g.max(x, y)
                })
            }
            // Either branch may be taken: the outer of their bounds.
            Node::Select(_, a, b) => {
                let (x, y) = (same(self, a)?, same(self, b)?);
                Ok(if up {
                    self.g.max(x, y)
                } else {
                    self.g.min(x, y)
                })
            }
            _ => {
                let m = self.mag(n)?;
                Ok(if up { m } else { self.g.neg(m) })
            }
        }
    }

    /// sup (`up`) or inf over Θ⁰ of n = f(a).
    fn extreme_call(&mut self, n: Id, f: Fun, a: Id, up: bool) -> Result<Id, Why> {
        let same = |s: &mut Self, a: Id| if up { s.upper(a) } else { s.lower(a) };
        match f {
            // ln has no inf where its argument may come to 0.
            Fun::Ln if !up => {
                let x = self.lower(a)?;
                if !self.positive(x) {
                    return Err(self.vanishes(a, x));
                }
                Ok(self.g.call(Fun::Ln, x))
            }
            // sqrt is ≥ 0 even where its argument's inf is a (loose) negative bound.
            Fun::Sqrt if !up => match self.lower(a) {
                Ok(x) if self.nonneg(x) => Ok(self.g.call(Fun::Sqrt, x)),
                Ok(x) => {
                    let zero = self.zero();
                    let x = self.g.max(x, zero);
                    Ok(self.g.call(Fun::Sqrt, x))
                }
                Err(_) => Ok(self.zero()),
            },
            // Non-decreasing functions.
            Fun::Exp | Fun::Tanh | Fun::Sqrt | Fun::Ln | Fun::Sgn | Fun::Sat => match same(self, a)
            {
                Ok(x) => Ok(self.g.call(f, x)),
                Err(_) if !up && f == Fun::Exp => Ok(self.zero()),
                Err(w) => Err(w),
            },
            Fun::Sin | Fun::Cos => Ok(self.g.constant(if up { 1.0 } else { -1.0 })),
            _ => {
                let m = self.mag(n)?;
                Ok(if up { m } else { self.g.neg(m) })
            }
        }
    }

    /// max(x, 0), or x where it is ≥ 0 by its form.
    fn at_least_zero(&mut self, x: Id) -> Id {
        if self.nonneg(x) {
            return x;
        }
        let zero = self.zero();
        self.g.max(x, zero)
    }

    /// sup (`up`) or inf of a·b over Θ⁰, by the sign of a θ-free factor where one is known.
    fn extreme_product(&mut self, a: Id, b: Id, up: bool) -> Result<Id, Why> {
        let (free, moving) = match (self.uses_theta(a), self.uses_theta(b)) {
            (false, _) => (a, b),
            (_, false) => (b, a),
            _ => {
                if self.nonneg(a) && self.nonneg(b) {
                    // Both ≥ 0: sup at the sups; inf at the infs, each at least 0 (a loose
                    // negative inf of each would make a positive, too large product).
                    let (x, y) = if up {
                        (self.upper(a)?, self.upper(b)?)
                    } else {
                        let (x, y) = (self.lower(a)?, self.lower(b)?);
                        (self.at_least_zero(x), self.at_least_zero(y))
                    };
                    return Ok(self.g.mul(x, y));
                }
                let (ma, mb) = (self.mag(a)?, self.mag(b)?);
                let m = self.g.mul(ma, mb);
                return Ok(if up { m } else { self.g.neg(m) });
            }
        };
        if self.nonneg(free) {
            let x = if up {
                self.upper(moving)?
            } else {
                self.lower(moving)?
            };
            Ok(self.g.mul(free, x))
        } else if self.nonpos(free) {
            let x = if up {
                self.lower(moving)?
            } else {
                self.upper(moving)?
            };
            Ok(self.g.mul(free, x))
        } else {
            let (lo, hi) = (self.lower(moving)?, self.upper(moving)?);
            let (x, y) = (self.g.mul(free, lo), self.g.mul(free, hi));
            Ok(if up {
                self.g.max(x, y)
            } else {
                self.g.min(x, y)
            })
        }
    }
}

/// Every derived bound of a model as `(name, L in the spec's notation)`, `term.param` or
/// `term.h[k].param`, for `lipgen check`.
pub fn listing(model: &crate::model::Model) -> Vec<(String, String)> {
    use crate::model::TermModel;
    let names = |v: Var| match v {
        Var::Signal(i) => model.signals[usize::from(i)].to_string(),
        Var::Param(j) => model.params[usize::from(j)].name.to_string(),
        _ => "e".into(),
    };
    let printer = Printer::new(&model.graph, Style::Math, &names);
    let pname = |b: &Bound| model.params[usize::from(b.param)].name.to_string();
    let mut out = Vec::new();
    for term in &model.terms {
        let label = &term.label;
        match &term.kind {
            TermModel::Linear { .. } => {}
            TermModel::Lipschitz { bounds, .. } => {
                for b in bounds.iter().filter(|b| b.derived) {
                    out.push((format!("{label}.{}", pname(b)), printer.expr(b.expr)));
                }
            }
            TermModel::Product {
                g_bounds, h_bounds, ..
            } => {
                for (which, maps) in [("g", g_bounds), ("h", h_bounds)] {
                    for (k, m) in maps.iter().enumerate() {
                        for b in m.iter().filter(|b| b.derived) {
                            let name = format!("{label}.{which}[{k}].{}", pname(b));
                            out.push((name, printer.expr(b.expr)));
                        }
                    }
                }
            }
        }
    }
    out
}

/// The f64 box of a θ-only expression (an estimate's target: θ_j, |θ_j|, S, S²) as θ ranges
/// over `ranges`, ends rounded outward; `None` where the box is unbounded.
pub fn value_range(graph: &mut Graph, id: Id, ranges: &[Range]) -> (Option<f64>, Option<f64>) {
    let names: Vec<String> = (0..ranges.len()).map(|j| format!("θ{j}")).collect();
    let cx = Context {
        ranges,
        domains: &[],
        params: &names,
        signals: &[],
    };
    let mut b = Bounder::new(graph, &cx, u16::MAX);
    let (lo, hi) = (b.lower(id), b.upper(id));
    let end = |g: &Graph, r: Result<Id, Why>, low: bool| {
        let c = g.constant_of(r.ok()?)?;
        let v = if low { c.lo } else { c.hi };
        v.is_finite().then_some(v)
    };
    (end(graph, lo, true), end(graph, hi, false))
}

#[cfg(test)]
mod tests;
