//! The syntax of a strict-feedback spec (paper §3), read like a controller spec and with its
//! expressions, parameter declarations and bound maps:
//!
//! ```text
//! chain  := doc* vis? "chain" Name "{" item* "}"
//! item   := "states" name,+ ";"                      x₁ … xₙ, n ≤ 4, in the chain's order
//!         | "params" param,+ ";"                     θ, as in controllers (ranges, ref, init, gain)
//!         | "der" name "=" expr ("bounds" map)? ";"  ẋᵢ = xᵢ₊₁ + fᵢ(x̄ᵢ, θ) for i < n,
//!                                                    ẋₙ = b(x)·u + fₙ(x, θ); the map bounds |∂fᵢ/∂θⱼ|
//!         | "track" expr ";"                         y_d(t), in the time `t` (`track 0` regulates)
//!         | "rates" expr,+ ";"                       k₁ … kₙ > 0
//!         | "law" "smooth" "(" "eps" "=" expr ")" ";"  ε > 0 of every level's tanh term
//!         | "leakage" expr ";"                       σ ≥ 0 of the update (σ-modification)
//!         | "real" ("f32" | "f64") ";"               the emitted code's float type (f64 if absent)
//! ```

use proc_macro2::Span;
use syn::parse::{Parse, ParseStream};
use syn::spanned::Spanned;
use syn::{Ident, Token, parenthesized};

use crate::syntax::ast::{BoundMap, Expr, ParamDecl, keyword, param_list};

/// The keyword of the item: `chain Name { … }`.
pub use crate::syntax::symbol::CHAIN;

/// A whole strict-feedback spec.
pub struct ChainSpec {
    /// Outer doc comments.
    pub doc: Vec<String>,
    /// Visibility of the emitted items.
    pub vis: syn::Visibility,
    /// The controller's name.
    pub name: Ident,
    /// Items, in source order.
    pub items: Vec<ChainItem>,
}

/// `der x = expr bounds {…};`: one level of the chain.
pub struct DerDecl {
    /// The `der` keyword.
    pub kw: Ident,
    /// The state whose derivative this is.
    pub state: Ident,
    /// ẋ as written.
    pub rhs: Expr,
    /// `bounds {θⱼ: Lⱼ(x̄ᵢ)}`.
    pub bounds: Option<BoundMap>,
}

/// One item of a chain spec.
pub enum ChainItem {
    /// `states x1, x2;`
    States(Ident, Vec<Ident>),
    /// `params …;`
    Params(Ident, Vec<ParamDecl>),
    /// `der x = …;`
    Der(Box<DerDecl>),
    /// `track y_d(t);`
    Track(Ident, Expr),
    /// `rates k₁, …;`
    Rates(Ident, Vec<Expr>),
    /// `law smooth(eps = ε);`, with the `smooth`.
    Law(Ident, Expr),
    /// `leakage σ;`
    Leakage(Ident, Expr),
    /// `real f32;`, with the type.
    Real(Ident, Ident),
}

impl Parse for ChainSpec {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        let doc = doc_comments(input)?;
        let vis: syn::Visibility = input.parse()?;
        keyword(input, CHAIN)?;
        let name: Ident = input.parse()?;
        let body;
        syn::braced!(body in input);
        let mut items = Vec::new();
        while !body.is_empty() {
            items.push(body.parse()?);
        }
        if !input.is_empty() {
            return Err(input.error("unexpected tokens after the chain's closing brace"));
        }
        Ok(ChainSpec {
            doc,
            vis,
            name,
            items,
        })
    }
}

/// The `/// …` lines before the item; any other attribute is an error at it.
fn doc_comments(input: ParseStream) -> syn::Result<Vec<String>> {
    let mut doc = Vec::new();
    for attr in input.call(syn::Attribute::parse_outer)? {
        let text = match &attr.meta {
            syn::Meta::NameValue(nv) if nv.path.is_ident("doc") => match &nv.value {
                syn::Expr::Lit(syn::ExprLit {
                    lit: syn::Lit::Str(s),
                    ..
                }) => Some(s.value()),
                _ => None,
            },
            _ => None,
        };
        match text {
            Some(t) => doc.push(t),
            None => {
                return Err(syn::Error::new(
                    attr.span(),
                    "only doc comments (`/// …`) may stand before `chain`",
                ));
            }
        }
    }
    Ok(doc)
}

impl Parse for ChainItem {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        let head: Ident = input.call(syn::ext::IdentExt::parse_any)?;
        let item = match head.to_string().as_str() {
            "states" => {
                let names =
                    syn::punctuated::Punctuated::<Ident, Token![,]>::parse_separated_nonempty(
                        input,
                    )?;
                ChainItem::States(head, names.into_iter().collect())
            }
            "params" => ChainItem::Params(head, param_list(input)?),
            "der" => ChainItem::Der(Box::new(der(head, input)?)),
            "track" => ChainItem::Track(head, input.parse()?),
            "rates" => {
                let ks = syn::punctuated::Punctuated::<Expr, Token![,]>::parse_separated_nonempty(
                    input,
                )?;
                ChainItem::Rates(head, ks.into_iter().collect())
            }
            "law" => law(input)?,
            "leakage" => ChainItem::Leakage(head, input.parse()?),
            "real" => ChainItem::Real(head, input.parse()?),
            other => {
                return Err(syn::Error::new(
                    head.span(),
                    format!(
                        "unknown item `{other}` in a chain: expected `states`, `params`, `der`, \
                         `track`, `rates`, `law`, `leakage` or `real`"
                    ),
                ));
            }
        };
        input.parse::<Token![;]>()?;
        Ok(item)
    }
}

fn der(kw: Ident, input: ParseStream) -> syn::Result<DerDecl> {
    let state: Ident = input.parse()?;
    input.parse::<Token![=]>()?;
    let rhs: Expr = input.parse()?;
    let bounds = if input.fork().parse::<Ident>().is_ok_and(|i| i == "bounds") {
        input.parse::<Ident>()?;
        Some(input.parse()?)
    } else {
        None
    };
    Ok(DerDecl {
        kw,
        state,
        rhs,
        bounds,
    })
}

/// `smooth(eps = ε)`: the only law of a chain, whose virtual controls must be C¹.
fn law(input: ParseStream) -> syn::Result<ChainItem> {
    let kind: Ident = input.parse()?;
    if kind != "smooth" {
        return Err(syn::Error::new(
            kind.span(),
            format!(
                "a chain's law is `smooth(eps = ε)`, found `{kind}`: each virtual control is \
                 differentiated by the next level, so its robust term must be C¹ (tanh)"
            ),
        ));
    }
    let inner;
    parenthesized!(inner in input);
    keyword(&inner, "eps")?;
    inner.parse::<Token![=]>()?;
    let eps: Expr = inner.parse()?;
    Ok(ChainItem::Law(kind, eps))
}

/// The span of an item, for errors about a missing or repeated one.
pub fn item_span(item: &ChainItem) -> Span {
    match item {
        ChainItem::States(k, _)
        | ChainItem::Params(k, _)
        | ChainItem::Track(k, _)
        | ChainItem::Rates(k, _)
        | ChainItem::Law(k, _)
        | ChainItem::Leakage(k, _)
        | ChainItem::Real(k, _) => k.span(),
        ChainItem::Der(d) => d.kw.span(),
    }
}
