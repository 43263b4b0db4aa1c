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

/// The guide's firmware loop: the `c` block after "**The firmware loop.**".
fn firmware_loop() -> &'static str {
    let guide = include_str!("../docs/guide.md");
    let start = guide
        .find("**The firmware loop.**")
        .expect("the firmware loop");
    let block = &guide[start..];
    let open = block.find("```c\n").expect("its C block") + 5;
    let len = block[open..].find("```").expect("the block ends");
    &block[open..open + len]
}

/// The board the firmware loop runs on, simulated: the joint of the plant block at its `theta`
/// and start (filled in from the spec), the torque held over each 1 ms tick and integrated by
/// RK4 in 4 sub-steps; each sample's x, ẋ and u printed, and the run ended after `TICKS`.
const BOARD: &str = r#"#include <math.h>
#include <stdio.h>
#include <stdlib.h>

void control_loop(void);

static const double theta[4] = {THETA}; /* fc, fs, fv, w */
static double x[2] = {START};
static double u_held;
static long ticks;

/* ẋ, ẍ of the plant block: J·ẍ = u − F(ẋ, θ), 1/J = 20. */
static void rate(const double s[2], double u, double out[2])
{
    const double fc = theta[0], fs = theta[1], fv = theta[2], w = theta[3];
    const double v = s[1];
    const double sg = (v > 0) - (v < 0);
    const double g = exp(-v * v * w);
    out[0] = v;
    out[1] = 20.0 * (u - (fc * sg * (1.0 - g) + fs * sg * g + fv * v));
}

double read_angle(void) { return x[0]; }
double read_speed(void) { return x[1]; }

void write_torque(double u)
{
    u_held = u;
    printf("%.17g %.17g %.17g\n", x[0], x[1], u);
}

void wait_for_tick(void)
{
    const double h = 1e-3 / 4.0;
    if (ticks > 0) {
        for (int i = 0; i < 4; i++) {
            double k1[2], k2[2], k3[2], k4[2], s[2];
            rate(x, u_held, k1);
            for (int j = 0; j < 2; j++) s[j] = x[j] + 0.5 * h * k1[j];
            rate(s, u_held, k2);
            for (int j = 0; j < 2; j++) s[j] = x[j] + 0.5 * h * k2[j];
            rate(s, u_held, k3);
            for (int j = 0; j < 2; j++) s[j] = x[j] + h * k3[j];
            rate(s, u_held, k4);
            for (int j = 0; j < 2; j++) x[j] += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
        }
    }
    if (ticks == TICKS) exit(0);
    ticks++;
}

int main(void)
{
    control_loop();
    return 1;
}
"#;

/// One RK4 sub-step of the plant block's `der` lines, evaluated on the spec's IR.
fn plant_rk4(c: &lac_generator::Compiled, s: [f64; 2], u: f64, h: f64) -> [f64; 2] {
    let plant = c.model.plant.as_ref().unwrap();
    let rate = |s: [f64; 2]| -> [f64; 2] {
        let env = lac_generator::ir::eval::Env {
            states: &s,
            params: &plant.theta,
            input: u,
            ..Default::default()
        };
        let d = &plant.derivs;
        let g = &c.model.graph;
        [0, 1].map(|k| lac_generator::ir::eval::eval(g, d[k], &env))
    };
    let add = |a: [f64; 2], b: [f64; 2], f: f64| [a[0] + f * b[0], a[1] + f * b[1]];
    let k1 = rate(s);
    let k2 = rate(add(s, k1, h / 2.0));
    let k3 = rate(add(s, k2, h / 2.0));
    let k4 = rate(add(s, k3, h));
    [0, 1].map(|j| s[j] + h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]))
}

