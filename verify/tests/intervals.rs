//! The interval fallback proves on its own what it can (bounds with constant L, here Coulomb's
//! |∂f/∂F_c| = |sgn v| ≤ 1 and Stribeck's |∂g/∂F_s| ≤ 1), and never proves a false claim; every
//! interval operation's enclosure contains the true value at random points of random intervals
//! (huge and tiny magnitudes, overflow, 0·∞, negative and huge exponents), the truth computed
//! exactly with big integers where f64 is not enough. `LAC_HEAVY=1` runs 50× more cases.

use std::cmp::Ordering;
use std::ops::{Add, Div, Mul, Neg};

use lac_generator::ir::Fun;
use lac_verify::claim::claims;
use lac_verify::interval::Interval;
use lac_verify::prove::branch;
use lac_verify::rng::Rng;
use num_bigint::BigInt;

fn problem(spec: &str) -> lac_verify::claim::Problem {
    claims(&lac_generator::compile_str("t.lac", spec).unwrap_or_else(|d| panic!("{d}")))
}

#[test]
fn intervals_prove_constant_bounds_and_reject_false_ones() {
    let pb = problem(lac_generated::stribeck_56::StribeckShaftCoulomb::SPEC);
    for name in ["coulomb.fc", "stribeck.g[0].d"] {
        let c = pb.claims.iter().find(|c| c.name == name).unwrap();
        assert!(
            branch::prove(&pb, c.lhs, c.rhs, 20_000),
            "{name} should be shown by intervals"
        );
    }
    let wrong = problem(
        "pub controller W {
            signals v;
            error e: rate 1, known 0;
            params fc >= 0;
            lipschitz c: -fc * (2 * sgn(v)) bounds {fc: 1.5};
            law sign;
        }",
    );
    let c = wrong.claims.iter().find(|c| c.name == "c.fc").unwrap();
    assert!(
        !branch::prove(&wrong, c.lhs, c.rhs, 20_000),
        "|2·sgn v| ≤ 1.5 is false"
    );
}

// ---------------------------------------------------------------------------------------------
// Exact dyadic rationals m·2^e: every finite f64 is one, sums and products are exact.

/// The exact real m·2^e.
#[derive(Clone, Debug)]
struct Dy {
    m: BigInt,
    e: i64,
}

impl Dy {
    /// A finite f64, exactly.
    fn of(x: f64) -> Dy {
        assert!(x.is_finite(), "{x} is not a real");
        let bits = x.to_bits();
        let exp = ((bits >> 52) & 0x7ff) as i64;
        let frac = bits & ((1u64 << 52) - 1);
        let (mant, e) = if exp == 0 {
            (frac, -1074)
        } else {
            (frac | (1u64 << 52), exp - 1075)
        };
        let m = BigInt::from(mant);
        Dy {
            m: if x < 0.0 { -m } else { m },
            e,
        }
    }

    fn int(n: i64) -> Dy {
        Dy {
            m: BigInt::from(n),
            e: 0,
        }
    }

    fn is_zero(&self) -> bool {
        self.m.sign() == num_bigint::Sign::NoSign
    }

    fn is_neg(&self) -> bool {
        self.m.sign() == num_bigint::Sign::Minus
    }

    fn neg(&self) -> Dy {
        Dy {
            m: -self.m.clone(),
            e: self.e,
        }
    }

    fn add(&self, o: &Dy) -> Dy {
        let e = self.e.min(o.e);
        let a = self.m.clone() << (self.e - e) as usize;
        let b = o.m.clone() << (o.e - e) as usize;
        Dy { m: a + b, e }
    }

    fn mul(&self, o: &Dy) -> Dy {
        Dy {
            m: &self.m * &o.m,
            e: self.e + o.e,
        }
    }

    /// ⌊log2 |x|⌋ + 1 (for x ≠ 0).
    fn top(&self) -> i64 {
        self.m.bits() as i64 + self.e
    }

