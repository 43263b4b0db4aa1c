//! The syntax of a manipulator spec (paper §4), parsed like controller specs:
//!
//! ```text
//! robot   := doc* vis? "robot" Name "{" item* "}"
//! item    := "joints" n ";"                                  q1…qn, dq1…dqn are the joint variables
//!          | "urdf" "file" ("joints" "[" joint,+ "]")? ("lock" "[" joint,+ "]")? ";"
//!                                                            H, C, g and Y derived from a URDF (path relative
//!                                                            to the spec file); a joint: a name or "name"
//!          | "params" "standard" ("within" P "%")? ";"       with `urdf`: the 10 standard parameters per body
//!          | "params" "base" ("within" P "%")? ";"           … reduced to the identifiable ones (β)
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
//!          | "limit" "q" "in" "[" ("[" lo "," hi "]"),+ "]" ";"    each joint's position range (a URDF's by default)
//!          | "startup" seconds ";"                           the start-up blend's duration (see `robot::startup`)
//!          | "truth" name "=" expr,+ ";"                     the true a, α, θ (simulation)
//!          | "desired" name "=" expr,+ ";"                   q_d,i(t) per joint (simulation)
//! ```

use proc_macro2::Span;
use syn::parse::{Parse, ParseStream};
use syn::{Ident, Token, bracketed};

use crate::syntax::ast::{Expr, ParamDecl, Product, assignments, keyword, param_list, vector};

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

/// A joint of a URDF as the spec names it (an identifier or a string) and where.
pub type JointName = (String, Span);

/// `urdf "file" joints [...] lock [...];`
pub struct UrdfDecl {
    /// The `urdf` keyword.
    pub kw: Ident,
    /// The file, relative to the spec's.
    pub path: syn::LitStr,
    /// `joints [...]`: the chain's joints in q's order (absent: every movable joint, depth first).
    pub joints: Option<(Span, Vec<JointName>)>,
    /// `lock [...]`: joints held at 0 and folded into their parents.
    pub lock: Vec<JointName>,
}

/// One item of a robot spec.
pub enum RobotItem {
    /// `urdf "file" …;`
    Urdf(Box<UrdfDecl>),
    /// `params standard within P%;` or `params base …`: the keyword, then P and where it stands.
    Standard(Ident, Option<(f64, Span)>),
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
    /// `startup T;`: the keyword and the duration.
    Startup(Ident, Expr),
    /// `truth a1 = …, …;` / `desired q1 = …, …;`
    Assign(Ident, Vec<(Ident, Expr)>),
}

