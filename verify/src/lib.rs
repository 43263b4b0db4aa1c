//! Verification of generated controllers: every declared bound proved (z3, with a sound
//! interval fallback) or refuted with a real counterexample ([`prove`]), and the independent
//! reference evaluation of the laws ([`reference`]).
//!
//! ```no_run
//! // In a user's test suite: every bound of the controller must be proved.
//! lac_verify::prove(lac_generated::stribeck_53::StribeckShaft::SPEC).assert_all_proved();
//! ```

pub mod bounds;
pub mod build;
pub mod campaign;
pub mod checks;
pub mod claim;
pub mod interval;
pub mod number;
pub mod parallel;
pub mod prove;
pub mod reference;
pub mod rng;
pub mod simulate;
pub mod tightness;
pub mod tune;

pub use prove::{Budget, Outcome, Report, prove, prove_with};

/// `light` normally, `heavy` when the environment variable `LAC_HEAVY` is set: the count of
/// random cases of the property and Lyapunov tests (see docs/soundness.md, "Heavier runs").
pub fn cases(light: u32, heavy: u32) -> u32 {
    if std::env::var_os("LAC_HEAVY").is_some() {
        heavy
    } else {
        light
    }
}
