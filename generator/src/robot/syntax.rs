//! The syntax of a manipulator spec (paper §4), parsed like controller specs:
//!
//! ```text
//! robot   := doc* vis? "robot" Name "{" item* "}"
//! item    := "joints" n ";"                                  q1…qn, dq1…dqn are the joint variables
//!          | "params" param,+ ";"                            a: dynamic parameters, linear in H, C, g
//!                                                            (param: name, optional range and init,
//!                                                            as in controllers; `step` projects)
//!          | "inertia" "[" row,+ "]" ";"                     H(q, a), rows of expressions
//!          | "coriolis" "[" row,+ "]" ";"                    C(q, q̇, a)
//!          | "regressor" "[" row,+ "]" ";"                   Y(q, q̇, q̇_r, q̈_r) given (dqr_i, ddqr_i), checked against H, C, g
//!          | "gravity" vec ";"                               g(q, a) (default 0)
//!          | "alpha" name,+ ";"  "friction" vec ";"          Zα, linear in α
//!          | "theta" param,+ ";"                             θ of the nonlinear friction
//!          | "nonlinear" i ":" product ";"                   f_Ni = g_i·h_i with bounds, as in controllers
//!          | "lambda" vec ";"  "kd" vec ";"                  Λ, K_D (diagonal)
//!          | "gains" name vec ("," name vec)* ";"            Γ_a, Γ_α, Γ_β (diagonal), by `a`, `alpha`, `beta`
//!          | "law" ("lp" | "sign" | "smooth" "(" "eps" "=" vec ")"
//!                  | "layer" "(" "eps" "=" vec "," "gamma" "=" vec "," "gamma_h" "=" vec ")") ";"
//!          | "estimator" ("full" | "scalar") ";"
//!          | "limit" "tau" "in" "[" ("[" lo "," hi "]"),+ "]" ";"  each joint's torque range (containing 0)
//!          | "truth" name "=" expr,+ ";"                     the true a, α, θ (simulation)
//!          | "desired" name "=" expr,+ ";"                   q_d,i(t) per joint (simulation)
//! ```

use proc_macro2::Span;
use syn::parse::{Parse, ParseStream};
use syn::{Ident, Token, bracketed};

use crate::ast::{Expr, ParamDecl, Product, assignments, keyword, param_list, vector};

/// A whole robot spec.
pub struct RobotSpec {
    /// Doc comments.
    pub doc: Vec<String>,
    /// Visibility.
    pub vis: syn::Visibility,
    /// Name.
    pub name: Ident,
    /// Items in order.
    pub items: Vec<RobotItem>,
}

/// One `key = […]` argument of a law: the key, the vector's bracket and its entries.
pub type LawArg = (Ident, Span, Vec<Expr>);

/// One item of a robot spec.
pub enum RobotItem {
    /// `joints n;`
    Joints(Ident, syn::LitInt),
    /// `params …;` (a), `alpha …;` (α) or `theta …;` (θ).
    Params(Ident, Vec<ParamDecl>),
    /// `inertia [[…], …];`, `coriolis …;`, `regressor …;` or `limit tau in [[lo, hi], …];`: the
    /// outer bracket, then each row with its own bracket.
    Matrix(Ident, Span, Vec<(Span, Vec<Expr>)>),
    /// `gravity […];`, `friction […];`, `lambda […];`, `kd […];`
    Vector(Ident, Span, Vec<Expr>),
    /// `nonlinear i: product;`
    Nonlinear(Ident, syn::LitInt, Box<Product>),
    /// `gains a […], alpha […], beta […];`
    Gains(Ident, Vec<(Ident, Span, Vec<Expr>)>),
    /// `law lp;` / `law sign;` / `law smooth(eps = […]);` /
    /// `law layer(eps = […], gamma = […], gamma_h = […]);`: the law's name, then each `key = […]`
    /// argument in order.
    Law(Ident, Ident, Vec<LawArg>),
    /// `estimator full;` / `estimator scalar;`
    Estimator(Ident, Ident),
    /// `truth a1 = …, …;` / `desired q1 = …, …;`
    Assign(Ident, Vec<(Ident, Expr)>),
}

