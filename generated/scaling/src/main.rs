//! The scaling benchmark's driver: one command measures everything and writes the results.
//!
//! ```sh
//! cargo run --release --manifest-path generated/scaling/Cargo.toml [-- OPTIONS] [-- CRITERION…]
//! ```
//!
//! 1. builds `lipgen` (`cargo build --release --features cli --bin lipgen` in the repository);
//! 2. per arm of `lac_scaling::ROBOTS`: times `lipgen generate SPEC -o FILE` (`--repeats` runs,
//!    the median kept), measures the Rust's bytes, the temporaries of its `step` and, with
//!    `lipgen generate --lang c`, the C's bytes (header and source);
//! 3. runs the criterion benchmark `benches/step.rs` (`cargo bench --bench step`, the
//!    arguments after a second `--` passed to criterion), unless `--no-bench`, and reads its
//!    results: the median per step (criterion's estimate) and the fastest sample per step (the
//!    statistic Pinocchio's table calls "fastest");
//! 4. reads Pinocchio's times (`generated/robots/pinocchio_bench/timings.json`, variant `O3`:
//!    header-only, portable x86-64, the counterpart of a `cargo bench` without
//!    `-C target-cpu=native`);
//! 5. fits time ∝ nᵏ by least squares on log-log over the synthetic chains;
//! 6. writes `generated/scaling/results.json` and `docs/scaling.svg`, and prints the table of
//!    docs/performance.md.
//!
//! Options: `--repeats N` (generation runs per arm, default 5; an arm whose first run takes
//! longer than [`SLOW_S`] is run once), `--no-bench` (use criterion's last results), `--help`.

use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode, Stdio};
use std::time::{Instant, SystemTime};

use lac_scaling::{ROBOTS, Robot, SAMPLES, increments, loglog_fit};
use plotters::prelude::*;
use serde_json::{Value, json};

type Result<T> = std::result::Result<T, String>;

/// The Pinocchio variant set beside the emitted Rust.
const VARIANT: &str = "O3";

/// A first `lipgen generate` longer than this (s) is not repeated.
const SLOW_S: f64 = 30.0;

const USAGE: &str = "usage: scaling [--repeats N] [--no-bench] [-- CRITERION_ARGS…]";

struct Args {
    repeats: usize,
    bench: bool,
    criterion: Vec<String>,
}

fn parse_args(mut it: impl Iterator<Item = String>) -> Result<Option<Args>> {
    let mut args = Args {
        repeats: 5,
        bench: true,
        criterion: Vec::new(),
    };
    while let Some(a) = it.next() {
        match a.as_str() {
            "--repeats" => {
                let v = it.next().ok_or("--repeats needs a number")?;
                args.repeats = match v.parse() {
                    Ok(r) if (1..=100).contains(&r) => r,
                    _ => return Err(format!("--repeats {v}: give a whole number from 1 to 100")),
                };
            }
            "--no-bench" => args.bench = false,
            "--help" | "-h" => return Ok(None),
            "--" => args.criterion.extend(it.by_ref()),
            other => return Err(format!("unknown argument `{other}`")),
        }
    }
    Ok(Some(args))
}

fn main() -> ExitCode {
    let args = match parse_args(std::env::args().skip(1)) {
        Ok(Some(a)) => a,
        Ok(None) => {
            println!("{USAGE}");
            return ExitCode::SUCCESS;
        }
        Err(e) => {
            eprintln!("scaling: {e}\n{USAGE}");
            return ExitCode::from(64);
        }
    };
    match run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("scaling: {e}");
            ExitCode::FAILURE
        }
    }
}

/// What one arm measured.
struct Measured {
    robot: Robot,
    estimates: Option<usize>,
    generate_s: Vec<f64>,
    generate_c_s: f64,
    rust_bytes: usize,
    c_bytes: usize,
    step_temporaries: Option<usize>,
    step_ns: Option<(f64, f64)>,
    pinocchio: Option<Pinocchio>,
}

