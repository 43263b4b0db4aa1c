//! The emitted controllers of (53) and (95) — the Rust in `lac-generated` and the C in
//! `generated/c/` — against their peers on the same inputs: CasADi's generated C of the same
//! laws (`casadi/`, made by `casadi/generate.py`) and a hand-written plain-array reference
//! (`hand/`). `benches/peers.rs` times them in one criterion group per law;
//! `tests/agree.rs` checks that all four compute the same law, so the times compare like with
//! like.
//!
//! The C is compiled by `build.rs` at -O3, each file its own translation unit, and driven
//! through the loops of `src/loops.c`; and once more in one unit with the loops
//! (`src/loops_inline.c`: the emitted header-only C against CasADi's source included, so that
//! gcc may inline either): [`CPeers`] is their safe face.

use std::ffi::c_int;
use std::ptr::NonNull;

/// The hand-written reference: plain arrays, one pass (the project's benchmark opponent).
#[allow(clippy::all, clippy::pedantic, missing_docs)]
#[path = "../hand/arm2_95_hand.rs"]
pub mod hand;

/// 256 samples (v, e) of the shaft, along a smooth path, inside and outside the boundary layer.
pub fn shaft_states() -> Vec<[f64; 2]> {
    (0..256)
        .map(|k| {
            let t = f64::from(k) * 0.05;
            [1.5 * t.sin(), 0.2 * (0.7 * t).cos()]
        })
        .collect()
}

/// 256 samples (q, q̇, q_d, q̇_d, q̈_d) of the arm along a smooth path, some inside the boundary
/// layer, some outside.
pub fn arm_states() -> Vec<[f64; 10]> {
    (0..256)
        .map(|k| {
            let t = f64::from(k) * 0.05;
            let (s, c) = (t.sin(), (1.3 * t).cos());
            [
                0.5 * s,
                0.7 * c,
                0.3 * s,
                -0.2 * c,
                0.51 * s,
                0.69 * c,
                0.31 * s,
                -0.21 * c,
                0.2 * s,
                0.1 * c,
            ]
        })
        .collect()
}

#[allow(unsafe_code)]
mod ffi {
    use std::ffi::{c_int, c_void};

    /// A shaft loop: state, samples (v, e), their count, dt; the sum of u.
    pub type ShaftRun = unsafe extern "C" fn(*mut c_void, *const f64, c_int, f64) -> f64;
    /// An arm loop: state, samples, their count, dt, the sum of τ (two numbers) to add to.
    pub type ArmRun = unsafe extern "C" fn(*mut c_void, *const f64, c_int, f64, *mut f64);
    /// The estimates of the four into four arrays (3, 3, 11 and 11 numbers).
    pub type Estimates =
        unsafe extern "C" fn(*const c_void, *mut f64, *mut f64, *mut f64, *mut f64);

    /// One build of `src/loops_body.h`: `loops.c`, `loops_inline.c` or `loops_fixed.c`.
    pub struct Loops {
        pub new: unsafe extern "C" fn() -> *mut c_void,
        pub free: unsafe extern "C" fn(*mut c_void),
        pub reset: unsafe extern "C" fn(*mut c_void),
        pub c53: ShaftRun,
        pub casadi53: ShaftRun,
        pub c95: ArmRun,
        pub casadi95: ArmRun,
        pub estimates: Estimates,
    }

    macro_rules! loops {
        ($table:ident, $new:ident, $free:ident, $reset:ident, $c53:ident, $casadi53:ident,
         $c95:ident, $casadi95:ident, $estimates:ident) => {
            unsafe extern "C" {
                fn $new() -> *mut c_void;
                fn $free(p: *mut c_void);
                fn $reset(p: *mut c_void);
                fn $c53(p: *mut c_void, xs: *const f64, n: c_int, dt: f64) -> f64;
                fn $casadi53(p: *mut c_void, xs: *const f64, n: c_int, dt: f64) -> f64;
                fn $c95(p: *mut c_void, xs: *const f64, n: c_int, dt: f64, acc: *mut f64);
                fn $casadi95(p: *mut c_void, xs: *const f64, n: c_int, dt: f64, acc: *mut f64);
                fn $estimates(p: *const c_void, a: *mut f64, b: *mut f64, c: *mut f64, d: *mut f64);
            }
            pub static $table: Loops = Loops {
                new: $new,
                free: $free,
                reset: $reset,
                c53: $c53,
                casadi53: $casadi53,
                c95: $c95,
                casadi95: $casadi95,
                estimates: $estimates,
            };
        };
    }

    loops!(
        APART,
        peers_new,
        peers_free,
        peers_reset,
        peers_c53_run,
        peers_casadi53_run,
        peers_c95_run,
        peers_casadi95_run,
        peers_estimates
    );
    loops!(
        FIXED,
        peers_fixed_new,
        peers_fixed_free,
        peers_fixed_reset,
        peers_fixed_c53_run,
        peers_fixed_casadi53_run,
        peers_fixed_c95_run,
        peers_fixed_casadi95_run,
        peers_fixed_estimates
    );
    loops!(
        INLINE,
        peers_inline_new,
        peers_inline_free,
        peers_inline_reset,
        peers_inline_c53_run,
        peers_inline_casadi53_run,
        peers_inline_c95_run,
        peers_inline_casadi95_run,
        peers_inline_estimates
    );
}

