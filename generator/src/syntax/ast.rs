//! The spec's syntax tree, parsed with syn from tokens, so that the proc macro, `build.rs` and
//! `lipgen` read the same text the same way and every error can point at a token.
//!
//! ```text
//! spec     := doc* vis? "controller" Name "{" item* "}"
//! item     := "signals" (name ("in" "[" lo "," hi "]")?),+ ";"
//!           | "error" name ":" "rate" expr ("," "known" expr)? ";"
//!           | "params" param,+ ";"            param := name range? ("ref" expr)? ("init" expr)? ("gain" expr)?
//!           | "const" name "=" expr ";"
//!           | "linear" label? expr ";"
//!           | "lipschitz" label? expr ("bounds" map)? ("gain" expr)? ";"
//!           | "product" label? "-"? vec "*" vec "bounds" "g" ":" "[" map,+ "]" "," "h" ":" "[" map,+ "]"
//!                 ("," "gbar" ":" expr)? ("," "hbar" ":" expr)? ("gain" expr)? ";"
//!           | "law" ("sign" | "smooth" "(" "eps" "=" expr ")") ";"
//!           | "estimator" ("full" | "scalar") ";"
//!           | "real" ("f32" | "f64") ";"
//! label    := name ":"        map := "{" (name ":" expr),* "}"        vec := "[" expr,+ "]"
//! expr     := numbers, names, + − * /, ^ integer, f(args) for exp ln sqrt sin cos tanh abs sgn min max
//! ```
//!
//! A spec file holds one item, a `controller` (this module) or a `robot` ([`crate::robot::syntax`]);
//! [`item_kind`] tells which from the keyword after the doc comments and the visibility.
//!
//! Nesting is bounded: an expression may nest at most [`MAX_DEPTH`] levels (each `(…)`, call and
//! unary minus is one), and no bracket of the text may nest deeper, so that no input, however
//! deep, can overflow the parser's stack; deeper input is an error at the level that crosses it.

use num_rational::BigRational;
use proc_macro2::{Span, TokenStream};
use syn::ext::IdentExt;
use syn::parse::{Parse, ParseStream, Parser};
use syn::spanned::Spanned;
use syn::{Ident, Token, braced, bracketed, parenthesized};

use crate::ir::exact;
use crate::syntax::symbol as kw;

/// A whole spec.
pub struct Spec {
    /// Outer doc comments.
    pub doc: Vec<String>,
    /// Visibility of the emitted items.
    pub vis: syn::Visibility,
    /// The controller's name.
    pub name: Ident,
    /// Items, in source order.
    pub items: Vec<Item>,
}

/// One item of the spec body.
pub enum Item {
    /// `signals a, b in [lo, hi];`
    Signals(Ident, Vec<SignalDecl>),
    /// `error e: rate k, known φ₀;`
    Error {
        /// The `error` keyword.
        kw: Ident,
        /// The error variable's name.
        name: Ident,
        /// The rate k.
        rate: Expr,
        /// The known part φ₀(x, e).
        known: Option<Expr>,
        /// The known input gain b(x) of ė = … + b(x)·u.
        input: Option<Expr>,
    },
    /// `params …;`
    Params(Ident, Vec<ParamDecl>),
    /// `const name = value;`
    Const(Ident, Expr),
    /// `linear`, `lipschitz` or `product`.
    Term(Box<TermDecl>),
    /// `law sign;` / `law smooth(eps = ε);`
    Law {
        /// The `law` keyword.
        kw: Ident,
        /// `sign` or `smooth`.
        kind: Ident,
        /// ε of the smooth law.
        eps: Option<Expr>,
    },
    /// `estimator full;` / `estimator scalar;`
    Estimator(Ident, Ident),
    /// `limit u in [lo, hi];`: the actuator's range, with the bracket's span.
    Limit(Ident, (Span, Expr, Expr)),
    /// `real f32;`
    Real(Ident, Ident),
    /// `plant { … }`: the plant to simulate and to check the error dynamics against.
    Plant(Box<PlantDecl>),
}

/// `plant { states …; der(s) = …; signal x = …; error = …; theta … ; track s = r(t); }`.
pub struct PlantDecl {
    /// The `plant` keyword.
    pub kw: Ident,
    /// `states s = s(0), …;`
    pub states: Vec<(Ident, Expr)>,
    /// `der(s) = ṡ;` per state.
    pub derivs: Vec<(Ident, Expr)>,
    /// `signal x = x(s, t);` per measured signal.
    pub signals: Vec<(Ident, Expr)>,
    /// `error = e(s, t);`, with the `error` keyword.
    pub error: Option<(Ident, Expr)>,
    /// `theta θ_j = value, …;` the true parameters of the simulation.
    pub theta: Vec<(Ident, Expr)>,
    /// `track s = r(t), …;` the states meant to follow a reference, with it.
    pub tracks: Vec<(Ident, Expr)>,
}

