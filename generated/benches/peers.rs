//! The emitted steps of (53) and (95) against the plain-array hand-written reference of the
//! same laws (`hand/arm2_95_hand.rs`: one pass over plain arrays, as one writes them for a DSP;
//! its (95) torques are bit-identical to `Arm2Smooth::torque`), on the same inputs precomputed
//! in memory, the implementations alternating within one criterion group.
//!
//! `cargo bench -p lac-generated --bench peers --features std` measures the emitted code with
//! std's math (hosted); without `--features std` with the libm crate's (`no_std`), where the
//! hand-written (95) is also measured with libm's sincos. The README reports the ratios.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use lac_generated::{arm2_95::Arm2Smooth, stribeck_53::StribeckShaft};
use nalgebra::Vector2;

#[allow(clippy::all, clippy::pedantic, missing_docs)]
#[path = "hand/arm2_95_hand.rs"]
mod hand;

type V2 = Vector2<f64>;

/// 256 states along a smooth path, some inside the boundary layer, some outside.
fn arm_states() -> Vec<[[f64; 2]; 5]> {
    (0..256)
        .map(|k| {
            let t = f64::from(k) * 0.05;
            let v = |a: f64, b: f64| [a * t.sin(), b * (1.3 * t).cos()];
            [
                v(0.5, 0.7),
                v(0.3, -0.2),
                v(0.51, 0.69),
                v(0.31, -0.21),
                v(0.2, 0.1),
            ]
        })
        .collect()
}

fn shaft_states() -> Vec<(f64, f64)> {
    (0..256)
        .map(|k| {
            let t = f64::from(k) * 0.05;
            (1.5 * t.sin(), 0.2 * (0.7 * t).cos())
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let std_math = cfg!(feature = "std");
    let suffix = if std_math { "std" } else { "libm" };
    let dt = 1e-5;

    let xs = shaft_states();
    let mut g = c.benchmark_group(format!("step53_x256_{suffix}"));
    g.bench_function("generated", |b| {
        let mut ctl = StribeckShaft::new();
        b.iter(|| {
            let mut acc = 0.0;
            for &(v, e) in black_box(&xs) {
                acc += ctl.step(v, e, dt);
            }
            black_box(acc)
        })
    });
    g.bench_function("hand_written", |b| {
        let mut est = [0.0; 3];
        b.iter(|| {
            let mut acc = 0.0;
            for &(v, e) in black_box(&xs) {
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
    g.bench_function("generated", |b| {
        let mut ctl = Arm2Smooth::new();
        b.iter(|| {
            let mut acc = V2::zeros();
            for [q, dq, qd, dqd, ddqd] in black_box(&xs) {
                let v = |x: &[f64; 2]| V2::from(*x);
                acc += ctl.step(&v(q), &v(dq), &v(qd), &v(dqd), &v(ddqd), dt);
            }
            black_box(acc)
        })
    });
    let hand = |b: &mut criterion::Bencher, libm: bool| {
        let (mut ah, mut alh, mut bh) = ([0.0; 3], [0.0; 4], [0.0; 4]);
        b.iter(|| {
            let mut acc = [0.0; 2];
            for [q, dq, qd, dqd, ddqd] in black_box(&xs) {
                let law = if libm {
                    hand::robot95_libm
                } else {
                    hand::robot95
                };
                let (tau, da, dal, db) = law(q, dq, qd, dqd, ddqd, &ah, &alh, &bh);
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
