//! Reals as text.

/// A real as text that parses back to the same f64: Rust's shortest round-trip digits, plain
/// for moderate magnitudes and in exponent form otherwise.
pub fn real(v: f64) -> String {
    let a = v.abs();
    if a == 0.0 || (1e-4..1e16).contains(&a) || !a.is_finite() {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}
