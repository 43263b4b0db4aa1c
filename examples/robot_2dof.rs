//! The paper's 2-DOF arm simulations (§4.4.2): the LP baseline (97) against controller (95),
//! and the scalar estimators (89), all from zero estimates, with Table 1's gains, Γ_β = 50·I,
//! ε = 0.05, on the model and friction of the spec (a from Table 3, F_c = 0.49, F_s = 3.5,
//! F_v = 0.15, v_s = 0.189) tracking q_d = (π/6, π/4)(1 − cos t).
//!
//! Then an experiment-like run (§4.4.3): 2 ms sampling with zero-order hold, Table 2's gains,
//! Γ_β = I, ε = 0.1, positions quantised like a 12-bit A/D over 350° with ±0.05° noise,
//! velocities from a filtered difference (10 ms), torques limited to ±5 N·m; (97) against
//! (95), with the FFT of the tracking errors (cf. Figure 9).
//!
//! `cargo run --release --example robot_2dof [-- [--out-dir] OUT_DIR]` writes figures like the paper's
//! Figures 3, 4, 6 and 9 as SVG into OUT_DIR (default `target/robot_2dof`, outside the
//! sources; `-- docs` regenerates those of docs/paper.md) and prints the comparison tables.

use std::path::{Path, PathBuf};
use std::time::Instant;

use lac_generated::arm2_95_exp::Arm2SmoothExp;
use lac_generated::arm2_97_exp::Arm2LpExp;
use lac_generated::{arm2_89::Arm2Scalar, arm2_95::Arm2Smooth, arm2_97::Arm2Lp};
use lac_runtime::Manipulator;
use lac_verify::simulate::robot::{Hardware, Run, simulate};
use plotters::prelude::*;

#[path = "shared/figure.rs"]
mod figure;
use figure::figure;

const T_END: f64 = 40.0;
/// The sample time: sat_ε's slope β̂₂/κ on an inertia of 0.0188 makes the loop stiff, so the
/// continuous-time laws are simulated at 10 µs (the paper used a variable-step solver).
const DT: f64 = 1e-5;
const AFTER: f64 = 5.0;

fn desired(t: f64) -> [[f64; 2]; 3] {
    let [q, dq, ddq] = Arm2Smooth::desired(t);
    [q.data.0[0], dq.data.0[0], ddq.data.0[0]]
}

/// An error if the run diverged, saying where: the tables below print no numbers of such a run.
fn finished(name: &str, r: &Run) -> Result<(), String> {
    match &r.diverged {
        Some(_) => Err(format!("{name}: {}", r.summary(0.0))),
        None => Ok(()),
    }
}

/// max |q̃_i| and RMS q̃_i for t ≥ `after`, and max |τ_i|, of a run that [`finished`] (every one
/// exists then: a run that diverged has none).
struct Stats {
    max: [f64; 2],
    rms: [f64; 2],
    torque: [f64; 2],
}

fn stats(r: &Run, after: f64) -> Stats {
    let get = |x: Option<f64>| x.unwrap_or_else(|| panic!("{}", r.summary(after)));
    Stats {
        max: [0, 1].map(|i| get(r.max_error(i, after))),
        rms: [0, 1].map(|i| get(r.rms_error(i, after))),
        torque: [0, 1].map(|i| get(r.max_torque(i))),
    }
}

/// Runs a controller and times its control step separately.
fn run<M: Manipulator<2> + Clone>(ctl: M, theta: &M::Params) -> (Run, f64) {
    let mut c = ctl.clone();
    let r = simulate(&mut c, theta, desired, DT, T_END, 1, Hardware::default(), 1);
    // Time per control step, on the states of the run.
    let mut c = ctl;
    let start = Instant::now();
    let reps = 5;
    let samples = r.t.len().min(200_000);
    for _ in 0..reps {
        for (k, t) in r.t.iter().enumerate().take(samples) {
            let [qd, dqd, ddqd] = desired(*t);
            let q = [r.error[k][0] + qd[0], r.error[k][1] + qd[1]];
            std::hint::black_box(c.step(&q, &dqd, &qd, &dqd, &ddqd, DT));
        }
    }
    let per_step = start.elapsed().as_secs_f64() / (reps * samples) as f64;
    (r, per_step)
}

