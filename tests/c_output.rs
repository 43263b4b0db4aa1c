//! The C99 output of every controller in `generated/c/` (and its header-only twin in
//! `generated/c/inline/`) against its Rust twin in `generated/src/`: each `.c` (each inline
//! `.h`) is compiled by the system C compiler (`$CC`, else `cc`) with
//! `-std=c99 -pedantic -Wall -Wextra -Werror` together with a small harness that runs 400
//! samples — random signals, errors (often inside the boundary layer) and periods, with NaN, ±∞
//! and huge values mixed in, `limit` set so it binds — through `control`, `rates`, `step` and
//! `lyapunov`, printing every result at round-trip precision. The Rust controller runs the same
//! samples. Tolerance: 1e-12·max(1, |Rust|) for f64 (the two differ only where the C library's
//! exp, sin, … round differently from `libm`'s), 1e-5 for f32; a NaN must be a NaN in both.

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use lac_runtime::{Controller, Manipulator, Zeroed};
use lac_verify::rng::Rng;

/// The harness for `stem`'s C: reads θ, the limit and the gains' scale, then one sample per
/// line (signals, e, dt), and prints control, rates, step's u, the estimates after it and V.
/// Under fixed tuning (`fixed`) the limit and the scale are read but not applied: the C has
/// them as macros.
fn harness(stem: &str, c: &lac_generator::Compiled, fixed: bool) -> String {
    let ty = c.model.name.to_string();
    let prefix = lac_generator::emit::c::snake(&ty);
    let r = match c.model.real {
        lac_generator::model::Real::F64 => "double",
        lac_generator::model::Real::F32 => "float",
    };
    let (ns, p) = (c.model.signals.len(), c.model.params.len());
    let n = c.law.estimates.len();
    let mut s = format!(
        "#include <stdio.h>\n#include \"{stem}.h\"\nint main(void)\n{{\n    {ty} c;\n    {prefix}_init(&c);\n    double theta_in[{}], limit, scale, x[{}], dt;\n    {r} theta[{}], xs[{}], rates[{}], est[{}];\n",
        p.max(1),
        ns + 1,
        p.max(1),
        ns + 1,
        n.max(1),
        n.max(1)
    );
    let _ = writeln!(
        s,
        "    for (int j = 0; j < {p}; j++) {{ if (scanf(\"%lf\", &theta_in[j]) != 1) return 1; theta[j] = ({r})theta_in[j]; }}\n    if (scanf(\"%lf %lf\", &limit, &scale) != 2) return 1;"
    );
    if fixed {
        s.push_str("    (void)limit;\n    (void)scale;\n");
    } else {
        let _ = writeln!(s, "    c.guard = ({r})limit;");
        for est in &c.law.estimates {
            let g = lac_generator::emit::rust::gain_name(&est.field);
            let _ = writeln!(s, "    c.{g} = c.{g} * ({r})scale;");
        }
    }
    let _ = writeln!(
        s,
        "    for (;;) {{\n        for (int i = 0; i < {}; i++) {{ if (scanf(\"%lf\", &x[i]) != 1) return 0; xs[i] = ({r})x[i]; }}\n        if (scanf(\"%lf\", &dt) != 1) return 1;",
        ns + 1
    );
    let args: Vec<String> = (0..=ns).map(|i| format!("xs[{i}]")).collect();
    let args = args.join(", ");
    let _ = writeln!(
        s,
        "        printf(\"%.17g\", (double){prefix}_control(&c, {args}));\n        {prefix}_rates(&c, {args}, rates);\n        for (int k = 0; k < {n}; k++) printf(\" %.17g\", (double)rates[k]);\n        printf(\" %.17g\", (double){prefix}_step(&c, {args}, ({r})dt));"
    );
    let _ = writeln!(
        s,
        "        {prefix}_estimates(&c, est);\n        for (int k = 0; k < {n}; k++) printf(\" %.17g\", (double)est[k]);"
    );
    let _ = writeln!(
        s,
        "        printf(\" %.17g %u\\n\", (double){prefix}_lyapunov(&c, xs[{ns}], theta), (unsigned)c.rejected);\n    }}\n}}"
    );
    s
}

/// The directory of the checked-in C.
fn checked_in() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("generated/c")
}

/// The directory of the checked-in header-only C.
fn checked_in_inline() -> PathBuf {
    checked_in().join("inline")
}

/// Compiles `stem`'s C in `c_dir` with its harness into an executable in a fresh directory:
/// `{stem}.c` with it, or the harness alone when `c_dir` has only the header (header-only).
fn build(stem: &str, c_dir: &Path, harness: &str) -> PathBuf {
    build_as("", stem, c_dir, harness)
}

/// [`build`] in a directory of its own for the harness `label` (tests run in parallel: two
/// harnesses of one spec must not share a directory).
fn build_as(label: &str, stem: &str, c_dir: &Path, harness: &str) -> PathBuf {
    let source = c_dir.join(format!("{stem}.c"));
    let tag = if source.exists() { "" } else { "_inline" };
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("c_output_{stem}{tag}{label}"));
    std::fs::create_dir_all(&dir).unwrap();
    let main = dir.join("main.c");
    std::fs::write(&main, harness).unwrap();
    let exe = dir.join("harness");
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".into());
    let out = Command::new(&cc)
        .args([
            "-std=c99",
            "-pedantic",
            "-Wall",
            "-Wextra",
            "-Werror",
            "-O2",
            "-I",
        ])
        .arg(c_dir)
        .args(source.exists().then_some(&source))
        .arg(&main)
        .arg("-lm")
        .arg("-o")
        .arg(&exe)
        .output()
        .unwrap_or_else(|e| panic!("{cc} runs: {e}"));
    assert!(
        out.status.success(),
        "{stem}'s C in {} does not compile cleanly:\n{}",
        c_dir.display(),
        String::from_utf8_lossy(&out.stderr)
    );
    exe
}

/// Runs a harness on `input`, its standard output.
fn run(exe: &Path, input: &str, stem: &str) -> String {
    let mut child = Command::new(exe)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .expect("the harness runs");
    // Fed from a thread while the output is read: a harness whose output outgrows the pipe
    // (the Panda's 98 estimates per line) would otherwise block on it while we block on input.
    let mut stdin = child.stdin.take().unwrap();
    let input = input.to_owned();
    let feeder = std::thread::spawn(move || stdin.write_all(input.as_bytes()));
    let out = child.wait_with_output().unwrap();
    feeder.join().unwrap().unwrap();
    assert!(out.status.success(), "{stem}: the harness failed");
    String::from_utf8(out.stdout).unwrap()
}

/// Checks one line of the harness's output against the Rust's `expected` numbers (a NaN must
/// be a NaN, counted in `nan_seen`); the rejected count that ends the line.
fn agree(line: &str, expected: &[f64], tol: f64, nan_seen: &mut usize, what: &str) -> u32 {
    let got: Vec<&str> = line.split(' ').collect();
    assert_eq!(got.len(), expected.len() + 1, "{what}: {line}");
    for (i, (g, want)) in got.iter().zip(expected).enumerate() {
        let g: f64 = if g.contains("nan") {
            f64::NAN
        } else {
            g.parse()
                .unwrap_or_else(|_| panic!("{what}: `{g}` is a number"))
        };
        let same = if want.is_nan() {
            *nan_seen += 1;
            g.is_nan()
        } else {
            g == *want || (g - want).abs() <= tol * want.abs().max(1.0)
        };
        assert!(same, "{what}, output {i}: C {g} vs Rust {want}\n{line}");
    }
    got[expected.len()].parse().unwrap()
}

/// A sample value: mostly moderate, sometimes tiny or huge, now and then NaN or ±∞.
fn value(rng: &mut Rng, scale: f64) -> f64 {
    match (rng.uniform(0.0, 1.0) * 40.0) as u32 {
        0 => f64::NAN,
        1 => f64::INFINITY,
        2 => f64::NEG_INFINITY,
        3 => rng.uniform(-1e200, 1e200),
        4 => rng.uniform(-1e-3, 1e-3),
        _ => rng.uniform(-scale, scale),
    }
}

