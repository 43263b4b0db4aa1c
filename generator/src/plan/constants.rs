//! The constants and fields both back ends emit, checked once: every constant finite in the
//! chosen float type (and no non-zero one rounded to 0 by it), and the controller's fields
//! distinct. [`check`] runs for `check`, the Rust and the C alike, so that they accept the same
//! specs at the same precision.

use crate::emit::rust::gain_name;
use crate::ir::{Constant, Id, Node};
use crate::law::Law;
use crate::model::{LawKind, Model, Real, TermModel};

/// [`check_constants`] and [`check_fields`], for the float type of `model.real`.
pub fn check(model: &Model, law: &Law) -> Result<(), syn::Error> {
    check_constants(model, law)?;
    check_fields(model, law)
}

/// Whether emitted code of the float type `real` can hold the constant `x`: finite in the type,
/// and not a non-zero that the type rounds to 0.
pub fn fits(real: Real, x: f64) -> bool {
    match real {
        Real::F64 => x.is_finite(),
        Real::F32 => (x as f32).is_finite() && (x == 0.0 || x as f32 != 0.0),
    }
}

/// The range [`fits`] accepts, for a message.
pub fn range_text(real: Real) -> &'static str {
    match real {
        Real::F64 => "±1.7976931348623157e308 (f64::MAX)",
        Real::F32 => {
            "±3.4028235e38 (f32::MAX), and a non-zero one above 1.4e-45 in magnitude (f32's smallest), under `real f32`"
        }
    }
}

/// Every constant the emitted code holds must be finite in its float type. The spec's own
/// numbers are checked at their token when lowered; this catches what the derivation makes of
/// them (L·ℓ of a product term) and what `real f32` cannot hold (beyond f32::MAX).
pub fn check_constants(model: &Model, law: &Law) -> Result<(), syn::Error> {
    let fits = |x: f64| fits(model.real, x);
    let limit = range_text(model.real);
    let fail = |what: &str, shown: String, at: proc_macro2::Span| {
        Err(syn::Error::new(
            at,
            format!(
                "{what} needs the constant {shown}, which emitted code cannot hold: the spec's numbers, and what the law makes of them (such as L·ℓ of a product term), must stay within {limit}"
            ),
        ))
    };
    // The spec's own items first, each at its place; then what the law derives from them.
    let mut located: Vec<(&str, Vec<Id>, proc_macro2::Span)> = model
        .terms
        .iter()
        .zip(&law.terms)
        .map(|(t, &f)| ("this term", vec![f], t.expr_span))
        .collect();
    for (term, t) in model.terms.iter().enumerate() {
        if let TermModel::Product { g, h, .. } = &t.kind {
            let factors = g.iter().chain(h).copied().collect();
            located.push((
                "this product's factors",
                factors,
                model.terms[term].expr_span,
            ));
        }
    }
    if let Some((b, at)) = model.input {
        located.push(("the input gain b(x)", vec![b], at));
    }
    located.extend(
        constant_roots(model, law)
            .into_iter()
            .map(|(what, roots)| (what, roots, model.name.span())),
    );
    for (what, roots, at) in located {
        let live = model.graph.reachable_from(&roots);
        for (i, node) in model.graph.nodes()[..live.len()].iter().enumerate() {
            if let (true, Node::Const(k)) = (live[i], node) {
                let c = model.graph.constant_at(*k);
                if !fits(c.value) {
                    return fail(what, approx(c), at);
                }
            }
        }
    }
    let eps = match model.law {
        LawKind::Smooth { eps } => eps,
        LawKind::Sign => 1.0,
    };
    let mut scalars = vec![("the rate k".to_owned(), model.rate), ("ε".into(), eps)];
    for est in &law.estimates {
        scalars.push((format!("the initial value of `{}`", est.field), est.init));
        scalars.push((format!("the gain of `{}`", est.field), est.gain));
    }
    match scalars.into_iter().find(|&(_, x)| !fits(x)) {
        Some((what, x)) => fail(&what, format!("{x:e}"), model.name.span()),
        None => Ok(()),
    }
}

/// The expressions emitted, by what a reader would call them.
fn constant_roots(model: &Model, law: &Law) -> Vec<(&'static str, Vec<Id>)> {
    let mut factors = Vec::new();
    for term in &model.terms {
        if let TermModel::Product { g, h, .. } = &term.kind {
            factors.extend(g.iter().chain(h));
        }
    }
    vec![
        ("the control law", vec![law.control]),
        ("the update laws", law.rates.clone()),
        ("the Lyapunov function", vec![law.lyapunov]),
        ("the model f", vec![law.model, law.known]),
        ("the bounds", law.bounds.iter().map(|b| b.expr).collect()),
        ("the terms", law.terms.clone()),
        ("the product factors", factors),
        (
            "the product weights",
            law.products.iter().flat_map(|w| [w.w1, w.w2]).collect(),
        ),
    ]
}

/// A constant for a message: its f64 value, or for an exact one beyond f64 its magnitude
/// (`≈ 1.000e400`).
pub fn approx(c: &Constant) -> String {
    match &c.exact {
        Some(q) if !c.value.is_finite() => {
            let digits = |n: &num_bigint::BigInt| n.magnitude().to_string();
            let (n, d) = (digits(q.numer()), digits(q.denom()));
            let lead = |s: &str| {
                let m = s.len().min(16);
                s[..m].parse::<f64>().unwrap_or(1.0) / 10f64.powi(m as i32 - 1)
            };
            let mut m = lead(&n) / lead(&d);
            let mut exp = n.len() as i64 - d.len() as i64;
            if m < 1.0 {
                m *= 10.0;
                exp -= 1;
            }
            let sign = if q.numer().sign() == num_bigint::Sign::Minus {
                "-"
            } else {
                ""
            };
            format!("≈ {sign}{m:.3}e{exp}")
        }
        _ => format!("{:e}", c.value),
    }
}

/// The struct's field names must be distinct: two estimates can meet in one name (a labeled
/// term's `label_a_hat` and a parameter `label_a`), which no valid Rust struct allows.
pub fn check_fields(model: &Model, law: &Law) -> Result<(), syn::Error> {
    let mut fields: Vec<String> = law.estimates.iter().map(|e| e.field.clone()).collect();
    fields.extend((0..law.estimates.len()).map(|k| gain_name(&law.estimates[k].field)));
    fields.extend(["eps", "limit", "u_held", "rejected"].map(String::from));
    for (i, f) in fields.iter().enumerate() {
        if fields[..i].contains(f) {
            return Err(syn::Error::new(
                model.name.span(),
                format!(
                    "two of the controller's fields would be named `{f}` (estimates are named after their term's label and parameter): rename a label or a parameter"
                ),
            ));
        }
    }
    Ok(())
}
