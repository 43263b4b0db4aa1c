//! The Franka Panda's controller (95), H, C, g and Y derived from its URDF (issue 13),
//! tracking q_d,i = A_i (1 − cos t) about the zero configuration from zero estimates (the
//! ends of their ±50% ranges nearest 0) on the URDF's own dynamics, 1 ms zero-order hold, RK4.
//!
//! `cargo run --release --example robot_panda [-- [--out-dir] OUT_DIR]` prints the per-joint
//! errors and torques and writes `panda_95.svg` (q̃ and τ per joint) into OUT_DIR (default
//! `target/robot_panda`; `-- docs` regenerates the README's figure).

use std::path::PathBuf;
use std::time::Instant;

use lac_generated::panda_95::Panda95;
use lac_verify::robot::{Hardware, simulate};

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
    let mut ctl = Panda95::new();
    let start = Instant::now();
    let r = simulate(
        &mut ctl,
        &Panda95::TRUTH,
        desired,
        DT,
        T_END,
        4,
        Hardware::default(),
        1,
    );
    let took = start.elapsed().as_secs_f64();
    if r.diverged.is_some() {
        return Err(r.summary(AFTER).into());
    }
    println!(
        "Panda (95), {} estimates: {T_END} s at dt = {DT} s in {took:.2} s (the plant's H, C, g, RK4 included)",
        Panda95::ESTIMATES.len()
    );
    println!("| joint | max |q̃| for t ≥ {AFTER} s | RMS q̃ for t ≥ {AFTER} s | max |τ| |");
    println!("|---|---|---|---|");
    for i in 0..7 {
        let get = |x: Option<f64>| x.unwrap_or(f64::NAN);
        println!(
            "| {} | {:.2e} | {:.2e} | {:.2} |",
            i + 1,
            get(r.max_error(i, AFTER)),
            get(r.rms_error(i, AFTER)),
            get(r.max_torque(i))
        );
    }
    let path = out.join("panda_95.svg");
    figure::figure(
        &path,
        "Franka Panda from its URDF: controller (95) from zero estimates",
        &[("(95)", &r)],
        false,
        T_END,
    )?;
    println!("wrote {}", path.display());
    Ok(())
}
