//! The Franka Panda's controller (95) against the LP baseline (97), H, C, g and Y derived from
//! its URDF (issue 13), tracking q_d,i = A_i (1 − cos t) about the zero configuration from zero
//! estimates (the ends of their ±50% ranges nearest 0) on the URDF's own dynamics with its
//! joints' Stribeck friction, 1 ms zero-order hold, RK4.
//!
//! `cargo run --release --example robot_panda [-- [--out-dir] OUT_DIR]` prints the per-joint
//! errors and torques of both laws and their step times, and writes `panda_95.svg` (q̃ and τ
//! per joint, both laws) into OUT_DIR (default `target/robot_panda`; `-- docs` regenerates the
//! README's figure).

use std::path::PathBuf;
use std::time::Instant;

use lac_generated::{panda_95::Panda95, panda_97::Panda97};
use lac_runtime::Manipulator;
use lac_verify::robot::{Hardware, Run, simulate};

#[path = "shared/figure.rs"]
mod figure;

const T_END: f64 = 12.0;
const DT: f64 = 1e-3;
const AFTER: f64 = 8.0;
/// The amplitude of each joint's trajectory [rad].
const A: [f64; 7] = [0.4, 0.3, 0.3, 0.4, 0.3, 0.3, 0.4];

fn desired(t: f64) -> [[f64; 7]; 3] {
    let (s, c) = t.sin_cos();
    [A.map(|a| a * (1.0 - c)), A.map(|a| a * s), A.map(|a| a * c)]
}

/// A run of `ctl` (the seconds it took, the plant included) and the time of one control step
/// on the run's own samples.
fn run<M: Manipulator<7> + Clone>(ctl: &M, theta: &M::Params) -> Result<(Run, f64, f64), String> {
    let mut c = ctl.clone();
    let start = Instant::now();
    let r = simulate(&mut c, theta, desired, DT, T_END, 4, Hardware::default(), 1);
    let took = start.elapsed().as_secs_f64();
    if r.diverged.is_some() {
        return Err(r.summary(AFTER));
    }
    let mut c = ctl.clone();
    let reps = 3;
    let start = Instant::now();
    for _ in 0..reps {
        for (k, &t) in r.t.iter().enumerate() {
            let [qd, dqd, ddqd] = desired(t);
            let q: [f64; 7] = std::array::from_fn(|i| qd[i] + r.error[k][i]);
            std::hint::black_box(c.step(&q, &dqd, &qd, &dqd, &ddqd, DT));
        }
    }
    let per_step = start.elapsed().as_secs_f64() / (reps * r.t.len()) as f64;
    Ok((r, took, per_step))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let usage = "usage: robot_panda [--out-dir DIR | DIR]";
    let args: Vec<String> = std::env::args().skip(1).collect();
    let out = match args.as_slice() {
        [] => PathBuf::from("target/robot_panda"),
        [flag, dir] if flag == "--out-dir" => PathBuf::from(dir),
        [dir] if !dir.starts_with('-') => PathBuf::from(dir),
        _ => return Err(usage.into()),
    };
    std::fs::create_dir_all(&out)?;
    let (lp, took97, step97) =
        run(&Panda97::new(), &Panda97::TRUTH).map_err(|e| format!("(97): {e}"))?;
    let (sm, took95, step95) =
        run(&Panda95::new(), &Panda95::TRUTH).map_err(|e| format!("(95): {e}"))?;
    println!(
        "Franka Panda, {T_END} s at dt = {DT} s (the plant's H, C, g and RK4 included): (97) with {} estimates in {took97:.2} s, (95) with {} in {took95:.2} s",
        Panda97::ESTIMATES.len(),
        Panda95::ESTIMATES.len()
    );
    println!(
        "| joint | max |q̃| (97) | max |q̃| (95) | RMS q̃ (97) | RMS q̃ (95) | max |τ| (97) | max |τ| (95) |"
    );
    println!("|---|---|---|---|---|---|---|");
    let get = |x: Option<f64>| x.unwrap_or(f64::NAN);
    let (mut worst97, mut worst95) = (0.0f64, 0.0f64);
    for i in 0..7 {
        let (m97, m95) = (get(lp.max_error(i, AFTER)), get(sm.max_error(i, AFTER)));
        worst97 = worst97.max(m97);
        worst95 = worst95.max(m95);
        println!(
            "| {} | {m97:.2e} | {m95:.2e} | {:.2e} | {:.2e} | {:.1} | {:.1} |",
            i + 1,
            get(lp.rms_error(i, AFTER)),
            get(sm.rms_error(i, AFTER)),
            get(lp.max_torque(i)),
            get(sm.max_torque(i))
        );
    }
    println!("errors for t ≥ {AFTER} s");
    println!(
        "largest joint error (97)/(95) = {:.1}×; step time (97) {:.2} µs, (95) {:.2} µs",
        worst97 / worst95,
        step97 * 1e6,
        step95 * 1e6
    );
    let path = out.join("panda_95.svg");
    figure::figure(
        &path,
        "Franka Panda from its URDF: LP baseline (97) vs (95), from zero estimates",
        &[("(97)", &lp), ("(95)", &sm)],
        false,
        T_END,
    )?;
    println!("wrote {}", path.display());
    Ok(())
}
