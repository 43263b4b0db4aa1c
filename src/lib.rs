//! lipschitz-ac: verified adaptive controllers for plants whose unknown parameters enter
//! nonlinearly, generated from a short model spec (the Lipschitzian-parameterization framework).
//!
//! This façade re-exports the workspace's crates: [`generator`] (spec → law → Rust),
//! [`controller!`] (the proc macro), [`runtime`] (the `no_std` trait and helpers generated code
//! uses) and [`verify`].

pub use lac_generator as generator;
pub use lac_macros::controller;
pub use lac_runtime as runtime;
pub use lac_verify as verify;
