//! `controller! { … }`: the spec language inside Rust source. The macro expands to the same
//! items `lipgen` and `build.rs` write, and reports every spec mistake at its token.
//!
//! The expansion refers to `::lac_runtime`, so the calling crate depends on `lac-runtime`.

use proc_macro::TokenStream;

/// Generates an adaptive controller from a spec; see the README for the language.
#[proc_macro]
pub fn controller(input: TokenStream) -> TokenStream {
    lac_generator::expand(input.into()).into()
}
