//! The "emit" stage: the derived law printed as Rust ([`rust`]) and as C99 ([`c`]).

pub mod c;
pub mod rust;
