//! An adaptive controller generated and proved at build time from `specs/shaft.lac`, and the
//! closed loop on its plant.

include!(concat!(env!("OUT_DIR"), "/shaft.rs"));

pub mod closed_loop;