/// |DFT| of a real signal (radix-2, zero-padded to a power of two), with the frequencies.
fn spectrum(x: &[f64], dt: f64) -> Vec<(f64, f64)> {
    let n = x.len().next_power_of_two();
    let mut re: Vec<f64> = x
        .iter()
        .copied()
        .chain(std::iter::repeat(0.0))
        .take(n)
        .collect();
    let mut im = vec![0.0; n];
    let mut j = 0;
    for i in 1..n {
        let mut bit = n >> 1;
        while j & bit != 0 {
            j ^= bit;
            bit >>= 1;
        }
        j |= bit;
        if i < j {
            re.swap(i, j);
            im.swap(i, j);
        }
    }
    let mut len = 2;
    while len <= n {
        let ang = -std::f64::consts::TAU / len as f64;
        for start in (0..n).step_by(len) {
            for k in 0..len / 2 {
                let (wr, wi) = ((ang * k as f64).cos(), (ang * k as f64).sin());
                let (a, b) = (start + k, start + k + len / 2);
                let (xr, xi) = (re[b] * wr - im[b] * wi, re[b] * wi + im[b] * wr);
                re[b] = re[a] - xr;
                im[b] = im[a] - xi;
                re[a] += xr;
                im[a] += xi;
            }
        }
        len <<= 1;
    }
    (0..n / 2)
        .map(|k| {
            (
                k as f64 / (n as f64 * dt),
                2.0 * re[k].hypot(im[k]) / x.len() as f64,
            )
        })
        .collect()
}

fn fft_figure(
    path: &Path,
    runs: &[(&str, &Run)],
    dt: f64,
    after: f64,
) -> Result<(), Box<dyn std::error::Error>> {
    let root = SVGBackend::new(path, (1100, 700)).into_drawing_area();
    root.fill(&WHITE)?;
    let root = root.titled(
        "Experiment-like run: spectrum of the tracking errors — cf. the paper's Figure 9",
        ("sans-serif", 20),
    )?;
    let cells = root.split_evenly((2, runs.len()));
    for (col, (name, r)) in runs.iter().enumerate() {
        for joint in 0..2 {
            let x: Vec<f64> =
                r.t.iter()
                    .zip(&r.error)
                    .filter(|(t, _)| **t >= after)
                    .map(|(_, e)| e[joint])
                    .collect();
            let spec: Vec<(f64, f64)> = spectrum(&x, dt)
                .into_iter()
                .filter(|(f, _)| *f <= 10.0)
                .collect();
            let top = spec.iter().map(|p| p.1).fold(1e-12, f64::max);
            let mut chart = ChartBuilder::on(&cells[joint * runs.len() + col])
                .caption(
                    format!("{name}: |FFT(q̃{})| [rad]", joint + 1),
                    ("sans-serif", 16),
                )
                .margin(8)
                .x_label_area_size(30)
                .y_label_area_size(70)
                .build_cartesian_2d(0.0..10.0, 0.0..1.05 * top)?;
            chart.configure_mesh().x_desc("f [Hz]").draw()?;
            chart.draw_series(LineSeries::new(spec, BLUE.stroke_width(1)))?;
        }
    }
    root.present()?;
    Ok(())
}

