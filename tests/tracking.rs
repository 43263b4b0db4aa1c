//! The tracking tutorial (docs/guide.md, "Tracking a reference"): the guide shows the very spec
//! of `examples/tracking/joint.lac`, every bound it rests on is proved, and in closed loop on its
//! plant block e enters its boundary layer and stays there.

use lac_verify::simulate::{Setup, simulate};

const SPEC: &str = include_str!("../examples/tracking/joint.lac");

#[test]
fn the_guide_shows_the_tutorial_spec() {
    let guide = include_str!("../docs/guide.md");
    let start = guide.find("## Tracking a reference").expect("the tutorial");
    let block = &guide[start..];
    let open = block.find("```text\n").expect("the spec's block") + 8;
    let len = block[open..].find("```").expect("the block ends");
    assert_eq!(&block[open..open + len], SPEC);
}

#[test]
fn every_bound_of_the_tutorial_is_proved() {
    lac_verify::prove(SPEC).assert_all_proved();
}

#[test]
fn the_tutorial_loop_tracks_its_reference() {
    let c = lac_generator::compile_str("joint.lac", SPEC).unwrap_or_else(|d| panic!("{d}"));
    let plant = c.model.plant.as_ref().unwrap();
    let setup = Setup {
        theta: plant.theta.clone(),
        dt: 1e-3,
        t_end: 20.0,
        substeps: 4,
        sensor: Default::default(),
        eps: None,
        init: None,
    };
    let run = simulate(&c, &setup).unwrap();
    assert!(run.diverged.is_none());
    let eps = run.eps.unwrap();
    let entered = run.entered().expect("e enters its band");
    assert!(entered < 1.0, "e enters |e| ≤ ε at {entered} s");
    let tail = run.tail_error();
    assert!(tail <= 1.05 * eps, "max |e| over the last quarter: {tail}");
}

/// `lipgen simulate` of the tutorial with a CSV and a figure into a scratch directory; the CSV
/// as its header and rows.
fn simulated_csv() -> (Vec<String>, Vec<Vec<f64>>, String) {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("tracking-csv");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let (csv, svg) = (dir.join("joint.csv"), dir.join("joint.svg"));
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_lipgen"))
        .args(["simulate", "examples/tracking/joint.lac"])
        .args([
            "--csv",
            csv.to_str().unwrap(),
            "--plot",
            svg.to_str().unwrap(),
        ])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("lipgen runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    (header, rows, std::fs::read_to_string(&svg).unwrap())
}

#[test]
fn the_csv_has_the_plant_the_reference_and_the_tracking_error() {
    // The documented command (docs/guide.md), into a scratch directory.
    let (header, rows, figure) = simulated_csv();
    assert_eq!(
        header.join(","),
        "t,e,u,V,fv_hat,stribeck_alpha_hat,stribeck_theta_hat,x,xd,v,rd,rdd,x_ref,x_err"
    );
    assert_eq!(rows.len(), 20_000, "20 s at 1 ms, every sample stored");
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let [t, e, x, xd, v, rd, rdd, r, err] =
        ["t", "e", "x", "xd", "v", "rd", "rdd", "x_ref", "x_err"].map(col);
    for row in &rows {
        let time = row[t];
        // The reference and its derivatives, computed here from t alone.
        let want = [
            (r, 0.5 * (2.0 * time).sin()),
            (rd, (2.0 * time).cos()),
            (rdd, -2.0 * (2.0 * time).sin()),
            (v, row[xd]),
            (err, row[x] - 0.5 * (2.0 * time).sin()),
            // e of the plant block, from the stored states: (ẋ − ṙ) + 5·(x − r).
            (
                e,
                (row[xd] - (2.0 * time).cos()) + 5.0 * (row[x] - 0.5 * (2.0 * time).sin()),
            ),
        ];
        for (c, w) in want {
            assert!(
                (row[c] - w).abs() <= 1e-12,
                "{} at t = {time}: {} against {w}",
                header[c],
                row[c]
            );
        }
    }
    assert_eq!((rows[0][x], rows[0][xd]), (0.0, 0.0), "the plant's start");
    // x follows r: e is in its band from 0.164 s, so once the filter x̃' = −λ·x̃ + e has
    // forgotten its start |x − r| is within ε/λ = 0.01 rad (measured 3.7e-3 rad after 1 s).
    let tail = rows[1000..]
        .iter()
        .map(|r| r[err].abs())
        .fold(0.0, f64::max);
    assert!(tail <= 0.01, "max |x − r| after 1 s: {tail}");
    for panel in [
        "plant states and references",
        "tracking error s − r",
        "x_ref",
    ] {
        assert!(figure.contains(panel), "the figure has no `{panel}`");
    }
}
