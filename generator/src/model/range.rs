//! Declared ranges: a signal's domain `x in [lo, hi]` and a parameter's range Θ_j
//! (`θ in [lo, hi]`, `θ > lo`, `lo <= θ < hi`, …), each end a node of the graph (exact for z3)
//! with a rigorous f64 enclosure.
//!
//! The laws compare f(x, θ) with f(x, θ₀) (eq. 5, Theorem 3, with the reference point θ₀ of
//! [`crate::model::Reference`]), so every bound the proofs use must hold on the segment from θ₀
//! to θ: claims range over the hull of Θ_j and θ₀_j — [`Range::with_zero`] where θ₀_j = 0, else
//! [`Range::closure`] — while true values and samples of θ come from Θ_j itself.

use proc_macro2::Span;

use crate::diag::Ctxt;
use crate::ir::{Graph, Id};
use crate::model::{Scope, number_node};
use crate::syntax::ast::{Expr, RangeDecl};

/// One end of a range: its node and a rigorous f64 enclosure below ≤ end ≤ above; `open` when
/// the end itself is excluded.
#[derive(Clone, Copy, Debug)]
pub struct End {
    /// The end as a node of the graph.
    pub id: Id,
    /// An f64 at or below the real end.
    pub below: f64,
    /// An f64 at or above the real end.
    pub above: f64,
    /// The end is excluded (`θ > lo`, `θ < hi`).
    pub open: bool,
}

impl End {
    /// The end of the constant expression `e`, enclosed by the constant's own enclosure where
    /// it folded to one, else by its f64 value widened by 4 ulps (libm functions are within 1
    /// ulp).
    pub(crate) fn lower(
        graph: &mut Graph,
        scope: &Scope,
        e: &Expr,
        open: bool,
        cx: &mut Ctxt,
        what: &str,
    ) -> Option<End> {
        let (id, v) = number_node(graph, scope, e, cx, what)?;
        let (below, above) = match graph.constant_of(id) {
            Some(c) => (c.lo, c.hi),
            None => {
                let (mut lo, mut hi) = (v, v);
                for _ in 0..4 {
                    (lo, hi) = (lo.next_down(), hi.next_up());
                }
                (lo, hi)
            }
        };
        Some(End {
            id,
            below,
            above,
            open,
        })
    }

    /// A closed end at the f64 `v`, as the graph's constant of it.
    pub fn exact(graph: &mut Graph, v: f64) -> End {
        let id = graph.constant(v);
        let (below, above) = graph.constant_of(id).map_or((v, v), |c| (c.lo, c.hi));
        End {
            id,
            below,
            above,
            open: false,
        }
    }

    /// The end's f64 value: itself where it is one f64, else its enclosure's midpoint.
    pub fn nearest(&self) -> f64 {
        if self.is_point() {
            self.below
        } else {
            self.below / 2.0 + self.above / 2.0
        }
    }

    /// Whether the end is one f64 exactly.
    fn is_point(&self) -> bool {
        self.below == self.above
    }
}

/// A parameter's range Θ_j: lo ≤ θ_j ≤ hi (or strict at an open end), either end optional.
#[derive(Clone, Copy, Debug, Default)]
pub struct Range {
    /// The lower end; `None`: unbounded below.
    pub lo: Option<End>,
    /// The upper end; `None`: unbounded above.
    pub hi: Option<End>,
}

impl Range {
    /// θ_j ≥ 0 throughout Θ_j (eq. 5); otherwise of unknown sign (Theorem 3).
    pub fn nonneg(&self) -> bool {
        self.lo.is_some_and(|e| e.below >= 0.0)
    }

    /// Whether the f64 `v` certainly lies in Θ_j (an end too close to tell rejects it).
    pub fn admits(&self, v: f64) -> bool {
        // An enclosure end that is not the end itself lies strictly beyond it.
        let above_lo = self
            .lo
            .is_none_or(|e| v > e.above || (v == e.above && (!e.open || !e.is_point())));
        let below_hi = self
            .hi
            .is_none_or(|e| v < e.below || (v == e.below && (!e.open || !e.is_point())));
        v.is_finite() && above_lo && below_hi
    }

    /// The f64 ends inside Θ_j (−∞/∞ where unbounded): every finite f64 between them that is
    /// not an open end's own value is in Θ_j; sampling and counterexamples live here.
    pub fn inner(&self) -> (f64, f64) {
        let lo = self.lo.map_or(f64::NEG_INFINITY, |e| {
            if e.open && e.is_point() {
                e.above.next_up()
            } else {
                e.above
            }
        });
        let hi = self.hi.map_or(f64::INFINITY, |e| {
            if e.open && e.is_point() {
                e.below.next_down()
            } else {
                e.below
            }
        });
        (lo, hi)
    }

    /// The f64 ends outside Θ_j's closure (−∞/∞ where unbounded): what interval proofs cover.
    pub fn outer(&self) -> (f64, f64) {
        (
            self.lo.map_or(f64::NEG_INFINITY, |e| e.below),
            self.hi.map_or(f64::INFINITY, |e| e.above),
        )
    }

