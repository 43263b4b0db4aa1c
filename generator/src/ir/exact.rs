//! Exact constants: a spec's numbers are the rationals of their decimal text, folded exactly;
//! f64 is only their nearest value, for evaluation and emission, and a rigorous f64 enclosure
//! [lo, hi] ∋ q serves interval arithmetic.

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Signed, ToPrimitive, Zero};

/// The largest decimal exponent a literal may have after normalisation: beyond it, the value
/// is outside f64 whatever the digits (f64 spans about 10⁻³²⁴…10³⁰⁸).
const MAX_DECIMAL_EXPONENT: i64 = 400;

/// The largest size, in bits of numerator plus denominator, of a folded constant; a fold that
/// would exceed it is left as an expression (e.g. 1.1^100000).
pub const MAX_BITS: u64 = 1 << 14;

/// Why a literal is not a finite f64 number.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum LiteralError {
    /// Not decimal digits with an optional fraction and exponent.
    Malformed,
    /// Above f64::MAX in magnitude.
    TooLarge,
    /// Non-zero but nearer to 0 than the smallest f64.
    TooSmall,
}

/// The exact rational of a decimal literal's digits, `12`, `0.189`, `1e-16`, `2.5E+3`.
pub fn parse_decimal(text: &str) -> Result<BigRational, LiteralError> {
    let text = text.replace('_', "");
    let (mant, exp) = match text.find(['e', 'E']) {
        Some(i) => (&text[..i], Some(&text[i + 1..])),
        None => (text.as_str(), None),
    };
    let exp: i64 = match exp {
        None => 0,
        Some(e) => {
            let digits = e.trim_start_matches(['+', '-']);
            if digits.is_empty() || !digits.bytes().all(|b| b.is_ascii_digit()) {
                return Err(LiteralError::Malformed);
            }
            // Long exponents saturate: they are out of range either way.
            let mag: i64 = digits.parse().unwrap_or(i64::MAX / 4).min(i64::MAX / 4);
            if e.starts_with('-') { -mag } else { mag }
        }
    };
    let (int, frac) = mant.split_once('.').unwrap_or((mant, ""));
    if int.is_empty() && frac.is_empty()
        || !int.bytes().chain(frac.bytes()).all(|b| b.is_ascii_digit())
    {
        return Err(LiteralError::Malformed);
    }
    let digits = format!("{int}{frac}");
    let digits = digits.trim_start_matches('0');
    if digits.is_empty() {
        return Ok(BigRational::zero());
    }
    // Value = digits · 10^(exp − |frac|); its magnitude is about 10^(scale + len − 1).
    let scale = exp - frac.len() as i64;
    let magnitude = scale + digits.len() as i64 - 1;
    if magnitude > MAX_DECIMAL_EXPONENT {
        return Err(LiteralError::TooLarge);
    }
    if magnitude < -MAX_DECIMAL_EXPONENT {
        return Err(LiteralError::TooSmall);
    }
    let n: BigInt = digits.parse().map_err(|_| LiteralError::Malformed)?;
    let ten = BigInt::from(10u8);
    let q = if scale >= 0 {
        BigRational::from_integer(n * num_traits::pow(ten, scale as usize))
    } else {
        BigRational::new(n, num_traits::pow(ten, (-scale) as usize))
    };
    match nearest(&q) {
        x if x.is_infinite() => Err(LiteralError::TooLarge),
        0.0 => Err(LiteralError::TooSmall),
        _ => Ok(q),
    }
}

/// The exact rational of a finite f64 (every finite f64 is a dyadic rational).
pub fn of_f64(x: f64) -> Option<BigRational> {
    BigRational::from_float(x)
}

/// The f64 nearest to q (±∞ beyond f64::MAX).
pub fn nearest(q: &BigRational) -> f64 {
    q.to_f64().unwrap_or(f64::NAN)
}

/// f64 lo ≤ q ≤ hi with lo = hi = q when q is an f64, else neighbours one ulp apart (or an
/// infinite end beyond f64::MAX), established by exact comparison, not by trusting rounding.
pub fn enclosure(q: &BigRational) -> (f64, f64) {
    let x = nearest(q);
    if x.is_nan() {
        return (f64::NEG_INFINITY, f64::INFINITY);
    }
    let cmp = |y: f64| of_f64(y).map(|r| r.cmp(q));
    use std::cmp::Ordering::*;
    let (mut lo, mut hi) = match cmp(x) {
        Some(Equal) => return (x, x),
        Some(Less) => (x, x.next_up()),
        Some(Greater) => (x.next_down(), x),
        None if x > 0.0 => (f64::MAX, f64::INFINITY),
        None => (f64::NEG_INFINITY, f64::MIN),
    };
    // Guards against a conversion off by more than one ulp: widen until the comparison holds.
    while lo.is_finite() && cmp(lo) == Some(Greater) {
        lo = lo.next_down();
    }
    while hi.is_finite() && cmp(hi) == Some(Less) {
        hi = hi.next_up();
    }
    (lo, hi)
}

