//! Adaptive backstepping with Lipschitzian parameterisation (paper §3): a strict-feedback chain
//! ẋᵢ = xᵢ₊₁ + fᵢ(x̄ᵢ, θ), ẋₙ = b(x)·u + fₙ(x, θ) from a `chain` spec to a controller, by the
//! design of docs/backstepping.md.
//!
//! The same stages as controllers: [`syntax`] → [`model`] (names, the chain's shape, the
//! bounds) → [`design`] (the virtual controls and tuning functions, derived in the IR) →
//! [`emit`] (Rust, `no_std`) and [`emit_c`] (C99).

pub mod constants;
pub mod design;
pub mod emit;
pub mod emit_c;
pub mod model;
pub mod readable;
pub mod syntax;

use proc_macro2::TokenStream;
use syn::parse::{Parse, Parser};

use crate::diag::{Ctxt, Diagnostics};

/// A chain spec through every stage.
pub struct CompiledChain {
    /// The lowered chain.
    pub chain: model::Chain,
    /// Its design.
    pub design: design::Design,
}

/// parse → lower → derive, for tokens of a `chain` spec.
pub fn compile(tokens: TokenStream) -> syn::Result<CompiledChain> {
    compile_with(tokens, design::Mutation::None)
}

/// [`compile`] with a deliberate error in the design (for the tests that show it is caught).
pub fn compile_with(tokens: TokenStream, mutation: design::Mutation) -> syn::Result<CompiledChain> {
    crate::syntax::ast::check_nesting(&tokens)?;
    let spec = <syntax::ChainSpec as Parse>::parse.parse2(tokens)?;
    let mut cx = Ctxt::new();
    let name = spec.name.clone();
    let chain = model::lower(spec, &mut cx);
    // The chain's name is the emitted controller's type, as a controller's is.
    crate::plan::names::check_type_name(&name, &mut cx);
    let Some(mut chain) = chain.filter(|_| !cx.has_errors()) else {
        return Err(cx.check().expect_err("lowering stopped without an error"));
    };
    match design::derive_with(&mut chain, mutation) {
        Ok(design) => Ok(CompiledChain { chain, design }),
        Err(e) => Err(syn::Error::new(
            chain.levels[e.culprit(&chain)].rhs_span,
            "this level's bounds or f(x, θ₀) are not differentiable in the states (|·|, sgn, min \
             or max): each virtual control is differentiated by the next level, so write |g| as \
             sqrt(g^2 + η^2)",
        )),
    }
}

/// Compiles a chain spec's text; errors located in `file`.
pub fn compile_str(file: &str, source: &str) -> Result<CompiledChain, Diagnostics> {
    compile(crate::tokenize(file, source)?).map_err(|e| Diagnostics::new(file, source, e))
}

/// The controller's items for the proc macro, or the spec's errors.
pub fn expand(tokens: TokenStream, spec: &str) -> syn::Result<String> {
    let c = compile(tokens)?;
    constants::check(&c)?;
    Ok(emit::emit(&c.chain, &c.design, spec))
}

/// The formatted Rust of a chain spec's text, with the generated-file header.
pub fn generate_with(
    file: &str,
    source: &str,
    options: crate::Options,
) -> Result<crate::Generated, Diagnostics> {
    let mut c = compile_str(file, source)?;
    if let Some(real) = options.real {
        c.chain.real = real;
    }
    constants::check(&c).map_err(|e| Diagnostics::new(file, source, e))?;
    let body = emit::emit(&c.chain, &c.design, &crate::origin::tagged(file, source));
    let code = crate::finish(file, source, &body, options)?;
    Ok(crate::Generated {
        code,
        law: readable::law_text(&c),
        name: c.chain.name.to_string(),
    })
}

/// Whether a spec's text declares a `chain` (cheap: reads the tokens' head only).
pub fn is_chain(source: &str) -> bool {
    source.parse::<TokenStream>().is_ok_and(|ts| {
        crate::syntax::ast::item_kind(&ts) == Some(crate::syntax::ast::ItemKind::Chain)
    })
}
