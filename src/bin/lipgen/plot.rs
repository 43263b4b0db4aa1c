//! SVG figures of a simulated run: the error with its boundary layer, the input, the plant's
//! states with the references it tracks and the tracking errors, the estimates.

use std::path::Path;

use lac_verify::simulate::Run;
use plotters::element::DashedPathElement;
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
    let estimates = series.pop().expect("the estimates' panel");
    series.extend(plant_panels(&run.plant));
    series.push(estimates);
    draw(&run.t, series, title, path)
}

/// The plant's panels of a controller's run: every state and each `track` line's reference r
/// (named `s_ref`); then, when the plant tracks a reference, each tracking error s − r.
fn plant_panels(plant: &lac_verify::simulate::PlantRun) -> Vec<Panel> {
    let refs = plant
        .tracked
        .iter()
        .map(|&s| format!("{}_ref", plant.state_names[s]));
    let mut panels = vec![Panel {
        title: "plant states and references",
        lines: plant
            .states
            .iter()
            .chain(&plant.references)
            .cloned()
            .collect(),
        names: plant.state_names.iter().cloned().chain(refs).collect(),
    }];
    if !plant.tracked.is_empty() {
        panels.push(Panel {
            title: "tracking error s − r",
            lines: (0..plant.tracked.len())
                .map(|k| plant.tracking_error(k))
                .collect(),
            names: plant
                .tracked
                .iter()
                .map(|&s| format!("{0} − {0}_ref", plant.state_names[s]))
                .collect(),
        });
    }
    panels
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

/// A qualitative palette (Tableau 10): ten colours told apart by most readers, cycled with
/// [`DASHES`] so that any number of traces stay distinct.
const PALETTE: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

/// Line styles, (dash, gap) in pixels; (0, 0) is solid. Trace i has colour i mod 10 and style
/// ⌊i/10⌋ mod 4.
const DASHES: [(u32, u32); 4] = [(0, 0), (8, 4), (2, 3), (12, 3)];

/// How many legend entries a panel shows; the rest are counted in one line.
const LEGEND_ROWS: usize = 12;

/// A tick label in engineering notation: at most three significant digits and an exponent that
/// is a multiple of 3 (`1.25e-3`, `40`, `-2.5e6`), never a long decimal.
pub fn eng(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return if v == 0.0 { "0".into() } else { format!("{v}") };
    }
    let exp = (v.abs().log10().floor() / 3.0).floor() as i32 * 3;
    let mantissa = v / 10f64.powi(exp);
    let decimals = (2 - mantissa.abs().log10().floor() as i32).clamp(0, 2) as usize;
    let digits = format!("{mantissa:.decimals$}");
    let digits = if digits.contains('.') {
        digits.trim_end_matches('0').trim_end_matches('.')
    } else {
        &digits
    };
    match exp {
        0 => digits.to_string(),
        e => format!("{digits}e{e}"),
    }
}

/// The label of tick `v` on an axis spanning `span`: [`eng`], with a value within rounding of 0
/// (a tick computed as lo + k·step lands at −2.2e-16, not 0) labelled `0`.
fn tick(v: f64, span: f64) -> String {
    if v.abs() <= 1e-9 * span.abs() {
        return "0".into();
    }
    eng(v)
}

/// Trace `i`'s colour and dash.
fn style(i: usize) -> (RGBColor, (u32, u32)) {
    (
        PALETTE[i % PALETTE.len()],
        DASHES[(i / PALETTE.len()) % DASHES.len()],
    )
}

