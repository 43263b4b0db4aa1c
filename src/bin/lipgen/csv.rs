//! `lipgen simulate --csv FILE`: the stored trajectory as comma-separated values, one row per
//! stored sample, numbers at round-trip precision, a header naming each column (the estimates
//! by their field names, as the generated struct has them; a controller's plant by its spec
//! names).

use std::fmt::Write as _;
use std::path::Path;

/// The table as text: `header`, then one row per sample of `columns` (equal lengths).
fn table(header: &[String], columns: &[&[f64]]) -> String {
    let mut s = header.join(",");
    s.push('\n');
    let rows = columns.first().map_or(0, |c| c.len());
    for k in 0..rows {
        for (i, c) in columns.iter().enumerate() {
            if i > 0 {
                s.push(',');
            }
            let _ = write!(s, "{}", c[k]);
        }
        s.push('\n');
    }
    s
}

fn write(path: &Path, text: &str) -> Result<(), String> {
    std::fs::write(path, text).map_err(|e| format!("{}: {e}", path.display()))
}

/// A controller's run: t, e, u, V, each estimate, then the plant's columns ([`plant`]).
pub fn controller(
    run: &lac_verify::simulate::Run,
    fields: &[String],
    path: &Path,
) -> Result<(), String> {
    let mut header: Vec<String> = ["t", "e", "u", "V"].map(String::from).to_vec();
    header.extend(fields.iter().cloned());
    let (names, values) = plant(&run.plant, &header);
    header.extend(names);
    let mut columns: Vec<&[f64]> = vec![&run.t, &run.e, &run.u, &run.v];
    columns.extend(run.estimates.iter().map(Vec::as_slice));
    columns.extend(values.iter().map(Vec::as_slice));
    write(path, &table(&header, &columns))
}

/// The plant's columns of a controller's run: each state and each signal by its spec name
/// (`state_NAME` or `signal_NAME` when an earlier column has the name), then per `track s = r(t);`
/// line `s_ref`, r(t), and `s_err`, the tracking error s − r.
fn plant(run: &lac_verify::simulate::PlantRun, taken: &[String]) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut names: Vec<String> = Vec::new();
    let mut values: Vec<Vec<f64>> = Vec::new();
    let kinds = [
        ("state", &run.state_names, &run.states),
        ("signal", &run.signal_names, &run.signals),
    ];
    for (kind, kind_names, trajectories) in kinds {
        for (name, traj) in kind_names.iter().zip(trajectories) {
            let used = taken.contains(name) || names.contains(name);
            names.push(if used {
                format!("{kind}_{name}")
            } else {
                name.clone()
            });
            values.push(traj.clone());
        }
    }
    for (k, &s) in run.tracked.iter().enumerate() {
        let state = &run.state_names[s];
        names.push(format!("{state}_ref"));
        values.push(run.references[k].clone());
        names.push(format!("{state}_err"));
        values.push(run.tracking_error(k));
    }
    (names, values)
}

/// A robot's run: t, q̃_i and τ_i per joint, V and each estimate.
pub fn robot(
    run: &lac_verify::simulate::robot::Run,
    fields: &[String],
    path: &Path,
) -> Result<(), String> {
    let n = run.error.first().map_or(0, Vec::len);
    let per_joint =
        |rows: &[Vec<f64>], i: usize| -> Vec<f64> { rows.iter().map(|r| r[i]).collect() };
    let errors: Vec<Vec<f64>> = (0..n).map(|i| per_joint(&run.error, i)).collect();
    let torques: Vec<Vec<f64>> = (0..n).map(|i| per_joint(&run.torque, i)).collect();
    let mut header = vec!["t".to_string()];
    header.extend((1..=n).map(|i| format!("q_err{i}")));
    header.extend((1..=n).map(|i| format!("tau{i}")));
    header.push("V".into());
    header.extend(fields.iter().cloned());
    let mut columns: Vec<&[f64]> = vec![&run.t];
    columns.extend(errors.iter().map(Vec::as_slice));
    columns.extend(torques.iter().map(Vec::as_slice));
    columns.push(&run.v);
    columns.extend(run.estimates.iter().map(Vec::as_slice));
    write(path, &table(&header, &columns))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_table_is_a_header_and_a_row_per_sample() {
        let (a, b) = ([0.0, 0.5], [1.0, 0.1 + 0.2]);
        assert_eq!(
            table(&["t".into(), "x".into()], &[&a, &b]),
            "t,x\n0,1\n0.5,0.30000000000000004\n"
        );
    }
}
