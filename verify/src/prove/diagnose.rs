//! A claim that is not proved, as a diagnostic at its bound, rendered as rustc renders errors
//! ([`lac_generator::diag::render`]): a refutation with the point that refutes it, both sides
//! there, the derivative that was bounded and the notes; or why the claim is unknown. The
//! `build.rs` path and `lipgen verify` add their own help.

use lac_generator::diag::{Diagnostic, Severity};

use crate::claim::Claim;
use crate::prove::{Counterexample, real};

/// What to do about a refuted bound (the help under it in `build.rs` and `prove`).
pub const RAISE_BOUND: &str = "the declared L(x) must be at least the left side at every point \
     of the domain: raise it where the counterexample shows";

/// The refutation of `claim` by `c`: the headline names the claim and the point (only the
/// variables the claim uses), the carets sit under the declared bound with both sides there.
pub fn refuted(claim: &Claim, c: &Counterexample) -> Diagnostic {
    let mut d = Diagnostic::error(
        claim.at.line,
        claim.at.column,
        format!(
            "bound `{}` is refuted: {} fails at {}",
            claim.name,
            c.checked,
            c.assignment()
        ),
    );
    d.label = Some(format!(
        "there {} {} {}, found by {}",
        real(c.lhs),
        claim.violation(),
        real(c.rhs),
        c.by
    ));
    if let Some(b) = &c.bounded {
        d.notes.push(format!("the derivative bounded: {b}"));
    }
    if let Some(n) = &c.note {
        d.notes.push(n.clone());
    }
    d
}

/// `claim` neither proved nor refuted, for `why`: an error, or a warning where unknown bounds
/// are allowed.
pub fn unknown(claim: &Claim, why: &str, severity: Severity) -> Diagnostic {
    let mut d = Diagnostic::error(
        claim.at.line,
        claim.at.column,
        format!(
            "bound `{}` is unknown, neither proved nor refuted: {why}",
            claim.name
        ),
    );
    d.severity = severity;
    d.label = Some(format!("not proved: {}", claim.what));
    d
}
