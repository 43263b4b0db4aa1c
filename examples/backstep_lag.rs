//! The shaft of §2.8 behind an actuator lag (docs/backstepping.md, example 2): the plant
//! ẋ = v, v̇ = τ − F(v, θ), τ̇ = (u − τ)/T_a with the Stribeck F of eq. (47) and the 2-DOF
//! arm's friction, under two laws from zero estimates and x(0) = 1:
//!
//! - the backstepping law of `generated/specs/backstep_lagged_shaft.lac`, derived for each T_a
//!   (the spec's `100 * u - 100 * tau` rewritten with 1/T_a);
//! - the paper's (53), `generated/specs/stribeck_53.lac`, applied as if the lag were absent:
//!   its u is the torque command.
//!
//! Both are sampled at 10 µs with a zero-order hold (estimates by forward Euler, as `step`
//! does), the plant integrated by RK4 at 5 µs between samples, for T_a = 1, 10 and 50 ms (the
//! issue's) and 200 and 500 ms. At 0.1 ms the backstepping law's sampled loop diverges at
//! t ≈ 1.4 s whatever T_a: its fastest rate, β̂·M²/ε near z = 0, is beyond a 0.1 ms hold
//! (docs/backstepping.md, "Stiffness: the limit of this design").
//!
//! `cargo run --example backstep_lag [-- OUT_DIR]` prints the table of final tracking errors
//! and writes `backstep_lag.svg` into OUT_DIR (default `target/backstep_lag`; `-- docs`
//! regenerates the figure of docs/backstepping.md).

use std::path::PathBuf;

use lac_generated::stribeck_53::StribeckShaft;
use lac_verify::checks::backstep::DesignLaw;
use lipschitz_ac::generator::backstep::compile_str;
use plotters::prelude::*;

/// F_C, F_S, F_v and w (1/v_s² = 28·w) of the spec; (53)'s plant block has the same friction.
const THETA: [f64; 4] = [0.49, 3.5, 0.15, 1.0];
const T_END: f64 = 20.0;
const DT: f64 = 1e-5;
const SUBSTEPS: usize = 2;
/// The tail over which the final tracking error is measured.
const TAIL: f64 = 5.0;

/// The lagged plant (x, v, τ) under torque command u.
fn plant(s: &[f64; 3], u: f64, t_a: f64) -> [f64; 3] {
    let [_, v, tau] = *s;
    let w = 28.0 * THETA[3];
    let sgn = if v > 0.0 {
        1.0
    } else if v < 0.0 {
        -1.0
    } else {
        0.0
    };
    let stribeck =
        THETA[0] * sgn * (1.0 - (-w * v * v).exp()) + THETA[1] * sgn * (-w * v * v).exp();
    [v, tau - stribeck - THETA[2] * v, (u - tau) / t_a]
}