    fn cmp(&self, o: &Dy) -> Ordering {
        let sign = |d: &Dy| d.m.sign() as i8;
        if sign(self) != sign(o) || self.is_zero() {
            return sign(self).cmp(&sign(o));
        }
        let mag = if self.top() != o.top() {
            self.top().cmp(&o.top())
        } else {
            let e = self.e.min(o.e);
            let a = self.m.magnitude() << (self.e - e) as usize;
            let b = o.m.magnitude() << (o.e - e) as usize;
            a.cmp(&b)
        };
        if self.is_neg() { mag.reverse() } else { mag }
    }

    fn le(&self, o: &Dy) -> bool {
        self.cmp(o) != Ordering::Greater
    }

    /// |x| rounded to `p` significant bits, down (toward 0) or up.
    fn round_mag(&self, p: u64, up: bool) -> Dy {
        let m = self.m.magnitude().clone();
        let bits = m.bits();
        if bits <= p {
            return Dy {
                m: BigInt::from(m),
                e: self.e,
            };
        }
        let shift = bits - p;
        let mut q = &m >> shift;
        if up && (q.clone() << shift) != m {
            q += 1u32;
        }
        Dy {
            m: BigInt::from(q),
            e: self.e + shift as i64,
        }
    }
}

/// Whether the end `lo` (−∞ or finite) is ≤ the real t.
fn lo_ok(lo: f64, t: &Dy) -> bool {
    lo == f64::NEG_INFINITY || Dy::of(lo).le(t)
}

/// Whether the real t is ≤ the end `hi` (finite or +∞).
fn hi_ok(t: &Dy, hi: f64) -> bool {
    hi == f64::INFINITY || t.le(&Dy::of(hi))
}

/// The representation invariants: no NaN, lo ≤ hi, lo < +∞, hi > −∞.
fn well_formed(r: Interval) -> bool {
    !r.lo.is_nan()
        && !r.hi.is_nan()
        && r.lo <= r.hi
        && r.lo < f64::INFINITY
        && r.hi > f64::NEG_INFINITY
}

/// Whether r contains every real of the bracket [tl, th].
fn encloses(r: Interval, tl: &Dy, th: &Dy) -> bool {
    well_formed(r) && lo_ok(r.lo, tl) && hi_ok(th, r.hi)
}

// ---------------------------------------------------------------------------------------------
// Random intervals and points.

/// A finite f64 from a mixture: special values, ordinary and extreme magnitudes, integers,
/// values next to powers of two.
fn finite(rng: &mut Rng) -> f64 {
    const SPECIAL: [f64; 9] = [
        0.0,
        1.0,
        f64::MAX,
        f64::MIN_POSITIVE,
        5e-324,
        1e-300,
        1e300,
        2.0,
        0.5,
    ];
    let s = rng.sign();
    match rng.next_u64() % 6 {
        0 => s * SPECIAL[(rng.next_u64() % SPECIAL.len() as u64) as usize],
        1 | 2 => s * rng.decades(-4.0, 4.0),
        3 => s * rng.decades(-323.0, 308.25).min(f64::MAX),
        4 => s * (rng.next_u64() % 20) as f64,
        _ => {
            let k = (rng.next_u64() % 2000) as i32 - 1000;
            let x = s * 2f64.powi(k);
            let steps = rng.next_u64() % 5;
            (0..steps).fold(x, |y, _| {
                if rng.chance(0.5) {
                    y.next_up()
                } else {
                    y.next_down()
                }
            })
        }
    }
}

/// A random interval: sometimes a point, sometimes a few ulps wide, sometimes unbounded.
fn interval(rng: &mut Rng) -> Interval {
    let a = finite(rng);
    let iv = match rng.next_u64() % 8 {
        0 => Interval::point(a),
        1 => Interval::new(a, (0..rng.next_u64() % 4).fold(a, |y, _| y.next_up())),
        2 => Interval::new(a.min(0.0), f64::INFINITY),
        3 => Interval::new(f64::NEG_INFINITY, a),
        4 => Interval::new(0.0, a.abs()),
        5 => Interval::new(-a.abs(), 0.0),
        _ => {
            let b = finite(rng);
            Interval::new(a.min(b), a.max(b))
        }
    };
    if rng.chance(0.01) {
        Interval::entire()
    } else {
        iv
    }
}