    /// `t` brought into the range: reflected at an end it passed (|t| for [0, ∞)), then
    /// clamped to the f64 ends inside; samplers keep their spread near 0 this way.
    pub fn fold(&self, t: f64) -> f64 {
        let (lo, hi) = self.inner();
        let mut v = t;
        if v < lo {
            v = lo + (lo - v);
        }
        if v > hi {
            v = hi - (v - hi);
        }
        v.clamp(lo, hi)
    }

    /// The f64 ends inside the range, when both are finite.
    pub fn bounded(&self) -> Option<(f64, f64)> {
        let (lo, hi) = self.inner();
        (lo.is_finite() && hi.is_finite()).then_some((lo, hi))
    }

    /// A point of Θ_j for a unit sample u ∈ [0, 1): uniform between bounded ends, within 3 of a
    /// single end, in [−3, 3) for a free parameter.
    pub fn sample(&self, u: f64) -> f64 {
        let (lo, hi) = self.inner();
        let v = match (lo.is_finite(), hi.is_finite()) {
            (true, true) => lo + u * (hi - lo),
            (true, false) => lo + 3.0 * u,
            (false, true) => hi - 3.0 * u,
            (false, false) => 6.0 * u - 3.0,
        };
        v.clamp(lo, hi)
    }

    /// The closed hull of Θ_j and 0, where the claims must hold: the laws use f(x, θ) − f(x, 0)
    /// along the segment from 0 to θ.
    pub fn with_zero(&self, graph: &mut Graph) -> Range {
        Range {
            lo: self.lo.map(|e| end_with_zero(graph, e, true)),
            hi: self.hi.map(|e| end_with_zero(graph, e, false)),
        }
    }

    /// Θ_j's closure: its ends closed. Where the claims of a parameter whose reference point
    /// θ₀_j lies in it hold (see [`crate::model::Reference`]).
    pub fn closure(&self) -> Range {
        let closed = |e: End| End { open: false, ..e };
        Range {
            lo: self.lo.map(closed),
            hi: self.hi.map(closed),
        }
    }

    /// Θ_j in the spec's notation, with the f64 values of the ends: `θ ≥ 0`, `0 < θ ≤ 5`, ….
    pub fn describe(&self, name: &str) -> String {
        let rel = |open: bool| if open { "<" } else { "≤" };
        let mid = |e: &End| {
            if e.is_point() {
                e.below
            } else {
                (e.below + e.above) / 2.0
            }
        };
        match (&self.lo, &self.hi) {
            (None, None) => format!("{name} ∈ ℝ"),
            (Some(l), None) => format!("{name} {} {}", if l.open { ">" } else { "≥" }, mid(l)),
            (None, Some(h)) => format!("{name} {} {}", rel(h.open), mid(h)),
            (Some(l), Some(h)) => {
                format!(
                    "{} {} {name} {} {}",
                    mid(l),
                    rel(l.open),
                    rel(h.open),
                    mid(h)
                )
            }
        }
    }
}

/// One end of a range's hull with 0, closed: 0 where the end lies on 0's side, the end itself
/// where it lies beyond 0, min(end, 0) (max for an upper end) where its enclosure straddles 0.
fn end_with_zero(graph: &mut Graph, e: End, lower: bool) -> End {
    let zero = graph.constant(0.0);
    let (on_zeros_side, beyond) = if lower {
        (e.below >= 0.0, e.above <= 0.0)
    } else {
        (e.above <= 0.0, e.below >= 0.0)
    };
    let closed = End { open: false, ..e };
    if on_zeros_side {
        End {
            id: zero,
            below: 0.0,
            above: 0.0,
            open: false,
        }
    } else if beyond {
        closed
    } else if lower {
        End {
            id: graph.min(e.id, zero),
            above: 0.0,
            ..closed
        }
    } else {
        End {
            id: graph.max(e.id, zero),
            below: 0.0,
            ..closed
        }
    }
}

/// Lowers a written range, reporting an empty or reversed one at its span.
pub(crate) fn lower(
    graph: &mut Graph,
    scope: &Scope,
    decl: &RangeDecl,
    name: &syn::Ident,
    cx: &mut Ctxt,
) -> Range {
    let mut end = |e: &Option<crate::syntax::ast::RangeEnd>, what| {
        e.as_ref()
            .and_then(|e| End::lower(graph, scope, &e.value, e.open, cx, what))
    };
    let lo = end(&decl.lo, "a range's lower end");
    let hi = end(&decl.hi, "a range's upper end");
    let range = Range { lo, hi };
    if let (Some(l), Some(h)) = (lo, hi) {
        let span: Span = decl.span.unwrap_or_else(|| name.span());
        let touching = l.is_point() && h.is_point() && l.below == h.below;
        if l.below > h.above || (touching && (l.open || h.open)) {
            cx.error(
                span,
                format!(
                    "an empty range {}: the lower end must be below the upper",
                    range.describe(&name.to_string())
                ),
            );
        } else if !(l.above < h.below || touching) {
            cx.error(
                span,
                format!(
                    "the ends of {} are too close to order in f64: give ends at least a few ulps apart",
                    range.describe(&name.to_string())
                ),
            );
        }
    }
    range
}
