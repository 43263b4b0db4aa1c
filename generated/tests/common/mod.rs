//! What the bad-sample tests of controllers and arms share.

use proptest::prelude::*;

/// A bad value: NaN, ±∞, ±f64::MAX, or a spike of random sign and magnitude 10^(0…308.25)
/// (up to f64::MAX).
pub fn bad_value() -> impl Strategy<Value = f64> {
    let spike = (any::<bool>(), 0.0..308.25f64).prop_map(|(neg, p)| {
        let m = 10f64.powf(p).min(f64::MAX);
        if neg { -m } else { m }
    });
    prop_oneof![
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(f64::NEG_INFINITY),
        1 => Just(f64::MAX),
        1 => Just(-f64::MAX),
        6 => spike,
    ]
}