/// A finite point of the interval: an end, or a random value that falls inside.
fn point_in(rng: &mut Rng, iv: Interval) -> f64 {
    if iv.lo.is_finite() && rng.chance(0.2) {
        return iv.lo;
    }
    if iv.hi.is_finite() && rng.chance(0.2) {
        return iv.hi;
    }
    for _ in 0..30 {
        let x = finite(rng);
        if iv.contains(x) {
            return x;
        }
    }
    if iv.is_bounded() {
        (0.5 * iv.lo + 0.5 * iv.hi).clamp(iv.lo, iv.hi)
    } else if iv.lo.is_finite() {
        iv.lo
    } else if iv.hi.is_finite() {
        iv.hi
    } else {
        0.0
    }
}

fn cases() -> u32 {
    lac_verify::cases(4_000, 200_000)
}

/// Runs `check` on random pairs of intervals and points in them.
fn for_pairs(seed: u64, mut check: impl FnMut(Interval, Interval, f64, f64)) {
    let mut rng = Rng::new(seed);
    for _ in 0..cases() {
        let (a, b) = (interval(&mut rng), interval(&mut rng));
        let (x, y) = (point_in(&mut rng, a), point_in(&mut rng, b));
        check(a, b, x, y);
    }
}

#[test]
fn sums_products_and_quotients_contain_the_exact_result() {
    for_pairs(1, |a, b, x, y| {
        let (dx, dy) = (Dy::of(x), Dy::of(y));
        let s = dx.add(&dy);
        assert!(
            encloses(a.add(b), &s, &s),
            "{x} + {y} ∉ {a:?} + {b:?} = {:?}",
            a.add(b)
        );
        let p = dx.mul(&dy);
        assert!(
            encloses(a.mul(b), &p, &p),
            "{x}·{y} ∉ {a:?}·{b:?} = {:?}",
            a.mul(b)
        );
        let n = dx.neg();
        assert!(encloses(a.neg(), &n, &n));
        if y != 0.0 {
            // lo ≤ n/y ⇔ lo·y ≤ n for y > 0, ≥ for y < 0; the same for hi, reversed.
            let side = |end: f64, num: &Dy, bad: Ordering| {
                !end.is_finite() || {
                    let c = Dy::of(end).mul(&dy).cmp(num);
                    (if y < 0.0 { c.reverse() } else { c }) != bad
                }
            };
            let q = a.div(b);
            assert!(
                well_formed(q)
                    && side(q.lo, &dx, Ordering::Greater)
                    && side(q.hi, &dx, Ordering::Less),
                "{x}/{y} ∉ {a:?}/{b:?} = {q:?}"
            );
            let r = b.recip();
            let one = Dy::int(1);
            assert!(
                well_formed(r)
                    && side(r.lo, &one, Ordering::Greater)
                    && side(r.hi, &one, Ordering::Less),
                "1/{y} ∉ {r:?}"
            );
        }
    });
}

#[test]
fn exact_functions_contain_their_values() {
    for_pairs(2, |a, b, x, y| {
        let exact = |r: Interval, v: f64| well_formed(r) && r.contains(v);
        assert!(exact(a.abs(), x.abs()), "|{x}| ∉ {:?}", a.abs());
        assert!(
            exact(a.sgn(), lac_runtime::sgn(x)),
            "sgn {x} ∉ {:?}",
            a.sgn()
        );
        assert!(exact(a.sat(), x.clamp(-1.0, 1.0)));
        assert!(exact(a.min(b), x.min(y)), "min({x}, {y}) ∉ {:?}", a.min(b));
        assert!(exact(a.max(b), x.max(y)), "max({x}, {y}) ∉ {:?}", a.max(b));
        // √x: lo ≤ √x ⇔ lo ≤ 0 or lo² ≤ x; √x ≤ hi ⇔ x ≤ hi², hi ≥ 0.
        if x >= 0.0 {
            let r = a.call(Fun::Sqrt);
            let dx = Dy::of(x);
            let lo = !r.lo.is_finite() || r.lo <= 0.0 || Dy::of(r.lo).mul(&Dy::of(r.lo)).le(&dx);
            let hi =
                r.hi == f64::INFINITY || (r.hi >= 0.0 && dx.le(&Dy::of(r.hi).mul(&Dy::of(r.hi))));
            assert!(well_formed(r) && lo && hi, "√{x} ∉ {r:?} (of {a:?})");
        }
    });
}