/// One state of each C implementation: the emitted `StribeckShaft` and `Arm2Smooth`, and the
/// estimates CasADi's functions carry from sample to sample; driven through the loops of
/// `src/loops.c` ([`CPeers::new`]: each step a call into another translation unit) or of
/// `src/loops_inline.c` ([`CPeers::inlined`]: the emitted header-only C and CasADi's source in
/// the loops' unit, each step open to inlining).
pub struct CPeers {
    state: NonNull<std::ffi::c_void>,
    loops: &'static ffi::Loops,
}

/// The estimates of every C implementation ([`CPeers::estimates`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CEstimates {
    /// The emitted C of (53).
    pub c53: [f64; 3],
    /// CasADi's (53).
    pub casadi53: [f64; 3],
    /// The emitted C of (95).
    pub c95: [f64; 11],
    /// CasADi's (95).
    pub casadi95: [f64; 11],
}

fn len(n: usize) -> c_int {
    c_int::try_from(n).expect("fewer than 2^31 samples")
}

#[allow(unsafe_code)]
impl CPeers {
    /// Every state at its initial estimates, each step called in its own translation unit.
    pub fn new() -> Self {
        Self::with(&ffi::APART)
    }

    /// Every state at its initial estimates, each step in the loops' translation unit.
    pub fn inlined() -> Self {
        Self::with(&ffi::INLINE)
    }

    /// As [`CPeers::inlined`], but (53) is the emitted C of fixed tuning.
    pub fn fixed_inlined() -> Self {
        Self::with(&ffi::FIXED)
    }

    fn with(loops: &'static ffi::Loops) -> Self {
        // SAFETY: `new` takes nothing; it returns an owned allocation or NULL.
        let p = unsafe { (loops.new)() };
        CPeers {
            state: NonNull::new(p).expect("the C states are allocated"),
            loops,
        }
    }

    /// Back to the initial estimates.
    pub fn reset(&mut self) {
        // SAFETY: `self.state` is a live state of `self.loops`, owned by `self`.
        unsafe { (self.loops.reset)(self.state.as_ptr()) }
    }

    /// The emitted C of (53) over `xs` (v, e); the sum of u.
    pub fn c53(&mut self, xs: &[[f64; 2]], dt: f64) -> f64 {
        self.shaft(self.loops.c53, xs, dt)
    }

    /// CasADi's (53) over `xs`; the sum of u.
    pub fn casadi53(&mut self, xs: &[[f64; 2]], dt: f64) -> f64 {
        self.shaft(self.loops.casadi53, xs, dt)
    }

    /// The emitted C of (95) over `xs` (q, q̇, q_d, q̇_d, q̈_d); the sum of τ.
    pub fn c95(&mut self, xs: &[[f64; 10]], dt: f64) -> [f64; 2] {
        self.arm(self.loops.c95, xs, dt)
    }

    /// CasADi's (95) over `xs`; the sum of τ.
    pub fn casadi95(&mut self, xs: &[[f64; 10]], dt: f64) -> [f64; 2] {
        self.arm(self.loops.casadi95, xs, dt)
    }

    /// One of the shaft's loops of `src/loops.c` over `xs`.
    fn shaft(&mut self, run: ffi::ShaftRun, xs: &[[f64; 2]], dt: f64) -> f64 {
        // SAFETY: `xs` holds `2·len` f64s, read only; the state is live and exclusively
        // borrowed, and `run` is one of its own loops.
        unsafe { run(self.state.as_ptr(), xs.as_ptr().cast(), len(xs.len()), dt) }
    }

    /// One of the arm's loops of `src/loops.c` over `xs`.
    fn arm(&mut self, run: ffi::ArmRun, xs: &[[f64; 10]], dt: f64) -> [f64; 2] {
        let mut acc = [0.0; 2];
        // SAFETY: `xs` holds `10·len` f64s, `acc` two; the state is live and exclusive, and
        // `run` is one of its own loops.
        unsafe {
            run(
                self.state.as_ptr(),
                xs.as_ptr().cast(),
                len(xs.len()),
                dt,
                acc.as_mut_ptr(),
            );
        }
        acc
    }

    /// The estimates of each, in the specs' order.
    pub fn estimates(&self) -> CEstimates {
        let mut e = CEstimates {
            c53: [0.0; 3],
            casadi53: [0.0; 3],
            c95: [0.0; 11],
            casadi95: [0.0; 11],
        };
        // SAFETY: the four arrays have the lengths `estimates` writes; the state is live.
        unsafe {
            (self.loops.estimates)(
                self.state.as_ptr(),
                e.c53.as_mut_ptr(),
                e.casadi53.as_mut_ptr(),
                e.c95.as_mut_ptr(),
                e.casadi95.as_mut_ptr(),
            );
        }
        e
    }
}

impl Default for CPeers {
    fn default() -> Self {
        Self::new()
    }
}

#[allow(unsafe_code)]
impl Drop for CPeers {
    fn drop(&mut self) {
        // SAFETY: the state came from its loops' `new` and is freed once, here, by their `free`.
        unsafe { (self.loops.free)(self.state.as_ptr()) }
    }
}
