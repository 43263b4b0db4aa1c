//! Checks of the emitted code itself: the paper's Lemmas 1–5 as property tests ([`lemmas`]) and
//! Lyapunov decrease along the controller's own V ([`lyapunov`]).

pub mod backstep;
pub mod lemmas;
pub mod lyapunov;