/// Runs `C`'s C in `c_dir` and its Rust over the same samples and compares every printed
/// number. `set_limit` is `None` under fixed tuning: the limit stays the type's largest value
/// and the gains the spec's.
fn compare<C: Controller + Default>(
    stem: &str,
    c_dir: &Path,
    tol: f64,
    to_f64: fn(C::Real) -> f64,
    from_f64: fn(f64) -> C::Real,
    set_limit: Option<fn(&mut C, C::Real)>,
) {
    let c = lac_generator::compile_str("SPEC", C::SPEC).unwrap_or_else(|d| panic!("{d}"));
    let exe = build(stem, c_dir, &harness(stem, &c, set_limit.is_none()));
    let mut rng = Rng::new(17);
    let ns = C::Signals::zeroed().as_ref().len();
    let p = C::Params::zeroed().as_ref().len();
    let (limit, scale) = if set_limit.is_some() {
        (50.0, 3.0)
    } else {
        (f64::MAX, 1.0)
    };
    let theta: Vec<f64> = (0..p).map(|_| rng.uniform(0.0, 2.0)).collect();
    let mut input = String::new();
    for t in &theta {
        let _ = write!(input, "{t:e} ");
    }
    let _ = writeln!(input, "{limit:e} {scale:e}");
    let mut rows = Vec::new();
    for _ in 0..400 {
        let mut row: Vec<f64> = (0..ns).map(|_| value(&mut rng, 4.0)).collect();
        let e = if rng.uniform(0.0, 1.0) < 0.5 {
            rng.uniform(-0.1, 0.1)
        } else {
            value(&mut rng, 5.0)
        };
        row.push(e);
        row.push(rng.uniform(1e-3, 0.2));
        for v in &row {
            // `{:e}` prints NaN and ±∞ as `NaN`, `inf`, `-inf`, which C's scanf reads.
            let _ = write!(input, "{v:e} ");
        }
        input.push('\n');
        rows.push(row);
    }
    let text = run(&exe, &input, stem);
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), rows.len(), "{stem}: one line per sample");
    let mut rust = C::default();
    if let Some(set) = set_limit {
        set(&mut rust, from_f64(limit));
    }
    let mut gains = rust.gains();
    for g in gains.as_mut() {
        *g = from_f64(to_f64(*g) * scale);
    }
    rust.set_gains(&gains);
    let mut params = C::Params::zeroed();
    for (d, s) in params.as_mut().iter_mut().zip(&theta) {
        *d = from_f64(*s);
    }
    let (mut rejected_seen, mut nan_seen) = (0u32, 0usize);
    for (k, (row, line)) in rows.iter().zip(&lines).enumerate() {
        let mut xs = C::Signals::zeroed();
        for (d, s) in xs.as_mut().iter_mut().zip(row) {
            *d = from_f64(*s);
        }
        let (e, dt) = (from_f64(row[ns]), from_f64(row[ns + 1]));
        let mut expected = vec![to_f64(rust.control(&xs, e))];
        expected.extend(rust.rates(&xs, e).as_ref().iter().map(|&v| to_f64(v)));
        expected.push(to_f64(rust.step(&xs, e, dt)));
        expected.extend(rust.estimates().as_ref().iter().map(|&v| to_f64(v)));
        expected.push(to_f64(rust.lyapunov(e, &params)));
        let rejected = agree(
            line,
            &expected,
            tol,
            &mut nan_seen,
            &format!("{stem}, sample {k} ({row:?})"),
        );
        assert_eq!(rejected, rust.rejected(), "{stem}, sample {k}: rejected");
        rejected_seen = rejected;
    }
    assert!(
        rejected_seen > 10,
        "{stem}: bad samples were rejected ({rejected_seen})"
    );
    assert!(nan_seen > 0, "{stem}: some outputs were NaN");
}

macro_rules! c_matches_rust {
    ($($test:ident: $stem:literal => $ty:ty, $real:ty;)*) => {$(
        #[test]
        fn $test() {
            for dir in [checked_in(), checked_in_inline()] {
                compare::<$ty>(
                    $stem,
                    &dir,
                    if std::mem::size_of::<$real>() == 8 { 1e-12 } else { 1e-5 },
                    |v| v as f64,
                    |v| v as $real,
                    Some(|c, l| c.guard = l),
                );
            }
        }
    )*};
}

c_matches_rust! {
    full_lipschitz: "full_lipschitz" => lac_generated::full_lipschitz::FullLipschitz, f64;
    lp_34: "lp_34" => lac_generated::lp_34::LpPlantSign, f64;
    lp_35: "lp_35" => lac_generated::lp_35::LpPlantSmooth, f64;
    stribeck_52: "stribeck_52" => lac_generated::stribeck_52::StribeckShaftSign, f64;
    stribeck_53: "stribeck_53" => lac_generated::stribeck_53::StribeckShaft, f64;
    stribeck_53_f32: "stribeck_53_f32" => lac_generated::stribeck_53_f32::StribeckShaftF32, f32;
    stribeck_55: "stribeck_55" => lac_generated::stribeck_55::StribeckShaftReparam, f64;
    stribeck_56: "stribeck_56" => lac_generated::stribeck_56::StribeckShaftCoulomb, f64;
}

/// The harness for a robot's C: sets the fields as the C statements `tuning` say (`c` is the
/// state), reads θ, the limit and the initial estimates, then one sample per line (q, q̇, q_d,
/// q̇_d, q̈_d, dt), and prints τ, the rates, step's τ, the estimates after it, s, s̄ and V.
fn robot_harness(stem: &str, c: &lac_generator::robot::CompiledRobot, tuning: &str) -> String {
    let ty = c.robot.name.to_string();
    let prefix = lac_generator::emit::c::snake(&ty);
    let (n, p, m) = (c.robot.n, c.robot.params.len(), c.law.estimates.len());
    let mut s = format!(
        "#include <stdio.h>\n#include \"{stem}.h\"\nint main(void)\n{{\n    {ty} c;\n    {prefix}_init(&c);\n    {tuning}\n    double theta[{p}], limit, est[{m}], x[{}], dt, tau[{n}], r[{m}], s[{n}], sb[{n}];\n    for (int j = 0; j < {p}; j++) {{ if (scanf(\"%lf\", &theta[j]) != 1) return 1; }}\n    if (scanf(\"%lf\", &limit) != 1) return 1;\n    c.guard = limit;\n    for (int k = 0; k < {m}; k++) {{ if (scanf(\"%lf\", &est[k]) != 1) return 1; }}\n",
        5 * n
    );
    let _ = writeln!(s, "    {prefix}_set_estimates(&c, est);");
    let args = format!("x, x + {n}, x + {}, x + {}, x + {}", 2 * n, 3 * n, 4 * n);
    let print = |v: &str, len: usize| {
        format!("        for (int i = 0; i < {len}; i++) printf(\"%.17g \", {v}[i]);\n")
    };
    let _ = write!(
        s,
        "    for (;;) {{\n        for (int i = 0; i < {}; i++) {{ if (scanf(\"%lf\", &x[i]) != 1) return 0; }}\n        if (scanf(\"%lf\", &dt) != 1) return 1;\n        {prefix}_torque(&c, {args}, tau);\n{}        {prefix}_rates(&c, {args}, r);\n{}        {prefix}_step(&c, {args}, dt, tau);\n{}",
        5 * n,
        print("tau", n),
        print("r", m),
        print("tau", n)
    );
    let _ = write!(
        s,
        "        {prefix}_estimates(&c, est);\n{}",
        print("est", m)
    );
    let _ = write!(
        s,
        "        {prefix}_sliding(&c, {args}, s, sb);\n{}{}        printf(\"%.17g %u\\n\", {prefix}_lyapunov(&c, {args}, theta), (unsigned)c.rejected);\n    }}\n}}\n",
        print("s", n),
        print("sb", n)
    );
    s
}

/// Runs a robot's C and Rust over the same samples and compares every printed number.
fn compare_robot<const N: usize, M: Manipulator<N> + Default>(
    stem: &str,
    c_dir: &Path,
    set_limit: fn(&mut M, f64),
) {
    compare_robot_tuned::<N, M>("", stem, c_dir, set_limit, ("", |_| {}));
}

