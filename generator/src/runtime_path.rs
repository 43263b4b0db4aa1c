//! The path through which generated code reaches its runtime. The emitters write
//! `::lac_runtime::…`; a crate that depends on the runtime under another path — the façade's
//! `::lipschitz_ac::runtime`, or a renamed dependency — has every such prefix rewritten, token
//! by token, so the text of the code is otherwise the same.
//!
//! In the proc macro the path is given by a leading `#![runtime = path]`; in `build.rs` and
//! `lipgen` by [`crate::Options::runtime`].

use proc_macro2::{Delimiter, Group, Spacing, TokenStream, TokenTree};
use quote::ToTokens;

/// The runtime path the emitters write: the `lac-runtime` crate.
pub const DEFAULT: &str = "::lac_runtime";

/// The runtime path of a crate that depends on the `lipschitz-ac` façade alone.
pub const FACADE: &str = "::lipschitz_ac::runtime";

/// Splits a leading `#![runtime = path]` off a macro's input: the path's tokens (if given) and
/// the rest. Any other `#![…]` is an error saying what would be right.
pub fn header(tokens: TokenStream) -> syn::Result<(Option<TokenStream>, TokenStream)> {
    let trees: Vec<TokenTree> = tokens.clone().into_iter().collect();
    let (Some(TokenTree::Punct(hash)), Some(TokenTree::Punct(bang))) =
        (trees.first(), trees.get(1))
    else {
        return Ok((None, tokens));
    };
    if hash.as_char() != '#' || bang.as_char() != '!' {
        return Ok((None, tokens));
    }
    let Some(TokenTree::Group(g)) = trees.get(2).filter(|t| is_bracket(t)) else {
        return Err(syn::Error::new(bang.span(), EXPECTED));
    };
    let inner: Vec<TokenTree> = g.stream().into_iter().collect();
    match inner.as_slice() {
        [TokenTree::Ident(key), TokenTree::Punct(eq), path @ ..]
            if key == "runtime" && eq.as_char() == '=' && !path.is_empty() =>
        {
            let rest = trees[3..].iter().cloned().collect();
            Ok((Some(path.iter().cloned().collect()), rest))
        }
        _ => Err(syn::Error::new(g.span(), EXPECTED)),
    }
}

/// The message for a malformed header.
const EXPECTED: &str = "expected `#![runtime = path]` (the path of the lipschitz-ac runtime, \
                        e.g. `#![runtime = ::lipschitz_ac::runtime]`) before the spec";

/// Whether a token is a `[…]` group.
fn is_bracket(t: &TokenTree) -> bool {
    matches!(t, TokenTree::Group(g) if g.delimiter() == Delimiter::Bracket)
}

/// `tokens` with every path that starts `::lac_runtime` starting with `path` instead.
pub fn rewrite(tokens: TokenStream, path: &TokenStream) -> TokenStream {
    let trees: Vec<TokenTree> = tokens.into_iter().collect();
    let mut out = Vec::with_capacity(trees.len());
    let mut i = 0;
    while i < trees.len() {
        if starts_default(&trees[i..]) && !continues_path(out.last()) {
            out.extend(path.clone());
            i += 3;
            continue;
        }
        out.push(match &trees[i] {
            TokenTree::Group(g) => {
                let mut ng = Group::new(g.delimiter(), rewrite(g.stream(), path));
                ng.set_span(g.span());
                TokenTree::Group(ng)
            }
            t => t.clone(),
        });
        i += 1;
    }
    out.into_iter().collect()
}

/// Whether `trees` start with `::lac_runtime`.
fn starts_default(trees: &[TokenTree]) -> bool {
    match trees {
        [
            TokenTree::Punct(a),
            TokenTree::Punct(b),
            TokenTree::Ident(name),
            ..,
        ] => {
            a.as_char() == ':'
                && a.spacing() == Spacing::Joint
                && b.as_char() == ':'
                && name == "lac_runtime"
        }
        _ => false,
    }
}

/// Whether a `::` after `prev` continues a path (`a::lac_runtime`, `T<U>::lac_runtime`) rather
/// than starting one (`impl ::lac_runtime::…`, `(::lac_runtime::…`): after a name that is not
/// a keyword, or after `>`.
fn continues_path(prev: Option<&TokenTree>) -> bool {
    match prev {
        Some(TokenTree::Ident(name)) => syn::parse2::<syn::Ident>(name.to_token_stream()).is_ok(),
        Some(TokenTree::Punct(p)) => p.as_char() == '>',
        _ => false,
    }
}

/// A runtime path's tokens, or what is wrong with it.
pub fn parse(path: &str) -> Result<TokenStream, String> {
    syn::parse_str::<syn::Path>(path)
        .map(|p| p.into_token_stream())
        .map_err(|e| {
            format!(
                "the runtime path `{path}` is not a Rust path ({e}): give one such as \
                 `::lipschitz_ac::runtime`"
            )
        })
}

/// The emitted text with its runtime path replaced by `path` (unchanged for [`DEFAULT`]).
pub fn rewrite_str(body: &str, path: &str) -> syn::Result<String> {
    if path == DEFAULT {
        return Ok(body.to_string());
    }
    let path = parse(path).map_err(|e| syn::Error::new(proc_macro2::Span::call_site(), e))?;
    let tokens: TokenStream = syn::parse_str(body)?;
    Ok(rewrite(tokens, &path).to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tokens(s: &str) -> TokenStream {
        s.parse().unwrap()
    }

    #[test]
    fn rewrites_every_leading_runtime_path_and_nothing_else() {
        let out = rewrite(
            tokens(
                "impl ::lac_runtime::Controller for A {} \
                 let u = ::lac_runtime::sat(e); \
                 f(::lac_runtime::libm::exp(x)); a::lac_runtime::b",
            ),
            &tokens("::lipschitz_ac::runtime"),
        );
        assert_eq!(
            out.to_string(),
            tokens(
                "impl ::lipschitz_ac::runtime::Controller for A {} \
                 let u = ::lipschitz_ac::runtime::sat(e); \
                 f(::lipschitz_ac::runtime::libm::exp(x)); a::lac_runtime::b"
            )
            .to_string()
        );
    }

    #[test]
    fn the_header_is_split_off_and_a_wrong_one_is_an_error() {
        let (path, rest) = header(tokens("#![runtime = ::x::rt] pub controller A {}")).unwrap();
        assert_eq!(path.unwrap().to_string(), tokens("::x::rt").to_string());
        assert_eq!(rest.to_string(), tokens("pub controller A {}").to_string());
        let (path, _) = header(tokens("/// doc\npub controller A {}")).unwrap();
        assert!(path.is_none());
        let e = header(tokens("#![crate = ::x] pub controller A {}")).unwrap_err();
        assert!(e.to_string().contains("#![runtime = path]"), "{e}");
    }

    #[test]
    fn a_path_that_is_not_rust_is_refused() {
        let e = rewrite_str("fn f() {}", "not a path").unwrap_err();
        assert!(e.to_string().contains("is not a Rust path"), "{e}");
        assert_eq!(rewrite_str("fn  f() {}", DEFAULT).unwrap(), "fn  f() {}");
    }
}