/// libm's value widened by one ulp: the truth under libm's documented accuracy (≤ 1 ulp for
/// these functions in glibc, tanh ≤ 2); overflow is [MAX, ∞).
fn libm_bracket(y: f64, ulps: u32) -> (f64, f64) {
    let lo = if y == f64::INFINITY {
        f64::MAX
    } else {
        (0..ulps).fold(y, |v, _| v.next_down())
    };
    let hi = if y == f64::NEG_INFINITY {
        -f64::MAX
    } else {
        (0..ulps).fold(y, |v, _| v.next_up())
    };
    (lo, hi)
}

#[test]
fn transcendental_functions_contain_libms_values() {
    for_pairs(3, |a, _, x, _| {
        for f in [Fun::Exp, Fun::Ln, Fun::Tanh, Fun::Sin, Fun::Cos] {
            let y = f.apply(x);
            if y.is_nan() || (f == Fun::Ln && x == 0.0) {
                continue;
            }
            // Exact at 0 (and ln 1 = 0); else libm's documented accuracy.
            let exact = x == 0.0 || (f == Fun::Ln && x == 1.0);
            let ulps = if exact {
                0
            } else if f == Fun::Tanh {
                2
            } else {
                1
            };
            let (lo, hi) = libm_bracket(y, ulps);
            // The functions' ranges are known exactly: |tanh|, |sin|, |cos| ≤ 1, exp ≥ 0.
            let (mut lo, mut hi) = match f {
                Fun::Exp => (lo.max(0.0), hi),
                Fun::Ln => (lo, hi),
                _ => (lo.max(-1.0), hi.min(1.0)),
            };
            // exp, ln, tanh increase: f(x) lies between their exact values at exact ends.
            if matches!(f, Fun::Exp | Fun::Ln | Fun::Tanh) {
                let exact_at = |t: f64| t == 0.0 && f != Fun::Ln || t == 1.0 && f == Fun::Ln;
                if exact_at(a.lo) {
                    lo = lo.max(f.apply(a.lo));
                }
                if exact_at(a.hi) {
                    hi = hi.min(f.apply(a.hi));
                }
            }
            let r = a.call(f);
            assert!(
                well_formed(r) && r.lo <= lo && hi <= r.hi,
                "{}({x}) = {y} ∉ {r:?} (of {a:?})",
                f.name()
            );
        }
    });
}

// ---------------------------------------------------------------------------------------------
// Powers, against exact (or 512-bit directed) square-and-multiply.

/// A bracket [l, u] of |x|^m: exact for small results, else every product rounded to 512 bits
/// down and up, so l ≤ |x|^m ≤ u rigorously.
fn pow_bracket(x: f64, m: u32) -> (Dy, Dy) {
    let base = Dy::of(x.abs());
    let go = |up: bool| {
        let (mut acc, mut b, mut n) = (Dy::int(1), base.clone(), m);
        while n > 0 {
            if n & 1 == 1 {
                acc = acc.mul(&b).round_mag(512, up);
            }
            n >>= 1;
            if n > 0 {
                b = b.mul(&b).round_mag(512, up);
            }
        }
        acc
    };
    (go(false), go(true))
}

