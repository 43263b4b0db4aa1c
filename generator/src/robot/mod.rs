//! Robot manipulators (paper §4): H(q)q̈ + C(q, q̇)q̇ + g(q) + Zα + f_N(x, θ) = τ with H, C, g
//! linear in the dynamic parameters a, from a spec to the controllers (72)/(76), (85)/(86) with
//! friction (95), (87)/(89) and the LP baseline (97).
//!
//! The same stages as controllers: [`syntax`] → [`lower`] (names, the regressor Y derived
//! symbolically and checked linear in a, Z in α) → [`law`] → [`emit`] (nalgebra fixed-size
//! types, `no_std`).

pub mod emit;
pub mod law;
pub mod lower;
pub mod syntax;

use proc_macro2::TokenStream;
use syn::parse::{Parse, Parser};

use crate::diag::{Ctxt, Diagnostics};

/// A robot spec through every stage.
pub struct CompiledRobot {
    /// The lowered model.
    pub robot: lower::Robot,
    /// The derived law.
    pub law: law::RobotLaw,
}

/// parse → lower → derive for tokens.
pub fn compile(tokens: TokenStream) -> syn::Result<CompiledRobot> {
    let spec = <syntax::RobotSpec as Parse>::parse.parse2(tokens)?;
    let mut cx = Ctxt::new();
    let robot = lower::lower(spec, &mut cx);
    cx.check()?;
    let mut robot = robot.expect("lowering without errors gives a robot");
    let law = law::derive(&mut robot);
    Ok(CompiledRobot { robot, law })
}

/// Compiles a robot spec's text; errors located in `file`.
pub fn compile_str(file: &str, source: &str) -> Result<CompiledRobot, Diagnostics> {
    compile(crate::tokenize(file, source)?).map_err(|e| Diagnostics::new(file, source, e))
}

/// Whether a spec's text declares a robot (`… robot Name { … }`) rather than a controller.
pub fn is_robot(source: &str) -> bool {
    source.parse::<TokenStream>().is_ok_and(|ts| {
        ts.into_iter()
            .any(|tt| matches!(&tt, proc_macro2::TokenTree::Ident(i) if i == "robot"))
    })
}
