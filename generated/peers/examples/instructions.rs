//! The implementations of `benches/ratios.rs`, one round (256 samples) per call of a function
//! of its own, for an instruction counter and a disassembler: `instructions WHICH ROUNDS` runs
//! ROUNDS rounds of WHICH (`rust53`, `fixed53` — with fixed tuning —, `c53`, `casadi53`,
//! `hand53`, `rust95`, `c95`, `casadi95`, `hand95`; and `c53_inline`, `c53_fixed_inline`,
//! `casadi53_inline`, `c95_inline`, `casadi95_inline`, the C built for inlining). Under
//! `valgrind --tool=callgrind`, the inclusive count of the round function
//! (`instructions::rust53`, …; for the C its loop, `peers_c53_run`, `peers_inline_c53_run`, …)
//! over ROUNDS × 256 is the instructions per step:
//!
//! ```sh
//! cargo build --release -p lac-peers --features std --example instructions
//! valgrind --tool=callgrind --callgrind-out-file=cg.out target/release/examples/instructions rust53 200
//! callgrind_annotate --inclusive=yes cg.out | grep 'instructions::rust53 '
//! ```
//!
//! (the count that line starts with, over 200 × 256 = 51 200 steps).

#![allow(clippy::needless_range_loop)] // the loops of `benches/ratios.rs`, as they are there

use std::hint::black_box;

use lac_generated::{
    arm2_95::Arm2Smooth, stribeck_53::StribeckShaft,
    stribeck_53_fixed::StribeckShaft as StribeckShaftFixed,
};
use lac_peers::{CPeers, arm_states, hand, shaft_states};
use nalgebra::Vector2;

const DT: f64 = 1e-5;

/// The hand-written (53)'s estimates, and (95)'s â, α̂, β̂.
#[derive(Default)]
struct Hand {
    est53: [f64; 3],
    ah: [f64; 3],
    alh: [f64; 4],
    bh: [f64; 4],
}

#[inline(never)]
fn rust53(ctl: &mut StribeckShaft, xs: &[[f64; 2]]) -> f64 {
    let mut acc = 0.0;
    for &[v, e] in xs {
        acc += ctl.step(v, e, DT);
    }
    acc
}

#[inline(never)]
fn fixed53(ctl: &mut StribeckShaftFixed, xs: &[[f64; 2]]) -> f64 {
    let mut acc = 0.0;
    for &[v, e] in xs {
        acc += ctl.step(v, e, DT);
    }
    acc
}

#[inline(never)]
fn hand53(h: &mut Hand, xs: &[[f64; 2]]) -> f64 {
    let mut acc = 0.0;
    for &[v, e] in xs {
        let (u, r) = hand::stribeck53(e, v, 0.05, &h.est53);
        for k in 0..3 {
            h.est53[k] += DT * r[k];
        }
        acc += u;
    }
    acc
}

#[inline(never)]
fn rust95(ctl: &mut Arm2Smooth, xs: &[[f64; 10]]) -> f64 {
    let mut t = Vector2::zeros();
    for x in xs {
        let v = |i: usize| Vector2::new(x[2 * i], x[2 * i + 1]);
        t += ctl.step(&v(0), &v(1), &v(2), &v(3), &v(4), DT);
    }
    t[0] + t[1]
}

#[inline(never)]
fn hand95(h: &mut Hand, xs: &[[f64; 10]]) -> f64 {
    let mut acc = 0.0;
    for x in xs {
        let p = |i: usize| [x[2 * i], x[2 * i + 1]];
        let (tau, da, dal, db) =
            hand::robot95(&p(0), &p(1), &p(2), &p(3), &p(4), &h.ah, &h.alh, &h.bh);
        for k in 0..3 {
            h.ah[k] += DT * da[k];
        }
        for k in 0..4 {
            h.alh[k] += DT * dal[k];
            h.bh[k] += DT * db[k];
        }
        acc += tau[0] + tau[1];
    }
    acc
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let (which, rounds) = match args.as_slice() {
        [_, w, r] => (w.as_str(), r.parse::<usize>().expect("ROUNDS is a count")),
        _ => {
            eprintln!("usage: instructions WHICH ROUNDS");
            std::process::exit(64);
        }
    };
    let (shaft, arm) = (shaft_states(), arm_states());
    let (mut peers, mut inlined) = (CPeers::new(), CPeers::inlined());
    let mut fixed_c = CPeers::fixed_inlined();
    let (mut s53, mut s95, mut h) = (StribeckShaft::new(), Arm2Smooth::new(), Hand::default());
    let mut f53 = StribeckShaftFixed::new();
    let mut acc = 0.0;
    for _ in 0..rounds {
        acc += match which {
            "rust53" => rust53(&mut s53, black_box(&shaft)),
            "fixed53" => fixed53(&mut f53, black_box(&shaft)),
            "c53" => peers.c53(black_box(&shaft), DT),
            "casadi53" => peers.casadi53(black_box(&shaft), DT),
            "hand53" => hand53(&mut h, black_box(&shaft)),
            "rust95" => rust95(&mut s95, black_box(&arm)),
            "c95" => peers.c95(black_box(&arm), DT).iter().sum(),
            "casadi95" => peers.casadi95(black_box(&arm), DT).iter().sum(),
            "c53_inline" => inlined.c53(black_box(&shaft), DT),
            "c53_fixed_inline" => fixed_c.c53(black_box(&shaft), DT),
            "casadi53_inline" => inlined.casadi53(black_box(&shaft), DT),
            "c95_inline" => inlined.c95(black_box(&arm), DT).iter().sum(),
            "casadi95_inline" => inlined.casadi95(black_box(&arm), DT).iter().sum(),
            "hand95" => hand95(&mut h, black_box(&arm)),
            _ => {
                eprintln!("instructions: no implementation `{which}`");
                std::process::exit(64);
            }
        };
    }
    println!("{}", black_box(acc));
}