/// The output directory: `--out-dir DIR`, or `DIR` alone, else `target/robot_2dof`.
fn out_dir(mut args: impl Iterator<Item = String>) -> Result<PathBuf, String> {
    let usage = "usage: robot_2dof [--out-dir DIR | DIR]";
    let dir = match (args.next(), args.next()) {
        (None, _) => "target/robot_2dof".to_string(),
        (Some(flag), Some(dir)) if flag == "--out-dir" => dir,
        (Some(dir), None) if !dir.starts_with('-') => dir,
        _ => return Err(usage.into()),
    };
    match args.next() {
        None => Ok(PathBuf::from(dir)),
        Some(_) => Err(usage.into()),
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = out_dir(std::env::args().skip(1))?;
    std::fs::create_dir_all(&out)?;
    let theta = Arm2Smooth::TRUTH;
    println!("2-DOF arm, §4.4.2: {T_END} s at dt = {DT} s (RK4), zero initial estimates");
    let (lp, t97) = run(Arm2Lp::new(), &theta);
    let (sm, t95) = run(Arm2Smooth::new(), &theta);
    let (sc, t89) = run(Arm2Scalar::new(), &theta);
    for (name, r) in [("(97)", &lp), ("(95)", &sm), ("(89)", &sc)] {
        finished(name, r)?;
    }
    let bound = (3f64.sqrt() - 1.0) * 0.05 / (2.0 * 5.0);
    println!();
    println!(
        "| controller | estimates | max |q̃1| | RMS q̃1 | max |q̃2| | RMS q̃2 | max |τ1| | max |τ2| | µs/step |"
    );
    println!("|---|---|---|---|---|---|---|---|---|");
    let (lps, sms, scs) = (stats(&lp, AFTER), stats(&sm, AFTER), stats(&sc, AFTER));
    for (name, r, n, t) in [
        ("(97) LP", &lps, Arm2Lp::ESTIMATES.len(), t97),
        ("(95)", &sms, Arm2Smooth::ESTIMATES.len(), t95),
        ("(89)", &scs, Arm2Scalar::ESTIMATES.len(), t89),
    ] {
        println!(
            "| {name} | {n} | {:.2e} | {:.2e} | {:.2e} | {:.2e} | {:.3} | {:.3} | {:.3} |",
            r.max[0],
            r.rms[0],
            r.max[1],
            r.rms[1],
            r.torque[0],
            r.torque[1],
            t * 1e6
        );
    }
    println!();
    println!(
        "errors after t = {AFTER} s; Theorem 6's ultimate bound (√3−1)ε/(2λ) = {bound:.5} rad"
    );
    for (name, r) in [("(95)", &sm), ("(89)", &sc)] {
        let late = stats(r, T_END - 5.0);
        println!(
            "{name}: max |q̃| over the last 5 s = {:.2e}, {:.2e} rad",
            late.max[0], late.max[1]
        );
    }
    println!(
        "joint-1 error, (97)/(95): max {:.1}×, RMS {:.1}×",
        lps.max[0] / sms.max[0],
        lps.rms[0] / sms.rms[0]
    );
    println!(
        "joint-2 error, (97)/(95): max {:.1}×; peak torque (97)/(95): τ1 {:.1}×, τ2 {:.1}×",
        lps.max[1] / sms.max[1],
        lps.torque[0] / sms.torque[0],
        lps.torque[1] / sms.torque[1]
    );
    println!(
        "step time (89)/(95) = {:.2}, (89)/(97) = {:.2}; peak torque (89)/(95) = {:.1}×",
        t89 / t95,
        t89 / t97,
        scs.torque[0].max(scs.torque[1]) / sms.torque[0].max(sms.torque[1])
    );
    figure(
        &out.join("robot_fig3.svg"),
        "2-DOF arm: LP baseline (97) vs proposed (95) — cf. the paper's Figure 3",
        &[("(97)", &lp), ("(95)", &sm)],
        false,
        T_END,
    )?;
    figure(
        &out.join("robot_fig4.svg"),
        "2-DOF arm: scalar estimators (89) — cf. the paper's Figure 4",
        &[("(89)", &sc)],
        true,
        T_END,
    )?;
    println!(
        "wrote {} and {}",
        out.join("robot_fig3.svg").display(),
        out.join("robot_fig4.svg").display()
    );
    experiment(&out)
}

/// §4.4.3: the experiment-like run, (97) against (95).
fn experiment(out: &Path) -> Result<(), Box<dyn std::error::Error>> {
    let hw = Hardware {
        quantum: 350f64.to_radians() / 4096.0,
        velocity_filter: 0.01,
        torque_limit: 5.0,
        noise: 0.05f64.to_radians(),
    };
    let (dt, t_end) = (2e-3, 40.0);
    println!();
    println!(
        "experiment-like run (§4.4.3): {t_end} s at 2 ms, 12-bit positions over 350° with ±0.05° noise, filtered velocities, |τ| ≤ 5 N·m"
    );
    let mut c97 = Arm2LpExp::new();
    let e97 = simulate(&mut c97, &Arm2LpExp::TRUTH, desired, dt, t_end, 20, hw, 7);
    let mut c95 = Arm2SmoothExp::new();
    let e95 = simulate(
        &mut c95,
        &Arm2SmoothExp::TRUTH,
        desired,
        dt,
        t_end,
        20,
        hw,
        7,
    );
    finished("(97)", &e97)?;
    finished("(95)", &e95)?;
    println!();
    println!("| controller | max |q̃1| | RMS q̃1 | max |q̃2| | RMS q̃2 | max |τ1| | max |τ2| |");
    println!("|---|---|---|---|---|---|---|");
    let (s97, s95) = (stats(&e97, AFTER), stats(&e95, AFTER));
    for (name, r) in [("(97) LP", &s97), ("(95)", &s95)] {
        println!(
            "| {name} | {:.2e} | {:.2e} | {:.2e} | {:.2e} | {:.3} | {:.3} |",
            r.max[0], r.rms[0], r.max[1], r.rms[1], r.torque[0], r.torque[1]
        );
    }
    println!(
        "RMS error (97)/(95): joint 1 {:.1}×, joint 2 {:.1}×",
        s97.rms[0] / s95.rms[0],
        s97.rms[1] / s95.rms[1]
    );
    figure(
        &out.join("robot_fig6.svg"),
        "Experiment-like run: (97) vs (95) — cf. the paper's Figures 5 and 6",
        &[("(97)", &e97), ("(95)", &e95)],
        false,
        T_END,
    )?;
    fft_figure(
        &out.join("robot_fig9.svg"),
        &[("(97)", &e97), ("(95)", &e95)],
        dt,
        AFTER,
    )?;
    println!(
        "wrote {} and {}",
        out.join("robot_fig6.svg").display(),
        out.join("robot_fig9.svg").display()
    );
    Ok(())
}