/// One hold of u over DT.
fn hold(s: &mut [f64; 3], u: f64, t_a: f64) {
    let h = DT / SUBSTEPS as f64;
    for _ in 0..SUBSTEPS {
        let add = |a: &[f64; 3], b: &[f64; 3], k: f64| {
            [a[0] + k * b[0], a[1] + k * b[1], a[2] + k * b[2]]
        };
        let k1 = plant(s, u, t_a);
        let k2 = plant(&add(s, &k1, h / 2.0), u, t_a);
        let k3 = plant(&add(s, &k2, h / 2.0), u, t_a);
        let k4 = plant(&add(s, &k3, h), u, t_a);
        for i in 0..3 {
            s[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
    }
}

/// x(t) at every sample, stopping at the first non-finite state.
type Trace = Vec<(f64, f64)>;

fn backstepping(t_a: f64) -> Trace {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/generated/specs/backstep_lagged_shaft.lac"
    );
    let spec = std::fs::read_to_string(path).expect("the example's spec");
    let b = 1.0 / t_a;
    let lag = "100 * u - 100 * tau";
    assert!(spec.contains(lag), "the spec's lag");
    let lagged = spec.replace(lag, &format!("{b} * u - {b} * tau"));
    let c = compile_str("backstep_lagged_shaft.lac", &lagged).unwrap_or_else(|d| panic!("{d}"));
    let law = DesignLaw(&c);
    let mut hat = vec![0.0; 4];
    let mut s: [f64; 3] = [1.0, 0.0, 0.0];
    let mut out = Vec::new();
    for k in 0..(T_END / DT) as usize {
        let t = k as f64 * DT;
        out.push((t, s[0]));
        let u = law.control(&s, t, &hat);
        let rates = law.rates(&s, t, &hat);
        if !u.is_finite() || !s[0].is_finite() {
            eprintln!("backstepping, T_a = {t_a}: not finite at t = {t}");
            break;
        }
        for (b, r) in hat.iter_mut().zip(rates) {
            *b += DT * r;
        }
        hold(&mut s, u, t_a);
    }
    out
}

fn shaft_53(t_a: f64) -> Trace {
    let mut c = StribeckShaft::new();
    let mut s: [f64; 3] = [1.0, 0.0, 0.0];
    let mut out = Vec::new();
    for k in 0..(T_END / DT) as usize {
        out.push((k as f64 * DT, s[0]));
        if !s[0].is_finite() {
            break;
        }
        let u = c.step(s[1], s[0] + s[1], DT);
        hold(&mut s, u, t_a);
    }
    out
}

/// max |x| over the last TAIL seconds, or ∞ for a run that diverged.
fn final_error(trace: &Trace) -> f64 {
    if trace.len() < (T_END / DT) as usize || trace.iter().any(|(_, x)| !x.is_finite()) {
        return f64::INFINITY;
    }
    trace
        .iter()
        .filter(|(t, _)| *t >= T_END - TAIL)
        .map(|(_, x)| x.abs())
        .fold(0.0, f64::max)
}

fn figure(path: &PathBuf, runs: &[(f64, Trace, Trace)]) -> Result<(), Box<dyn std::error::Error>> {
    let root = SVGBackend::new(path, (1500, 360)).into_drawing_area();
    root.fill(&WHITE)?;
    let root = root.titled("shaft behind an actuator lag: x(t)", ("sans-serif", 20))?;
    for ((t_a, bs, p53), area) in runs.iter().zip(root.split_evenly((1, runs.len()))) {
        let mut chart = ChartBuilder::on(&area)
            .caption(format!("T_a = {} ms", t_a * 1e3), ("sans-serif", 16))
            .margin(8)
            .x_label_area_size(30)
            .y_label_area_size(45)
            .build_cartesian_2d(0.0..T_END, -1.2..1.2)?;
        chart.configure_mesh().x_desc("t [s]").draw()?;
        let clip = |tr: &Trace| -> Vec<(f64, f64)> {
            tr.iter()
                .step_by(2000)
                .filter(|(_, x)| x.is_finite())
                .map(|&(t, x)| (t, x.clamp(-1.2, 1.2)))
                .collect()
        };
        chart
            .draw_series(LineSeries::new(clip(p53), &RED))?
            .label("(53), lag ignored")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], RED));
        chart
            .draw_series(LineSeries::new(clip(bs), &BLUE))?
            .label("backstepping")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLUE));
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE)
            .border_style(BLACK)
            .draw()?;
    }
    root.present()?;
    Ok(())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = PathBuf::from(
        std::env::args()
            .nth(1)
            .unwrap_or_else(|| "target/backstep_lag".into()),
    );
    std::fs::create_dir_all(&dir)?;
    let mut runs = Vec::new();
    println!("| T_a | backstepping: max |x| over the last {TAIL} s | (53), lag ignored |");
    println!("|---|---|---|");
    for t_a in [0.001, 0.01, 0.05, 0.2, 0.5] {
        let (bs, p53) = (backstepping(t_a), shaft_53(t_a));
        let show = |e: f64| {
            if e.is_finite() {
                format!("{e:.4}")
            } else {
                "diverges".into()
            }
        };
        println!(
            "| {} ms | {} | {} |",
            t_a * 1e3,
            show(final_error(&bs)),
            show(final_error(&p53))
        );
        runs.push((t_a, bs, p53));
    }
    let path = dir.join("backstep_lag.svg");
    figure(&path, &runs)?;
    println!("wrote {}", path.display());
    Ok(())
}
