//! The Franka Panda's controller (95), H, C, g and Y derived from its URDF (issue 13),
//! tracking q_d,i = A_i (1 − cos t) about the zero configuration from zero estimates (the
//! ends of their ±50% ranges nearest 0) on the URDF's own dynamics, 1 ms zero-order hold, RK4.
//!
//! `cargo run --release --example robot_panda [-- [--payload KG] [--out-dir] OUT_DIR]` prints
//! the per-joint errors and torques and writes `panda_95.svg` (q̃ and τ per joint) into OUT_DIR
//! (default `target/robot_panda`; `-- docs` regenerates the README's figure). With
//! `--payload KG` the simulated arm carries KG kilograms at its flange (0.107 m along link 7's
//! z axis) that the controller's model does not know: the plant's link 7 gets the point mass's
//! parameters ([`lac_verify::plant::add_point_mass`]), the figure is `panda_95_payload.svg`, and
//! the same law with its estimates held at the URDF's values (exact without the payload) is
//! run beside it.

use std::path::PathBuf;
use std::time::Instant;

use lac_generated::panda_95::Panda95;
use lac_runtime::Manipulator;
use lac_verify::plant::{Model, add_point_mass};
use lac_verify::robot::{Held, Run, simulate_on};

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

/// The loop of the example: 1 ms zero-order hold, RK4 in 4 sub-steps, V at the plant's θ.
fn run<M: Manipulator<7, Params = [f64; 98]>>(ctl: &mut M, theta: &[f64; 98]) -> Run {
    let plant = Model::<Panda95, 7>::new(*theta);
    simulate_on(
        ctl,
        &plant,
        Some(theta),
        desired,
        DT,
        T_END,
        4,
        Default::default(),
        1,
    )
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
    let mut theta = Panda95::TRUTH;
    if let Some(kg) = payload {
        let first = Panda95::PARAMS
            .iter()
            .position(|p| *p == "m_7")
            .ok_or("the spec has no parameter m_7")?;
        add_point_mass(&mut theta, first, kg, FLANGE)?;
    }
    let mut ctl = Panda95::new();
    let start = Instant::now();
    let r = run(&mut ctl, &theta);
    let took = start.elapsed().as_secs_f64();
    if r.diverged.is_some() {
        return Err(r.summary(AFTER).into());
    }
    let what = match payload {
        Some(kg) => format!(" with {kg} kg at the flange that the model does not know"),
        None => String::new(),
    };
    println!(
        "Panda (95){what}, {} estimates: {T_END} s at dt = {DT} s in {took:.2} s (the plant's H, C, g, RK4 included)",
        Panda95::ESTIMATES.len()
    );
    // With a payload, the same law at the URDF's a and α (β̂, the Stribeck bound, at 0; a and
    // α come first, in the order of θ), estimates held.
    let known = Panda95::ESTIMATES
        .iter()
        .position(|e| e.starts_with("beta"))
        .ok_or("the spec has no β̂")?;
    let held = payload.map(|_| {
        let mut exact = Panda95::new();
        let mut est = exact.estimates();
        est[..known].copy_from_slice(&Panda95::TRUTH[..known]);
        est[known..].fill(0.0);
        exact.set_estimates(&est);
        run(&mut Held(exact), &theta)
    });
    let get = |x: Option<f64>| x.unwrap_or(f64::NAN);
    match &held {
        None => {
            println!("| joint | max |q̃| for t ≥ {AFTER} s | RMS q̃ for t ≥ {AFTER} s | max |τ| |");
            println!("|---|---|---|---|");
        }
        Some(_) => {
            println!(
                "| joint | max |q̃| for t ≥ {AFTER} s | RMS q̃ for t ≥ {AFTER} s | max |τ| | held: max |q̃| for t ≥ {AFTER} s |"
            );
            println!("|---|---|---|---|---|");
        }
    }
    for i in 0..7 {
        let held = held.as_ref().map_or(String::new(), |h| {
            format!(" {:.2e} |", get(h.max_error(i, AFTER)))
        });
        println!(
            "| {} | {:.2e} | {:.2e} | {:.2} |{held}",
            i + 1,
            get(r.max_error(i, AFTER)),
            get(r.rms_error(i, AFTER)),
            get(r.max_torque(i))
        );
    }
    let name = if payload.is_some() {
        "panda_95_payload.svg"
    } else {
        "panda_95.svg"
    };
    let path = out.join(name);
    let title = match payload {
        Some(kg) => format!("Franka Panda from its URDF, {kg} kg unknown payload: controller (95)"),
        None => "Franka Panda from its URDF: controller (95) from zero estimates".into(),
    };
    let mut runs = vec![("(95)", &r)];
    if let Some(h) = &held {
        runs.push(("held at the URDF's values", h));
    }
    figure::figure(&path, &title, &runs, false, T_END)?;
    println!("wrote {}", path.display());
    Ok(())
}