/// [`compare_robot`] with fields of both set at run time: the C statements `tuning.0` after
/// `init`, `tuning.1` on the Rust after `new` (a harness of its own, `label`). Returns on how
/// many samples the tuned τ differs (beyond 1e-9 relative) from the spec's controller's at the
/// same state and estimates.
fn compare_robot_tuned<const N: usize, M: Manipulator<N> + Default>(
    label: &str,
    stem: &str,
    c_dir: &Path,
    set_limit: fn(&mut M, f64),
    tuning: (&str, fn(&mut M)),
) -> usize {
    // Compiled as if from its file in generated/specs, so a `urdf "…"` resolves beside it.
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("generated/specs/{stem}.lac"));
    let c = lac_generator::robot::compile_str(&file.to_string_lossy(), M::SPEC)
        .unwrap_or_else(|d| panic!("{d}"));
    let exe = build_as(label, stem, c_dir, &robot_harness(stem, &c, tuning.0));
    let mut rng = Rng::new(29);
    let p = <M::Params as lac_runtime::Zeroed>::zeroed().as_ref().len();
    let limit = 60.0;
    let theta: Vec<f64> = (0..p).map(|_| rng.uniform(0.0, 2.0)).collect();
    let mut est = <M::Estimates as lac_runtime::Zeroed>::zeroed();
    for v in est.as_mut() {
        *v = rng.uniform(-3.0, 3.0);
    }
    let mut input = String::new();
    for t in theta.iter().chain(&[limit]).chain(est.as_ref()) {
        let _ = write!(input, "{t:e} ");
    }
    input.push('\n');
    let mut rows = Vec::new();
    for _ in 0..400 {
        // s near its boundary layer often: q close to q_d, q̇ close to q̇_d.
        let q: Vec<f64> = (0..N).map(|_| value(&mut rng, 3.0)).collect();
        let dq: Vec<f64> = (0..N).map(|_| value(&mut rng, 4.0)).collect();
        let near = rng.uniform(0.0, 1.0) < 0.5;
        let d = |rng: &mut Rng, x: f64| {
            if near {
                x + rng.uniform(-0.02, 0.02)
            } else {
                value(rng, 3.0)
            }
        };
        let qd: Vec<f64> = q.iter().map(|&x| d(&mut rng, x)).collect();
        let dqd: Vec<f64> = dq.iter().map(|&x| d(&mut rng, x)).collect();
        let ddqd: Vec<f64> = (0..N).map(|_| value(&mut rng, 5.0)).collect();
        let mut row = [q, dq, qd, dqd, ddqd].concat();
        row.push(rng.uniform(1e-4, 0.02));
        for v in &row {
            let _ = write!(input, "{v:e} ");
        }
        input.push('\n');
        rows.push(row);
    }
    let text = run(&exe, &input, stem);
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), rows.len(), "{stem}: one line per sample");
    let mut rust = M::default();
    tuning.1(&mut rust);
    set_limit(&mut rust, limit);
    rust.set_estimates(&est);
    let (mut spec, mut changed) = (M::default(), 0);
    let mut params = <M::Params as lac_runtime::Zeroed>::zeroed();
    params.as_mut().copy_from_slice(&theta);
    let (mut rejected_seen, mut nan_seen) = (0u32, 0usize);
    for (k, (row, line)) in rows.iter().zip(&lines).enumerate() {
        let v = |i: usize| -> [f64; N] { std::array::from_fn(|j| row[i * N + j]) };
        let (q, dq, qd, dqd, ddqd) = (v(0), v(1), v(2), v(3), v(4));
        let mut expected = rust.torque(&q, &dq, &qd, &dqd, &ddqd).to_vec();
        spec.set_estimates(&rust.estimates());
        let untuned = spec.torque(&q, &dq, &qd, &dqd, &ddqd);
        if expected
            .iter()
            .zip(untuned)
            .any(|(a, b)| !close(*a, b, 1e-9))
        {
            changed += 1;
        }
        expected.extend(rust.rates(&q, &dq, &qd, &dqd, &ddqd).as_ref());
        expected.extend(rust.step(&q, &dq, &qd, &dqd, &ddqd, row[5 * N]));
        expected.extend(rust.estimates().as_ref());
        let [s, s_bar] = rust.sliding(&q, &dq, &qd, &dqd, &ddqd);
        expected.extend(s.iter().chain(&s_bar));
        expected.push(rust.lyapunov(&q, &dq, &qd, &dqd, &ddqd, &params));
        let what = format!("{stem}, sample {k} ({row:?})");
        let rejected = agree(line.trim_end(), &expected, 1e-12, &mut nan_seen, &what);
        assert_eq!(rejected, rust.rejected(), "{what}: rejected");
        rejected_seen = rejected;
    }
    assert!(
        rejected_seen > 10,
        "{stem}: bad samples were rejected ({rejected_seen})"
    );
    assert!(nan_seen > 0, "{stem}: some outputs were NaN");
    changed
}

/// (53) with fixed tuning: its C (the pair and the header-only) against its Rust.
#[test]
fn stribeck_53_fixed() {
    for dir in [checked_in(), checked_in_inline()] {
        compare::<lac_generated::stribeck_53_fixed::StribeckShaft>(
            "stribeck_53_fixed",
            &dir,
            1e-12,
            |v| v,
            |v| v,
            None,
        );
    }
}

macro_rules! c_robot_matches_rust {
    ($($test:ident: $stem:literal => $ty:ty, $n:literal joints;)*) => {$(
        #[test]
        fn $test() {
            for dir in [checked_in(), checked_in_inline()] {
                compare_robot::<$n, $ty>($stem, &dir, |c, l| c.guard = l);
            }
        }
    )*};
}

c_robot_matches_rust! {
    arm2_89: "arm2_89" => lac_generated::arm2_89::Arm2Scalar, 2 joints;
    arm2_95: "arm2_95" => lac_generated::arm2_95::Arm2Smooth, 2 joints;
    arm2_95_exp: "arm2_95_exp" => lac_generated::arm2_95_exp::Arm2SmoothExp, 2 joints;
    // Fixed tuning: Λ, K_D and ε folded into the law.
    arm2_95_fixed: "arm2_95_fixed" => lac_generated::arm2_95_fixed::Arm2Smooth, 2 joints;
    arm2_97: "arm2_97" => lac_generated::arm2_97::Arm2Lp, 2 joints;
    arm2_97_exp: "arm2_97_exp" => lac_generated::arm2_97_exp::Arm2LpExp, 2 joints;
    // H, C, g and Y derived from the URDFs: the Panda's 98, 84 and (base parameters) 71
    // estimates, the UR5's 84.
    panda_95: "panda_95" => lac_generated::panda_95::Panda95, 7 joints;
    panda_97: "panda_97" => lac_generated::panda_97::Panda97, 7 joints;
    panda_base_95: "panda_base_95" => lac_generated::panda_base_95::PandaBase95, 7 joints;
    ur5_95: "ur5_95" => lac_generated::ur5_95::Ur595, 6 joints;
}

/// Λ, K_D and ε are fields the C reads at run time: doubled on joint 2 of the 2-DOF arm's (95),
/// the C's τ, rates, step, estimates, s, s̄ and V are the Rust's with the same fields doubled
/// (1e-12 relative), and τ differs from the spec's controller's on many samples (those with
/// finite inputs: the harness mixes in NaN, ±∞ and huge values).
#[test]
fn robot_knobs_tune_at_run_time() {
    use lac_generated::arm2_95::Arm2Smooth as T;
    let c = "c.lambda[1] = 10.0; c.kd[1] = 20.0; c.eps[1] = 0.1;";
    let rust = |c: &mut T| {
        c.lambda[1] = 10.0;
        c.kd[1] = 20.0;
        c.eps[1] = 0.1;
    };
    for dir in [checked_in(), checked_in_inline()] {
        let changed =
            compare_robot_tuned::<2, T>("_knobs", "arm2_95", &dir, |c, l| c.guard = l, (c, rust));
        assert!(
            changed > 100,
            "the new Λ, K_D, ε change τ on {changed} of 400 samples"
        );
    }
}

/// ε alone, set at run time, changes τ (the field is read, in the C as in the Rust): ε₁ halved
/// on the 2-DOF arm's (95) and on its scalar (89), the C agrees with the Rust so tuned and
/// both differ from the spec's controller on many samples.
#[test]
fn robot_eps_field_changes_tau() {
    use lac_generated::arm2_89::Arm2Scalar;
    use lac_generated::arm2_95::Arm2Smooth;
    for dir in [checked_in(), checked_in_inline()] {
        let changed = compare_robot_tuned::<2, Arm2Smooth>(
            "_eps",
            "arm2_95",
            &dir,
            |c, l| c.guard = l,
            ("c.eps[0] = 0.025;", |c| c.eps[0] = 0.025),
        );
        assert!(
            changed > 100,
            "ε₁ changes τ (95) on {changed} of 400 samples"
        );
        let changed = compare_robot_tuned::<2, Arm2Scalar>(
            "_eps",
            "arm2_89",
            &dir,
            |c, l| c.guard = l,
            ("c.eps[0] = 0.025;", |c| c.eps[0] = 0.025),
        );
        assert!(
            changed > 100,
            "ε₁ changes τ (89) on {changed} of 400 samples"
        );
    }
}