/// Pinocchio's ns per call, (fastest, median).
#[derive(Clone, Copy)]
struct Pinocchio {
    rnea: (f64, f64),
    regressor: (f64, f64),
}

fn run(args: &Args) -> Result<()> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .canonicalize()
        .map_err(|e| format!("the repository's root: {e}"))?;
    let crate_dir = root.join("generated/scaling");
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let load_before = load_average();
    let started = SystemTime::now();

    eprintln!("== building lipgen (release)");
    let lipgen = build_lipgen(&cargo, &root)?;

    let scratch = std::env::temp_dir().join(format!("lac-scaling-{}", std::process::id()));
    std::fs::create_dir_all(&scratch).map_err(|e| format!("{}: {e}", scratch.display()))?;
    let pinocchio = read_pinocchio(&root)?;
    let mut measured = Vec::new();
    for robot in ROBOTS {
        eprintln!("== {}: lipgen generate ×{}", robot.stem, args.repeats);
        let m = measure_generation(&lipgen, &root, &scratch, robot, args.repeats);
        let m = m.map(|mut m| {
            m.pinocchio = pinocchio
                .iter()
                .find(|(name, _)| name == robot.pinocchio)
                .map(|(_, p)| *p);
            m
        });
        match m {
            Ok(m) => measured.push(m),
            Err(e) => {
                let _ = std::fs::remove_dir_all(&scratch);
                return Err(e);
            }
        }
    }
    let _ = std::fs::remove_dir_all(&scratch);

    if args.bench {
        eprintln!("== cargo bench --bench step");
        let status = Command::new(&cargo)
            .current_dir(&crate_dir)
            .args(["bench", "--bench", "step", "--"])
            .args(&args.criterion)
            .status()
            .map_err(|e| format!("cargo bench: {e}"))?;
        if !status.success() {
            return Err(format!("cargo bench failed ({status})"));
        }
    }
    let criterion = target_dir(&cargo, &crate_dir)?.join("criterion/step95");
    for m in &mut measured {
        m.step_ns = read_criterion(&criterion.join(m.robot.stem));
        if m.step_ns.is_none() {
            eprintln!(
                "warning: no criterion results for {} (run without --no-bench)",
                m.robot.stem
            );
        }
    }

    let fits = fits(&measured);
    let results = results_json(&root, &measured, &fits, started, load_before)?;
    let json_path = crate_dir.join("results.json");
    let text = serde_json::to_string_pretty(&results).map_err(|e| e.to_string())? + "\n";
    std::fs::write(&json_path, text).map_err(|e| format!("{}: {e}", json_path.display()))?;
    let svg = root.join("docs/scaling.svg");
    plot(&svg, &measured, &fits).map_err(|e| format!("{}: {e}", svg.display()))?;
    println!("{}", table(&measured, &fits));
    eprintln!("wrote generated/scaling/results.json and docs/scaling.svg");
    Ok(())
}

/// `cargo build --release --features cli --bin lipgen` in the repository; the binary's path.
fn build_lipgen(cargo: &str, root: &Path) -> Result<PathBuf> {
    let out = Command::new(cargo)
        .current_dir(root)
        .args([
            "build",
            "--release",
            "--features",
            "cli",
            "--bin",
            "lipgen",
            "--message-format=json-render-diagnostics",
        ])
        .stderr(Stdio::inherit())
        .output()
        .map_err(|e| format!("cargo build: {e}"))?;
    if !out.status.success() {
        return Err(format!("cargo build of lipgen failed ({})", out.status));
    }
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .filter_map(|l| serde_json::from_str::<Value>(l).ok())
        .filter(|v| v["reason"] == "compiler-artifact" && v["target"]["name"] == "lipgen")
        .find_map(|v| v["executable"].as_str().map(PathBuf::from))
        .ok_or_else(|| "cargo build named no lipgen executable".into())
}

