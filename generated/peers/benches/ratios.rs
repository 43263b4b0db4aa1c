//! The ratios docs/performance.md reports, measured so that a noisy machine cannot fake them: the
//! implementations of `benches/peers.rs` run 256 samples each in turn, round after round (1000
//! rounds, after 100 to warm up), and each one's fastest round and median round are kept. The
//! fastest round is the one least disturbed by whatever else the machine did; alternating
//! within a round puts every implementation under the same conditions.
//!
//! For (53) the emitted Rust runs twice too: as checked in, and with fixed tuning
//! (`emitted_rust_fixed`: the gains, ε and limit as constants), and so does its C
//! (`emitted_c_fixed_inline`, header-only). The C runs twice: each step a call into its own translation unit (`emitted_c`, `casadi_c`),
//! and in the loops' unit (`emitted_c_inline`: the header-only C; `casadi_c_inline`: CasADi's
//! source included), where gcc may inline either.
//!
//! Last, the 2-DOF arm's (89), (95) and (97) as emitted, for the paper's load ratios.
//!
//! `cargo bench -p lac-peers --bench ratios --features std` (hosted math in the emitted Rust),
//! and without `--features std` (the libm crate's, as `no_std`).

use std::hint::black_box;
use std::time::Instant;

use lac_generated::{
    arm2_89::Arm2Scalar, arm2_95::Arm2Smooth, arm2_97::Arm2Lp, stribeck_53::StribeckShaft,
    stribeck_53_fixed::StribeckShaft as StribeckShaftFixed,
};
use lac_peers::{CPeers, arm_states, hand, shaft_states};
use nalgebra::Vector2;

const ROUNDS: usize = 1000;
const WARM_UP: usize = 100;
const DT: f64 = 1e-5;

/// One implementation: its name and one round (256 samples).
type Run<'a> = (&'static str, Box<dyn FnMut() + 'a>);