/// A measured signal with its optional domain.
pub struct SignalDecl {
    /// Its name.
    pub name: Ident,
    /// `in [lo, hi]`, with the bracket's span.
    pub domain: Option<(Span, Expr, Expr)>,
}

/// A parameter declaration.
pub struct ParamDecl {
    /// Its name.
    pub name: Ident,
    /// Its range Θ_j as written (both ends absent: any real).
    pub range: RangeDecl,
    /// `ref θ₀`: the reference point the laws compare f(x, θ) with, in Θ_j's closure.
    pub reference: Option<Expr>,
    /// `init θ̂(0)`.
    pub init: Option<Expr>,
    /// `gain γ`.
    pub gain: Option<Expr>,
}

/// A parameter's range as written: `θ in [lo, hi]`, `θ >= lo`, `θ > lo`, `θ <= hi`, `θ < hi`,
/// or a chain `lo <= θ < hi` (`<`/`<=` on either side).
#[derive(Default)]
pub struct RangeDecl {
    /// The lower end, if any.
    pub lo: Option<RangeEnd>,
    /// The upper end, if any.
    pub hi: Option<RangeEnd>,
    /// Where the range was written (the bracket, or the relations), for errors about it.
    pub span: Option<Span>,
}

/// One end of a written range.
pub struct RangeEnd {
    /// The end's value, a constant expression.
    pub value: Expr,
    /// Whether the end is excluded (`<`, `>`).
    pub open: bool,
}

/// An uncertainty term.
pub struct TermDecl {
    /// `linear`, `lipschitz` or `product`.
    pub kw: Ident,
    /// `label:` before the term.
    pub label: Option<Ident>,
    /// What kind of term, with its parts.
    pub kind: TermKind,
    /// `gain γ` for the term's own estimates.
    pub gain: Option<Expr>,
}

/// The three forms of a term.
pub enum TermKind {
    /// θᵀφ(x).
    Linear(Expr),
    /// f(x, θ) with bounds per parameter (derived when absent).
    Lipschitz(Expr, Option<BoundMap>),
    /// g(x, θ)·h(x, θ).
    Product(Product),
}

/// The parts of `product`.
pub struct Product {
    /// The `-` before g, if any.
    pub minus: Option<Span>,
    /// The bracket of g.
    pub g_span: Span,
    /// The components of g.
    pub g: Vec<Expr>,
    /// The bracket of h.
    pub h_span: Span,
    /// The components of h.
    pub h: Vec<Expr>,
    /// `g: […]`, with the span of the `g`; `None`: derived (`bounds auto`, or no `bounds`).
    pub g_bounds: Option<(Span, Vec<BoundMap>)>,
    /// `h: […]`, with the span of the `h`; `None` with `g_bounds`.
    pub h_bounds: Option<(Span, Vec<BoundMap>)>,
    /// Remark 2's ḡ(x).
    pub gbar: Option<Expr>,
    /// Remark 2's h̄(x).
    pub hbar: Option<Expr>,
}

/// `{θ_j: L_j(x), …}`.
pub struct BoundMap {
    /// The braces.
    pub span: Span,
    /// The entries, in source order.
    pub entries: Vec<(Ident, Expr)>,
}

/// An arithmetic expression with the span of each part.
#[derive(Clone)]
pub enum Expr {
    /// A number: the exact rational of its decimal text.
    Num(Box<BigRational>, Span),
    /// A name: signal, error, parameter or constant.
    Name(Ident),
    /// −a.
    Neg(Span, Box<Expr>),
    /// a op b.
    Bin(BinOp, Span, Box<Expr>, Box<Expr>),
    /// aⁿ; the span is the exponent's.
    Pow(Box<Expr>, i32, Span),
    /// f(args).
    Call(Ident, Vec<Expr>),
}

/// Binary operators.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BinOp {
    /// +
    Add,
    /// −
    Sub,
    /// ·
    Mul,
    /// /
    Div,
}

impl Expr {
    /// A span to point at for this expression: its first token.
    pub fn span(&self) -> Span {
        match self {
            Expr::Num(_, s) | Expr::Neg(s, _) => *s,
            Expr::Name(i) | Expr::Call(i, _) => i.span(),
            Expr::Bin(_, _, a, _) | Expr::Pow(a, _, _) => a.span(),
        }
    }
}

/// How deep an expression (or any bracket of a spec) may nest: parentheses, calls and unary
/// minus each count one level.
pub const MAX_DEPTH: usize = 256;

