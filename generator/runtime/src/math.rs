//! The math generated code calls, as `::lac_runtime::libm::…` (the names of the C library, which
//! the `libm` crate shares): with the `std` feature (the default, for hosted targets) each goes
//! to `std`'s, which is the platform's own — vectorised and hardware-backed where the platform
//! has it; without (`default-features = false`, for `no_std` boards) to the `libm` crate's
//! portable software. The emitted text is the same either way: only this module changes.

#[cfg(not(feature = "std"))]
pub use ::libm::{
    cos, cosf, exp, expf, fabs, fabsf, log, logf, pow, powf, sin, sincos, sincosf, sinf, sqrt,
    sqrtf, tanh, tanhf,
};

#[cfg(feature = "std")]
pub use hosted::*;

#[cfg(feature = "std")]
mod hosted {
    macro_rules! unary {
        ($($name:ident, $f:ident: $t:ty => $method:ident;)*) => {$(
            #[doc = concat!("`", stringify!($t), "::", stringify!($method), "`.")]
            #[inline(always)]
            pub fn $name(x: $t) -> $t {
                x.$method()
            }
        )*};
    }

    unary! {
        exp, exp: f64 => exp;
        expf, expf: f32 => exp;
        log, log: f64 => ln;
        logf, logf: f32 => ln;
        sqrt, sqrt: f64 => sqrt;
        sqrtf, sqrtf: f32 => sqrt;
        sin, sin: f64 => sin;
        sinf, sinf: f32 => sin;
        cos, cos: f64 => cos;
        cosf, cosf: f32 => cos;
        tanh, tanh: f64 => tanh;
        tanhf, tanhf: f32 => tanh;
        fabs, fabs: f64 => abs;
        fabsf, fabsf: f32 => abs;
    }

    /// `f64::powf`.
    #[inline(always)]
    pub fn pow(x: f64, y: f64) -> f64 {
        x.powf(y)
    }

    /// `f32::powf`.
    #[inline(always)]
    pub fn powf(x: f32, y: f32) -> f32 {
        x.powf(y)
    }

    /// `f64::sin_cos`.
    #[inline(always)]
    pub fn sincos(x: f64) -> (f64, f64) {
        x.sin_cos()
    }

    /// `f32::sin_cos`.
    #[inline(always)]
    pub fn sincosf(x: f32) -> (f32, f32) {
        x.sin_cos()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each routed function against the `libm` crate's: the same function, to a few ulps.
    #[test]
    fn each_function_is_the_one_it_is_named_for() {
        let close = |a: f64, b: f64| (a - b).abs() <= 4.0 * f64::EPSILON * b.abs().max(1e-300);
        for &x in &[0.3, 1.7, -2.2, 10.0, 1e-8] {
            assert!(close(exp(x), ::libm::exp(x)));
            assert!(close(sin(x), ::libm::sin(x)));
            assert!(close(cos(x), ::libm::cos(x)));
            assert!(close(tanh(x), ::libm::tanh(x)));
            assert!(close(fabs(x), ::libm::fabs(x)));
            assert!(close(pow(x.abs(), 2.5), ::libm::pow(x.abs(), 2.5)));
            let (s, c) = sincos(x);
            assert!(close(s, ::libm::sin(x)) && close(c, ::libm::cos(x)));
            if x > 0.0 {
                assert!(close(log(x), ::libm::log(x)));
                assert!(close(sqrt(x), ::libm::sqrt(x)));
            }
            let y = x as f32;
            let closef = |a: f32, b: f32| (a - b).abs() <= 4.0 * f32::EPSILON * b.abs().max(1e-30);
            assert!(closef(expf(y), ::libm::expf(y)));
            assert!(closef(sinf(y), ::libm::sinf(y)) && closef(cosf(y), ::libm::cosf(y)));
            assert!(closef(fabsf(y), ::libm::fabsf(y)) && closef(tanhf(y), ::libm::tanhf(y)));
            let (s, c) = sincosf(y);
            assert!(closef(s, ::libm::sinf(y)) && closef(c, ::libm::cosf(y)));
            assert!(closef(powf(y.abs(), 1.5), ::libm::powf(y.abs(), 1.5)));
            if y > 0.0 {
                assert!(closef(logf(y), ::libm::logf(y)) && closef(sqrtf(y), ::libm::sqrtf(y)));
            }
        }
    }
}