/// The target directory of the crate at `dir`, from `cargo metadata`.
fn target_dir(cargo: &str, dir: &Path) -> Result<PathBuf> {
    let out = Command::new(cargo)
        .current_dir(dir)
        .args([
            "metadata",
            "--format-version",
            "1",
            "--no-deps",
            "--offline",
        ])
        .stderr(Stdio::inherit())
        .output()
        .map_err(|e| format!("cargo metadata: {e}"))?;
    let v: Value =
        serde_json::from_slice(&out.stdout).map_err(|e| format!("cargo metadata: {e}"))?;
    v["target_directory"]
        .as_str()
        .map(PathBuf::from)
        .ok_or_else(|| "cargo metadata gave no target directory".into())
}

/// Runs `lipgen` with `args` in `root`; its wall time in s.
fn lipgen_run(lipgen: &Path, root: &Path, args: &[&str]) -> Result<f64> {
    let t0 = Instant::now();
    let out = Command::new(lipgen)
        .current_dir(root)
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .output()
        .map_err(|e| format!("lipgen: {e}"))?;
    let took = t0.elapsed().as_secs_f64();
    if !out.status.success() {
        return Err(format!(
            "lipgen {} failed:\n{}",
            args.join(" "),
            String::from_utf8_lossy(&out.stderr)
        ));
    }
    Ok(took)
}

fn measure_generation(
    lipgen: &Path,
    root: &Path,
    scratch: &Path,
    robot: Robot,
    repeats: usize,
) -> Result<Measured> {
    let rs = scratch.join(format!("{}.rs", robot.stem));
    let rs_arg = rs.to_string_lossy().into_owned();
    let mut generate_s = Vec::new();
    for _ in 0..repeats {
        generate_s.push(lipgen_run(
            lipgen,
            root,
            &["generate", robot.spec, "-o", &rs_arg],
        )?);
        if generate_s[0] > SLOW_S {
            eprintln!("   {:.0} s: not repeated", generate_s[0]);
            break;
        }
    }
    let code = std::fs::read_to_string(&rs).map_err(|e| format!("{}: {e}", rs.display()))?;
    let c_dir = scratch.join("c");
    let c_arg = c_dir.to_string_lossy().into_owned();
    let generate_c_s = lipgen_run(
        lipgen,
        root,
        &["generate", robot.spec, "--lang", "c", "-o", &c_arg],
    )?;
    let mut c_bytes = 0;
    for ext in ["h", "c"] {
        let p = c_dir.join(format!("{}.{ext}", robot.stem));
        c_bytes += std::fs::metadata(&p)
            .map_err(|e| format!("{}: {e}", p.display()))?
            .len() as usize;
    }
    Ok(Measured {
        robot,
        estimates: estimates(&code),
        generate_s,
        generate_c_s,
        rust_bytes: code.len(),
        c_bytes,
        step_temporaries: step_temporaries(&code),
        step_ns: None,
        pinocchio: None,
    })
}

/// The number of estimates, from the emitted `ESTIMATES: [&'static str; K]`.
fn estimates(code: &str) -> Option<usize> {
    let at = code.find("ESTIMATES: [&'static str; ")? + "ESTIMATES: [&'static str; ".len();
    code[at..].split(']').next()?.trim().parse().ok()
}

/// The temporaries `t1`, `t2`, … of the emitted `pub fn step(`: one per IR node the straight-line
/// code of a sample binds (a node used once is written in place and not counted).
fn step_temporaries(code: &str) -> Option<usize> {
    let mut lines = code
        .lines()
        .skip_while(|l| !l.starts_with("    pub fn step("));
    lines.next()?;
    let names: std::collections::BTreeSet<&str> = lines
        .take_while(|l| *l != "    }")
        .flat_map(|l| l.split(|c: char| !(c.is_ascii_alphanumeric() || c == '_')))
        .filter(|w| {
            w.strip_prefix('t')
                .is_some_and(|d| !d.is_empty() && d.bytes().all(|b| b.is_ascii_digit()))
        })
        .collect();
    Some(names.len())
}

