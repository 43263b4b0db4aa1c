//! Verification of generated controllers. This release has the independent reference
//! evaluation of the laws ([`reference`]); bound proofs (z3 + intervals), property tests of
//! Lemmas 1–5 and Lyapunov checks come next.

pub mod reference;
