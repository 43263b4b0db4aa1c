//! The C99 output of every controller in `generated/c/` against its Rust twin in
//! `generated/src/`: each `.c` is compiled by the system C compiler (`$CC`, else `cc`) with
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

use lac_runtime::Controller;
use lac_verify::rng::Rng;

/// The harness for `stem`'s C: reads θ, the limit and the gains' scale, then one sample per
/// line (signals, e, dt), and prints control, rates, step's u, the estimates after it and V.
fn harness(stem: &str, c: &lac_generator::Compiled) -> String {
    let ty = c.model.name.to_string();
    let prefix = lac_generator::emit_c::snake(&ty);
    let r = match c.model.real {
        lac_generator::model::Real::F64 => "double",
        lac_generator::model::Real::F32 => "float",
    };
    let (ns, p) = (c.model.signals.len(), c.model.params.len());
    let n = c.law.estimates.len();
    let mut s = format!(
        "#include <stdio.h>\n#include \"{stem}.h\"\nint main(void)\n{{\n    {ty} c;\n    {prefix}_init(&c);\n    double theta_in[{}], limit, scale, x[{}], dt;\n    {r} theta[{}], xs[{}], rates[{}];\n",
        p.max(1),
        ns + 1,
        p.max(1),
        ns + 1,
        n.max(1)
    );
    let _ = writeln!(
        s,
        "    for (int j = 0; j < {p}; j++) {{ if (scanf(\"%lf\", &theta_in[j]) != 1) return 1; theta[j] = ({r})theta_in[j]; }}\n    if (scanf(\"%lf %lf\", &limit, &scale) != 2) return 1;\n    c.limit = ({r})limit;"
    );
    for est in &c.law.estimates {
        let g = lac_generator::emit::gain_name(&est.field);
        let _ = writeln!(s, "    c.{g} = c.{g} * ({r})scale;");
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
    for est in &c.law.estimates {
        let _ = writeln!(s, "        printf(\" %.17g\", (double)c.{});", est.field);
    }
    let _ = writeln!(
        s,
        "        printf(\" %.17g %u\\n\", (double){prefix}_lyapunov(&c, xs[{ns}], theta), (unsigned)c.rejected);\n    }}\n}}"
    );
    s
}

/// Compiles `stem`'s C with its harness into an executable in a fresh directory.
fn build(stem: &str, c: &lac_generator::Compiled) -> PathBuf {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("c_output_{stem}"));
    std::fs::create_dir_all(&dir).unwrap();
    let main = dir.join("main.c");
    std::fs::write(&main, harness(stem, c)).unwrap();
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
        .arg(root.join("generated/c"))
        .arg(root.join(format!("generated/c/{stem}.c")))
        .arg(&main)
        .arg("-lm")
        .arg("-o")
        .arg(&exe)
        .output()
        .unwrap_or_else(|e| panic!("{cc} runs: {e}"));
    assert!(
        out.status.success(),
        "{stem}.c does not compile cleanly:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    exe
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

/// Runs `C`'s C and Rust over the same samples and compares every printed number.
fn compare<C: Controller + Default>(
    stem: &str,
    tol: f64,
    to_f64: fn(C::Real) -> f64,
    from_f64: fn(f64) -> C::Real,
    set_limit: fn(&mut C, C::Real),
) {
    let c = lac_generator::compile_str("SPEC", C::SPEC).unwrap_or_else(|d| panic!("{d}"));
    let exe = build(stem, &c);
    let mut rng = Rng::new(17);
    let ns = C::Signals::default().as_ref().len();
    let p = C::Params::default().as_ref().len();
    let (limit, scale) = (50.0, 3.0);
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
    let mut child = Command::new(&exe)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .expect("the harness runs");
    child
        .stdin
        .take()
        .unwrap()
        .write_all(input.as_bytes())
        .unwrap();
    let out = child.wait_with_output().unwrap();
    assert!(out.status.success(), "{stem}: the harness failed");
    let text = String::from_utf8(out.stdout).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), rows.len(), "{stem}: one line per sample");
    let mut rust = C::default();
    set_limit(&mut rust, from_f64(limit));
    let mut gains = rust.gains();
    for g in gains.as_mut() {
        *g = from_f64(to_f64(*g) * scale);
    }
    rust.set_gains(&gains);
    let mut params = C::Params::default();
    for (d, s) in params.as_mut().iter_mut().zip(&theta) {
        *d = from_f64(*s);
    }
    let (mut rejected_seen, mut nan_seen) = (0u32, 0usize);
    for (k, (row, line)) in rows.iter().zip(&lines).enumerate() {
        let mut xs = C::Signals::default();
        for (d, s) in xs.as_mut().iter_mut().zip(row) {
            *d = from_f64(*s);
        }
        let (e, dt) = (from_f64(row[ns]), from_f64(row[ns + 1]));
        let mut expected = vec![to_f64(rust.control(&xs, e))];
        expected.extend(rust.rates(&xs, e).as_ref().iter().map(|&v| to_f64(v)));
        expected.push(to_f64(rust.step(&xs, e, dt)));
        expected.extend(rust.estimates().as_ref().iter().map(|&v| to_f64(v)));
        expected.push(to_f64(rust.lyapunov(e, &params)));
        let got: Vec<&str> = line.split(' ').collect();
        assert_eq!(got.len(), expected.len() + 1, "{stem}, sample {k}: {line}");
        for (i, (g, want)) in got.iter().zip(&expected).enumerate() {
            let g: f64 = if g.contains("nan") {
                f64::NAN
            } else {
                g.parse()
                    .unwrap_or_else(|_| panic!("{stem}: `{g}` is a number"))
            };
            let agree = if want.is_nan() {
                nan_seen += 1;
                g.is_nan()
            } else {
                g == *want || (g - want).abs() <= tol * want.abs().max(1.0)
            };
            assert!(
                agree,
                "{stem}, sample {k} ({row:?}), output {i}: C {g} vs Rust {want}\n{line}"
            );
        }
        let rejected: u32 = got[expected.len()].parse().unwrap();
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
            compare::<$ty>(
                $stem,
                if std::mem::size_of::<$real>() == 8 { 1e-12 } else { 1e-5 },
                |v| v as f64,
                |v| v as $real,
                |c, l| c.limit = l,
            );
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

/// Every controller spec of `generated/specs/` has its C checked here.
#[test]
fn every_controller_spec_is_compared() {
    let listed = include_str!("c_output.rs");
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("generated/specs");
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        let source = std::fs::read_to_string(&path).unwrap();
        if lac_generator::robot::is_robot(&source) {
            continue;
        }
        let stem = path.file_stem().unwrap().to_string_lossy().into_owned();
        assert!(
            listed.contains(&format!("{stem}: \"{stem}\" =>")),
            "generated/specs/{stem}.lac has no C comparison in tests/c_output.rs"
        );
    }
}
