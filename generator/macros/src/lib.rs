//! `controller! { … }`: the spec language inside Rust source. The macro expands to the same
//! items `lipgen` and `build.rs` write, and reports every spec mistake at its token.
//!
//! [`controller!`] refers to the runtime as `::lac_runtime`, so the calling crate depends on
//! `lac-runtime`; [`facade_controller!`] — which the `lipschitz-ac` façade re-exports as its
//! `controller!` — refers to it as `::lipschitz_ac::runtime`, so the façade is the one
//! dependency. Either takes a leading `#![runtime = path]` for a runtime under another path
//! (a renamed dependency).

use proc_macro::TokenStream;

/// Generates an adaptive controller from a spec; the language is in docs/reference.md. The
/// expansion reaches the runtime through `::lac_runtime` (or a leading `#![runtime = path]`).
#[proc_macro]
pub fn controller(input: TokenStream) -> TokenStream {
    lac_generator::expand(input.into()).into()
}

/// Generates an adaptive controller from a spec; the language is in docs/reference.md. The
/// expansion reaches the runtime through `::lipschitz_ac::runtime` (or a leading
/// `#![runtime = path]`): the `lipschitz-ac` façade's `controller!`.
#[proc_macro]
pub fn facade_controller(input: TokenStream) -> TokenStream {
    lac_generator::expand_in(input.into(), lac_generator::runtime_path::FACADE).into()
}
