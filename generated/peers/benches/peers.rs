//! One criterion group per law, the implementations alternating on the same 256 samples held
//! in memory: the emitted Rust (`lac-generated`), the emitted C (`generated/c/`), CasADi's
//! generated C (`casadi/`) — each also built for inlining (`_inline`: the header-only C,
//! CasADi's source in the loops' unit) — and the hand-written plain-array reference (`hand/`).
//! Each sample is a whole `step`: the law, then the estimates over dt. `tests/agree.rs` checks
//! that they compute the same numbers.
//!
//! `cargo bench -p lac-peers --features std` measures the emitted Rust with std's math (hosted);
//! without `--features std` with the libm crate's (`no_std`), where the hand-written (95) is
//! measured with libm's sincos too. The C always uses the C library's math (gcc -O3). The
//! docs/performance.md reports the ratios.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use lac_generated::{arm2_95::Arm2Smooth, stribeck_53::StribeckShaft};
use lac_peers::{CPeers, arm_states, hand, shaft_states};
use nalgebra::Vector2;

fn bench(c: &mut Criterion) {
    let std_math = cfg!(feature = "std");
    let suffix = if std_math { "std" } else { "libm" };
    let dt = 1e-5;
    let mut peers = CPeers::new();
    let mut inlined = CPeers::inlined();

    let xs = shaft_states();
    let mut g = c.benchmark_group(format!("step53_x256_{suffix}"));
    g.bench_function("emitted_rust", |b| {
        let mut ctl = StribeckShaft::new();
        b.iter(|| {
            let mut acc = 0.0;
            for &[v, e] in black_box(&xs) {
                acc += ctl.step(v, e, dt);
            }
            black_box(acc)
        })
    });
    g.bench_function("emitted_c", |b| {
        peers.reset();
        b.iter(|| black_box(peers.c53(black_box(&xs), dt)))
    });
    g.bench_function("casadi_c", |b| {
        peers.reset();
        b.iter(|| black_box(peers.casadi53(black_box(&xs), dt)))
    });
    g.bench_function("emitted_c_inline", |b| {
        inlined.reset();
        b.iter(|| black_box(inlined.c53(black_box(&xs), dt)))
    });
    g.bench_function("casadi_c_inline", |b| {
        inlined.reset();
        b.iter(|| black_box(inlined.casadi53(black_box(&xs), dt)))
    });
    g.bench_function("hand_written", |b| {
        let mut est = [0.0; 3];
        b.iter(|| {
            let mut acc = 0.0;
            for &[v, e] in black_box(&xs) {
                let (u, r) = hand::stribeck53(e, v, 0.05, &est);
                for k in 0..3 {
                    est[k] += dt * r[k];
                }
                acc += u;
            }
            black_box(acc)
        })
    });
    g.finish();

    let xs = arm_states();
    let mut g = c.benchmark_group(format!("step95_x256_{suffix}"));
    g.bench_function("emitted_rust", |b| {
        let mut ctl = Arm2Smooth::new();
        b.iter(|| {
            let mut acc = Vector2::zeros();
            for x in black_box(&xs) {
                let v = |i: usize| Vector2::new(x[2 * i], x[2 * i + 1]);
                acc += ctl.step(&v(0), &v(1), &v(2), &v(3), &v(4), dt);
            }
            black_box(acc)
        })
    });
    g.bench_function("emitted_c", |b| {
        peers.reset();
        b.iter(|| black_box(peers.c95(black_box(&xs), dt)))
    });
    g.bench_function("casadi_c", |b| {
        peers.reset();
        b.iter(|| black_box(peers.casadi95(black_box(&xs), dt)))
    });
    g.bench_function("emitted_c_inline", |b| {
        inlined.reset();
        b.iter(|| black_box(inlined.c95(black_box(&xs), dt)))
    });
    g.bench_function("casadi_c_inline", |b| {
        inlined.reset();
        b.iter(|| black_box(inlined.casadi95(black_box(&xs), dt)))
    });
    let hand = |b: &mut criterion::Bencher, libm: bool| {
        let (mut ah, mut alh, mut bh) = ([0.0; 3], [0.0; 4], [0.0; 4]);
        let law = if libm {
            hand::robot95_libm
        } else {
            hand::robot95
        };
        b.iter(|| {
            let mut acc = [0.0; 2];
            for x in black_box(&xs) {
                let p = |i: usize| [x[2 * i], x[2 * i + 1]];
                let (tau, da, dal, db) = law(&p(0), &p(1), &p(2), &p(3), &p(4), &ah, &alh, &bh);
                for k in 0..3 {
                    ah[k] += dt * da[k];
                }
                for k in 0..4 {
                    alh[k] += dt * dal[k];
                    bh[k] += dt * db[k];
                }
                acc[0] += tau[0];
                acc[1] += tau[1];
            }
            black_box(acc)
        })
    };
    g.bench_function("hand_written", |b| hand(b, false));
    if !std_math {
        g.bench_function("hand_written_libm", |b| hand(b, true));
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