/// Builds the guide's firmware loop with the C generated from the spec and the simulated board
/// (`BOARD`), runs it for `ticks` samples, and returns each sample's (x, ẋ, u).
fn run_firmware(c: &lac_generator::Compiled, ticks: usize) -> Vec<[f64; 3]> {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("tracking-firmware");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let code = lac_generator::generate_c("joint.lac", SPEC, Default::default(), "")
        .unwrap_or_else(|d| panic!("{d}"));
    for (ext, text) in code.files() {
        std::fs::write(dir.join(format!("joint.{ext}")), text).unwrap();
    }
    let plant = c.model.plant.as_ref().unwrap();
    let list = |v: &[f64]| {
        v.iter()
            .map(|x| format!("{x:?}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let board = BOARD
        .replace("THETA", &list(&plant.theta))
        .replace("START", &list(&plant.init))
        .replace("TICKS", &ticks.to_string());
    std::fs::write(dir.join("board.c"), board).unwrap();
    std::fs::write(dir.join("loop.c"), firmware_loop()).unwrap();
    let exe = dir.join("firmware");
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".into());
    let built = std::process::Command::new(cc)
        .args([
            "-std=c99",
            "-pedantic",
            "-Wall",
            "-Wextra",
            "-Werror",
            "-O2",
        ])
        .args(["loop.c", "joint.c", "board.c", "-lm", "-o"])
        .arg(&exe)
        .current_dir(&dir)
        .output()
        .expect("cc runs");
    let stderr = String::from_utf8_lossy(&built.stderr);
    assert!(built.status.success(), "{stderr}");
    let run = std::process::Command::new(&exe).output().unwrap();
    assert!(run.status.success(), "the board's run ends with exit 0");
    String::from_utf8(run.stdout)
        .unwrap()
        .lines()
        .map(|l| {
            let v: Vec<f64> = l.split(' ').map(|x| x.parse().unwrap()).collect();
            [v[0], v[1], v[2]]
        })
        .collect()
}

#[test]
fn the_guide_firmware_loop_tracks_within_eps_over_lambda_on_a_simulated_joint() {
    let c = lac_generator::compile_str("joint.lac", SPEC).unwrap_or_else(|d| panic!("{d}"));
    let rows = run_firmware(&c, 20_000);
    assert_eq!(rows.len(), 20_000, "20 s of samples at 1 kHz");
    assert!(rows.iter().flatten().all(|v| v.is_finite()));
    // The board is the plant block: each tick is, to rounding, RK4 of its `der` lines on the
    // spec's IR from the sample before under the torque the loop sent.
    for (k, w) in rows.windows(2).enumerate() {
        let mut s = [w[0][0], w[0][1]];
        for _ in 0..4 {
            s = plant_rk4(&c, s, w[0][2], 1e-3 / 4.0);
        }
        let gap = (s[0] - w[1][0]).abs().max((s[1] - w[1][1]).abs());
        assert!(
            gap <= 1e-9,
            "tick {k}: the board's joint is {gap} off the plant block"
        );
    }
    // After the transient |x − r| stays within ε/λ = 0.05/5, the bound the guide states.
    let tracking: Vec<f64> = rows
        .iter()
        .enumerate()
        .map(|(k, r)| (r[0] - 0.5 * (2.0 * k as f64 * 1e-3).sin()).abs())
        .collect();
    let tail = tracking[1000..].iter().copied().fold(0.0, f64::max);
    println!("firmware loop: max |x − r| after 1 s = {tail:.3e} rad");
    assert!(tail <= 0.05 / 5.0, "max |x − r| after 1 s: {tail}");
    assert!(tracking[0] == 0.0 && tracking[100..].iter().any(|&d| d > 0.0));
    // And the board runs the loop that `lipgen simulate` does: the same x(t) and u(t).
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
    assert_eq!(run.stride, 1);
    let x_gap = (0..rows.len())
        .map(|k| (rows[k][0] - run.plant.states[0][k]).abs())
        .fold(0.0, f64::max);
    let u_gap = (0..rows.len())
        .map(|k| (rows[k][2] - run.u[k]).abs())
        .fold(0.0, f64::max);
    println!("firmware against the simulation: |Δx| ≤ {x_gap:.1e}, |Δu| ≤ {u_gap:.1e}");
    assert!(x_gap <= 1e-6 && u_gap <= 1e-3, "Δx {x_gap}, Δu {u_gap}");
}