/// The LP baseline (97) has Λ and K_D as fields and no ε: set at run time, the C agrees with the
/// Rust so tuned.
#[test]
fn robot_knobs_of_the_lp_law() {
    use lac_generated::arm2_97::Arm2Lp as T;
    let c = "c.lambda[0] = 2.5; c.kd[0] = 4.0;";
    let rust = |c: &mut T| {
        c.lambda[0] = 2.5;
        c.kd[0] = 4.0;
    };
    for dir in [checked_in(), checked_in_inline()] {
        let changed =
            compare_robot_tuned::<2, T>("_knobs", "arm2_97", &dir, |c, l| c.guard = l, (c, rust));
        assert!(
            changed > 100,
            "the new Λ, K_D change τ on {changed} of 400 samples"
        );
    }
}

lac_macros::controller! {
    /// The paper's 2-DOF arm with (95), a range for every parameter and the joints' torque
    /// limited: the C's projection and its clip with anti-windup against the Rust's.
    pub robot Arm2Bounded {
        joints 2;
        params a1 in [0, 0.01], a2 in [0.2, 0.3], a3 in [0, 0.05];
        inertia [[a2 + a3 + 2 * a1 * cos(q2), a3 + a1 * cos(q2)], [a3 + a1 * cos(q2), a3]];
        coriolis [[-a1 * sin(q2) * dq2, -a1 * sin(q2) * (dq1 + dq2)], [a1 * sin(q2) * dq1, 0]];
        alpha fc1 in [0, 1], fv1 in [0, 1], fc2 in [0, 1], fv2 in [0, 1];
        friction [fc1 * sgn(dq1) + fv1 * dq1, fc2 * sgn(dq2) + fv2 * dq2];
        theta d1 in [0, 4], w1 in [0, 40], d2 in [0, 4], w2 in [0, 40];
        nonlinear 1: [d1] * [sgn(dq1) * exp(-dq1^2 * w1)] bounds g: [{d1: 1}], h: [{w1: dq1^2}], hbar: 1;
        nonlinear 2: [d2] * [sgn(dq2) * exp(-dq2^2 * w2)] bounds g: [{d2: 1}], h: [{w2: dq2^2}], hbar: 1;
        lambda [5, 5];
        kd [10, 10];
        gains a [5, 5, 5], alpha [3, 3, 3, 3], beta [50, 50, 50, 50];
        law smooth(eps = [0.05, 0.05]);
        limit tau in [[-20, 20], [-8, 8]];
    }
}

#[test]
fn arm2_bounded() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("c_output_arm2_bounded_src");
    std::fs::create_dir_all(&dir).unwrap();
    let c = lac_generator::generate_c(
        "arm2_bounded.lac",
        Arm2Bounded::SPEC,
        Default::default(),
        "",
    )
    .unwrap_or_else(|d| panic!("{d}"));
    let source = c.source.as_deref().expect("a source file");
    assert!(
        source.contains("lac_project(next[7], -self->guard, "),
        "β̂'s box has no lower end: the guard stands in for it"
    );
    assert!(source.contains("self->tau_min[1] = -8.0;\n    self->tau_max[1] = 8.0;"));
    assert!(source.contains("clipped |= lac_clip(&u[1], self->tau_min[1], self->tau_max[1]);"));
    std::fs::write(dir.join("arm2_bounded.h"), &c.header).unwrap();
    std::fs::write(dir.join("arm2_bounded.c"), source).unwrap();
    compare_robot::<2, Arm2Bounded>("arm2_bounded", &dir, |c, l| c.guard = l);
}

lac_macros::controller! {
    /// The paper's 2-DOF arm with a dynamic boundary layer: K_D and ε enter the layer states'
    /// rates u̇ too.
    pub robot Arm2Layer {
        joints 2;
        params a1, a2, a3;
        inertia [[a2 + a3 + 2 * a1 * cos(q2), a3 + a1 * cos(q2)], [a3 + a1 * cos(q2), a3]];
        coriolis [[-a1 * sin(q2) * dq2, -a1 * sin(q2) * (dq1 + dq2)], [a1 * sin(q2) * dq1, 0]];
        alpha fc1, fv1, fc2, fv2;
        friction [fc1 * sgn(dq1) + fv1 * dq1, fc2 * sgn(dq2) + fv2 * dq2];
        lambda [5, 5];
        kd [10, 10];
        gains a [5, 5, 5], alpha [3, 3, 3, 3];
        law layer(eps = [0.05, 0.05], gamma = [10, 10], gamma_h = [100, 100]);
    }
}

/// The layer law's Λ, K_D and ε as fields: its C, generated here, against its Rust (from the
/// proc macro) with the spec's values, then with K_D₁, ε₁ and Λ₂ changed at run time in both.
#[test]
fn arm2_layer_knobs() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("c_output_arm2_layer_src");
    std::fs::create_dir_all(&dir).unwrap();
    let c = lac_generator::generate_c("arm2_layer.lac", Arm2Layer::SPEC, Default::default(), "")
        .unwrap_or_else(|d| panic!("{d}"));
    std::fs::write(dir.join("arm2_layer.h"), &c.header).unwrap();
    std::fs::write(dir.join("arm2_layer.c"), c.source.as_deref().unwrap()).unwrap();
    compare_robot::<2, Arm2Layer>("arm2_layer", &dir, |c, l| c.guard = l);
    let changed = compare_robot_tuned::<2, Arm2Layer>(
        "_knobs",
        "arm2_layer",
        &dir,
        |c, l| c.guard = l,
        ("c.kd[0] = 20.0; c.eps[0] = 0.1; c.lambda[1] = 10.0;", |c| {
            c.kd[0] = 20.0;
            c.eps[0] = 0.1;
            c.lambda[1] = 10.0;
        }),
    );
    assert!(
        changed > 100,
        "the new K_D, ε, Λ change τ on {changed} of 400 samples"
    );
}

/// Every spec of `generated/specs/` has its C checked here.
#[test]
fn every_spec_is_compared() {
    let listed = include_str!("c_output.rs");
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("generated/specs");
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        let stem = path.file_stem().unwrap().to_string_lossy().into_owned();
        assert!(
            listed.contains(&format!("{stem}: \"{stem}\" =>")),
            "generated/specs/{stem}.lac has no C comparison in tests/c_output.rs"
        );
    }
}

/// Header-only controllers of both float types, a robot among them, in one translation unit:
/// the helpers are defined once per type, the file compiles cleanly and each `step` links.
#[test]
fn header_only_controllers_share_a_file() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("c_output_header_only_together");
    std::fs::create_dir_all(&dir).unwrap();
    let main = dir.join("main.c");
    std::fs::write(
        &main,
        "#include <stdio.h>\n#include \"stribeck_53.h\"\n#include \"stribeck_53_f32.h\"\n#include \"arm2_95.h\"\n#include \"stribeck_53.h\"\nint main(void)\n{\n    StribeckShaft a;\n    StribeckShaftF32 b;\n    Arm2Smooth c;\n    const double q[2] = {0.1, 0.2}, z[2] = {0.0, 0.0};\n    double tau[2];\n    stribeck_shaft_init(&a);\n    stribeck_shaft_f32_init(&b);\n    arm2_smooth_init(&c);\n    arm2_smooth_step(&c, q, z, z, z, z, 0.001, tau);\n    printf(\"%.17g %.9g %.17g\\n\", stribeck_shaft_step(&a, 0.5, 0.2, 0.001), (double)stribeck_shaft_f32_step(&b, 0.5f, 0.2f, 0.001f), tau[0]);\n    return 0;\n}\n",
    )
    .unwrap();
    let exe = dir.join("together");
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".into());
    let out = Command::new(&cc)
        .args(["-std=c99", "-pedantic", "-Wall", "-Wextra", "-Werror", "-I"])
        .arg(checked_in_inline())
        .arg(&main)
        .args(["-lm", "-o"])
        .arg(&exe)
        .output()
        .unwrap_or_else(|e| panic!("{cc} runs: {e}"));
    assert!(
        out.status.success(),
        "three header-only controllers in one file:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = run(&exe, "", "together");
    let got: Vec<f64> = text
        .split_whitespace()
        .map(|x| x.parse().unwrap())
        .collect();
    let mut a = lac_generated::stribeck_53::StribeckShaft::new();
    let mut b = lac_generated::stribeck_53_f32::StribeckShaftF32::new();
    let mut c = lac_generated::arm2_95::Arm2Smooth::new();
    let (q, z) = (nalgebra::Vector2::new(0.1, 0.2), nalgebra::Vector2::zeros());
    let tau = c.step(&q, &z, &z, &z, &z, 0.001);
    let want = [
        a.step(0.5, 0.2, 0.001),
        f64::from(b.step(0.5, 0.2, 0.001)),
        tau[0],
    ];
    for (g, w) in got.iter().zip(want) {
        assert!(
            (g - w).abs() <= 1e-6 * w.abs().max(1.0),
            "C {g} vs Rust {w}"
        );
    }
    assert_eq!(got.len(), 3);
}