impl Parse for RobotSpec {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        let mut doc = Vec::new();
        for attr in input.call(syn::Attribute::parse_outer)? {
            if let syn::Meta::NameValue(nv) = &attr.meta {
                if let syn::Expr::Lit(syn::ExprLit {
                    lit: syn::Lit::Str(s),
                    ..
                }) = &nv.value
                {
                    doc.push(s.value());
                    continue;
                }
            }
            return Err(syn::Error::new_spanned(
                attr,
                "only doc comments (`/// …`) may stand before `robot`",
            ));
        }
        let vis = input.parse()?;
        keyword(input, "robot")?;
        let name = input.parse()?;
        let body;
        syn::braced!(body in input);
        let mut items = Vec::new();
        while !body.is_empty() {
            items.push(body.parse()?);
        }
        Ok(RobotSpec {
            doc,
            vis,
            name,
            items,
        })
    }
}

impl Parse for RobotItem {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        let head: Ident = input.call(syn::ext::IdentExt::parse_any)?;
        let word = head.to_string();
        let item = match word.as_str() {
            "joints" => RobotItem::Joints(head, input.parse()?),
            "params" | "alpha" | "theta" => RobotItem::Params(head, param_list(input)?),
            "inertia" | "coriolis" | "regressor" | "limit" => {
                if word == "limit" {
                    // `limit tau in [[lo, hi], …]`: a row [lo, hi] per joint.
                    keyword(input, "tau")?;
                    input.parse::<Token![in]>()?;
                }
                let inner;
                let b = bracketed!(inner in input);
                let mut rows = Vec::new();
                while !inner.is_empty() {
                    rows.push(vector(&inner)?);
                    if inner.parse::<Option<Token![,]>>()?.is_none() {
                        break;
                    }
                }
                RobotItem::Matrix(head, b.span.join(), rows)
            }
            "gravity" | "friction" | "lambda" | "kd" => {
                let (span, v) = vector(input)?;
                RobotItem::Vector(head, span, v)
            }
            "nonlinear" => {
                let joint = input.parse()?;
                input.parse::<Token![:]>()?;
                RobotItem::Nonlinear(head, joint, Box::new(input.parse()?))
            }
            "gains" => {
                let mut out = Vec::new();
                loop {
                    let which: Ident = input.parse()?;
                    let (span, v) = vector(input)?;
                    out.push((which, span, v));
                    if input.parse::<Option<Token![,]>>()?.is_none() {
                        break;
                    }
                }
                RobotItem::Gains(head, out)
            }
            "law" => {
                let kind: Ident = input.parse()?;
                let mut args = Vec::new();
                if input.peek(syn::token::Paren) {
                    let inner;
                    syn::parenthesized!(inner in input);
                    while !inner.is_empty() {
                        let key: Ident = inner.parse()?;
                        inner.parse::<Token![=]>()?;
                        let (span, v) = vector(&inner)?;
                        args.push((key, span, v));
                        if inner.parse::<Option<Token![,]>>()?.is_none() {
                            break;
                        }
                    }
                    if !inner.is_empty() {
                        return Err(inner.error("expected `,` between the law's arguments, as in `(eps = […], gamma = […])`"));
                    }
                }
                RobotItem::Law(head, kind, args)
            }
            "estimator" => RobotItem::Estimator(head, input.parse()?),
            "truth" | "desired" => RobotItem::Assign(head, assignments(input)?),
            other => {
                return Err(syn::Error::new(
                    head.span(),
                    format!(
                        "unknown robot item `{other}`; expected joints, params, inertia, coriolis, gravity, alpha, \
                         friction, theta, nonlinear, lambda, kd, gains, law, estimator, limit, truth or desired"
                    ),
                ));
            }
        };
        if !input.peek(Token![;]) {
            return Err(input.error(format!("expected `;` to end the `{word}` item")));
        }
        input.parse::<Token![;]>()?;
        Ok(item)
    }
}