/// criterion's (fastest sample, median) per step, in ns, from `dir/new/`.
fn read_criterion(dir: &Path) -> Option<(f64, f64)> {
    let read = |f: &str| -> Option<Value> {
        serde_json::from_str(&std::fs::read_to_string(dir.join("new").join(f)).ok()?).ok()
    };
    let per_step = SAMPLES as f64;
    let median = read("estimates.json")?["median"]["point_estimate"].as_f64()? / per_step;
    let sample = read("sample.json")?;
    let (iters, times) = (sample["iters"].as_array()?, sample["times"].as_array()?);
    let fastest = iters
        .iter()
        .zip(times)
        .filter_map(|(i, t)| Some(t.as_f64()? / i.as_f64()?))
        .fold(f64::INFINITY, f64::min)
        / per_step;
    fastest.is_finite().then_some((fastest, median))
}

/// Pinocchio's times of [`VARIANT`] per arm, from `timings.json`.
fn read_pinocchio(root: &Path) -> Result<Vec<(String, Pinocchio)>> {
    let path = root.join("generated/robots/pinocchio_bench/timings.json");
    let text = std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    let v: Value = serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?;
    let pair = |t: &Value| Some((t["fastest"].as_f64()?, t["median"].as_f64()?));
    Ok(v["timings"]
        .as_array()
        .map(Vec::as_slice)
        .unwrap_or_default()
        .iter()
        .filter(|t| t["variant"] == VARIANT)
        .filter_map(|t| {
            Some((
                t["robot"].as_str()?.to_owned(),
                Pinocchio {
                    rnea: pair(&t["rnea_ns"])?,
                    regressor: pair(&t["regressor_ns"])?,
                },
            ))
        })
        .collect())
}

fn median(v: &[f64]) -> f64 {
    let mut v = v.to_vec();
    v.sort_by(f64::total_cmp);
    match v.len() {
        0 => f64::NAN,
        n if n % 2 == 1 => v[n / 2],
        n => 0.5 * (v[n / 2 - 1] + v[n / 2]),
    }
}