/// An outward-rounded enclosure of {a ∘ b : a ∈ [a.0, a.1], b ∈ [b.0, b.1]} for ∘ one of the
/// four arithmetic operations (monotone in each argument on the box, the divisor's interval
/// free of 0), from the four corners, each end moved one ulp outward (f64 operations round to
/// nearest, within half an ulp). Any NaN corner gives the whole line.
pub fn hull(op: fn(f64, f64) -> f64, a: (f64, f64), b: (f64, f64)) -> (f64, f64) {
    let corners = [op(a.0, b.0), op(a.0, b.1), op(a.1, b.0), op(a.1, b.1)];
    if corners.iter().any(|c| c.is_nan()) {
        return (f64::NEG_INFINITY, f64::INFINITY);
    }
    let lo = corners.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = corners.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    (lo.next_down(), hi.next_up())
}

/// Bits of numerator and denominator, a measure of a constant's size.
pub fn bits(q: &BigRational) -> u64 {
    q.numer().bits() + q.denom().bits()
}

/// qⁿ exactly, when the result stays within [`MAX_BITS`]; `None` for 0 to a negative power.
pub fn powi(q: &BigRational, n: i32) -> Option<BigRational> {
    if n == 0 {
        return Some(BigRational::one());
    }
    if q.is_zero() {
        return (n > 0).then(BigRational::zero);
    }
    if q.abs().is_one() {
        return Some(if n % 2 == 0 {
            BigRational::one()
        } else {
            q.clone()
        });
    }
    if bits(q).saturating_mul(u64::from(n.unsigned_abs())) > MAX_BITS {
        return None;
    }
    let p = num_traits::pow(q.clone(), n.unsigned_abs() as usize);
    Some(if n < 0 { p.recip() } else { p })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn q(n: i64, d: i64) -> BigRational {
        BigRational::new(n.into(), d.into())
    }

    #[test]
    fn decimal_text_is_exact() {
        assert_eq!(parse_decimal("0.189"), Ok(q(189, 1000)));
        assert_eq!(parse_decimal("1e-16"), Ok(q(1, 10_000_000_000_000_000)));
        assert_eq!(parse_decimal("2.5E+3"), Ok(q(2500, 1)));
        assert_eq!(parse_decimal("1_000"), Ok(q(1000, 1)));
        assert_eq!(parse_decimal("0.000"), Ok(q(0, 1)));
        assert_eq!(parse_decimal("1e400"), Err(LiteralError::TooLarge));
        assert_eq!(parse_decimal("1e309"), Err(LiteralError::TooLarge));
        assert_eq!(parse_decimal("1e-400"), Err(LiteralError::TooSmall));
        assert_eq!(
            parse_decimal("1e99999999999999999999"),
            Err(LiteralError::TooLarge)
        );
        assert!(parse_decimal("1.7e308").is_ok());
        assert!(parse_decimal("5e-324").is_ok());
        assert_eq!(parse_decimal("1e"), Err(LiteralError::Malformed));
    }

    #[test]
    fn enclosures_contain_the_rational() {
        for r in [q(1, 10), q(-1, 3), q(189, 1000), q(7, 1), q(-22, 7)] {
            let (lo, hi) = enclosure(&r);
            assert!(of_f64(lo).unwrap() <= r && r <= of_f64(hi).unwrap(), "{r}");
            assert!(hi == lo || hi == lo.next_up(), "{r}: {lo} {hi}");
        }
        assert_eq!(enclosure(&q(1, 4)), (0.25, 0.25));
        // 1 + 1e-16 is not an f64: the enclosure is [1, 1 + 2⁻⁵²].
        let r = q(1, 1) + parse_decimal("1e-16").unwrap();
        assert_eq!(enclosure(&r), (1.0, 1.0f64.next_up()));
        let big = of_f64(f64::MAX).unwrap() * q(2, 1);
        assert_eq!(enclosure(&big), (f64::MAX, f64::INFINITY));
    }

    #[test]
    fn hulls_round_outward() {
        let third = (1.0f64 / 3.0, 1.0f64 / 3.0);
        let (lo, hi) = hull(|x, y| x * y, third, (3.0, 3.0));
        assert!(lo < 1.0 && 1.0 < hi, "{lo} {hi}");
        let (lo, hi) = hull(|x, y| x / y, (1.0, 2.0), (-4.0, -2.0));
        assert!(lo < -1.0 && -0.25 < hi && hi < 0.0, "{lo} {hi}");
        let (lo, hi) = hull(|x, y| x * y, (0.0, 0.0), (1.0, f64::INFINITY));
        assert_eq!((lo, hi), (f64::NEG_INFINITY, f64::INFINITY));
    }

    #[test]
    fn powers_are_exact_and_bounded() {
        assert_eq!(powi(&q(3, 10), 2), Some(q(9, 100)));
        assert_eq!(powi(&q(2, 1), -3), Some(q(1, 8)));
        assert_eq!(powi(&q(-1, 1), 2147483647), Some(q(-1, 1)));
        assert_eq!(powi(&q(-1, 1), 2147483646), Some(q(1, 1)));
        assert_eq!(powi(&q(0, 1), 5), Some(q(0, 1)));
        assert_eq!(powi(&q(0, 1), -5), None);
        assert_eq!(powi(&q(11, 10), 100_000), None);
    }
}