/// Whether r contains x^n, from the bracket of |x|^|n| (signs and the reciprocal applied).
fn powi_ok(r: Interval, x: f64, n: i32) -> bool {
    let m = n.unsigned_abs();
    let (l, u) = pow_bracket(x, m);
    let negative = x < 0.0 && m % 2 == 1;
    if n >= 0 {
        return if negative {
            encloses(r, &u.neg(), &l.neg())
        } else {
            encloses(r, &l, &u)
        };
    }
    // x^n = ±1/P with P ∈ [l, u], l > 0 for x ≠ 0: lo ≤ 1/u ⇔ lo·u ≤ 1, 1/l ≤ hi ⇔ 1 ≤ hi·l.
    let one = Dy::int(1);
    let (lo, hi) = if negative {
        (-r.hi, -r.lo)
    } else {
        (r.lo, r.hi)
    };
    well_formed(r)
        && (!lo.is_finite() || lo <= 0.0 || Dy::of(lo).mul(&u).le(&one))
        && (hi == f64::INFINITY || (hi > 0.0 && one.le(&Dy::of(hi).mul(&l))))
}

fn exponent(rng: &mut Rng) -> i32 {
    match rng.next_u64() % 5 {
        0 => (rng.next_u64() % 9) as i32 - 4,
        1 => (rng.next_u64() % 600) as i32 - 300,
        2 => [
            i32::MAX,
            i32::MIN,
            i32::MIN + 1,
            1 << 20,
            (1 << 20) + 1,
            -65537,
        ][(rng.next_u64() % 6) as usize],
        _ => (rng.next_u64() % 40) as i32,
    }
}

#[test]
fn powers_contain_the_exact_power() {
    let mut rng = Rng::new(4);
    for _ in 0..cases() / 4 {
        let a = interval(&mut rng);
        let x = point_in(&mut rng, a);
        let n = exponent(&mut rng);
        if n < 0 && x == 0.0 {
            continue;
        }
        let r = a.powi(n);
        assert!(powi_ok(r, x, n), "{x}^{n} ∉ {r:?} (of {a:?})");
    }
    // Narrow intervals near 1, where products accumulate many ulps of error.
    for _ in 0..cases() / 4 {
        let x = rng.uniform(0.5, 2.0);
        let n = (rng.next_u64() % 400) as i32 - 100;
        let r = Interval::point(x).powi(n);
        assert!(powi_ok(r, x, n), "{x}^{n} ∉ {r:?}");
    }
}

#[test]
fn one_ulp_around_f64_powi_is_not_an_enclosure() {
    // The old rule, [powi(x, n) − 1 ulp, + 1 ulp], misses x^255 at some of these points: the
    // oracle above can tell (so the property test would have failed it); the new rule does not.
    let mut rng = Rng::new(5);
    let mut missed = 0;
    for _ in 0..2_000 {
        let x = rng.uniform(1.0, 2.0);
        let y = x.powi(255);
        let old = Interval::new(y.next_down(), y.next_up());
        if !powi_ok(old, x, 255) {
            missed += 1;
        }
        assert!(powi_ok(Interval::point(x).powi(255), x, 255), "{x}^255");
    }
    assert!(missed > 0, "the one-ulp rule was never caught");
}

#[test]
fn huge_exponents_finish_and_enclose() {
    let cases = [
        (Interval::new(0.5, 2.0), i32::MAX, (0.0, f64::INFINITY)),
        (
            Interval::new(-2.0, -0.5),
            i32::MAX,
            (f64::NEG_INFINITY, 0.0),
        ),
        (Interval::new(-2.0, -0.5), i32::MIN, (0.0, f64::INFINITY)),
        (Interval::new(-1.0, 1.0), i32::MIN, (1.0, f64::INFINITY)),
        (Interval::new(-1.0, 1.0), i32::MAX - 1, (0.0, 1.0)),
        (Interval::point(1.0), i32::MAX, (1.0, 1.0)),
        (Interval::point(-1.0), i32::MAX, (-1.0, -1.0)),
        (Interval::new(2.0, 3.0), i32::MAX, (f64::MAX, f64::INFINITY)),
    ];
    for (x, n, (lo, hi)) in cases {
        let r = x.powi(n);
        // Underflowed ends may be one subnormal off 0.
        let near = |a: f64, b: f64| a == b || (b == 0.0 && a.abs() <= 5e-324);
        assert!(near(r.lo, lo) && near(r.hi, hi), "{x:?}^{n} = {r:?}");
    }
    let tiny = Interval::new(2.0, 3.0).powi(i32::MIN);
    assert!(tiny.lo == 0.0 && tiny.hi < 1e-300, "{tiny:?}");
    // The exact points stay exact.
    assert_eq!(Interval::point(3.0).powi(5), Interval::point(243.0));
    assert_eq!(Interval::point(-2.0).powi(-3), Interval::point(-0.125));
    assert_eq!(Interval::new(-3.0, 2.0).powi(0), Interval::point(1.0));
}

