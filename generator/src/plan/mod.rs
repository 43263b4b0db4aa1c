//! The "plan" stage, between the derived law and its printers: what both back ends must agree
//! on before either prints a line. So far the names ([`names`]): one table of what the emitted
//! Rust and C cannot call a spec's identifiers.

pub mod constants;
pub mod names;