/// The harness of the estimate API: prints the count, the names, the estimates after `init`,
/// then `set_estimates(in)` and prints `estimates` and each field named by the Rust's
/// `ESTIMATE_NAMES` (so a name in the wrong place, or a setter that writes the wrong field,
/// shows).
fn estimate_api_harness(stem: &str, ty: &str, real: &str, names: &[&str], input: &[f64]) -> String {
    let prefix = lac_generator::emit::c::snake(ty);
    let upper = prefix.to_uppercase();
    let n = names.len();
    let values: Vec<String> = input.iter().map(|v| format!("{v:?}")).collect();
    let mut s = format!(
        "#include <stdio.h>\n#include \"{stem}.h\"\nint main(void)\n{{\n    {ty} c;\n    const {real} in[{n}] = {{{}}};\n    {real} out[{n}];\n    {prefix}_init(&c);\n    printf(\"%d\\n\", (int){upper}_ESTIMATE_COUNT);\n    for (int k = 0; k < {upper}_ESTIMATE_COUNT; k++) printf(\"%s\\n\", {upper}_ESTIMATE_NAMES[k]);\n    {prefix}_estimates(&c, out);\n    for (int k = 0; k < {n}; k++) printf(\"%.17g\\n\", (double)out[k]);\n    {prefix}_set_estimates(&c, in);\n    {prefix}_estimates(&c, out);\n    for (int k = 0; k < {n}; k++) printf(\"%.17g\\n\", (double)out[k]);\n",
        values.join(", ")
    );
    for name in names {
        let _ = writeln!(s, "    printf(\"%.17g\\n\", (double)c.{name});");
    }
    s.push_str("    return 0;\n}\n");
    s
}

/// Checks a spec's C estimate API against its Rust: the count and names are the Rust's, the
/// estimates after `init` are the Rust's `new().estimates()`, and `set_estimates` then
/// `estimates` gives back exactly what was set, in the Rust's order, in both languages.
fn check_estimate_api(
    stem: &str,
    ty: &str,
    real: &str,
    names: &[&str],
    initial: &[f64],
    rust_round_trip: &dyn Fn(&[f64]) -> Vec<f64>,
) {
    let n = names.len();
    // Dyadic values, exact in f32 as in f64, and each different.
    let input: Vec<f64> = (0..n)
        .map(|k| 0.25 * k as f64 - 1.5 + (k * k) as f64 / 1024.0)
        .collect();
    assert_eq!(
        rust_round_trip(&input),
        input,
        "{stem}: the Rust round trip"
    );
    let harness = estimate_api_harness(stem, ty, real, names, &input);
    for dir in [checked_in(), checked_in_inline()] {
        let exe = build_as("_estimate_api", stem, &dir, &harness);
        let text = run(&exe, "", stem);
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 1 + 4 * n, "{stem}: {text}");
        assert_eq!(lines[0], n.to_string(), "{stem}: ESTIMATE_COUNT");
        assert_eq!(&lines[1..=n], names, "{stem}: ESTIMATE_NAMES");
        let numbers: Vec<f64> = lines[n + 1..].iter().map(|x| x.parse().unwrap()).collect();
        assert_eq!(&numbers[..n], initial, "{stem}: the estimates after init");
        assert_eq!(&numbers[n..2 * n], &input[..], "{stem}: set then get");
        assert_eq!(&numbers[2 * n..], &input[..], "{stem}: the fields by name");
    }
}

macro_rules! estimate_api_matches_rust {
    ($($test:ident: $stem:literal => $ty:ty, $real:ident;)*) => {$(
        #[test]
        fn $test() {
            type T = $ty;
            assert_eq!(T::ESTIMATE_COUNT, T::ESTIMATE_NAMES.len());
            assert_eq!(T::ESTIMATE_NAMES, T::ESTIMATES);
            let initial: Vec<f64> = T::new().estimates().iter().map(|&v| v as f64).collect();
            let name = std::any::type_name::<T>().rsplit("::").next().unwrap();
            let real = if stringify!($real) == "f64" { "double" } else { "float" };
            check_estimate_api($stem, name, real, &T::ESTIMATE_NAMES, &initial, &|v| {
                let mut c = T::new();
                let mut a = [0.0 as $real; T::ESTIMATE_COUNT];
                for (d, s) in a.iter_mut().zip(v) {
                    *d = *s as $real;
                }
                c.set_estimates(&a);
                c.estimates().iter().map(|&x| x as f64).collect()
            });
        }
    )*};
}

estimate_api_matches_rust! {
    estimate_api_stribeck_53: "stribeck_53" => lac_generated::stribeck_53::StribeckShaft, f64;
    estimate_api_stribeck_53_f32: "stribeck_53_f32" => lac_generated::stribeck_53_f32::StribeckShaftF32, f32;
    estimate_api_stribeck_53_fixed: "stribeck_53_fixed" => lac_generated::stribeck_53_fixed::StribeckShaft, f64;
    estimate_api_full_lipschitz: "full_lipschitz" => lac_generated::full_lipschitz::FullLipschitz, f64;
    estimate_api_arm2_95: "arm2_95" => lac_generated::arm2_95::Arm2Smooth, f64;
    estimate_api_ur5_95: "ur5_95" => lac_generated::ur5_95::Ur595, f64;
}

/// The harness of a robot's model functions: prints `PREFIX_TRUTH`, then reads θ and one
/// sample per line (q, q̇, t) and prints H (row-major), C·q̇ + g, g, the friction and q_d, q̇_d,
/// q̈_d at t.
fn model_harness(stem: &str, ty: &str, n: usize, p: usize) -> String {
    let prefix = lac_generator::emit::c::snake(ty);
    let upper = prefix.to_uppercase();
    let print = |v: &str, len: usize| {
        format!("        for (int i = 0; i < {len}; i++) printf(\"%.17g \", {v}[i]);\n")
    };
    format!(
        "#include <stdio.h>\n#include \"{stem}.h\"\nint main(void)\n{{\n    double theta[{p}], q[{n}], dq[{n}], t, H[{nn}], b[{n}], g[{n}], f[{n}], qd[{n}], dqd[{n}], ddqd[{n}];\n    for (int j = 0; j < {p}; j++) printf(\"%.17g \", {upper}_TRUTH[j]);\n    printf(\"\\n\");\n    for (int j = 0; j < {p}; j++) {{ if (scanf(\"%lf\", &theta[j]) != 1) return 1; }}\n    for (;;) {{\n        for (int i = 0; i < {n}; i++) {{ if (scanf(\"%lf\", &q[i]) != 1) return 0; }}\n        for (int i = 0; i < {n}; i++) {{ if (scanf(\"%lf\", &dq[i]) != 1) return 1; }}\n        if (scanf(\"%lf\", &t) != 1) return 1;\n        {prefix}_inertia(q, theta, H);\n        {prefix}_bias(q, dq, theta, b);\n        {prefix}_gravity(q, theta, g);\n        {prefix}_friction(q, dq, theta, f);\n        {prefix}_desired(t, qd, dqd, ddqd);\n{}{}{}{}{}{}{}        printf(\"\\n\");\n    }}\n}}\n",
        print("H", n * n),
        print("b", n),
        print("g", n),
        print("f", n),
        print("qd", n),
        print("dqd", n),
        print("ddqd", n),
        nn = n * n
    )
}

/// Parses a line of numbers printed with `%.17g` (`nan` as NaN).
fn numbers(line: &str) -> Vec<f64> {
    line.split_whitespace()
        .map(|x| {
            if x.contains("nan") {
                f64::NAN
            } else {
                x.parse().unwrap()
            }
        })
        .collect()
}

/// `a` and `b` agree to `tol` relative to max(1, |b|), NaN with NaN.
fn close(a: f64, b: f64, tol: f64) -> bool {
    (a.is_nan() && b.is_nan()) || a == b || (a - b).abs() <= tol * b.abs().max(1.0)
}