/// Each run's fastest and median round, per sample, in ns.
fn measure(runs: &mut [Run<'_>], samples: usize) -> Vec<(f64, f64)> {
    let mut times = vec![Vec::with_capacity(ROUNDS); runs.len()];
    for round in 0..WARM_UP + ROUNDS {
        for (k, (_, run)) in runs.iter_mut().enumerate() {
            let t0 = Instant::now();
            run();
            let ns = t0.elapsed().as_nanos() as f64 / samples as f64;
            if round >= WARM_UP {
                times[k].push(ns);
            }
        }
    }
    times
        .into_iter()
        .map(|mut t| {
            t.sort_by(f64::total_cmp);
            (t[0], t[t.len() / 2])
        })
        .collect()
}

fn report(law: &str, runs: &[Run<'_>], times: &[(f64, f64)], against: &[&str]) {
    println!("{law}: ns per step, fastest (median) of {ROUNDS} rounds");
    let find = |name: &str| runs.iter().position(|(n, _)| *n == name).expect("a run");
    for ((name, _), (min, med)) in runs.iter().zip(times) {
        let mut line = format!("  {name:<22} {min:6.2} ({med:6.2})");
        for a in against {
            let (amin, amed) = times[find(a)];
            line.push_str(&format!("  {:.2} ({:.2})× {a}", min / amin, med / amed));
        }
        println!("{line}");
    }
}

fn main() {
    let suffix = if cfg!(feature = "std") { "std" } else { "libm" };
    let mut peers = CPeers::new();
    let mut inlined = CPeers::inlined();
    let mut fixed_c = CPeers::fixed_inlined();

    let xs = shaft_states();
    let mut rust = StribeckShaft::new();
    let mut fixed = StribeckShaftFixed::new();
    let mut est = [0.0; 3];
    let c_peers = std::cell::RefCell::new(&mut peers);
    let c_inline = std::cell::RefCell::new(&mut inlined);
    let mut runs: Vec<Run<'_>> = vec![
        (
            "emitted_rust",
            Box::new(|| {
                let mut acc = 0.0;
                for &[v, e] in black_box(&xs) {
                    acc += rust.step(v, e, DT);
                }
                black_box(acc);
            }),
        ),
        (
            "emitted_rust_fixed",
            Box::new(|| {
                let mut acc = 0.0;
                for &[v, e] in black_box(&xs) {
                    acc += fixed.step(v, e, DT);
                }
                black_box(acc);
            }),
        ),
        (
            "emitted_c",
            Box::new(|| {
                black_box(c_peers.borrow_mut().c53(black_box(&xs), DT));
            }),
        ),
        (
            "casadi_c",
            Box::new(|| {
                black_box(c_peers.borrow_mut().casadi53(black_box(&xs), DT));
            }),
        ),
        (
            "emitted_c_inline",
            Box::new(|| {
                black_box(c_inline.borrow_mut().c53(black_box(&xs), DT));
            }),
        ),
        (
            "emitted_c_fixed_inline",
            Box::new(|| {
                black_box(fixed_c.c53(black_box(&xs), DT));
            }),
        ),
        (
            "casadi_c_inline",
            Box::new(|| {
                black_box(c_inline.borrow_mut().casadi53(black_box(&xs), DT));
            }),
        ),
        (
            "hand_written",
            Box::new(|| {
                let mut acc = 0.0;
                for &[v, e] in black_box(&xs) {
                    let (u, r) = hand::stribeck53(e, v, 0.05, &est);
                    for k in 0..3 {
                        est[k] += DT * r[k];
                    }
                    acc += u;
                }
                black_box(acc);
            }),
        ),
    ];
    let times = measure(&mut runs, xs.len());
    report(
        &format!("(53), {suffix}"),
        &runs,
        &times,
        &["hand_written", "casadi_c", "casadi_c_inline"],
    );
    drop(runs);

    let xs = arm_states();
    let mut rust = Arm2Smooth::new();
    let hand_run = |libm: bool| {
        let (mut ah, mut alh, mut bh) = ([0.0; 3], [0.0; 4], [0.0; 4]);
        let law = if libm {
            hand::robot95_libm
        } else {
            hand::robot95
        };
        let xs = &xs;
        move || {
            let mut acc = [0.0; 2];
            for x in black_box(xs) {
                let p = |i: usize| [x[2 * i], x[2 * i + 1]];
                let (tau, da, dal, db) = law(&p(0), &p(1), &p(2), &p(3), &p(4), &ah, &alh, &bh);
                for k in 0..3 {
                    ah[k] += DT * da[k];
                }
                for k in 0..4 {
                    alh[k] += DT * dal[k];
                    bh[k] += DT * db[k];
                }
                acc[0] += tau[0];
                acc[1] += tau[1];
            }
            black_box(acc);
        }
    };
    let mut runs: Vec<Run<'_>> = vec![
        (
            "emitted_rust",
            Box::new(|| {
                let mut acc = Vector2::zeros();
                for x in black_box(&xs) {
                    let v = |i: usize| Vector2::new(x[2 * i], x[2 * i + 1]);
                    acc += rust.step(&v(0), &v(1), &v(2), &v(3), &v(4), DT);
                }
                black_box(acc);
            }),
        ),
        (
            "emitted_c",
            Box::new(|| {
                black_box(c_peers.borrow_mut().c95(black_box(&xs), DT));
            }),
        ),
        (
            "casadi_c",
            Box::new(|| {
                black_box(c_peers.borrow_mut().casadi95(black_box(&xs), DT));
            }),
        ),
        (
            "emitted_c_inline",
            Box::new(|| {
                black_box(c_inline.borrow_mut().c95(black_box(&xs), DT));
            }),
        ),
        (
            "casadi_c_inline",
            Box::new(|| {
                black_box(c_inline.borrow_mut().casadi95(black_box(&xs), DT));
            }),
        ),
        ("hand_written", Box::new(hand_run(false))),
        ("hand_written_libm", Box::new(hand_run(true))),
    ];
    let times = measure(&mut runs, xs.len());
    let against: &[&str] = if cfg!(feature = "std") {
        &["hand_written", "casadi_c", "casadi_c_inline"]
    } else {
        &["hand_written_libm", "casadi_c", "casadi_c_inline"]
    };
    report(&format!("(95), {suffix}"), &runs, &times, against);
    drop(runs);

    // The paper's load ratios: (89) against (95) and (97), all as emitted.
    let (mut a89, mut a95, mut a97) = (Arm2Scalar::new(), Arm2Smooth::new(), Arm2Lp::new());
    macro_rules! arm_run {
        ($ctl:expr) => {
            Box::new(|| {
                let mut acc = Vector2::zeros();
                for x in black_box(&xs) {
                    let v = |i: usize| Vector2::new(x[2 * i], x[2 * i + 1]);
                    acc += $ctl.step(&v(0), &v(1), &v(2), &v(3), &v(4), DT);
                }
                black_box(acc);
            })
        };
    }
    let mut runs: Vec<Run<'_>> = vec![
        ("arm2_89", arm_run!(a89)),
        ("arm2_95", arm_run!(a95)),
        ("arm2_97", arm_run!(a97)),
    ];
    let times = measure(&mut runs, xs.len());
    report(
        &format!("the arm's laws as emitted, {suffix}"),
        &runs,
        &times,
        &["arm2_95", "arm2_97"],
    );
}
