//! The paper's 2-DOF arm simulations (§4.4.2): the LP baseline (97) against controller (95),
//! and the scalar estimators (89), all from zero estimates, with Table 1's gains, Γ_β = 50·I,
//! ε = 0.05, on the model and friction of the spec (a from Table 3, F_c = 0.49, F_s = 3.5,
//! F_v = 0.15, v_s = 0.189) tracking q_d = (π/6, π/4)(1 − cos t).
//!
//! `cargo run --release --example robot_2dof [-- OUT_DIR]` writes figures like the paper's
//! Figures 3 and 4 as SVG and prints the comparison table.

use std::path::{Path, PathBuf};
use std::time::Instant;

use lac_generated::{arm2_89::Arm2Scalar, arm2_95::Arm2Smooth, arm2_97::Arm2Lp};
use lac_runtime::Manipulator;
use lac_verify::robot::{Hardware, Run, simulate};
use plotters::prelude::*;

const T_END: f64 = 40.0;
/// The sample time: sat_ε's slope β̂₂/κ on an inertia of 0.0188 makes the loop stiff, so the
/// continuous-time laws are simulated at 10 µs (the paper used a variable-step solver).
const DT: f64 = 1e-5;
const AFTER: f64 = 5.0;

fn desired(t: f64) -> [[f64; 2]; 3] {
    let [q, dq, ddq] = Arm2Smooth::desired(t);
    [q.data.0[0], dq.data.0[0], ddq.data.0[0]]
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

fn figure(
    path: &Path,
    title: &str,
    runs: &[(&str, &Run)],
    estimates: bool,
) -> Result<(), Box<dyn std::error::Error>> {
    let root = SVGBackend::new(path, (1100, 330 * (2 + usize::from(estimates)) as u32))
        .into_drawing_area();
    root.fill(&WHITE)?;
    let root = root.titled(title, ("sans-serif", 22))?;
    let rows = 2 + usize::from(estimates);
    let cells = root.split_evenly((rows, runs.len()));
    for (col, (name, r)) in runs.iter().enumerate() {
        let series: Vec<(String, Vec<Vec<f64>>, Vec<String>)> = {
            let mut v = vec![
                (
                    format!("{name}: tracking errors q̃ [rad]"),
                    (0..2)
                        .map(|j| r.error.iter().map(|e| e[j]).collect())
                        .collect(),
                    vec!["q̃1".into(), "q̃2".into()],
                ),
                (
                    format!("{name}: torques τ [N·m]"),
                    (0..2)
                        .map(|j| r.torque.iter().map(|e| e[j]).collect())
                        .collect(),
                    vec!["τ1".into(), "τ2".into()],
                ),
            ];
            if estimates {
                v.push((
                    format!("{name}: estimates"),
                    r.estimates.clone(),
                    (1..=r.estimates.len()).map(|k| format!("({k})")).collect(),
                ));
            }
            v
        };
        for (row, (caption, lines, names)) in series.into_iter().enumerate() {
            let area = &cells[row * runs.len() + col];
            let (lo, hi) = lines
                .iter()
                .flatten()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                    (a.min(*v), b.max(*v))
                });
            let pad = 0.05 * (hi - lo).max(1e-9);
            let mut chart = ChartBuilder::on(area)
                .caption(caption, ("sans-serif", 16))
                .margin(8)
                .x_label_area_size(30)
                .y_label_area_size(60)
                .build_cartesian_2d(0.0..T_END, (lo - pad)..(hi + pad))?;
            chart.configure_mesh().x_desc("t [s]").draw()?;
            let colors = [BLUE, RED, GREEN, MAGENTA];
            for (k, (line, label)) in lines.iter().zip(&names).enumerate() {
                let color = colors[k % colors.len()];
                let pts: Vec<(f64, f64)> =
                    r.t.iter()
                        .copied()
                        .zip(line.iter().copied())
                        .step_by(1000)
                        .collect();
                chart
                    .draw_series(LineSeries::new(pts, color.stroke_width(1)))?
                    .label(label.as_str())
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], color));
            }
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.8))
                .border_style(BLACK)
                .draw()?;
        }
    }
    root.present()?;
    Ok(())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = std::env::args()
        .nth(1)
        .map_or_else(|| PathBuf::from("docs"), PathBuf::from);
    std::fs::create_dir_all(&out)?;
    let theta = Arm2Smooth::TRUTH;
    println!("2-DOF arm, §4.4.2: {T_END} s at dt = {DT} s (RK4), zero initial estimates");
    let (lp, t97) = run(Arm2Lp::new(), &theta);
    let (sm, t95) = run(Arm2Smooth::new(), &theta);
    let (sc, t89) = run(Arm2Scalar::new(), &theta);
    let bound = (3f64.sqrt() - 1.0) * 0.05 / (2.0 * 5.0);
    println!();
    println!(
        "| controller | estimates | max |q̃1| | RMS q̃1 | max |q̃2| | RMS q̃2 | max |τ1| | max |τ2| | µs/step |"
    );
    println!("|---|---|---|---|---|---|---|---|---|");
    for (name, r, n, t) in [
        ("(97) LP", &lp, Arm2Lp::ESTIMATES.len(), t97),
        ("(95)", &sm, Arm2Smooth::ESTIMATES.len(), t95),
        ("(89)", &sc, Arm2Scalar::ESTIMATES.len(), t89),
    ] {
        println!(
            "| {name} | {n} | {:.2e} | {:.2e} | {:.2e} | {:.2e} | {:.3} | {:.3} | {:.3} |",
            r.max_error(0, AFTER),
            r.rms_error(0, AFTER),
            r.max_error(1, AFTER),
            r.rms_error(1, AFTER),
            r.max_torque(0),
            r.max_torque(1),
            t * 1e6
        );
    }
    println!();
    println!(
        "errors after t = {AFTER} s; Theorem 6's ultimate bound (√3−1)ε/(2λ) = {bound:.5} rad"
    );
    for (name, r) in [("(95)", &sm), ("(89)", &sc)] {
        println!(
            "{name}: max |q̃| over the last 5 s = {:.2e}, {:.2e} rad",
            r.max_error(0, T_END - 5.0),
            r.max_error(1, T_END - 5.0)
        );
    }
    println!(
        "joint-1 error, (97)/(95): max {:.1}×, RMS {:.1}×",
        lp.max_error(0, AFTER) / sm.max_error(0, AFTER),
        lp.rms_error(0, AFTER) / sm.rms_error(0, AFTER)
    );
    println!(
        "joint-2 error, (97)/(95): max {:.1}×; peak torque (97)/(95): τ1 {:.1}×, τ2 {:.1}×",
        lp.max_error(1, AFTER) / sm.max_error(1, AFTER),
        lp.max_torque(0) / sm.max_torque(0),
        lp.max_torque(1) / sm.max_torque(1)
    );
    println!(
        "step time (89)/(95) = {:.2}, (89)/(97) = {:.2}; peak torque (89)/(95) = {:.1}×",
        t89 / t95,
        t89 / t97,
        sc.max_torque(0).max(sc.max_torque(1)) / sm.max_torque(0).max(sm.max_torque(1))
    );
    figure(
        &out.join("robot_fig3.svg"),
        "2-DOF arm: LP baseline (97) vs proposed (95) — cf. the paper's Figure 3",
        &[("(97)", &lp), ("(95)", &sm)],
        false,
    )?;
    figure(
        &out.join("robot_fig4.svg"),
        "2-DOF arm: scalar estimators (89) — cf. the paper's Figure 4",
        &[("(89)", &sc)],
        true,
    )?;
    println!(
        "wrote {} and {}",
        out.join("robot_fig3.svg").display(),
        out.join("robot_fig4.svg").display()
    );
    Ok(())
}