macro_rules! model_matches_rust {
    ($($test:ident: $stem:literal => $ty:ty, $n:literal joints;)*) => {$(
        /// The robot's C `inertia`, `bias`, `gravity`, `friction`, `desired` and `TRUTH` against the Rust's
        /// to round-off (1e-12 relative), over random states and parameters.
        #[test]
        fn $test() {
            type T = $ty;
            const N: usize = $n;
            let p = T::PARAMS.len();
            let name = std::any::type_name::<T>().rsplit("::").next().unwrap();
            let harness = model_harness($stem, name, N, p);
            let mut rng = Rng::new(41);
            let theta: Vec<f64> = (0..p).map(|_| rng.uniform(0.0, 2.0)).collect();
            let mut input: String = theta.iter().map(|t| format!("{t:e} ")).collect();
            input.push('\n');
            let mut rows = Vec::new();
            for _ in 0..60 {
                let row: Vec<f64> = (0..2 * N + 1).map(|_| rng.uniform(-3.0, 3.0)).collect();
                input.extend(row.iter().map(|v| format!("{v:e} ")));
                input.push('\n');
                rows.push(row);
            }
            let theta: [f64; T::PARAMS.len()] = theta.try_into().unwrap();
            for dir in [checked_in(), checked_in_inline()] {
                let exe = build_as("_model", $stem, &dir, &harness);
                let text = run(&exe, &input, $stem);
                let mut lines = text.lines();
                let truth = numbers(lines.next().unwrap());
                assert_eq!(truth.len(), p);
                for (c, r) in truth.iter().zip(T::TRUTH) {
                    assert!(close(*c, r, 0.0), "{}: TRUTH {c} vs {r}", $stem);
                }
                let lines: Vec<&str> = lines.collect();
                assert_eq!(lines.len(), rows.len(), "{}: one line per sample", $stem);
                for (row, line) in rows.iter().zip(lines) {
                    let q = nalgebra::SVector::<f64, N>::from_fn(|i, _| row[i]);
                    let dq = nalgebra::SVector::<f64, N>::from_fn(|i, _| row[N + i]);
                    let h = T::inertia(&q, &theta);
                    let g = T::gravity(&q, &theta);
                    let b = T::bias(&q, &dq, &theta);
                    let f = T::friction(&q, &dq, &theta);
                    let [qd, dqd, ddqd] = T::desired(row[2 * N]);
                    let mut want: Vec<f64> = (0..N * N).map(|k| h[(k / N, k % N)]).collect();
                    want.extend(b.iter().chain(&g).chain(&f).chain(&qd).chain(&dqd).chain(&ddqd));
                    let got = numbers(line);
                    assert_eq!(got.len(), want.len(), "{}: {line}", $stem);
                    for (k, (c_val, r_val)) in got.iter().zip(&want).enumerate() {
                        assert!(
                            close(*c_val, *r_val, 1e-12),
                            "{}, output {k}: C {c_val} vs Rust {r_val} at {row:?}", $stem
                        );
                    }
                }
            }
        }
    )*};
}

model_matches_rust! {
    model_arm2_95: "arm2_95" => lac_generated::arm2_95::Arm2Smooth, 2 joints;
    model_ur5_95: "ur5_95" => lac_generated::ur5_95::Ur595, 6 joints;
}

/// The tuning `config_*` sets, as C statements on `c` and as the same on the Rust's fields.
const STRIBECK_TUNING: &str = "c.gamma_fv = 2.0; c.gamma_stribeck_alpha = 3.0; c.gamma_stribeck_theta = 0.5; c.eps = 0.2; c.u_min = -0.7; c.u_max = 0.4; c.guard = 50.0;";

/// A controller's tunables (gains, ε, the actuator range, the limit) are members the C reads
/// at run time: set to other values than the spec's, the C's control, step and estimates are
/// the Rust's with its fields set alike (1e-12 relative); u stays in [u_min, u_max] and is
/// clipped at both ends on some samples; and the new ε changes the control inside the layer.
#[test]
fn config_fields_tune_a_controller() {
    use lac_generated::stribeck_53::StribeckShaft as T;
    let harness = format!(
        "#include <stdio.h>\n#include \"stribeck_53.h\"\nint main(void)\n{{\n    StribeckShaft c;\n    double v, e, dt, est[3];\n    stribeck_shaft_init(&c);\n    {STRIBECK_TUNING}\n    while (scanf(\"%lf %lf %lf\", &v, &e, &dt) == 3) {{\n        printf(\"%.17g \", stribeck_shaft_control(&c, v, e));\n        printf(\"%.17g \", stribeck_shaft_step(&c, v, e, dt));\n        stribeck_shaft_estimates(&c, est);\n        printf(\"%.17g %.17g %.17g\\n\", est[0], est[1], est[2]);\n    }}\n    return 0;\n}}\n"
    );
    let tune = |c: &mut T| {
        c.gamma_fv = 2.0;
        c.gamma_stribeck_alpha = 3.0;
        c.gamma_stribeck_theta = 0.5;
        c.eps = 0.2;
        c.u_min = -0.7;
        c.u_max = 0.4;
        c.guard = 50.0;
    };
    let mut rng = Rng::new(7);
    let rows: Vec<[f64; 3]> = (0..300)
        .map(|_| {
            [
                rng.uniform(-2.0, 2.0),
                rng.uniform(-0.3, 0.3),
                rng.uniform(1e-3, 0.05),
            ]
        })
        .collect();
    let input: String = rows
        .iter()
        .map(|r| format!("{:e} {:e} {:e}\n", r[0], r[1], r[2]))
        .collect();
    for dir in [checked_in(), checked_in_inline()] {
        let exe = build_as("_config", "stribeck_53", &dir, &harness);
        let text = run(&exe, &input, "stribeck_53");
        let (mut rust, mut spec) = (T::new(), T::new());
        tune(&mut rust);
        let (mut low, mut high, mut eps_shows) = (0, 0, 0);
        for (row, line) in rows.iter().zip(text.lines()) {
            let [v, e, dt] = *row;
            let before = rust.estimates();
            let control = rust.control(v, e);
            spec.set_estimates(&before);
            if e.abs() < 0.2 && (control - spec.control(v, e)).abs() > 1e-6 {
                eps_shows += 1;
            }
            let u = rust.step(v, e, dt);
            let mut want = vec![control, u];
            want.extend(rust.estimates());
            let got = numbers(line);
            assert_eq!(got.len(), want.len(), "{line}");
            for (g, w) in got.iter().zip(&want) {
                assert!(close(*g, *w, 1e-12), "C {g} vs Rust {w} at {row:?}");
            }
            assert!((-0.7..=0.4).contains(&u), "u = {u} outside [u_min, u_max]");
            if u == -0.7 || u == 0.4 {
                assert_eq!(
                    rust.estimates(),
                    before,
                    "estimates held on a clipped sample"
                );
                if u < 0.0 { low += 1 } else { high += 1 }
            }
        }
        assert_eq!(text.lines().count(), rows.len());
        assert!(
            low > 0 && high > 0,
            "clipped at both ends: {low} low, {high} high"
        );
        assert!(
            eps_shows > 0,
            "the new ε changes the control inside the layer"
        );
    }
}

/// A robot's per-joint torque ranges are members the C reads at run time: set to different
/// ranges per joint (with some gains retuned), the C's step and estimates are the Rust's with
/// its fields set alike; each τ_i stays in its own joint's range, each joint is clipped on some
/// sample where the other is not, and the estimates are held on every clipped sample.
#[test]
fn per_joint_limits_clip_per_joint() {
    use lac_generated::arm2_95::Arm2Smooth as T;
    let tuning = "c.tau_min[0] = -0.8; c.tau_max[0] = 0.6; c.tau_min[1] = -0.3; c.tau_max[1] = 1.5; c.gamma_a1 = 20.0; c.gamma_beta1_1 = 5.0;";
    let harness = format!(
        "#include <stdio.h>\n#include \"arm2_95.h\"\nint main(void)\n{{\n    Arm2Smooth c;\n    double x[10], dt, tau[2], est[ARM2_SMOOTH_ESTIMATE_COUNT];\n    arm2_smooth_init(&c);\n    {tuning}\n    for (;;) {{\n        for (int i = 0; i < 10; i++) {{ if (scanf(\"%lf\", &x[i]) != 1) return 0; }}\n        if (scanf(\"%lf\", &dt) != 1) return 1;\n        arm2_smooth_step(&c, x, x + 2, x + 4, x + 6, x + 8, dt, tau);\n        arm2_smooth_estimates(&c, est);\n        printf(\"%.17g %.17g\", tau[0], tau[1]);\n        for (int k = 0; k < ARM2_SMOOTH_ESTIMATE_COUNT; k++) printf(\" %.17g\", est[k]);\n        printf(\"\\n\");\n    }}\n}}\n"
    );
    let mut rng = Rng::new(11);
    let rows: Vec<Vec<f64>> = (0..300)
        .map(|_| {
            let mut r: Vec<f64> = (0..4).map(|_| rng.uniform(-1.0, 1.0)).collect();
            let near: Vec<f64> = r.iter().map(|x| x + rng.uniform(-0.1, 0.1)).collect();
            r.extend(near);
            r.extend((0..2).map(|_| rng.uniform(-2.0, 2.0)));
            r.push(rng.uniform(1e-3, 0.01));
            r
        })
        .collect();
    let input: String = rows
        .iter()
        .map(|r| r.iter().map(|v| format!("{v:e} ")).collect::<String>() + "\n")
        .collect();
    let (lo, hi) = ([-0.8, -0.3], [0.6, 1.5]);
    for dir in [checked_in(), checked_in_inline()] {
        let exe = build_as("_per_joint", "arm2_95", &dir, &harness);
        let text = run(&exe, &input, "arm2_95");
        let mut rust = T::new();
        (rust.tau_min, rust.tau_max) = (lo, hi);
        (rust.gamma_a1, rust.gamma_beta1_1) = (20.0, 5.0);
        let mut only = [0, 0];
        for (row, line) in rows.iter().zip(text.lines()) {
            let v = |i: usize| nalgebra::Vector2::new(row[2 * i], row[2 * i + 1]);
            let before = rust.estimates();
            let tau = rust.step(&v(0), &v(1), &v(2), &v(3), &v(4), row[10]);
            let mut want = vec![tau[0], tau[1]];
            want.extend(rust.estimates());
            let got = numbers(line);
            assert_eq!(got.len(), want.len(), "{line}");
            for (g, w) in got.iter().zip(&want) {
                assert!(close(*g, *w, 1e-12), "C {g} vs Rust {w} at {row:?}");
            }
            let at_end: Vec<bool> = (0..2)
                .map(|i| {
                    assert!((lo[i]..=hi[i]).contains(&tau[i]), "τ{i} = {}", tau[i]);
                    tau[i] == lo[i] || tau[i] == hi[i]
                })
                .collect();
            if at_end[0] || at_end[1] {
                assert_eq!(
                    rust.estimates(),
                    before,
                    "estimates held on a clipped sample"
                );
            }
            for i in 0..2 {
                if at_end[i] && !at_end[1 - i] {
                    only[i] += 1;
                }
            }
        }
        assert_eq!(text.lines().count(), rows.len());
        assert!(
            only[0] > 0 && only[1] > 0,
            "each joint clipped alone: {only:?}"
        );
    }
}