/// The two kinds of spec item.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ItemKind {
    /// `controller Name { … }`: a scalar adaptive controller.
    Controller,
    /// `robot Name { … }`: a manipulator (paper §4).
    Robot,
    /// `chain Name { … }`: a strict-feedback chain (paper §3, [`crate::backstep`]).
    Chain,
}

/// Which item a spec declares: the keyword after its doc comments (or other attributes) and its
/// visibility (`pub`, `pub(crate)`, …). `None` when that word is neither `controller` nor
/// `robot`; the controller parser then reports what it expected. Reads token trees only, so it
/// is cheap and safe on any input.
pub fn item_kind(tokens: &TokenStream) -> Option<ItemKind> {
    use proc_macro2::{Delimiter, TokenTree};
    let mut it = tokens.clone().into_iter().peekable();
    // Attributes: `#` followed by a bracket (doc comments arrive in this form).
    while matches!(it.peek(), Some(TokenTree::Punct(p)) if p.as_char() == '#') {
        it.next();
        match it.next() {
            Some(TokenTree::Group(g)) if g.delimiter() == Delimiter::Bracket => {}
            _ => return None,
        }
    }
    let mut word = it.next();
    if matches!(&word, Some(TokenTree::Ident(i)) if i == "pub") {
        word = it.next();
        if let Some(TokenTree::Group(g)) = &word
            && g.delimiter() == Delimiter::Parenthesis
        {
            word = it.next();
        }
    }
    match word {
        Some(TokenTree::Ident(i)) if i == kw::CONTROLLER => Some(ItemKind::Controller),
        Some(TokenTree::Ident(i)) if i == "robot" => Some(ItemKind::Robot),
        Some(TokenTree::Ident(i)) if i == kw::CHAIN => Some(ItemKind::Chain),
        _ => None,
    }
}

/// Refuses brackets nested deeper than [`MAX_DEPTH`], at the first bracket past it, before
/// syn sees the tokens (syn's token buffer and the parser recurse per level). Iterative.
///
/// Refuses raw identifiers (`r#match`) too, at the first one: the emitted code builds its names
/// from the spec's (`match_hat` and the like), which a raw identifier would break.
pub fn check_nesting(tokens: &TokenStream) -> syn::Result<()> {
    use proc_macro2::TokenTree;
    let mut stack = vec![tokens.clone().into_iter()];
    while let Some(top) = stack.last_mut() {
        match top.next() {
            Some(TokenTree::Group(g)) => {
                if stack.len() > MAX_DEPTH {
                    return Err(too_deep(g.span_open()));
                }
                stack.push(g.stream().into_iter());
            }
            Some(TokenTree::Ident(id)) if id.to_string().starts_with("r#") => {
                return Err(syn::Error::new(
                    id.span(),
                    format!(
                        "raw identifier `{id}`: the emitted code builds its names from the \
                         spec's; choose a name that is not a Rust keyword"
                    ),
                ));
            }
            Some(_) => {}
            None => {
                stack.pop();
            }
        }
    }
    Ok(())
}

fn too_deep(span: Span) -> syn::Error {
    syn::Error::new(
        span,
        format!(
            "expression nested deeper than {MAX_DEPTH} levels: write it with fewer parentheses, \
             calls or unary minuses"
        ),
    )
}

/// Parses a whole spec from tokens.
pub fn parse(tokens: TokenStream) -> syn::Result<Spec> {
    check_nesting(&tokens)?;
    Spec::parse.parse2(tokens).map_err(keyword_help)
}

/// `e` with a `help:` on each error where a name was expected and a Rust keyword stands: the
/// spec's names are Rust identifiers (the proc macro reads the spec as Rust tokens).
pub(crate) fn keyword_help(e: syn::Error) -> syn::Error {
    let mut out: Option<syn::Error> = None;
    for one in e {
        let message = one.to_string();
        let helped = match message.strip_prefix("expected identifier, found keyword `") {
            Some(rest) => {
                let kw = rest.trim_end_matches('`');
                syn::Error::new(
                    one.span(),
                    format!("{message}, which cannot be a name\nhelp: call it `{kw}_`"),
                )
            }
            None => one,
        };
        match &mut out {
            Some(all) => all.combine(helped),
            None => out = Some(helped),
        }
    }
    out.expect("an error has at least one message")
}

