//! The figure of the robot examples: per run, the tracking errors q̃_i and the torques τ_i of
//! every joint against t (and the estimates if asked), as SVG.

use std::path::Path;

use lac_verify::simulate::robot::Run;
use plotters::prelude::*;

/// Writes `path`: one column per run, rows q̃_i and τ_i over t (and the estimates when
/// `estimates`), each line at most 4000 points; `t_end` is the time axis of an empty run.
pub fn figure(
    path: &Path,
    title: &str,
    runs: &[(&str, &Run)],
    estimates: bool,
    t_end: f64,
) -> Result<(), Box<dyn std::error::Error>> {
    let root = SVGBackend::new(path, (1100, 330 * (2 + usize::from(estimates)) as u32))
        .into_drawing_area();
    root.fill(&WHITE)?;
    let root = root.titled(title, ("sans-serif", 22))?;
    let rows = 2 + usize::from(estimates);
    let cells = root.split_evenly((rows, runs.len()));
    for (col, (name, r)) in runs.iter().enumerate() {
        let n = r.error.first().map_or(0, Vec::len);
        let series: Vec<(String, Vec<Vec<f64>>, Vec<String>)> = {
            let mut v = vec![
                (
                    format!("{name}: tracking errors q̃ [rad]"),
                    (0..n)
                        .map(|j| r.error.iter().map(|e| e[j]).collect())
                        .collect(),
                    (1..=n).map(|j| format!("q̃{j}")).collect(),
                ),
                (
                    format!("{name}: torques τ [N·m]"),
                    (0..n)
                        .map(|j| r.torque.iter().map(|e| e[j]).collect())
                        .collect(),
                    (1..=n).map(|j| format!("τ{j}")).collect(),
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
                .build_cartesian_2d(
                    0.0..r.t.last().copied().unwrap_or(t_end),
                    (lo - pad)..(hi + pad),
                )?;
            chart.configure_mesh().x_desc("t [s]").draw()?;
            let colors = [
                BLUE,
                RED,
                GREEN,
                MAGENTA,
                CYAN,
                BLACK,
                RGBColor(230, 140, 0),
            ];
            for (k, (line, label)) in lines.iter().zip(&names).enumerate() {
                let color = colors[k % colors.len()];
                let pts: Vec<(f64, f64)> =
                    r.t.iter()
                        .copied()
                        .zip(line.iter().copied())
                        .step_by((r.t.len() / 4000).max(1))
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