/// The README's firmware example (the `c` block under "## On a board, in C"): a 1 kHz loop on
/// the 2-DOF arm's C (`generated/c/arm2_95.h` and `.c`), with the desired trajectory, a torque
/// range per joint and the estimates logged by name. The board's `read_joints` and
/// `apply_torque` are the caller's.
fn firmware_snippet() -> &'static str {
    let readme = include_str!("../README.md");
    let section = &readme[readme
        .find("## On a board, in C")
        .expect("the README has the firmware section")..];
    let start = section.find("```c\n").expect("a C block") + 5;
    let len = section[start..].find("```").expect("the block ends");
    &section[start..start + len]
}

/// The board under [`firmware_snippet`] in the test: the arm itself (H, C·q̇ + g and the
/// friction of the model at its `TRUTH`), integrated by forward Euler at the loop's 1 ms for
/// 5 s; then the joint angles and rates, and the log.
const FIRMWARE_BOARD: &str = r#"
#define TICKS 5000
static double arm_q[2], arm_dq[2], arm_tau[2];

void read_joints(double q[2], double dq[2])
{
    q[0] = arm_q[0]; q[1] = arm_q[1]; dq[0] = arm_dq[0]; dq[1] = arm_dq[1];
}

void apply_torque(const double tau[2]) { arm_tau[0] = tau[0]; arm_tau[1] = tau[1]; }

int main(void)
{
    controller_start();
    for (unsigned long tick = 0; tick < TICKS; tick++) {
        double H[4], b[2], f[2];
        controller_tick(tick);
        arm2_smooth_inertia(arm_q, ARM2_SMOOTH_TRUTH, H);
        arm2_smooth_bias(arm_q, arm_dq, ARM2_SMOOTH_TRUTH, b);
        arm2_smooth_friction(arm_q, arm_dq, ARM2_SMOOTH_TRUTH, f);
        const double r0 = arm_tau[0] - b[0] - f[0], r1 = arm_tau[1] - b[1] - f[1];
        const double det = H[0] * H[3] - H[1] * H[2];
        const double a0 = (H[3] * r0 - H[1] * r1) / det, a1 = (H[0] * r1 - H[2] * r0) / det;
        arm_q[0] += 0.001 * arm_dq[0]; arm_q[1] += 0.001 * arm_dq[1];
        arm_dq[0] += 0.001 * a0; arm_dq[1] += 0.001 * a1;
    }
    printf("%.17g %.17g %.17g %.17g\n", arm_q[0], arm_q[1], arm_dq[0], arm_dq[1]);
    controller_log();
    return 0;
}
"#;

/// [`firmware_snippet`] compiles cleanly against the checked-in C (both layouts) and, run on
/// the simulated arm of [`FIRMWARE_BOARD`], does what the same loop on the Rust does: the
/// final state and every logged estimate agree to 1e-9 relative, the names are the Rust's, and
/// the arm tracks q_d (every joint within 0.05 rad of it over the last 3 s of the 5, where q_d swings over 1 rad; this run reaches 0.027).
#[test]
fn firmware_snippet_runs() {
    use lac_generated::arm2_95::Arm2Smooth as T;
    let program = format!("{}{FIRMWARE_BOARD}", firmware_snippet());
    let mut c = T::new();
    (c.tau_min, c.tau_max) = ([-10.0, -5.0], [10.0, 5.0]);
    let (mut q, mut dq) = (nalgebra::Vector2::zeros(), nalgebra::Vector2::zeros());
    let mut worst = 0.0f64;
    for tick in 0..5000u32 {
        let t = f64::from(tick) * 0.001;
        let [qd, dqd, ddqd] = T::desired(t);
        let tau = c.step(&q, &dq, &qd, &dqd, &ddqd, 0.001);
        let h = T::inertia(&q, &T::TRUTH);
        let b = T::bias(&q, &dq, &T::TRUTH);
        let f = T::friction(&q, &dq, &T::TRUTH);
        let (r0, r1) = (tau[0] - b[0] - f[0], tau[1] - b[1] - f[1]);
        let det = h[(0, 0)] * h[(1, 1)] - h[(0, 1)] * h[(1, 0)];
        let a0 = (h[(1, 1)] * r0 - h[(0, 1)] * r1) / det;
        let a1 = (h[(0, 0)] * r1 - h[(1, 0)] * r0) / det;
        if tick >= 2000 {
            worst = worst.max((q - qd).abs().max());
        }
        q += 0.001 * dq;
        dq += 0.001 * nalgebra::Vector2::new(a0, a1);
    }
    println!("largest |q − q_d| over the last 3 s: {worst:e} rad");
    assert!(
        worst < 0.05,
        "the arm tracks q_d: |q − q_d| reaches {worst} rad"
    );
    for dir in [checked_in(), checked_in_inline()] {
        let exe = build_as("_firmware", "arm2_95", &dir, &program);
        let text = run(&exe, "", "firmware");
        let mut lines = text.lines();
        let state = numbers(lines.next().unwrap());
        let want = [q[0], q[1], dq[0], dq[1]];
        for (g, w) in state.iter().zip(want) {
            assert!(close(*g, w, 1e-9), "the arm's state: C {g} vs Rust {w}");
        }
        let log: Vec<&str> = lines.collect();
        assert_eq!(log.len(), T::ESTIMATE_COUNT);
        for ((line, name), value) in log.iter().zip(T::ESTIMATE_NAMES).zip(c.estimates()) {
            let (n, v) = line.split_once(" = ").unwrap();
            assert_eq!(n, name);
            let v: f64 = v.parse().unwrap();
            assert!(close(v, value, 1e-9), "{name}: C {v} vs Rust {value}");
        }
    }
}

// ---- Chains (paper §3): the C of a `chain` spec against its Rust ----

/// What the comparison calls on a chain's Rust controller (they share no trait: each is a
/// struct with fixed-size arrays), slices in and vectors out.
trait ChainRust {
    const SPEC: &'static str;
    /// n, the states, and p, the parameters (and estimates).
    const N: usize;
    const P: usize;
    fn fresh() -> Self;
    fn set(&mut self, hat: &[f64]);
    fn hat(&self) -> Vec<f64>;
    fn rejected(&self) -> u32;
    fn errors(&self, x: &[f64], t: f64) -> Vec<f64>;
    fn control(&self, x: &[f64], t: f64) -> f64;
    fn rates(&self, x: &[f64], t: f64) -> Vec<f64>;
    fn step(&mut self, x: &[f64], t: f64, dt: f64) -> f64;
    fn lyapunov(&self, x: &[f64], t: f64, beta: &[f64]) -> f64;
    fn dynamics(x: &[f64], theta: &[f64], u: f64) -> Vec<f64>;
}

