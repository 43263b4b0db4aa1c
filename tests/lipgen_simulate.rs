//! `lipgen simulate` on options that cannot work and on loops that diverge: a command-line
//! error (exit 64) or a summary that says where the loop diverged, never a panic, a hang, or
//! inf/NaN printed as a number; and on a long run, its progress when asked for.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::{Duration, Instant};

use lac_generator::diag::short;

const SHAFT: &str = "generated/specs/stribeck_53.lac";

fn lipgen(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_lipgen"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("lipgen runs")
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn text(out: &Output) -> (String, String) {
    (
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// Simulates the shaft with `args`; asserts a command-line error (64) that says `why`, fast.
fn rejected(args: &[&str], why: &str) {
    let start = Instant::now();
    let mut all = vec!["simulate", SHAFT];
    all.extend(args);
    let out = lipgen(&all);
    let (stdout, stderr) = text(&out);
    assert_eq!(out.status.code(), Some(64), "{args:?}:\n{stdout}\n{stderr}");
    assert!(stderr.contains(why), "{args:?}: {stderr}");
    assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
    assert!(
        start.elapsed() < Duration::from_secs(20),
        "{args:?} took {:?}",
        start.elapsed()
    );
}

/// No `inf` or `NaN` printed as a number.
fn assert_no_non_finite(report: &str) {
    for word in report.split(|c: char| !(c.is_alphanumeric() || c == '-')) {
        assert!(
            !["inf", "-inf", "NaN", "nan"].contains(&word),
            "`{word}` printed:\n{report}"
        );
    }
}

#[test]
fn a_time_and_sample_time_that_give_no_sample_are_rejected() {
    rejected(
        &["--time", "1e-9"],
        "gives no sample: the time must be at least dt/2",
    );
    rejected(&["--dt", "1e9"], "gives no sample");
}

#[test]
fn runs_of_more_than_1e8_samples_are_rejected_at_once() {
    rejected(&["--dt", "1e-300"], "more than the limit of 10^8");
    rejected(&["--time", "1e12"], "more than the limit of 10^8");
}

#[test]
fn durations_must_be_finite_and_positive() {
    for (opt, v) in [
        ("--time", "0"),
        ("--time", "-1"),
        ("--time", "inf"),
        ("--time", "NaN"),
        ("--dt", "0"),
        ("--dt", "-1e-3"),
    ] {
        // `--time=-1`: a separate `-1` would be read as an option.
        rejected(&[&format!("{opt}={v}")], "must be a finite number > 0");
    }
}

#[test]
fn theta_names_are_unique_known_and_within_their_declared_sign() {
    rejected(&["--theta", "w=1,w=2"], "`w` is given twice");
    rejected(
        &["--theta", "w=-1000"],
        "the spec declares w ≥ 0; give a value in that range",
    );
    rejected(&["--theta", "w=inf"], "the value must be a finite number");
    rejected(&["--theta", "k=1"], "`k` is not a parameter of the spec");
    rejected(&["--theta", "w"], "expected name=value");
    // A parameter of any sign takes a negative value.
    let out = lipgen(&["simulate", SHAFT, "--theta", "fv=-0.1", "--time", "0.1"]);
    assert!(out.status.success(), "{:?}", text(&out));
}

/// With `w in [0, 100]` (the paper's w = 28 inside), a true w above 100 or at an open end is
/// refused; one inside simulates.
#[test]
fn theta_values_stay_within_a_declared_range() {
    let dir = temp_dir("theta_range");
    let spec = std::fs::read_to_string(SHAFT)
        .unwrap()
        .replace("w >= 0;", "w in [0, 100];")
        .replace("fs >= 0,", "0 < fs <= 10,");
    let path = dir.join("shaft.lac");
    std::fs::write(&path, spec).unwrap();
    let path = path.to_str().unwrap();
    for (value, why) in [
        ("w=101", "the spec declares 0 ≤ w ≤ 100"),
        ("fs=0", "the spec declares 0 < fs ≤ 10"),
    ] {
        let out = lipgen(&["simulate", path, "--theta", value, "--time", "0.1"]);
        let (stdout, stderr) = text(&out);
        assert_eq!(out.status.code(), Some(64), "{value}:\n{stdout}\n{stderr}");
        assert!(stderr.contains(why), "{value}: {stderr}");
    }
    let out = lipgen(&["simulate", path, "--theta", "w=99", "--time", "0.1"]);
    assert!(out.status.success(), "{:?}", text(&out));
}

#[test]
fn a_loop_that_overflows_at_once_says_so_without_printing_inf() {
    let out = lipgen(&["simulate", SHAFT, "--theta", "w=1e300", "--time", "1"]);
    let (stdout, stderr) = text(&out);
    assert!(out.status.success(), "{stdout}\n{stderr}");
    assert!(
        stdout.contains("the loop diverged at t = 0.000000 s: V became infinite or not a number"),
        "{stdout}"
    );
    assert!(stdout.contains("w = 1.0000e300"), "{stdout}");
    assert_no_non_finite(&stdout);
}

#[test]
fn a_loop_that_diverges_later_says_when_and_reports_only_what_came_before() {
    let dir = temp_dir("lipgen-simulate-diverges");
    let plot = dir.join("diverged.svg");
    let out = lipgen(&[
        "simulate",
        SHAFT,
        "--dt",
        "0.5",
        "--plot",
        plot.to_str().unwrap(),
    ]);
    let (stdout, stderr) = text(&out);
    assert!(out.status.success(), "{stdout}\n{stderr}");
    assert!(
        stdout.contains(
            "the loop diverged at t = 8.000000 s: the plant's state became infinite or not a number"
        ),
        "{stdout}"
    );
    assert!(stdout.contains("after 16 finite samples"), "{stdout}");
    assert!(!stdout.contains("last quarter"), "{stdout}");
    assert!(
        stdout.contains("estimates at the last finite sample"),
        "{stdout}"
    );
    assert_no_non_finite(&stdout);
    assert!(plot.exists());
}

#[test]
fn a_run_of_two_samples_reports_finite_numbers() {
    let out = lipgen(&["simulate", SHAFT, "--time", "0.0015"]);
    let (stdout, stderr) = text(&out);
    assert!(out.status.success(), "{stdout}\n{stderr}");
    assert!(stdout.contains("2 samples"), "{stdout}");
    assert!(
        stdout.contains("max |e| over the last quarter = 9.9973e-1"),
        "{stdout}"
    );
    assert_no_non_finite(&stdout);
}

/// A run of 40 000 samples (over a second in a debug build) with `--progress always`: a line
/// on standard error at each tenth, the summary on standard output exactly as without progress;
/// and without `--progress`, into a pipe, no progress at all.
#[test]
fn a_long_run_shows_progress_when_asked_and_still_completes_with_its_summary() {
    let args = ["simulate", SHAFT, "--time", "40"];
    let with = lipgen(&[&args[..], &["--progress", "always"]].concat());
    let without = lipgen(&args);
    let (stdout, stderr) = text(&with);
    assert!(with.status.success(), "{stdout}\n{stderr}");
    assert!(without.status.success(), "{:?}", text(&without));
    let lines: Vec<&str> = stderr.lines().collect();
    let want: Vec<String> = (1..=10)
        .map(|k| {
            format!(
                "    simulating: t = {}.0000 s of 40 s ({}%), {} of 40000 samples, ",
                4 * k,
                10 * k,
                4000 * k
            )
        })
        .collect();
    assert_eq!(lines.len(), 10, "{stderr}");
    for (line, want) in lines.iter().zip(&want) {
        assert!(
            line.starts_with(want.as_str()),
            "{line:?}, expected {want:?}…"
        );
        assert!(line.ends_with(" s"), "{line:?}");
    }
    // Standard output is the summary, the same with and without progress (but the time taken).
    let summary = |out: &Output| -> Vec<String> {
        String::from_utf8_lossy(&out.stdout)
            .lines()
            .filter(|l| !l.contains("samples in"))
            .map(str::to_owned)
            .collect()
    };
    assert_eq!(summary(&with), summary(&without));
    assert!(stdout.contains("    40000 samples in "), "{stdout}");
    for line in [
        "    e(0) = 1.0000, max |e| over the last quarter = 4.9994e-2",
        "    e entered |e| ≤ ε = 0.05 at t = 3.377 s",
        "    V: 5.2380e5 → 5.2368e5, largest rise between samples 1.16e-10",
        "    estimates at the end: fv̂ = 0.0585, α̂_stribeck = 0.0197, θ̂_stribeck = 3.4504",
    ] {
        assert!(
            stdout.lines().any(|l| l == line),
            "{line:?} missing:\n{stdout}"
        );
    }
    assert_no_non_finite(&stdout);
    // Not asked, into a pipe: nothing on standard error.
    assert_eq!(text(&without).1, "");
}

#[test]
fn progress_takes_auto_always_or_never() {
    let out = lipgen(&["simulate", SHAFT, "--time", "0.01", "--progress", "never"]);
    assert!(out.status.success(), "{:?}", text(&out));
    assert_eq!(text(&out).1, "");
    rejected(&["--progress", "sometimes"], "invalid value 'sometimes'");
}

#[test]
fn a_controller_with_a_signal_named_robot_simulates_as_a_controller() {
    let dir = temp_dir("lipgen-simulate-robot-signal");
    let spec = dir.join("robot_signal.lac");
    std::fs::write(
        &spec,
        "/// A first-order plant whose one signal is called `robot`.
pub controller Arm {
    signals robot;
    error e: rate 1, known 0;
    params a;
    linear a * robot;
    law sign;
    plant {
        states x = 1;
        der(x) = -x + a * x + u;
        signal robot = x;
        error = x;
        theta a = 0.5;
    }
}
",
    )
    .unwrap();
    let out = lipgen(&["simulate", spec.to_str().unwrap(), "--time", "1"]);
    let (stdout, stderr) = text(&out);
    assert!(out.status.success(), "{stdout}\n{stderr}");
    assert!(stdout.contains("simulating `Arm`"), "{stdout}");
}

#[test]
fn a_spec_that_is_not_utf8_is_located_by_every_command() {
    let dir = temp_dir("lipgen-simulate-utf8");
    let spec = dir.join("latin1.lac");
    let mut bytes = std::fs::read(Path::new(env!("CARGO_MANIFEST_DIR")).join(SHAFT)).unwrap();
    // A Latin-1 `é` after `signals v` on line 6 (column 14).
    let at = bytes.windows(9).position(|w| w == b"signals v").unwrap() + 9;
    bytes.insert(at, 0xE9);
    std::fs::write(&spec, bytes).unwrap();
    let path = spec.to_str().unwrap();
    for cmd in ["check", "generate", "verify", "simulate"] {
        let out = lipgen(&[cmd, path]);
        let (_, stderr) = text(&out);
        assert_eq!(out.status.code(), Some(1), "{cmd}: {stderr}");
        assert!(
            short(&stderr).contains(&format!(
                "{path}:6:14: error: the spec is not UTF-8 text: byte 0xe9"
            )),
            "{cmd}: {stderr}"
        );
    }
}

/// Sensor realism: noise and quantisation of what the controller measures. The summary says
/// so; the shaft still enters its band, and the error stays within twice it late in the run.
#[test]
fn a_noisy_quantised_sensor_is_simulated_and_reported() {
    let out = lipgen(&[
        "simulate",
        SHAFT,
        "--noise",
        "0.01",
        "--quantize",
        "0.001",
        "--time",
        "20",
    ]);
    let (stdout, stderr) = text(&out);
    assert!(out.status.success(), "{stdout}\n{stderr}");
    assert!(
        stdout.contains("sensor noise ±0.01, quantised to 0.001"),
        "{stdout}"
    );
    assert!(stdout.contains("e entered |e| ≤ ε = 0.05"), "{stdout}");
    let late: f64 = stdout
        .split("max |e| over the last quarter = ")
        .nth(1)
        .and_then(|r| r.split_whitespace().next())
        .and_then(|v| v.parse().ok())
        .expect("the late error");
    assert!(late < 0.1, "late |e| {late}");
    rejected(&["--noise=-1"], "must be a finite number ≥ 0");
    rejected(&["--quantize", "inf"], "must be a finite number ≥ 0");
}

/// Parses `max |q̃1| = 7.9e-3` (the first one) out of a robot summary.
fn max_error(stdout: &str, joint: usize) -> f64 {
    let key = format!("max |q̃{joint}| = ");
    let at = stdout
        .find(&key)
        .unwrap_or_else(|| panic!("no {key} in\n{stdout}"))
        + key.len();
    let end = stdout[at..].find(',').expect("a comma after the number") + at;
    stdout[at..end].parse().expect("a number")
}

#[test]
fn a_robot_spec_simulates_through_its_ir_and_tracks() {
    let dir = temp_dir("robot_simulate");
    let svg = dir.join("arm.svg");
    let out = lipgen(&[
        "simulate",
        "generated/specs/arm2_95.lac",
        "--dt",
        "0.0001",
        "--time",
        "10",
        "--plot",
        svg.to_str().unwrap(),
    ]);
    let (stdout, stderr) = text(&out);
    assert_eq!(out.status.code(), Some(0), "{stdout}\n{stderr}");
    assert!(stdout.contains("`Arm2Smooth` (2 joints)"), "{stdout}");
    // (95) with ε = 0.05 and Λ = 5: over the last 5 s |q̃| stays near ε/Λ = 0.01.
    for joint in [1, 2] {
        let e = max_error(&stdout, joint);
        assert!(
            e > 0.0 && e < 0.02,
            "joint {joint}: max |q̃| = {e}\n{stdout}"
        );
    }
    let figure = std::fs::read_to_string(&svg).expect("the figure is written");
    assert!(
        figure.contains("tracking error") && figure.contains("τ2"),
        "{figure:.300}"
    );
}

#[test]
fn a_robot_spec_at_a_period_it_does_not_tolerate_says_where_it_diverged_and_what_to_run() {
    let out = lipgen(&[
        "simulate",
        "generated/specs/arm2_95.lac",
        "--dt",
        "0.001",
        "--time",
        "4",
    ]);
    let (stdout, stderr) = text(&out);
    assert_eq!(out.status.code(), Some(0), "{stdout}\n{stderr}");
    assert!(
        stdout.contains("the loop diverged at t = 1.893 s"),
        "{stdout}"
    );
    assert!(
        stdout.contains("lipgen verify generated/specs/arm2_95.lac --dt 0.001"),
        "{stdout}"
    );
    assert!(
        !stdout.contains("NaN") && !stdout.contains("= inf"),
        "{stdout}"
    );
}

#[test]
fn a_plant_without_a_true_value_is_a_located_usage_error_before_anything_runs() {
    let dir = temp_dir("lipgen-simulate-no-truth");
    let source = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join(SHAFT))
        .unwrap()
        .replace(
            "theta fc = 0.49, fs = 3.5, fv = 0.15, w = 1 / 0.189^2;",
            "theta fc = 0.49, fs = 3.5, w = 1 / 0.189^2;",
        );
    assert!(!source.contains("fv = 0.15"), "the truth of fv is gone");
    let spec = dir.join("shaft.lac");
    std::fs::write(&spec, &source).unwrap();
    let out = lipgen(&["simulate", spec.to_str().unwrap()]);
    let (stdout, stderr) = text(&out);
    assert_eq!(out.status.code(), Some(64), "{stdout}{stderr}");
    assert!(stdout.is_empty(), "nothing simulated or printed: {stdout}");
    assert!(
        stderr.contains("shaft.lac:13:5: the plant gives no true value for `fv`: add it to the plant's `theta` item, or run with --theta fv=…"),
        "{stderr}"
    );
    let out = lipgen(&[
        "simulate",
        spec.to_str().unwrap(),
        "--theta",
        "fv=0.15",
        "--time",
        "1",
    ]);
    assert!(out.status.success(), "{}", text(&out).1);
}

#[test]
fn e_that_does_not_enter_its_band_is_told_how_near_it_came() {
    // The shaft's e enters |e| ≤ 0.05 at t ≈ 3.4 s: by 2 s it has not.
    let out = lipgen(&["simulate", SHAFT, "--time", "2"]);
    let (stdout, stderr) = text(&out);
    assert!(out.status.success(), "{stderr}");
    let line = stdout
        .lines()
        .find(|l| l.contains("e did not enter |e| ≤ ε = 0.05: the closest was |e| = "))
        .unwrap_or_else(|| panic!("{stdout}"));
    let number = |after: &str, before: &str| -> f64 {
        let rest = &line[line.find(after).unwrap() + after.len()..];
        rest[..rest.find(before).unwrap()].parse().unwrap()
    };
    let (closest, t, above) = (
        number("|e| = ", " at"),
        number("at t = ", " s,"),
        number(" s, ", " above"),
    );
    assert!(closest > 0.05 && (0.0..=2.0).contains(&t), "{line}");
    assert!((above - (closest - 0.05)).abs() <= 1e-3 * above, "{line}");
}

#[test]
fn csv_writes_the_stored_trajectory_with_a_header() {
    let dir = temp_dir("lipgen-simulate-csv");
    let path = dir.join("shaft.csv");
    let out = lipgen(&[
        "simulate",
        SHAFT,
        "--time",
        "1",
        "--csv",
        path.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", text(&out).1);
    let csv = std::fs::read_to_string(&path).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next(),
        Some("t,e,u,V,fv_hat,stribeck_alpha_hat,stribeck_theta_hat,x,xd,v")
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    // 1 s at 1 ms: every sample is stored.
    assert_eq!(rows.len(), 1000);
    assert!(
        rows.iter()
            .all(|r| r.len() == 10 && r.iter().all(|v| v.is_finite()))
    );
    assert_eq!(
        (rows[0][0], rows[0][1]),
        (0.0, 1.0),
        "t = 0, e(0) = 1 from the plant"
    );
    assert!(rows.windows(2).all(|w| w[1][0] > w[0][0]), "t increases");
    // The plant's columns: e = x + ẋ and v = ẋ of its block, from the stored states.
    assert!(
        rows.iter()
            .all(|r| (r[1] - (r[7] + r[8])).abs() <= 1e-12 && r[9] == r[8]),
        "e and v from x and xd"
    );
    // V never rises by more than the run's own bound between samples.
    assert!(rows.windows(2).all(|w| w[1][3] <= w[0][3] + 1e-6));
    // A robot run: q̃ and τ per joint, then V and the estimates.
    let arm = dir.join("arm.csv");
    let out = lipgen(&[
        "simulate",
        "generated/specs/arm2_95.lac",
        "--time",
        "0.01",
        "--dt",
        "0.0001",
        "--csv",
        arm.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", text(&out).1);
    let csv = std::fs::read_to_string(&arm).unwrap();
    assert!(
        csv.starts_with("t,q_err1,q_err2,tau1,tau2,V,a1_hat,"),
        "{csv}"
    );
    assert_eq!(csv.lines().count(), 101, "a header and 100 samples");
}

#[test]
fn x0_sets_the_initial_state_by_name() {
    let dir = temp_dir("lipgen-simulate-x0");
    let path = dir.join("shaft.csv");
    let out = lipgen(&[
        "simulate",
        SHAFT,
        "--time",
        "0.01",
        "--x0",
        "x=0.3,xd=0.1",
        "--csv",
        path.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", text(&out).1);
    let (stdout, _) = text(&out);
    // e = x + ẋ (the spec's plant): 0.3 + 0.1.
    assert!(stdout.contains("e(0) = 0.4000"), "{stdout}");
    let csv = std::fs::read_to_string(&path).unwrap();
    let first: Vec<f64> = csv
        .lines()
        .nth(1)
        .unwrap()
        .split(',')
        .map(|x| x.parse().unwrap())
        .collect();
    assert!((first[1] - 0.4).abs() < 1e-12, "{first:?}");
    for (bad, says) in [
        ("y=1", "`y` is not a state; the states are x, xd"),
        ("x=1,x=2", "`x` is given twice"),
        ("x=inf", "must be a finite number"),
        ("x", "expected name=value"),
    ] {
        let out = lipgen(&["simulate", SHAFT, "--x0", bad]);
        let (_, stderr) = text(&out);
        assert_eq!(out.status.code(), Some(64), "{bad}: {stderr}");
        assert!(stderr.contains(says), "{bad}: {stderr}");
    }
    // A robot: q and q̇ by joint.
    let arm = dir.join("arm.csv");
    let out = lipgen(&[
        "simulate",
        "generated/specs/arm2_95.lac",
        "--time",
        "0.001",
        "--dt",
        "0.0001",
        "--x0",
        "q1=0.2,dq2=-0.1",
        "--csv",
        arm.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", text(&out).1);
    let csv = std::fs::read_to_string(&arm).unwrap();
    assert!(csv.lines().nth(1).unwrap().starts_with("0,0.2,0,"), "{csv}");
}

/// The first data row of `path`'s CSV, by column name.
fn first_row(path: &Path) -> std::collections::BTreeMap<String, f64> {
    let csv = std::fs::read_to_string(path).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let row = lines.next().unwrap().split(',').map(|x| x.parse().unwrap());
    header.into_iter().map(String::from).zip(row).collect()
}

#[test]
fn an_initial_estimate_outside_its_box_starts_projected_at_t_0() {
    let dir = temp_dir("lipgen-simulate-init-box");
    // F̂_v's box is fv's range [0, 0.5]; its init 2 lies outside it.
    let spec = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join(SHAFT))
        .unwrap()
        .replace("fv, w >= 0;", "fv in [0, 0.5] init 2, w >= 0;");
    assert!(spec.contains("init 2"));
    let boxed = dir.join("boxed.lac");
    std::fs::write(&boxed, spec).unwrap();
    let run = |spec: &Path, csv: &str| {
        let path = dir.join(csv);
        let out = lipgen(&[
            "simulate",
            spec.to_str().unwrap(),
            "--time",
            "0.01",
            "--csv",
            path.to_str().unwrap(),
        ]);
        assert!(out.status.success(), "{}", text(&out).1);
        path
    };
    let boxed_csv = run(&boxed, "boxed.csv");
    let row = first_row(&boxed_csv);
    assert_eq!(row["t"], 0.0);
    assert_eq!(
        row["fv_hat"], 0.5,
        "the t = 0 row shows the projected start"
    );
    // V(0) uses it too: against the shaft's start F̂_v = 0 (true F_v = 0.15, γ = 1) V differs
    // by ((0.15 − 0.5)² − 0.15²)/2 = 0.05 and by nothing else.
    let shaft = first_row(&run(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join(SHAFT),
        "shaft.csv",
    ));
    assert!(
        (row["V"] - shaft["V"] - 0.05).abs() < 1e-9,
        "V(0) = {} against the shaft's {}",
        row["V"],
        shaft["V"]
    );
    let all = std::fs::read_to_string(&boxed_csv).unwrap();
    assert!(
        all.lines()
            .skip(1)
            .all(|l| (0.0..=0.5).contains(&l.split(',').nth(4).unwrap().parse::<f64>().unwrap())),
        "F̂_v stays in its box"
    );
    // The emitted controller starts there too.
    let rust = dir.join("boxed.rs");
    let out = lipgen(&[
        "generate",
        boxed.to_str().unwrap(),
        "-o",
        rust.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", text(&out).1);
    let code = std::fs::read_to_string(&rust).unwrap();
    assert!(
        code.contains("fv_hat: 0.5,") && !code.contains("fv_hat: 2"),
        "{code}"
    );
}

/// Every controller spec of the repository that has a plant block with its true θ, and the
/// shaft with an `init` outside its box.
fn simulated_controller_specs(dir: &Path) -> Vec<(PathBuf, lac_generator::Compiled)> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let boxed = dir.join("boxed.lac");
    let shaft = std::fs::read_to_string(root.join(SHAFT)).unwrap();
    std::fs::write(
        &boxed,
        shaft.replace("fv, w >= 0;", "fv in [0, 0.5] init 2, w >= 0;"),
    )
    .unwrap();
    let mut paths = vec![boxed];
    for folder in [
        "examples/tracking",
        "examples/motor-buildrs/specs",
        "generated/specs",
        "tests/specs",
        "verify/tests/specs",
    ] {
        for entry in std::fs::read_dir(root.join(folder)).unwrap() {
            paths.push(entry.unwrap().path());
        }
    }
    paths.sort();
    paths
        .into_iter()
        .filter(|p| p.extension().is_some_and(|e| e == "lac"))
        .filter_map(|p| {
            let source = std::fs::read_to_string(&p).ok()?;
            let c = lac_generator::compile_str("spec.lac", &source).ok()?;
            let plant = c.model.plant.as_ref()?;
            plant.theta.iter().all(|v| !v.is_nan()).then_some((p, c))
        })
        .collect()
}

#[test]
fn no_estimate_of_any_controller_spec_is_outside_its_box_at_t_0() {
    let dir = temp_dir("lipgen-simulate-t0-boxes");
    let specs = simulated_controller_specs(&dir);
    // The boxed shaft, the shaft, the tutorial, the unknown-bound spec and the verifier's three.
    let paths: Vec<_> = specs.iter().map(|(p, _)| p.display().to_string()).collect();
    assert_eq!(specs.len(), 7, "{paths:?}");
    for (spec, c) in &specs {
        let csv = dir.join("run.csv");
        let out = lipgen(&[
            "simulate",
            spec.to_str().unwrap(),
            "--time",
            "0.002",
            "--csv",
            csv.to_str().unwrap(),
        ]);
        assert!(out.status.success(), "{}: {}", spec.display(), text(&out).1);
        let row = first_row(&csv);
        assert_eq!(row["t"], 0.0);
        for (est, &(lo, hi)) in c.law.estimates.iter().zip(&c.law.projection) {
            let v = row[&est.field];
            let (lo, hi) = (lo.unwrap_or(f64::NEG_INFINITY), hi.unwrap_or(f64::INFINITY));
            assert!(
                (lo..=hi).contains(&v),
                "{}: {} = {v} at t = 0, outside [{lo}, {hi}]",
                spec.display(),
                est.field
            );
        }
    }
}