impl Parse for Spec {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        let mut doc = Vec::new();
        for attr in input.call(syn::Attribute::parse_outer)? {
            match &attr.meta {
                syn::Meta::NameValue(nv) if nv.path.is_ident("doc") => match &nv.value {
                    syn::Expr::Lit(syn::ExprLit {
                        lit: syn::Lit::Str(s),
                        ..
                    }) => doc.push(s.value()),
                    other => return Err(syn::Error::new(other.span(), "expected a doc string")),
                },
                _ => {
                    return Err(syn::Error::new(
                        attr.span(),
                        "only doc comments (`/// …`) may stand before `controller`",
                    ));
                }
            }
        }
        let vis: syn::Visibility = input.parse()?;
        let head: Ident = input.call(syn::ext::IdentExt::parse_any)?;
        if head == "robot" {
            return Err(syn::Error::new(
                head.span(),
                "a robot spec, not a controller: compile it with `robot::compile` \
                 (`generate_str`, `expand` and `lipgen` take either)",
            ));
        }
        if head != kw::CONTROLLER {
            return Err(syn::Error::new(
                head.span(),
                "expected `controller Name { … }` or `robot Name { … }` (or `chain Name { … }`)",
            ));
        }
        let name: Ident = input.parse()?;
        let body;
        braced!(body in input);
        let mut items = Vec::new();
        while !body.is_empty() {
            items.push(body.parse()?);
        }
        if !input.is_empty() {
            return Err(input.error("unexpected tokens after the controller's closing brace"));
        }
        Ok(Spec {
            doc,
            vis,
            name,
            items,
        })
    }
}

pub(crate) fn keyword(input: ParseStream, word: &str) -> syn::Result<Ident> {
    let id: Ident = input.parse()?;
    if id == word {
        Ok(id)
    } else {
        Err(syn::Error::new(
            id.span(),
            format!("expected `{word}`, found `{id}`"),
        ))
    }
}

/// `in [lo, hi]`, with the bracket's span.
fn in_brackets(input: ParseStream) -> syn::Result<(Span, Expr, Expr)> {
    input.parse::<Token![in]>()?;
    let inner;
    let b = bracketed!(inner in input);
    let lo = inner.parse()?;
    inner.parse::<Token![,]>()?;
    let hi = inner.parse()?;
    Ok((b.span.join(), lo, hi))
}

fn peek_keyword(input: ParseStream, word: &str) -> bool {
    input.fork().parse::<Ident>().is_ok_and(|id| id == word)
}

fn option(input: ParseStream, word: &str) -> syn::Result<Option<Expr>> {
    if peek_keyword(input, word) {
        keyword(input, word)?;
        Ok(Some(input.parse()?))
    } else {
        Ok(None)
    }
}

impl Parse for Item {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        let head: Ident = input.call(syn::ext::IdentExt::parse_any)?;
        let word = head.to_string();
        let item = match word.as_str() {
            kw::SIGNALS => signals(head, input)?,
            kw::ERROR => error_item(head, input)?,
            kw::PARAMS => Item::Params(head, param_list(input)?),
            kw::CONST => {
                let name = input.parse()?;
                input.parse::<Token![=]>()?;
                Item::Const(name, input.parse()?)
            }
            kw::LINEAR | kw::LIPSCHITZ | kw::PRODUCT => Item::Term(Box::new(term(head, input)?)),
            kw::LAW => law(head, input)?,
            kw::ESTIMATOR => Item::Estimator(head, input.parse()?),
            kw::LIMIT => {
                let u: Ident = input.parse()?;
                if u != "u" {
                    return Err(syn::Error::new(
                        u.span(),
                        "expected `limit u in [lo, hi];`: the actuator's range for u",
                    ));
                }
                Item::Limit(head, in_brackets(input)?)
            }
            kw::REAL => Item::Real(head, input.parse()?),
            kw::PLANT => {
                let plant = plant(head, input)?;
                let _ = input.parse::<Option<Token![;]>>()?;
                return Ok(Item::Plant(Box::new(plant)));
            }
            other => {
                let near = crate::diag::suggest(other, kw::ITEMS.iter().copied())
                    .map(|n| format!("; did you mean `{n}`?"))
                    .unwrap_or_default();
                return Err(syn::Error::new(
                    head.span(),
                    format!(
                        "unknown item `{other}`; expected one of: {}{near}",
                        kw::ITEMS.join(", ")
                    ),
                ));
            }
        };
        if !input.peek(Token![;]) {
            let list = matches!(word.as_str(), "signals" | "params");
            if list && input.peek(Ident) {
                return Err(input.error(format!(
                    "expected `,` between the names of the `{word}` item (or `;` to end it)"
                )));
            }
            return Err(input.error(format!("expected `;` to end the `{word}` item")));
        }
        input.parse::<Token![;]>()?;
        Ok(item)
    }
}

