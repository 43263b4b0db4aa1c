//! The "parse" stage: the spec's syntax tree and its keywords.

pub mod ast;
pub mod symbol;