// ---------------------------------------------------------------------------------------------
// Edges: overflow, 0·∞, poles, NaN.

#[test]
fn overflow_is_never_a_finite_bound() {
    let big = Interval::point(1e308);
    assert_eq!(big.add(big), Interval::new(f64::MAX, f64::INFINITY));
    assert_eq!(
        big.neg().add(big.neg()),
        Interval::new(f64::NEG_INFINITY, -f64::MAX)
    );
    assert_eq!(
        Interval::point(1e200).mul(Interval::point(1e200)),
        Interval::new(f64::MAX, f64::INFINITY)
    );
    // libm's exp may be a few ulps off near the overflow threshold: just below MAX.
    let e = Interval::new(710.0, 720.0).call(Fun::Exp);
    assert!(e.lo > 1.79e308 && e.hi == f64::INFINITY, "{e:?}");
    assert_eq!(
        Interval::point(1e-320).recip(),
        Interval::new(f64::MAX, f64::INFINITY)
    );
    // An overflowed constant is the enclosure [MAX, ∞), never the point ∞.
    assert_eq!(
        Interval::point(f64::INFINITY),
        Interval::new(f64::MAX, f64::INFINITY)
    );
    let ovf = Interval::new(f64::MAX, f64::INFINITY);
    assert!(!branch::discharged(ovf, ovf), "∞ ≤ ∞ is no proof");
    assert!(!branch::discharged(Interval::point(1.0), ovf.neg()));
    assert!(branch::discharged(
        Interval::point(1.0),
        Interval::new(1.0, f64::INFINITY)
    ));
    assert!(!branch::discharged(Interval::entire(), Interval::entire()));
}

#[test]
fn zero_times_infinity_poles_and_nan() {
    let e = Interval::entire();
    let z = Interval::point(0.0);
    let pos = Interval::new(0.0, f64::INFINITY);
    assert_eq!(z.mul(e), z, "exactly 0 times anything finite is 0");
    assert_eq!(
        Interval::new(0.0, 1.0).mul(Interval::new(1.0, f64::INFINITY)),
        pos
    );
    assert_eq!(Interval::new(-1.0, 0.0).mul(pos), pos.neg());
    assert_eq!(
        Interval::new(0.0, 2.0).recip(),
        Interval::new(0.5, f64::INFINITY)
    );
    assert_eq!(
        Interval::new(-4.0, 0.0).recip(),
        Interval::new(f64::NEG_INFINITY, -0.25)
    );
    assert_eq!(z.recip(), e);
    assert_eq!(Interval::new(-1.0, 1.0).recip(), e);
    assert_eq!(pos.recip(), pos);
    assert_eq!(
        Interval::new(-1.0, 4.0).call(Fun::Sqrt),
        e,
        "√ of negatives is undefined"
    );
    assert_eq!(Interval::new(-1.0, 4.0).call(Fun::Ln), e);
    assert_eq!(
        Interval::new(0.0, 4.0).call(Fun::Sqrt),
        Interval::new(0.0, 2.0)
    );
    assert_eq!(
        Interval::new(0.0, 1.0).call(Fun::Ln),
        Interval::new(f64::NEG_INFINITY, 0.0)
    );
    assert_eq!(Interval::new(f64::NAN, 1.0), e);
    assert_eq!(Interval::new(2.0, 1.0), e);
    assert_eq!(e.add(e), e);
    assert_eq!(e.mul(e), e);
}