/// The harness for a chain's C (`r`: its float type): per line the estimates, x, t, dt, θ, β
/// and a u, read as doubles and converted; it sets the estimates and prints z, u, the rates,
/// V(β), ẋ(x, θ, u), step's u, the estimates after it and the rejected count.
fn chain_harness(stem: &str, ty: &str, r: &str, n: usize, p: usize) -> String {
    let prefix = lac_generator::emit::c::snake(ty);
    let total = 3 * p + n + 3;
    let print = |v: &str, len: usize| {
        format!("        for (int i = 0; i < {len}; i++) printf(\"%.17g \", (double){v}[i]);\n")
    };
    format!(
        "#include <stdio.h>\n#include \"{stem}.h\"\nint main(void)\n{{\n    {ty} c;\n    {prefix}_init(&c);\n    double in[{total}];\n    {r} v[{total}], z[{n}], r[{p}], dx[{n}], est[{p}];\n    for (;;) {{\n        for (int i = 0; i < {total}; i++) {{ if (scanf(\"%lf\", &in[i]) != 1) return 0; v[i] = ({r})in[i]; }}\n        const {r} *x = v + {p}, t = v[{p} + {n}], dt = v[{p} + {n} + 1];\n        const {r} *theta = v + {p} + {n} + 2, *beta = theta + {p}, u = beta[{p}];\n        {prefix}_set_estimates(&c, v);\n        {prefix}_errors(&c, x, t, z);\n{}        printf(\"%.17g \", (double){prefix}_control(&c, x, t));\n        {prefix}_rates(&c, x, t, r);\n{}        printf(\"%.17g \", (double){prefix}_lyapunov(&c, x, t, beta));\n        {prefix}_dynamics(x, theta, u, dx);\n{}        printf(\"%.17g \", (double){prefix}_step(&c, x, t, dt));\n        {prefix}_estimates(&c, est);\n{}        printf(\"%u\\n\", (unsigned)c.rejected);\n    }}\n}}\n",
        print("z", n),
        print("r", p),
        print("dx", n),
        print("est", p),
    )
}

/// Runs a chain's C in `c_dir` and its Rust over 400 random samples — states mostly in
/// [−2, 2] and now and then NaN, ±∞, huge or tiny, estimates in [0, 3], t in [0, 10] — and
/// compares every printed number to `tol` relative to max(1, |Rust|) (a NaN must be a NaN).
fn compare_chain<C: ChainRust>(stem: &str, c_dir: &Path, tol: f64) {
    let c = lac_generator::backstep::compile_str("SPEC", C::SPEC).unwrap_or_else(|d| panic!("{d}"));
    let (n, p) = (C::N, C::P);
    assert_eq!((c.chain.states.len(), c.chain.params.len()), (n, p));
    let ty = c.chain.name.to_string();
    let r = match c.chain.real {
        lac_generator::model::Real::F64 => "double",
        lac_generator::model::Real::F32 => "float",
    };
    let exe = build(stem, c_dir, &chain_harness(stem, &ty, r, n, p));
    let mut rng = Rng::new(41);
    let mut rows = Vec::new();
    let mut input = String::new();
    for _ in 0..400 {
        let mut row: Vec<f64> = (0..p).map(|_| rng.uniform(0.0, 3.0)).collect();
        row.extend((0..n).map(|_| value(&mut rng, 2.0)));
        row.push(rng.uniform(0.0, 10.0));
        row.push(rng.uniform(1e-4, 1e-2));
        row.extend((0..2 * p).map(|_| rng.uniform(0.0, 2.0)));
        row.push(value(&mut rng, 5.0));
        for v in &row {
            let _ = write!(input, "{v:e} ");
        }
        input.push('\n');
        rows.push(row);
    }
    let text = run(&exe, &input, stem);
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), rows.len(), "{stem}: one line per sample");
    let mut rust = C::fresh();
    let (mut rejected_seen, mut nan_seen) = (0u32, 0usize);
    for (k, (row, line)) in rows.iter().zip(&lines).enumerate() {
        let (hat, x) = (&row[..p], &row[p..p + n]);
        let (t, dt) = (row[p + n], row[p + n + 1]);
        let (theta, beta, u) = (
            &row[p + n + 2..2 * p + n + 2],
            &row[2 * p + n + 2..3 * p + n + 2],
            row[3 * p + n + 2],
        );
        rust.set(hat);
        let mut expected = rust.errors(x, t);
        expected.push(rust.control(x, t));
        expected.extend(rust.rates(x, t));
        expected.push(rust.lyapunov(x, t, beta));
        expected.extend(C::dynamics(x, theta, u));
        expected.push(rust.step(x, t, dt));
        expected.extend(rust.hat());
        let what = format!("{stem}, sample {k} ({row:?})");
        let rejected = agree(line.trim_end(), &expected, tol, &mut nan_seen, &what);
        assert_eq!(rejected, rust.rejected(), "{what}: rejected");
        rejected_seen = rejected;
    }
    assert!(
        rejected_seen > 10,
        "{stem}: bad samples were rejected ({rejected_seen})"
    );
    assert!(nan_seen > 0, "{stem}: some outputs were NaN");
}

/// [`ChainRust`] for an emitted chain controller `$ty` of `$n` states and `$p` parameters in
/// the float type `$r`: arguments rounded to it, results widened to f64.
macro_rules! chain_rust {
    ($ty:ty, $r:ty, $n:literal, $p:literal) => {
        impl ChainRust for $ty {
            const SPEC: &'static str = <$ty>::SPEC;
            const N: usize = $n;
            const P: usize = $p;
            fn fresh() -> Self {
                <$ty>::new()
            }
            fn set(&mut self, hat: &[f64]) {
                self.beta_hat = std::array::from_fn(|j| hat[j] as $r);
            }
            fn hat(&self) -> Vec<f64> {
                self.beta_hat.iter().map(|&b| b as f64).collect()
            }
            fn rejected(&self) -> u32 {
                self.rejected
            }
            fn errors(&self, x: &[f64], t: f64) -> Vec<f64> {
                let z = <$ty>::errors(self, &std::array::from_fn(|i| x[i] as $r), t as $r);
                z.iter().map(|&v| v as f64).collect()
            }
            fn control(&self, x: &[f64], t: f64) -> f64 {
                <$ty>::control(self, &std::array::from_fn(|i| x[i] as $r), t as $r) as f64
            }
            fn rates(&self, x: &[f64], t: f64) -> Vec<f64> {
                let r = <$ty>::rates(self, &std::array::from_fn(|i| x[i] as $r), t as $r);
                r.iter().map(|&v| v as f64).collect()
            }
            fn step(&mut self, x: &[f64], t: f64, dt: f64) -> f64 {
                let x = std::array::from_fn(|i| x[i] as $r);
                <$ty>::step(self, &x, t as $r, dt as $r) as f64
            }
            fn lyapunov(&self, x: &[f64], t: f64, beta: &[f64]) -> f64 {
                let x = std::array::from_fn(|i| x[i] as $r);
                let beta = std::array::from_fn(|j| beta[j] as $r);
                <$ty>::lyapunov(self, &x, t as $r, &beta) as f64
            }
            fn dynamics(x: &[f64], theta: &[f64], u: f64) -> Vec<f64> {
                let x = std::array::from_fn(|i| x[i] as $r);
                let theta = std::array::from_fn(|j| theta[j] as $r);
                let dx = <$ty>::dynamics(&x, &theta, u as $r);
                dx.iter().map(|&v| v as f64).collect()
            }
        }
    };
}

macro_rules! c_chain_matches_rust {
    ($($test:ident: $stem:literal => $ty:ty, $r:ty, $n:literal states, $p:literal params;)*) => {$(
        chain_rust!($ty, $r, $n, $p);
        #[test]
        fn $test() {
            let tol = if std::mem::size_of::<$r>() == 8 { 1e-12 } else { 1e-5 };
            for dir in [checked_in(), checked_in_inline()] {
                compare_chain::<$ty>($stem, &dir, tol);
            }
        }
    )*};
}

c_chain_matches_rust! {
    backstep_57: "backstep_57" => lac_generated::backstep_57::Generalized57, f64, 2 states, 2 params;
    backstep_57_f32: "backstep_57_f32" => lac_generated::backstep_57_f32::Generalized57F32, f32, 2 states, 2 params;
    backstep_lagged_shaft: "backstep_lagged_shaft" => lac_generated::backstep_lagged_shaft::LaggedShaft, f64, 3 states, 4 params;
    backstep_third: "backstep_third" => lac_generated::backstep_third::ThirdOrder, f64, 3 states, 2 params;
}