/// The rest of `signals x in [lo, hi], …`: each name with its optional domain.
fn signals(head: Ident, input: ParseStream) -> syn::Result<Item> {
    let mut out = Vec::new();
    loop {
        let name: Ident = input.parse()?;
        let domain = if input.peek(Token![in]) {
            Some(in_brackets(input)?)
        } else {
            None
        };
        out.push(SignalDecl { name, domain });
        if input.parse::<Option<Token![,]>>()?.is_none() {
            break;
        }
    }
    Ok(Item::Signals(head, out))
}

/// The rest of `error e: rate k, known φ₀, input b`: the error's name, its rate and the
/// optional known part and input gain, in either order.
fn error_item(head: Ident, input: ParseStream) -> syn::Result<Item> {
    let name = input.parse()?;
    input.parse::<Token![:]>()?;
    keyword(input, kw::RATE)?;
    let rate = input.parse()?;
    let (mut known, mut gain) = (None, None);
    while input.parse::<Option<Token![,]>>()?.is_some() {
        if peek_keyword(input, kw::INPUT) {
            keyword(input, kw::INPUT)?;
            gain = Some(input.parse()?);
        } else {
            keyword(input, kw::KNOWN)?;
            known = Some(input.parse()?);
        }
    }
    Ok(Item::Error {
        kw: head,
        name,
        rate,
        known,
        input: gain,
    })
}

/// The rest of `law kind` or `law kind(eps = ε)`.
fn law(head: Ident, input: ParseStream) -> syn::Result<Item> {
    let kind: Ident = input.parse()?;
    let eps = if input.peek(syn::token::Paren) {
        let inner;
        parenthesized!(inner in input);
        keyword(&inner, kw::EPS)?;
        inner.parse::<Token![=]>()?;
        let eps = inner.parse()?;
        if !inner.is_empty() {
            return Err(inner.error("expected `)` after the value of eps"));
        }
        Some(eps)
    } else {
        None
    };
    Ok(Item::Law {
        kw: head,
        kind,
        eps,
    })
}

impl Parse for ParamDecl {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        let (name, range) = if starts_with_lower_end(input) {
            chain(input)?
        } else {
            let name: Ident = input.parse()?;
            let range = range_after_name(input)?;
            (name, range)
        };
        // `ref` is a Rust keyword, so it is read as any identifier.
        let reference = if input
            .fork()
            .call(<Ident as syn::ext::IdentExt>::parse_any)
            .is_ok_and(|id: Ident| id == kw::REF)
        {
            input.call(<Ident as syn::ext::IdentExt>::parse_any)?;
            Some(input.parse()?)
        } else {
            None
        };
        let init = option(input, kw::INIT)?;
        let gain = option(input, kw::GAIN)?;
        Ok(ParamDecl {
            name,
            range,
            reference,
            init,
            gain,
        })
    }
}

/// `<` (open: true) or `<=` (open: false), if next.
fn less(input: ParseStream) -> syn::Result<Option<(bool, Span)>> {
    if input.peek(Token![<=]) {
        let t = input.parse::<Token![<=]>()?;
        Ok(Some((false, t.spans[0])))
    } else if input.peek(Token![<]) {
        let t = input.parse::<Token![<]>()?;
        Ok(Some((true, t.span)))
    } else {
        Ok(None)
    }
}

/// Whether a declaration is a chain `lo < θ …`: a constant expression, `<` or `<=`, a name —
/// and, when the first part is a bare name too (`pi < c <= 4`), a second `<` or `<=`, since
/// `c < pi` names the parameter first.
fn starts_with_lower_end(input: ParseStream) -> bool {
    let f = input.fork();
    let Ok(first) = f.parse::<Expr>() else {
        return false;
    };
    if !matches!(less(&f), Ok(Some(_))) || f.parse::<Ident>().is_err() {
        return false;
    }
    !matches!(first, Expr::Name(_)) || matches!(less(&f), Ok(Some(_)))
}

/// `lo < θ`, `lo <= θ`, optionally followed by `< hi` or `<= hi`.
fn chain(input: ParseStream) -> syn::Result<(Ident, RangeDecl)> {
    let value: Expr = input.parse()?;
    let Some((open, span)) = less(input)? else {
        return Err(input.error("expected `<` or `<=` after the range's lower end"));
    };
    let name: Ident = input.parse()?;
    let hi = match less(input)? {
        Some((open, _)) => Some(RangeEnd {
            value: input.parse()?,
            open,
        }),
        None => None,
    };
    let range = RangeDecl {
        lo: Some(RangeEnd { value, open }),
        hi,
        span: Some(span),
    };
    Ok((name, range))
}