// ---------------------------------------------------------------------------------------------
// Sine and cosine: the reduction terminates and never misses an extremum.

/// π to 110 decimals.
const PI_DIGITS: &str = "31415926535897932384626433832795028841971693993751058209749445923078164062862089986280348253421170679821480865";

/// A dyadic bracket of π 2⁻⁴⁰⁰ wide.
fn pi_bracket() -> (Dy, Dy) {
    let digits: BigInt = PI_DIGITS.parse().unwrap();
    let ten = BigInt::from(10).pow(PI_DIGITS.len() as u32 - 1);
    let lo = (digits << 400usize) / ten;
    let hi = &lo + 1;
    (Dy { m: lo, e: -400 }, Dy { m: hi, e: -400 })
}

/// The tightest f64 interval [a, b] around the real bracket [tl, th]: a the largest f64 ≤ tl,
/// b the smallest ≥ th (so a guess computed in f64 may well lie outside).
fn f64_around(guess: f64, tl: &Dy, th: &Dy) -> (f64, f64) {
    let (mut a, mut b) = (guess, guess);
    while !Dy::of(a).le(tl) {
        a = a.next_down();
    }
    while Dy::of(a.next_up()).le(tl) {
        a = a.next_up();
    }
    while !th.le(&Dy::of(b)) {
        b = b.next_up();
    }
    while th.le(&Dy::of(b.next_down())) {
        b = b.next_down();
    }
    (a, b)
}

#[test]
fn trig_extrema_are_never_missed() {
    let (pl, ph) = pi_bracket();
    let mut rng = Rng::new(6);
    for i in 0..cases() {
        let sine = i % 2 == 0;
        let k = match i % 3 {
            0 => (rng.next_u64() % 40) as i64 - 20,
            1 => (rng.next_u64() % 10_000_000) as i64 - 5_000_000,
            _ => (rng.next_u64() % (1u64 << 48)) as i64 - (1i64 << 47),
        };
        // The extremum (−1)^k at c·π, c = k + ½ for sin, k for cos (exact in f64 here).
        let c = k as f64 + if sine { 0.5 } else { 0.0 };
        let dc = Dy::of(c);
        let (tl, th) = if c >= 0.0 {
            (dc.mul(&pl), dc.mul(&ph))
        } else {
            (dc.mul(&ph), dc.mul(&pl))
        };
        let (a, b) = f64_around(c * std::f64::consts::PI, &tl, &th);
        let f = if sine { Fun::Sin } else { Fun::Cos };
        let r = Interval::new(a, b).call(f);
        let want = if k.rem_euclid(2) == 0 {
            r.hi == 1.0
        } else {
            r.lo == -1.0
        };
        assert!(
            want,
            "{}([{a:e}, {b:e}]) = {r:?} misses the extremum at {c}·π",
            f.name()
        );
        // And the hull of the values at the ends is inside.
        for x in [a, b] {
            let y = f.apply(x);
            assert!(r.lo <= y && y <= r.hi);
        }
    }
}

#[test]
fn trig_of_huge_or_wide_arguments_is_the_unit_interval_at_once() {
    let unit = Interval::new(-1.0, 1.0);
    for iv in [
        Interval::new(3e16, 3e16 + 4.0),
        Interval::point(1e300),
        Interval::new(0.0, 7.0),
        Interval::new(f64::MAX, f64::INFINITY),
        Interval::entire(),
    ] {
        assert_eq!(iv.call(Fun::Sin), unit);
        assert_eq!(iv.call(Fun::Cos), unit);
    }
    assert_eq!(Interval::point(0.0).call(Fun::Sin), Interval::point(0.0));
    assert_eq!(Interval::point(0.0).call(Fun::Cos), Interval::point(1.0));
    let small = Interval::new(0.1, 0.2).call(Fun::Sin);
    assert!(small.hi < 0.2 && small.lo > 0.09);
}
