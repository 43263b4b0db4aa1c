//! The Franka Panda's controller (95) against the LP baseline (97), H, C, g and Y derived from
//! its URDF (issue 13), tracking q_d,i = A_i (1 − cos t) about the zero configuration from zero
//! estimates (the ends of their ±50% ranges nearest 0) on the URDF's own dynamics with its
//! joints' Stribeck friction, 1 ms zero-order hold, RK4.
//!
//! `cargo run --release --example robot_panda [-- [--payload KG] [--out-dir] OUT_DIR]` prints
//! the per-joint errors and torques of both laws and their step times, and writes
//! `panda_95.svg` (q̃ and τ per joint, both laws) into OUT_DIR (default `target/robot_panda`;
//! `-- docs` regenerates the figure of docs/robots.md).
//!
//! With `--payload KG` the simulated arm carries KG kilograms at its flange (0.107 m along link
//! 7's z axis) that the controller's model does not know: the plant's link 7 gets the point
//! mass's parameters ([`lac_verify::simulate::plant::add_point_mass`]), (95) is run against the same law
//! with its estimates held at the URDF's values (exact without the payload), and the figure is
//! `panda_95_payload.svg`.

use std::path::PathBuf;
use std::time::Instant;

use lac_generated::{panda_95::Panda95, panda_97::Panda97};
use lac_runtime::Manipulator;
use lac_verify::simulate::plant::{Model, add_point_mass};
use lac_verify::simulate::robot::{Held, Run, simulate_on};

#[path = "shared/figure.rs"]
mod figure;

const T_END: f64 = 12.0;
const DT: f64 = 1e-3;
const AFTER: f64 = 8.0;
/// The flange in link 7's frame [m] (`panda_link8`'s origin).
const FLANGE: [f64; 3] = [0.0, 0.0, 0.107];
/// The amplitude of each joint's trajectory [rad].
const A: [f64; 7] = [0.4, 0.3, 0.3, 0.4, 0.3, 0.3, 0.4];

fn desired(t: f64) -> [[f64; 7]; 3] {
    let (s, c) = t.sin_cos();
    [A.map(|a| a * (1.0 - c)), A.map(|a| a * s), A.map(|a| a * c)]
}

/// A run of `ctl` on the plant `M` at `theta` (the seconds it took, the plant included) and
/// the time of one control step on the run's own samples.
fn run<M: Manipulator<7> + Clone>(ctl: &M, theta: &M::Params) -> Result<(Run, f64, f64), String> {
    let mut c = ctl.clone();
    let plant = Model::<M, 7>::new(*theta);
    let start = Instant::now();
    let r = simulate_on(
        &mut c,
        &plant,
        Some(theta),
        desired,
        DT,
        T_END,
        4,
        Default::default(),
        1,
    );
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

/// `--payload KG` and the output directory, from the command line.
fn parse(args: &[String]) -> Result<(Option<f64>, PathBuf), String> {
    let usage = "usage: robot_panda [--payload KG] [--out-dir DIR | DIR]";
    let (payload, rest) = match args {
        [flag, kg, rest @ ..] if flag == "--payload" => {
            let kg: f64 = kg
                .parse()
                .map_err(|_| format!("--payload takes a mass in kg, not `{kg}`; {usage}"))?;
            if !kg.is_finite() || kg < 0.0 {
                return Err(format!("--payload must be finite and at least 0, not {kg}"));
            }
            (Some(kg), rest)
        }
        _ => (None, args),
    };
    let out = match rest {
        [] => PathBuf::from("target/robot_panda"),
        [flag, dir] if flag == "--out-dir" => PathBuf::from(dir),
        [dir] if !dir.starts_with('-') => PathBuf::from(dir),
        _ => return Err(usage.into()),
    };
    Ok((payload, out))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (payload, out) = parse(&args)?;
    std::fs::create_dir_all(&out)?;
    match payload {
        Some(kg) => with_payload(kg, &out),
        None => lp_against_95(&out),
    }
}

fn get(x: Option<f64>) -> f64 {
    x.unwrap_or(f64::NAN)
}

/// (97) against (95) on the URDF's own dynamics: the per-joint table and the figure.
fn lp_against_95(out: &std::path::Path) -> Result<(), Box<dyn std::error::Error>> {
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

/// (95) adapting from zero against (95) held at the URDF's values, both on the Panda with `kg`
/// at its flange.
fn with_payload(kg: f64, out: &std::path::Path) -> Result<(), Box<dyn std::error::Error>> {
    let mut theta = Panda95::TRUTH;
    let first = Panda95::PARAMS
        .iter()
        .position(|p| *p == "m_7")
        .ok_or("the spec has no parameter m_7")?;
    add_point_mass(&mut theta, first, kg, FLANGE)?;
    let (r, took, _) = run(&Panda95::new(), &theta).map_err(|e| format!("(95): {e}"))?;
    // The same law at the URDF's a and α (β̂, the Stribeck bound, at 0; a and α come first, in
    // the order of θ), estimates held.
    let known = Panda95::ESTIMATES
        .iter()
        .position(|e| e.starts_with("beta"))
        .ok_or("the spec has no β̂")?;
    let mut exact = Panda95::new();
    let mut est = exact.estimates();
    est[..known].copy_from_slice(&Panda95::TRUTH[..known]);
    est[known..].fill(0.0);
    exact.set_estimates(&est);
    let (held, _, _) = run(&Held(exact), &theta).map_err(|e| format!("held: {e}"))?;
    println!(
        "Panda (95) with {kg} kg at the flange that the model does not know, {} estimates: {T_END} s at dt = {DT} s in {took:.2} s",
        Panda95::ESTIMATES.len()
    );
    println!(
        "| joint | max |q̃| for t ≥ {AFTER} s | RMS q̃ for t ≥ {AFTER} s | max |τ| | held: max |q̃| for t ≥ {AFTER} s |"
    );
    println!("|---|---|---|---|---|");
    for i in 0..7 {
        println!(
            "| {} | {:.2e} | {:.2e} | {:.2} | {:.2e} |",
            i + 1,
            get(r.max_error(i, AFTER)),
            get(r.rms_error(i, AFTER)),
            get(r.max_torque(i)),
            get(held.max_error(i, AFTER))
        );
    }
    let path = out.join("panda_95_payload.svg");
    figure::figure(
        &path,
        &format!("Franka Panda from its URDF, {kg} kg unknown payload: controller (95)"),
        &[("(95)", &r), ("held at the URDF's values", &held)],
        false,
        T_END,
    )?;
    println!("wrote {}", path.display());
    Ok(())
}