/// What may follow a parameter's name: `in [lo, hi]`, `>= lo`, `> lo`, `<= hi`, `< hi`, or
/// nothing.
fn range_after_name(input: ParseStream) -> syn::Result<RangeDecl> {
    let end = |input: ParseStream, open| -> syn::Result<Option<RangeEnd>> {
        Ok(Some(RangeEnd {
            value: input.parse()?,
            open,
        }))
    };
    if input.peek(Token![in]) {
        input.parse::<Token![in]>()?;
        let inner;
        let b = bracketed!(inner in input);
        let lo = end(&inner, false)?;
        inner.parse::<Token![,]>()?;
        let hi = end(&inner, false)?;
        return Ok(RangeDecl {
            lo,
            hi,
            span: Some(b.span.join()),
        });
    }
    if input.peek(Token![>=]) {
        let t = input.parse::<Token![>=]>()?;
        return Ok(RangeDecl {
            lo: end(input, false)?,
            hi: None,
            span: Some(t.spans[0]),
        });
    }
    if input.peek(Token![>]) {
        let t = input.parse::<Token![>]>()?;
        return Ok(RangeDecl {
            lo: end(input, true)?,
            hi: None,
            span: Some(t.span),
        });
    }
    match less(input)? {
        Some((open, span)) => Ok(RangeDecl {
            lo: None,
            hi: end(input, open)?,
            span: Some(span),
        }),
        None => Ok(RangeDecl::default()),
    }
}

/// `decl, decl, …` of parameter declarations.
pub(crate) fn param_list(input: ParseStream) -> syn::Result<Vec<ParamDecl>> {
    let mut params = vec![input.parse()?];
    while input.parse::<Option<Token![,]>>()?.is_some() {
        params.push(input.parse()?);
    }
    Ok(params)
}

/// `name = expr, …`.
pub(crate) fn assignments(input: ParseStream) -> syn::Result<Vec<(Ident, Expr)>> {
    let mut out = Vec::new();
    loop {
        let name: Ident = input.parse()?;
        input.parse::<Token![=]>()?;
        out.push((name, input.parse()?));
        if input.parse::<Option<Token![,]>>()?.is_none() {
            return Ok(out);
        }
    }
}

fn plant(kw_ident: Ident, input: ParseStream) -> syn::Result<PlantDecl> {
    let body;
    braced!(body in input);
    let mut p = PlantDecl {
        kw: kw_ident,
        states: Vec::new(),
        derivs: Vec::new(),
        signals: Vec::new(),
        error: None,
        theta: Vec::new(),
        tracks: Vec::new(),
    };
    while !body.is_empty() {
        let head: Ident = body.parse()?;
        match head.to_string().as_str() {
            kw::STATES => p.states.extend(assignments(&body)?),
            kw::DER => {
                let inner;
                parenthesized!(inner in body);
                let state: Ident = inner.parse()?;
                body.parse::<Token![=]>()?;
                p.derivs.push((state, body.parse()?));
            }
            kw::SIGNAL => p.signals.extend(assignments(&body)?),
            kw::ERROR => {
                body.parse::<Token![=]>()?;
                p.error = Some((head, body.parse()?));
            }
            kw::THETA => p.theta.extend(assignments(&body)?),
            kw::TRACK => p.tracks.extend(assignments(&body)?),
            other => {
                return Err(syn::Error::new(
                    head.span(),
                    format!(
                        "unknown plant item `{other}`; expected states, der(s) = …, signal, error, theta or track"
                    ),
                ));
            }
        }
        if !body.peek(Token![;]) {
            return Err(body.error("expected `;` to end the plant item"));
        }
        body.parse::<Token![;]>()?;
    }
    Ok(p)
}

fn term(kw_ident: Ident, input: ParseStream) -> syn::Result<TermDecl> {
    // A keyword before `:` is a label too, refused as a name (with its help) when parsed.
    let label = if input.peek(Ident::peek_any) && input.peek2(Token![:]) && !input.peek2(Token![::])
    {
        let l = input.parse()?;
        input.parse::<Token![:]>()?;
        Some(l)
    } else {
        None
    };
    let kind = match kw_ident.to_string().as_str() {
        kw::LINEAR => {
            let e = input.parse()?;
            if peek_keyword(input, kw::GAIN) {
                // A linear term has no estimate of its own: its parameters' estimates θ̂_j
                // adapt with their `params` gains.
                let at: Ident = input.fork().parse()?;
                return Err(syn::Error::new(
                    at.span(),
                    "a linear term has no estimate of its own, so `gain` here would do nothing: \
                     each parameter θ_j of it is estimated with its own gain, written where it \
                     is declared (`params a gain 50;`)",
                ));
            }
            TermKind::Linear(e)
        }
        kw::LIPSCHITZ => {
            let f = input.parse()?;
            // `bounds auto` and no `bounds` alike leave them to derivation.
            let bounds = if peek_keyword(input, kw::BOUNDS) {
                keyword(input, kw::BOUNDS)?;
                if peek_keyword(input, kw::AUTO) {
                    keyword(input, kw::AUTO)?;
                    None
                } else {
                    Some(input.parse()?)
                }
            } else {
                None
            };
            TermKind::Lipschitz(f, bounds)
        }
        _ => TermKind::Product(input.parse()?),
    };
    let gain = option(input, kw::GAIN)?;
    Ok(TermDecl {
        kw: kw_ident,
        label,
        kind,
        gain,
    })
}

