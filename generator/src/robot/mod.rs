//! Robot manipulators (paper §4): H(q)q̈ + C(q, q̇)q̇ + g(q) + Zα + f_N(x, θ) = τ with H, C, g
//! linear in the dynamic parameters a, from a spec to the controllers (72)/(76), (85)/(86) with
//! friction (95), (87)/(89) and the LP baseline (97).
//!
//! The same stages as controllers: [`syntax`] → [`lower`] (names; what each item may depend
//! on, in `depends`; the regressor Y derived symbolically and checked linear in a, Z in α) →
//! [`law`] → [`emit`] (nalgebra fixed-size types, `no_std`).
//!
//! A spec with a `urdf` item ([`from_urdf`]) reads the chain from a URDF file ([`urdf`]) and
//! derives H, C, g and Y by the Slotine–Li recursion ([`rnea`]) instead of taking them written;
//! `params base` reduces its standard parameters to the identifiable ones ([`base`]).

/// The most joints a robot spec may have (a humanoid has about 32).
pub const MAX_JOINTS: usize = 64;

pub mod arc;
pub mod base;
mod bias;
mod depends;
pub mod emit;
pub mod emit_c;
pub mod from_urdf;
pub mod law;
pub mod lower;
pub mod rnea;
mod startup;
pub mod syntax;
pub mod tuning;
pub mod urdf;

use std::path::Path;

use proc_macro2::TokenStream;
use syn::parse::{Parse, Parser};

use crate::diag::{Ctxt, Diagnostics};
use crate::ir::{Graph, Id, Node};

/// A robot spec through every stage.
pub struct CompiledRobot {
    /// The lowered model.
    pub robot: lower::Robot,
    /// The derived law.
    pub law: law::RobotLaw,
}

/// parse → lower → derive for tokens.
///
/// Lowering stops at a structural mistake (a matrix or vector of the wrong size, a count out of
/// range), so the law is only ever derived for a robot whose every size agrees with `joints`.
///
/// A relative `urdf` path is resolved against [`from_urdf::default_base`]; [`compile_in`] takes
/// the directory.
pub fn compile(tokens: TokenStream) -> syn::Result<CompiledRobot> {
    compile_in(tokens, &from_urdf::default_base())
}

/// [`compile`] with a relative `urdf` path resolved against `base` (the spec file's directory).
pub fn compile_in(tokens: TokenStream, base: &Path) -> syn::Result<CompiledRobot> {
    compile_in_with(tokens, base, tuning::Tuning::Folded)
}

/// [`compile_in`] with the law taking Λ, K_D and ε as `tuning` says: [`compile`]'s law folds
/// them (the one the provers and simulations take); the emitted code's law, without fixed
/// tuning, reads them from the controller's fields ([`tuning::Tuning::emitted`]).
pub fn compile_in_with(
    tokens: TokenStream,
    base: &Path,
    tuning: tuning::Tuning,
) -> syn::Result<CompiledRobot> {
    crate::syntax::ast::check_nesting(&tokens)?;
    let spec = <syntax::RobotSpec as Parse>::parse
        .parse2(tokens)
        .map_err(crate::syntax::ast::keyword_help)?;
    let mut cx = Ctxt::new();
    let name = spec.name.clone();
    let robot = lower::lower(spec, &mut cx, base);
    // The robot's name is the emitted controller's type, as a controller's is.
    crate::plan::names::check_type_name(&name, &mut cx);
    match robot {
        Some(mut robot) if !cx.has_errors() => {
            let law = law::derive_with(&mut robot, tuning);
            Ok(CompiledRobot { robot, law })
        }
        _ => Err(cx.check().expect_err("lowering stopped without an error")),
    }
}

/// Compiles a robot spec's text; errors located in `file`, a relative `urdf` path resolved
/// against `file`'s directory.
pub fn compile_str(file: &str, source: &str) -> Result<CompiledRobot, Diagnostics> {
    compile_str_with(file, source, tuning::Tuning::Folded)
}

/// [`compile_str`] with the law taking Λ, K_D and ε as `tuning` says ([`compile_in_with`]).
pub fn compile_str_with(
    file: &str,
    source: &str,
    tuning: tuning::Tuning,
) -> Result<CompiledRobot, Diagnostics> {
    let base = spec_dir(file);
    compile_in_with(crate::tokenize(file, source)?, &base, tuning)
        .map_err(|e| Diagnostics::new(file, source, e))
}

/// The directory of a spec file (the working directory for a bare name).
pub fn spec_dir(file: &str) -> std::path::PathBuf {
    Path::new(file)
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .map_or_else(|| ".".into(), Path::to_path_buf)
}

/// Whether a spec's text declares a robot (`pub robot Name { … }`) rather than a controller:
/// decided by the item's keyword ([`crate::syntax::ast::item_kind`]), never by words inside it.
pub fn is_robot(source: &str) -> bool {
    source.parse::<TokenStream>().is_ok_and(|ts| {
        crate::syntax::ast::item_kind(&ts) == Some(crate::syntax::ast::ItemKind::Robot)
    })
}

/// The first constant reachable from `roots` that is not finite, for a message (its magnitude
/// when it is exact, `≈ 1.000e600`), if any: emitted code cannot hold it (`inf` is no Rust
/// literal).
fn unfit_constant(graph: &Graph, roots: &[Id]) -> Option<String> {
    let live = graph.reachable_from(roots);
    graph
        .nodes()
        .iter()
        .zip(live)
        .find_map(|(node, live)| match node {
            Node::Const(k) if live && !graph.constant_at(*k).value.is_finite() => {
                Some(crate::plan::constants::approx(graph.constant_at(*k)))
            }
            _ => None,
        })
}