/// The fitted exponents, each over the synthetic chains: (name, k, c) of y = e^c·nᵏ.
type Fits = Vec<(&'static str, Option<(f64, f64)>)>;

/// What each fitted quantity is, per arm.
type Quantity = fn(&Measured) -> Option<f64>;

const QUANTITIES: [(&str, Quantity); 9] = [
    ("step_ns_fastest", |m| m.step_ns.map(|s| s.0)),
    ("step_ns_median", |m| m.step_ns.map(|s| s.1)),
    ("generate_s_median", |m| Some(median(&m.generate_s))),
    ("rust_bytes", |m| Some(m.rust_bytes as f64)),
    ("c_bytes", |m| Some(m.c_bytes as f64)),
    ("step_temporaries", |m| m.step_temporaries.map(|l| l as f64)),
    ("estimates", |m| m.estimates.map(|e| e as f64)),
    ("pinocchio_regressor_ns_fastest", |m| {
        m.pinocchio.map(|p| p.regressor.0)
    }),
    ("pinocchio_rnea_ns_fastest", |m| {
        m.pinocchio.map(|p| p.rnea.0)
    }),
];

fn fits(measured: &[Measured]) -> Fits {
    QUANTITIES
        .iter()
        .map(|&(name, f)| {
            // Over the chains that have the quantity (Pinocchio's times stop at n = 7).
            let pts: Vec<(f64, f64)> = measured
                .iter()
                .filter(|m| m.robot.synthetic)
                .filter_map(|m| Some((m.robot.n as f64, f(m)?)))
                .collect();
            (name, loglog_fit(&pts))
        })
        .collect()
}

fn exponent(fits: &Fits, name: &str) -> Option<f64> {
    fits.iter().find(|(n, _)| *n == name)?.1.map(|(k, _)| k)
}

/// The 1-, 5- and 15-minute load averages, where the system tells them.
fn load_average() -> Option<[f64; 3]> {
    let text = std::fs::read_to_string("/proc/loadavg").ok()?;
    let mut it = text.split_whitespace().map(|w| w.parse::<f64>().ok());
    Some([it.next()??, it.next()??, it.next()??])
}

fn cpu_model() -> Option<String> {
    let text = std::fs::read_to_string("/proc/cpuinfo").ok()?;
    text.lines()
        .find(|l| l.starts_with("model name"))
        .and_then(|l| l.split(':').nth(1))
        .map(|s| s.trim().to_owned())
}

/// The first line of a command's standard output, if it runs.
fn first_line(cmd: &str, args: &[&str], dir: &Path) -> Option<String> {
    let out = Command::new(cmd)
        .args(args)
        .current_dir(dir)
        .stderr(Stdio::null())
        .output()
        .ok()?;
    out.status.success().then(|| {
        String::from_utf8_lossy(&out.stdout)
            .lines()
            .next()
            .unwrap_or_default()
            .to_owned()
    })
}

/// UTC date and time of `t` as `YYYY-MM-DDTHH:MM:SSZ`.
fn utc(t: SystemTime) -> String {
    let secs = t
        .duration_since(SystemTime::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    let (days, rem) = ((secs / 86_400) as i64, secs % 86_400);
    // Civil from days (H. Hinnant's algorithm).
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!(
        "{y:04}-{m:02}-{d:02}T{:02}:{:02}:{:02}Z",
        rem / 3600,
        rem / 60 % 60,
        rem % 60
    )
}

fn results_json(
    root: &Path,
    measured: &[Measured],
    fits: &Fits,
    started: SystemTime,
    load_before: Option<[f64; 3]>,
) -> Result<Value> {
    let commit = first_line("git", &["rev-parse", "HEAD"], root);
    // Uncommitted changes to what is measured: the generator, the specs and URDFs, this crate.
    let watched = [
        "generator",
        "src",
        "generated/specs",
        "generated/robots",
        "generated/scaling/benches",
        "generated/scaling/build.rs",
        "generated/scaling/src",
    ];
    let dirty = first_line(
        "git",
        &[&["status", "--porcelain", "--"][..], &watched].concat(),
        root,
    )
    .map(|l| !l.is_empty());
    let pair = |p: (f64, f64)| json!({"fastest": p.0, "median": p.1});
    let robots: Vec<Value> = measured
        .iter()
        .map(|m| {
            json!({
                "robot": m.robot.stem,
                "n": m.robot.n,
                "spec": m.robot.spec,
                "synthetic": m.robot.synthetic,
                "estimates": m.estimates,
                "generate_s": {"median": median(&m.generate_s), "runs": m.generate_s},
                "generate_c_s": m.generate_c_s,
                "rust_bytes": m.rust_bytes,
                "c_bytes": m.c_bytes,
                "step_temporaries": m.step_temporaries,
                "step_ns": m.step_ns.map(pair),
                "pinocchio": m.pinocchio.map(|p| json!({
                    "rnea_ns": pair(p.rnea),
                    "regressor_ns": pair(p.regressor),
                })),
            })
        })
        .collect();
    let exponents: serde_json::Map<String, Value> = fits
        .iter()
        .map(|(name, f)| ((*name).to_owned(), json!(f.map(|(k, _)| k))))
        .collect();
    Ok(json!({
        "notes": {
            "what": "controller (95) as emitted for each arm: the time of `lipgen generate` (release), the bytes of its Rust and of its C (header and source, `--lang c`), the temporaries of its `step`, and the ns per `step` (criterion, benches/step.rs: 256 samples in memory per iteration, dt = 1 ms, std's math), beside Pinocchio's rnea and computeJointTorqueRegressor from generated/robots/pinocchio_bench/timings.json",
            "command": "cargo run --release --manifest-path generated/scaling/Cargo.toml",
            "statistics": "generate_s.median: median of the runs (one run where the first took longer than 30 s); step_ns.median: criterion's median estimate per step; step_ns.fastest: criterion's fastest sample per step (the statistic of Pinocchio's 'fastest': the machine's speed, least disturbed by other load)",
            "pinocchio_variant": VARIANT,
            "pinocchio_variant_note": "header-only, -O3, portable x86-64: the counterpart of a `cargo bench` without -C target-cpu=native (timings.json has 'native' and 'wheel' too)",
            "exponents": "least-squares slope k of ln y on ln n over the synthetic chains (n = 2, 3, 4, 6, 7, 10, 13, 16; Pinocchio's up to 7): y ∝ n^k",
            "tree": {
                "commit": commit,
                "uncommitted_changes": dirty,
                "uncommitted_changes_in": watched,
            },
            "started_utc": utc(started),
            "cpu": cpu_model(),
            "logical_cpus": std::thread::available_parallelism().map(usize::from).ok(),
            "load_average_1_5_15_before": load_before,
            "load_average_1_5_15_after": load_average(),
            "rustc": first_line("rustc", &["--version"], root),
        },
        "exponents": exponents,
        "robots": robots,
    }))
}

fn fmt_exp(k: Option<f64>) -> String {
    k.map_or_else(|| "—".into(), |k| format!("n^{k:.2}"))
}

fn fmt_ns(v: Option<f64>) -> String {
    v.map_or_else(|| "—".into(), |v| format!("{v:.0}"))
}

/// The table of docs/performance.md and the exponents, as Markdown.
fn table(measured: &[Measured], fits: &Fits) -> String {
    let mut out = String::from(
        "| arm | n | estimates | `lipgen generate` [s] | Rust [kB] | C [kB] | temporaries of `step` \
         | `step`, fastest [ns] | `step`, median [ns] | Pinocchio regressor [ns] \
         | Pinocchio rnea [ns] | `step` / regressor |\n\
         | --- | -: | -: | -: | -: | -: | -: | -: | -: | -: | -: | -: |\n",
    );
    for m in measured {
        let name = if m.robot.synthetic {
            format!("`{}`", m.robot.pinocchio)
        } else {
            match m.robot.pinocchio {
                "panda" => "Panda".into(),
                "ur5" => "UR5".into(),
                other => other.into(),
            }
        };
        let fastest = m.step_ns.map(|s| s.0);
        let ratio = fastest
            .zip(m.pinocchio)
            .map_or_else(|| "—".into(), |(s, p)| format!("{:.2}", s / p.regressor.0));
        out += &format!(
            "| {name} | {} | {} | {:.2} | {:.0} | {:.0} | {} | {} | {} | {} | {} | {ratio} |\n",
            m.robot.n,
            m.estimates.map_or_else(|| "—".into(), |e| e.to_string()),
            median(&m.generate_s),
            m.rust_bytes as f64 / 1000.0,
            m.c_bytes as f64 / 1000.0,
            m.step_temporaries
                .map_or_else(|| "—".into(), |l| l.to_string()),
            fmt_ns(fastest),
            fmt_ns(m.step_ns.map(|s| s.1)),
            fmt_ns(m.pinocchio.map(|p| p.regressor.0)),
            fmt_ns(m.pinocchio.map(|p| p.rnea.0)),
        );
    }
    let e = |name| fmt_exp(exponent(fits, name));
    out += &format!(
        "\nGrowth over the synthetic chains (least squares on log-log): `step` {} (fastest), {} \
         (median); `lipgen generate` {}; Rust {}, C {}; temporaries of `step` {}; Pinocchio's \
         regressor {}, rnea {} ({VARIANT}, fastest).",
        e("step_ns_fastest"),
        e("step_ns_median"),
        e("generate_s_median"),
        e("rust_bytes"),
        e("c_bytes"),
        e("step_temporaries"),
        e("pinocchio_regressor_ns_fastest"),
        e("pinocchio_rnea_ns_fastest"),
    );
    // What each added joint costs, chain to chain.
    let per_joint = |name: &str| -> String {
        let f = QUANTITIES.iter().find(|(n, _)| *n == name).map(|&(_, f)| f);
        let pts: Vec<(f64, f64)> = measured
            .iter()
            .filter(|m| m.robot.synthetic)
            .filter_map(|m| Some((m.robot.n as f64, f?(m)?)))
            .collect();
        let inc: Vec<String> = increments(&pts).iter().map(|d| format!("{d:.0}")).collect();
        inc.join(", ")
    };
    let ns: Vec<String> = measured
        .iter()
        .filter(|m| m.robot.synthetic)
        .map(|m| m.robot.n.to_string())
        .collect();
    // The slope once the first, cheaper joints are behind: over the chains from n = 6 on.
    let tail: Vec<(f64, f64)> = measured
        .iter()
        .filter(|m| m.robot.synthetic && m.robot.n >= 6)
        .filter_map(|m| Some((m.robot.n as f64, m.step_ns?.0)))
        .collect();
    out += &format!(
        " Over the chains from n = 6 on: `step` {} (fastest).",
        fmt_exp(loglog_fit(&tail).map(|(k, _)| k))
    );
    out += &format!(
        "\n\nPer added joint (the difference between consecutive chains over their \
         difference in n, n = {}): `step` {} ns (fastest); temporaries of `step` {}; \
         Pinocchio's regressor {} ns, rnea {} ns.",
        ns.join(" → "),
        per_joint("step_ns_fastest"),
        per_joint("step_temporaries"),
        per_joint("pinocchio_regressor_ns_fastest"),
        per_joint("pinocchio_rnea_ns_fastest"),
    );
    out
}

/// `docs/scaling.svg`: log-log, against n, (a) the time per step of the emitted (95) and of
/// Pinocchio's regressor and rnea, (b) the generation time, (c) the emitted code's size.
fn plot(path: &Path, measured: &[Measured], fits: &Fits) -> std::result::Result<(), String> {
    draw(path, measured, fits).map_err(|e| e.to_string())
}

type Series<'a> = (String, RGBColor, Vec<(f64, f64)>, Vec<(f64, f64)>);

fn draw(
    path: &Path,
    measured: &[Measured],
    fits: &Fits,
) -> std::result::Result<(), Box<dyn std::error::Error>> {
    let root = SVGBackend::new(path, (1500, 480)).into_drawing_area();
    root.fill(&WHITE)?;
    let root = root.titled(
        "Controller (95) from a URDF: cost against the number of joints n (log-log)",
        ("sans-serif", 22),
    )?;
    let cells = root.split_evenly((1, 3));
    // Per series: the synthetic chains (a line through them) and the vendored arms (marks).
    let split = |f: &dyn Fn(&Measured) -> Option<f64>| {
        let pts = |synthetic: bool| -> Vec<(f64, f64)> {
            measured
                .iter()
                .filter(|m| m.robot.synthetic == synthetic)
                .filter_map(|m| Some((m.robot.n as f64, f(m)?)))
                .collect()
        };
        (pts(true), pts(false))
    };
    let label = |what: &str, name: &str| match exponent(fits, name) {
        Some(k) => format!("{what}: chains ∝ n^{k:.2}"),
        None => what.to_owned(),
    };
    let orange = RGBColor(230, 140, 0);
    let series_of = |what: &str, name: &str, color, f: &dyn Fn(&Measured) -> Option<f64>| {
        let (chains, arms) = split(f);
        (label(what, name), color, chains, arms)
    };
    let panels: [(&str, &str, Vec<Series>); 3] = [
        (
            "time per call [ns] (fastest)",
            "(a) one step against Pinocchio (O3)",
            vec![
                series_of("emitted (95) step", "step_ns_fastest", BLUE, &|m| {
                    m.step_ns.map(|s| s.0)
                }),
                series_of(
                    "Pinocchio computeJointTorqueRegressor",
                    "pinocchio_regressor_ns_fastest",
                    RED,
                    &|m| m.pinocchio.map(|p| p.regressor.0),
                ),
                series_of(
                    "Pinocchio rnea",
                    "pinocchio_rnea_ns_fastest",
                    orange,
                    &|m| m.pinocchio.map(|p| p.rnea.0),
                ),
            ],
        ),
        (
            "time [s] (median)",
            "(b) lipgen generate",
            vec![series_of(
                "lipgen generate (Rust)",
                "generate_s_median",
                BLUE,
                &|m| Some(median(&m.generate_s)),
            )],
        ),
        (
            "size [kB]",
            "(c) emitted code",
            vec![
                series_of("Rust", "rust_bytes", BLUE, &|m| {
                    Some(m.rust_bytes as f64 / 1000.0)
                }),
                series_of("C (header + source)", "c_bytes", RED, &|m| {
                    Some(m.c_bytes as f64 / 1000.0)
                }),
            ],
        ),
    ];
    for (area, (y_desc, caption, series)) in cells.iter().zip(panels) {
        let ys = series
            .iter()
            .flat_map(|s| s.2.iter().chain(&s.3))
            .map(|p| p.1);
        let (lo, hi) = ys.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
        let (lo, hi) = if lo.is_finite() && lo > 0.0 {
            (lo / 1.6, hi * 2.5)
        } else {
            (1.0, 10.0)
        };
        let mut chart = ChartBuilder::on(area)
            .caption(caption, ("sans-serif", 16))
            .margin(10)
            .x_label_area_size(35)
            .y_label_area_size(65)
            .build_cartesian_2d(
                // A log axis from 1.8 to 18 has one power of 10 to mark: mark the chains' n.
                (1.8f64..18.0)
                    .log_scale()
                    .with_key_points(vec![2.0, 3.0, 4.0, 6.0, 7.0, 10.0, 13.0, 16.0]),
                (lo..hi).log_scale(),
            )?;
        chart
            .configure_mesh()
            .x_desc("joints n")
            .y_desc(y_desc)
            .x_label_formatter(&|x| format!("{x:.0}"))
            .y_label_formatter(&|y| format!("{y}"))
            .draw()?;
        for (name, color, chains, arms) in series {
            chart
                .draw_series(LineSeries::new(chains.clone(), color.stroke_width(2)))?
                .label(name)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], color));
            chart.draw_series(chains.iter().map(|&p| Circle::new(p, 4, color.filled())))?;
            chart.draw_series(
                arms.iter()
                    .map(|&p| TriangleMarker::new(p, 6, color.stroke_width(2))),
            )?;
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperLeft)
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()?;
    }
    root.present()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_temporaries_are_those_of_step_alone() {
        let code = "    pub fn rates() {\n        let t9 = 1;\n    }\n    pub fn step(\n        x: f64,\n    ) -> f64 {\n        let t1 = tau1;\n        let (t2, t3) = (\n            t1, t1 * t10x);\n        t2 + t3\n    }\n    pub fn other() {\n        let t4 = 0;\n    }\n";
        assert_eq!(step_temporaries(code), Some(3));
        assert_eq!(step_temporaries("fn main() {}"), None);
        assert_eq!(
            estimates("pub const ESTIMATES: [&'static str; 98] = ["),
            Some(98)
        );
        assert_eq!(estimates("nothing"), None);
    }

    #[test]
    fn dates_and_medians() {
        assert_eq!(utc(SystemTime::UNIX_EPOCH), "1970-01-01T00:00:00Z");
        let t = SystemTime::UNIX_EPOCH + std::time::Duration::from_secs(1_798_243_200);
        assert_eq!(utc(t), "2026-12-26T00:00:00Z");
        assert_eq!(median(&[3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(&[4.0, 1.0, 2.0, 3.0]), 2.5);
        assert!(median(&[]).is_nan());
    }

    #[test]
    fn bad_arguments_are_refused() {
        let args = |v: &[&str]| parse_args(v.iter().map(|s| (*s).to_owned()));
        assert!(args(&["--repeats", "0"]).is_err());
        assert!(args(&["--repeats"]).is_err());
        assert!(args(&["--frobnicate"]).is_err());
        assert!(args(&["--help"]).unwrap().is_none());
        let a = args(&["--repeats", "3", "--no-bench", "--", "--quick"])
            .unwrap()
            .unwrap();
        assert_eq!(
            (a.repeats, a.bench, a.criterion),
            (3, false, vec!["--quick".into()])
        );
    }
}