pub(crate) fn vector(input: ParseStream) -> syn::Result<(Span, Vec<Expr>)> {
    let inner;
    let bracket = bracketed!(inner in input);
    let list = inner.parse_terminated(Expr::parse, Token![,])?;
    Ok((bracket.span.join(), list.into_iter().collect()))
}

fn bound_list(input: ParseStream, word: &str) -> syn::Result<(Span, Vec<BoundMap>)> {
    let id = keyword(input, word)?;
    input.parse::<Token![:]>()?;
    let inner;
    bracketed!(inner in input);
    let list = inner.parse_terminated(BoundMap::parse, Token![,])?;
    Ok((id.span(), list.into_iter().collect()))
}

impl Parse for Product {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        let minus = input.parse::<Option<Token![-]>>()?.map(|m| m.span);
        if !input.peek(syn::token::Bracket) {
            return Err(input.error("expected `[g₁, …] * [h₁, …]` after `product`"));
        }
        let (g_span, g) = vector(input)?;
        input.parse::<Token![*]>()?;
        if !input.peek(syn::token::Bracket) {
            return Err(input.error("expected `[h₁, …]` after `*`"));
        }
        let (h_span, h) = vector(input)?;
        let (mut g_bounds, mut h_bounds) = (None, None);
        let (mut gbar, mut hbar) = (None, None);
        // No `bounds`, or `bounds auto` (with Remark 2's `gbar:`/`hbar:` if given): derived.
        let remark2 = if peek_keyword(input, kw::BOUNDS) {
            keyword(input, kw::BOUNDS)?;
            if peek_keyword(input, kw::AUTO) {
                keyword(input, kw::AUTO)?;
                input.peek(Token![,])
            } else {
                g_bounds = Some(bound_list(input, kw::G)?);
                input.parse::<Token![,]>()?;
                h_bounds = Some(bound_list(input, kw::H)?);
                true
            }
        } else {
            false
        };
        while remark2 && input.parse::<Option<Token![,]>>()?.is_some() {
            let id: Ident = input.parse()?;
            if id == kw::GAIN {
                return Err(syn::Error::new(
                    id.span(),
                    "`gain γ` ends the item, after the bounds and without a comma before it: \
                     write `…, hbar: 1 gain 2;`",
                ));
            }
            input.parse::<Token![:]>()?;
            let slot = match id.to_string().as_str() {
                kw::GBAR => &mut gbar,
                kw::HBAR => &mut hbar,
                _ => {
                    return Err(syn::Error::new(
                        id.span(),
                        "expected `gbar:` or `hbar:` (Remark 2)",
                    ));
                }
            };
            *slot = Some(input.parse()?);
        }
        Ok(Product {
            minus,
            g_span,
            g,
            h_span,
            h,
            g_bounds,
            h_bounds,
            gbar,
            hbar,
        })
    }
}

impl Parse for BoundMap {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        let inner;
        let brace = braced!(inner in input);
        let mut entries = Vec::new();
        while !inner.is_empty() {
            let name: Ident = inner.parse()?;
            inner.parse::<Token![:]>()?;
            entries.push((name, inner.parse()?));
            if inner.parse::<Option<Token![,]>>()?.is_none() {
                break;
            }
        }
        if !inner.is_empty() {
            return Err(inner.error("expected `,` between bounds, as in `{fc: 1, w: v^2}`"));
        }
        Ok(BoundMap {
            span: brace.span.join(),
            entries,
        })
    }
}

impl Parse for Expr {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        binary(input, 0, 0)
    }
}

/// One level deeper than `depth`, or the located error past [`MAX_DEPTH`].
fn deeper(input: ParseStream, depth: usize) -> syn::Result<usize> {
    if depth >= MAX_DEPTH {
        Err(too_deep(input.cursor().span()))
    } else {
        Ok(depth + 1)
    }
}