/// The panels over time `t`, one above the other, as an SVG file: each chart on the left, its
/// legend beside it (never over the data), ticks in engineering notation.
fn draw(t: &[f64], series: Vec<Panel>, title: &str, path: &Path) -> Result<(), String> {
    let err = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
    let height = 60 + 280 * series.len() as u32;
    let root = SVGBackend::new(path, (1100, height)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let root = root
        .titled(title, ("sans-serif", 22))
        .map_err(|e| err(&e))?;
    let panels = root.split_evenly((series.len(), 1));
    let t_end = t.last().copied().unwrap_or(1.0);
    for (
        panel,
        Panel {
            title: label,
            lines,
            names,
        },
    ) in panels.iter().zip(series)
    {
        let (plot_area, legend_area) = panel.split_horizontally(900);
        let (lo, hi) = range(lines.iter().flatten().copied());
        let mut chart = ChartBuilder::on(&plot_area)
            .caption(label, ("sans-serif", 18))
            .margin(10)
            .x_label_area_size(35)
            .y_label_area_size(70)
            .build_cartesian_2d(0.0..t_end, lo..hi)
            .map_err(|e| err(&e))?;
        chart
            .configure_mesh()
            .x_desc("t [s]")
            .x_label_formatter(&|v| tick(*v, t_end))
            .y_label_formatter(&|v| tick(*v, hi - lo))
            .draw()
            .map_err(|e| err(&e))?;
        for (i, line) in lines.iter().enumerate() {
            let (color, (dash, gap)) = style(i);
            let points = decimate(t, line, 1500);
            let stroke = color.stroke_width(1);
            if dash == 0 {
                chart.draw_series(LineSeries::new(points, stroke))
            } else {
                chart.draw_series(DashedLineSeries::new(points, dash, gap, stroke))
            }
            .map_err(|e| err(&e))?;
        }
        legend(&legend_area, &names).map_err(|e| err(&e))?;
    }
    root.present().map_err(|e| err(&e))
}

/// The legend of one panel in its own area: a sample of each trace's colour and dash, then its
/// name; past [`LEGEND_ROWS`] entries, how many more there are.
fn legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    names: &[String],
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let font = ("sans-serif", 13).into_font();
    let shown = names.len().min(LEGEND_ROWS);
    for (i, name) in names.iter().take(shown).enumerate() {
        let y = 40 + 16 * i as i32;
        let (color, (dash, gap)) = style(i);
        let stroke = color.stroke_width(2);
        if dash == 0 {
            area.draw(&PathElement::new(vec![(6, y), (34, y)], stroke))?;
        } else {
            area.draw(&DashedPathElement::new(
                vec![(6, y), (34, y)],
                dash,
                gap,
                stroke,
            ))?;
        }
        area.draw(&Text::new(name.clone(), (40, y - 7), font.clone()))?;
    }
    if names.len() > shown {
        let y = 40 + 16 * shown as i32;
        area.draw(&Text::new(
            format!("… and {} more", names.len() - shown),
            (6, y - 7),
            font,
        ))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_in_engineering_notation() {
        assert_eq!(eng(0.0), "0");
        assert_eq!(eng(40.0), "40");
        assert_eq!(eng(0.00125), "1.25e-3");
        assert_eq!(eng(-2_500_000.0), "-2.5e6");
        assert_eq!(eng(0.1), "100e-3");
        assert_eq!(eng(123.456), "123");
        assert_eq!(eng(1234.0), "1.23e3");
        assert_eq!(eng(-0.0456), "-45.6e-3");
    }

    #[test]
    fn a_tick_within_rounding_of_zero_is_labelled_0() {
        assert_eq!(tick(-2.22e-16, 1.6), "0");
        assert_eq!(tick(-2.78e-17, 0.15), "0");
        assert_eq!(tick(2e-3, 0.15), "2e-3");
        assert_eq!(tick(-1e-12, 1e-6), "-1e-12");
    }

    #[test]
    fn every_trace_of_forty_has_its_own_look() {
        let looks: std::collections::HashSet<_> = (0..40)
            .map(|i| {
                let (c, d) = style(i);
                (c.0, c.1, c.2, d)
            })
            .collect();
        assert_eq!(looks.len(), 40);
    }
}
