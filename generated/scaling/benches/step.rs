//! One `step` of controller (95) as emitted now (the build script generates it from the specs)
//! for each arm of `lac_scaling::ROBOTS`: the synthetic chains of 2, 3, 4, 6, 7, 10, 13, 16, 24
//! and 32 joints, the UR5 and the Panda. Each iteration runs the 256 samples of
//! `lac_scaling::states`, held in memory, through one controller (its estimates carried from
//! sample to sample, dt = 1 ms), as `generated/peers/benches/peers.rs` does. `src/main.rs` reads
//! criterion's results; run it, or `cargo bench --manifest-path generated/scaling/Cargo.toml`.

use std::hint::black_box;

use criterion::measurement::WallTime;
use criterion::{BenchmarkGroup, Criterion, Throughput, criterion_group, criterion_main};
use lac_runtime::Manipulator;
use lac_scaling::{DT, ROBOTS, SAMPLES, states};

macro_rules! arms {
    ($($stem:ident :: $ty:ident, $n:literal;)*) => {
        $(
            #[allow(missing_docs, clippy::all)]
            mod $stem {
                include!(concat!(env!("OUT_DIR"), "/", stringify!($stem), ".rs"));
            }
        )*

        /// Every arm of `ROBOTS`, in its order.
        fn bench(c: &mut Criterion) {
            let mut g = c.benchmark_group("step95");
            g.throughput(Throughput::Elements(SAMPLES as u64));
            $(
                run::<$stem::$ty, $n>(&mut g, stringify!($stem));
            )*
            g.finish();
            let benched = [$(stringify!($stem)),*];
            assert!(
                ROBOTS.iter().map(|r| r.stem).eq(benched),
                "benches/step.rs and src/robots.rs list different arms"
            );
        }
    };
}

arms! {
    chain_2_95::Chain2Smooth, 2;
    chain_3_95::Chain3Smooth, 3;
    chain_4_95::Chain4Smooth, 4;
    chain_6_95::Chain6Smooth, 6;
    chain_7_95::Chain7Smooth, 7;
    chain_10_95::Chain10Smooth, 10;
    chain_13_95::Chain13Smooth, 13;
    chain_16_95::Chain16Smooth, 16;
    chain_24_95::Chain24Smooth, 24;
    chain_32_95::Chain32Smooth, 32;
    ur5_95::Ur595, 6;
    panda_95::Panda95, 7;
}

/// Times [`SAMPLES`] steps of a fresh `M` per iteration, as `step95/{id}`.
fn run<M: Manipulator<N> + Default, const N: usize>(g: &mut BenchmarkGroup<WallTime>, id: &str) {
    let xs = states::<N>();
    let mut ctl = M::default();
    g.bench_function(id, |b| {
        b.iter(|| {
            let mut acc = [0.0; N];
            for [q, dq, qd, dqd, ddqd] in black_box(&xs) {
                let tau = ctl.step(q, dq, qd, dqd, ddqd, DT);
                for (a, t) in acc.iter_mut().zip(tau) {
                    *a += t;
                }
            }
            black_box(acc)
        })
    });
    // A rejected sample returns the held τ without the work: it would flatter the time.
    if ctl.rejected() != 0 {
        eprintln!("warning: {id} rejected {} samples", ctl.rejected());
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
