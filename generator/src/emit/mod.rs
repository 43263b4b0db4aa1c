//! The "emit" stage: the derived law printed as Rust ([`rust`]) and as C99 ([`c`]), with what
//! the plant block says the controller measures (`measure`).

pub mod c;
mod measure;
pub mod rust;
