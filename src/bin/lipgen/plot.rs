//! SVG figures of a simulated run: the error with its boundary layer, the input, the estimates.

use std::path::Path;

use lac_verify::simulate::Run;
use plotters::prelude::*;

fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if !lo.is_finite() {
        return (-1.0, 1.0);
    }
    let pad = 0.05 * (hi - lo).max(1e-9);
    (lo - pad, hi + pad)
}

/// At most `2·buckets` points of (t, y) keeping each bucket's minimum and maximum, so a
/// chattering signal keeps its envelope in a figure of reasonable size.
fn decimate(t: &[f64], y: &[f64], buckets: usize) -> Vec<(f64, f64)> {
    let n = t.len().min(y.len());
    let size = n.div_ceil(buckets.max(1)).max(1);
    let mut out = Vec::with_capacity(2 * buckets);
    for start in (0..n).step_by(size) {
        let end = (start + size).min(n);
        let (mut lo, mut hi) = (start, start);
        for i in start..end {
            if y[i] < y[lo] {
                lo = i;
            }
            if y[i] > y[hi] {
                hi = i;
            }
        }
        let (a, b) = if lo <= hi { (lo, hi) } else { (hi, lo) };
        out.push((t[a], y[a]));
        if b != a {
            out.push((t[b], y[b]));
        }
    }
    out
}

/// One panel of the figure: a title and named lines over the run's time.
struct Panel {
    title: &'static str,
    lines: Vec<Vec<f64>>,
    names: Vec<String>,
}

/// Writes e(t), u(t) and the estimates to an SVG file.
pub fn run(run: &Run, title: &str, path: &Path) -> Result<(), String> {
    let mut series = vec![
        Panel {
            title: "error e",
            lines: vec![run.e.clone()],
            names: vec!["e".into()],
        },
        Panel {
            title: "input u",
            lines: vec![run.u.clone()],
            names: vec!["u".into()],
        },
        Panel {
            title: "estimates",
            lines: run.estimates.clone(),
            names: run.names.clone(),
        },
    ];
    if let Some(eps) = run.eps {
        series[0].lines.push(vec![eps; run.t.len()]);
        series[0].lines.push(vec![-eps; run.t.len()]);
        series[0].names.push("+ε".into());
        series[0].names.push("−ε".into());
    }
    draw(&run.t, series, title, path)
}

/// Writes a manipulator's tracking errors q̃_i(t), torques τ_i(t) and estimates to an SVG file.
pub fn arm(
    run: &lac_verify::simulate::robot::Run,
    names: &[String],
    title: &str,
    path: &Path,
) -> Result<(), String> {
    let joints = run.error.first().map_or(0, Vec::len);
    let column = |rows: &[Vec<f64>], i: usize| rows.iter().map(|r| r[i]).collect::<Vec<f64>>();
    let series = vec![
        Panel {
            title: "tracking error q − q_d",
            lines: (0..joints).map(|i| column(&run.error, i)).collect(),
            names: (1..=joints).map(|i| format!("q̃{i}")).collect(),
        },
        Panel {
            title: "torque τ",
            lines: (0..joints).map(|i| column(&run.torque, i)).collect(),
            names: (1..=joints).map(|i| format!("τ{i}")).collect(),
        },
        Panel {
            title: "estimates",
            lines: run.estimates.clone(),
            names: names.to_vec(),
        },
    ];
    draw(&run.t, series, title, path)
}

/// The panels over time `t`, one above the other, as an SVG file.
fn draw(t: &[f64], series: Vec<Panel>, title: &str, path: &Path) -> Result<(), String> {
    let err = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
    let root = SVGBackend::new(path, (960, 900)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let root = root
        .titled(title, ("sans-serif", 22))
        .map_err(|e| err(&e))?;
    let panels = root.split_evenly((series.len(), 1));
    let t_end = t.last().copied().unwrap_or(1.0);
    let colors = [BLUE, RED, GREEN, MAGENTA, CYAN, BLACK];
    for (
        panel,
        Panel {
            title: label,
            lines,
            names,
        },
    ) in panels.iter().zip(series)
    {
        let (lo, hi) = range(lines.iter().flatten().copied());
        let mut chart = ChartBuilder::on(panel)
            .caption(label, ("sans-serif", 18))
            .margin(10)
            .x_label_area_size(35)
            .y_label_area_size(60)
            .build_cartesian_2d(0.0..t_end, lo..hi)
            .map_err(|e| err(&e))?;
        chart
            .configure_mesh()
            .x_desc("t [s]")
            .draw()
            .map_err(|e| err(&e))?;
        for (i, (line, name)) in lines.iter().zip(&names).enumerate() {
            let color = colors[i % colors.len()];
            chart
                .draw_series(LineSeries::new(
                    decimate(t, line, 1500),
                    color.stroke_width(1),
                ))
                .map_err(|e| err(&e))?
                .label(name.as_str())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], color));
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(|e| err(&e))?;
    }
    root.present().map_err(|e| err(&e))
}