impl Parse for RobotSpec {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        let mut doc = Vec::new();
        for attr in input.call(syn::Attribute::parse_outer)? {
            if let syn::Meta::NameValue(nv) = &attr.meta
                && let syn::Expr::Lit(syn::ExprLit {
                    lit: syn::Lit::Str(s),
                    ..
                }) = &nv.value
            {
                doc.push(s.value());
                continue;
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
            "urdf" => RobotItem::Urdf(Box::new(urdf(head, input)?)),
            "params" if standard_ahead(input) => {
                let kw: Ident = input.parse()?;
                RobotItem::Standard(kw, within(input)?)
            }
            "params" | "alpha" | "theta" => RobotItem::Params(head, param_list(input)?),
            "inertia" | "coriolis" | "regressor" | "limit" => matrix(head, input)?,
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
                RobotItem::Law(head, kind, law_args(input)?)
            }
            "estimator" => RobotItem::Estimator(head, input.parse()?),
            "startup" => RobotItem::Startup(head, input.parse()?),
            "truth" | "desired" => RobotItem::Assign(head, assignments(input)?),
            other => {
                return Err(syn::Error::new(
                    head.span(),
                    format!(
                        "unknown robot item `{other}`; expected joints, urdf, params, inertia, coriolis, gravity, alpha, \
                         friction, theta, nonlinear, lambda, kd, gains, law, estimator, limit, startup, truth or desired"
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

/// The optional `within P%` of `params standard` or `params base`: P and where it stands.
fn within(input: ParseStream) -> syn::Result<Option<(f64, Span)>> {
    if !input.peek(Ident) {
        return Ok(None);
    }
    keyword(input, "within")?;
    let lit: syn::Lit = input.parse()?;
    let value = match &lit {
        syn::Lit::Int(i) => i.base10_parse::<f64>()?,
        syn::Lit::Float(f) => f.base10_parse::<f64>()?,
        _ => {
            return Err(syn::Error::new(
                lit.span(),
                "expected a percentage, as in `within 50%`",
            ));
        }
    };
    if !input.peek(Token![%]) {
        return Err(input.error("expected `%` after the percentage, as in `within 50%`"));
    }
    input.parse::<Token![%]>()?;
    Ok(Some((value, lit.span())))
}

/// The rest of `inertia`, `coriolis`, `regressor` (`[[…], …]`) or `limit tau in [[lo, hi], …]`
/// / `limit q in …` (a row [lo, hi] per joint; `limit q` becomes the head `limit_q`).
fn matrix(head: Ident, input: ParseStream) -> syn::Result<RobotItem> {
    let mut head = head;
    if head == "limit" {
        let what: Ident = input.call(syn::ext::IdentExt::parse_any)?;
        if what != "tau" && what != "q" {
            return Err(syn::Error::new(
                what.span(),
                format!(
                    "expected `tau` (torque ranges) or `q` (joint position ranges) after `limit`, found `{what}`"
                ),
            ));
        }
        if what == "q" {
            head = Ident::new("limit_q", head.span());
        }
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
    Ok(RobotItem::Matrix(head, b.span.join(), rows))
}

/// The optional `(key = […], …)` after a law's name.
fn law_args(input: ParseStream) -> syn::Result<Vec<LawArg>> {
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
            return Err(inner.error(
                "expected `,` between the law's arguments, as in `(eps = […], gamma = […])`",
            ));
        }
    }
    Ok(args)
}

/// Whether `params` is followed by `standard` or `base` and then `;` or `within`.
fn standard_ahead(input: ParseStream) -> bool {
    let fork = input.fork();
    fork.parse::<Ident>()
        .is_ok_and(|w| w == "standard" || w == "base")
        && (fork.peek(Token![;])
            || fork.peek(Ident) && fork.parse::<Ident>().is_ok_and(|w| w == "within"))
}

/// The rest of `urdf "file" joints [...] lock [...]`.
fn urdf(kw: Ident, input: ParseStream) -> syn::Result<UrdfDecl> {
    let path: syn::LitStr = input.parse().map_err(|e| {
        syn::Error::new(
            e.span(),
            "expected the URDF file as a string, as in `urdf \"arm.urdf\"`",
        )
    })?;
    let mut decl = UrdfDecl {
        kw,
        path,
        joints: None,
        lock: Vec::new(),
    };
    while input.peek(Ident) {
        let word: Ident = input.parse()?;
        let slot = match word.to_string().as_str() {
            "joints" if decl.joints.is_none() => 0,
            "lock" if decl.lock.is_empty() => 1,
            "joints" | "lock" => {
                return Err(syn::Error::new(
                    word.span(),
                    format!("`{word}` is given twice"),
                ));
            }
            other => {
                return Err(syn::Error::new(
                    word.span(),
                    format!(
                        "unknown part `{other}` of the `urdf` item; expected `joints […]` or `lock […]`"
                    ),
                ));
            }
        };
        let inner;
        let b = bracketed!(inner in input);
        let mut names = Vec::new();
        while !inner.is_empty() {
            names.push(if inner.peek(syn::LitStr) {
                let s: syn::LitStr = inner.parse()?;
                (s.value(), s.span())
            } else {
                let i: Ident = inner.call(syn::ext::IdentExt::parse_any)?;
                (i.to_string(), i.span())
            });
            if inner.parse::<Option<Token![,]>>()?.is_none() {
                break;
            }
        }
        if !inner.is_empty() {
            return Err(inner.error("expected `,` between joint names"));
        }
        if slot == 0 {
            decl.joints = Some((b.span.join(), names));
        } else {
            decl.lock = names;
        }
    }
    Ok(decl)
}