fn binary(input: ParseStream, min_prec: u8, depth: usize) -> syn::Result<Expr> {
    let mut lhs = unary(input, depth)?;
    loop {
        let (op, prec) = if input.peek(Token![+]) {
            (BinOp::Add, 1)
        } else if input.peek(Token![-]) {
            (BinOp::Sub, 1)
        } else if input.peek(Token![*]) && !input.peek2(syn::token::Bracket) {
            (BinOp::Mul, 2)
        } else if input.peek(Token![/]) {
            (BinOp::Div, 2)
        } else {
            return Ok(lhs);
        };
        if prec < min_prec {
            return Ok(lhs);
        }
        let span = input.cursor().span();
        let _: proc_macro2::Punct = input.parse()?;
        let rhs = binary(input, prec + 1, depth)?;
        lhs = Expr::Bin(op, span, Box::new(lhs), Box::new(rhs));
    }
}

fn unary(input: ParseStream, depth: usize) -> syn::Result<Expr> {
    if input.peek(Token![-]) {
        let depth = deeper(input, depth)?;
        let minus: Token![-] = input.parse()?;
        let arg = unary(input, depth)?;
        return Ok(Expr::Neg(minus.span, Box::new(arg)));
    }
    power(input, depth)
}

fn power(input: ParseStream, depth: usize) -> syn::Result<Expr> {
    let base = primary(input, depth)?;
    if input.peek(Token![^]) {
        input.parse::<Token![^]>()?;
        let neg = input.parse::<Option<Token![-]>>()?.is_some();
        let (n, span) = if input.peek(syn::LitInt) {
            let lit: syn::LitInt = input.parse()?;
            (lit.base10_parse::<i32>()?, lit.span())
        } else {
            let span = input.cursor().span();
            return Err(syn::Error::new(
                span,
                "the exponent after `^` must be an integer literal, like `v^2`; use sqrt, exp and ln for other powers",
            ));
        };
        return Ok(Expr::Pow(Box::new(base), if neg { -n } else { n }, span));
    }
    Ok(base)
}

/// A literal as the exact rational of its digits; it must be a finite, non-zero-rounding f64.
fn number(digits: &str, suffix: &str, span: Span) -> syn::Result<Expr> {
    if !suffix.is_empty() {
        return Err(syn::Error::new(
            span,
            format!("a number takes no suffix (`{suffix}`); write `{digits}`"),
        ));
    }
    exact::parse_decimal(digits)
        .map(|q| Expr::Num(Box::new(q), span))
        .map_err(|e| {
            let why = match e {
                exact::LiteralError::TooLarge => {
                    "is too large: numbers must be finite f64 values, at most 1.7976931348623157e308 in magnitude"
                }
                exact::LiteralError::TooSmall => {
                    "is too small: it would round to 0 in f64 (the smallest is 5e-324); write 0 if that is meant"
                }
                exact::LiteralError::Malformed => "is not a decimal number",
            };
            syn::Error::new(span, format!("the number `{digits}` {why}"))
        })
}

fn primary(input: ParseStream, depth: usize) -> syn::Result<Expr> {
    if input.peek(syn::token::Paren) {
        let depth = deeper(input, depth)?;
        let inner;
        parenthesized!(inner in input);
        let e = binary(&inner, 0, depth)?;
        if !inner.is_empty() {
            return Err(inner.error("expected `)`"));
        }
        return Ok(e);
    }
    if input.peek(syn::LitInt) {
        let lit: syn::LitInt = input.parse()?;
        return number(lit.base10_digits(), lit.suffix(), lit.span());
    }
    if input.peek(syn::LitFloat) {
        let lit: syn::LitFloat = input.parse()?;
        return number(lit.base10_digits(), lit.suffix(), lit.span());
    }
    if input.peek(Ident) {
        let name: Ident = input.parse()?;
        if input.peek(syn::token::Paren) {
            let depth = deeper(input, depth)?;
            let inner;
            parenthesized!(inner in input);
            return Ok(Expr::Call(name, arguments(&inner, depth)?));
        }
        return Ok(Expr::Name(name));
    }
    if input.peek(Token![*]) {
        return Err(input.error(
            "`**` is not a power here: write powers with `^` and an integer exponent, like `v^2`",
        ));
    }
    if input.peek(Token![|]) {
        return Err(input.error("write |x| as `abs(x)`"));
    }
    Err(input.error("expected a number, a name, a function call or `(`"))
}

/// `expr, expr, …` (a trailing comma allowed) at `depth`, the arguments of a call.
fn arguments(input: ParseStream, depth: usize) -> syn::Result<Vec<Expr>> {
    let mut args = Vec::new();
    while !input.is_empty() {
        args.push(binary(input, 0, depth)?);
        if input.is_empty() {
            break;
        }
        input.parse::<Token![,]>()?;
    }
    Ok(args)
}
