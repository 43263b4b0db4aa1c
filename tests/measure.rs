//! The plant block's measurement as emitted — `signals`, `error` and `plant_rate` in Rust,
//! `NAME_signals` and `NAME_error` in C — against the plant block's own formulas, evaluated from
//! the spec's IR, at random states and times; and a spec without a plant block gets none.

use std::path::Path;
use std::process::Command;

use lac_generated::stribeck_53::StribeckShaft;
use lac_generator::ir::eval::{Env, eval};
use lac_verify::rng::Rng;

const SPEC: &str = include_str!("../generated/specs/stribeck_53.lac");

/// Random states around the plant's start, times, inputs: `(x, t, u)`.
fn samples() -> Vec<([f64; 2], f64, f64)> {
    let mut rng = Rng::new(0x3EA5);
    (0..200)
        .map(|_| {
            (
                [rng.uniform(-3.0, 3.0), rng.uniform(-3.0, 3.0)],
                rng.uniform(0.0, 20.0),
                rng.uniform(-5.0, 5.0),
            )
        })
        .collect()
}

#[test]
fn the_rust_measures_and_moves_as_the_plant_block_says() {
    let c = lac_generator::compile_str("stribeck_53.lac", SPEC).unwrap();
    let plant = c.model.plant.as_ref().unwrap();
    let g = &c.model.graph;
    assert_eq!(StribeckShaft::STATES, ["x", "xd"]);
    assert_eq!(StribeckShaft::PLANT_START.to_vec(), plant.init);
    assert_eq!(StribeckShaft::PLANT_THETA.to_vec(), plant.theta);
    let theta = StribeckShaft::PLANT_THETA;
    for (x, t, u) in samples() {
        let env = Env {
            states: &x,
            params: &theta,
            input: u,
            time: t,
            ..Env::default()
        };
        assert_eq!(
            StribeckShaft::signals(&x, t),
            [eval(g, plant.signals[0], &env)]
        );
        assert_eq!(StribeckShaft::error(&x, t), eval(g, plant.error, &env));
        let rate = StribeckShaft::plant_rate(&x, u, t, &theta);
        for (k, &d) in plant.derivs.iter().enumerate() {
            let want = eval(g, d, &env);
            assert!(
                (rate[k] - want).abs() <= 1e-14 * want.abs().max(1.0),
                "{k}: {rate:?} {want}"
            );
        }
    }
}

#[test]
fn the_c_measures_as_the_rust_does() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("measure_c");
    std::fs::create_dir_all(&dir).unwrap();
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("generated/c");
    let cases = samples();
    let mut main = String::from(
        "#include <stdio.h>\n#include \"stribeck_53.h\"\nint main(void)\n{\n    double out[1];\n",
    );
    for (x, t, _) in &cases {
        main.push_str(&format!(
            "    {{ const double x[2] = {{{:?}, {:?}}}; stribeck_shaft_signals(x, {t:?}, out); printf(\"%.17g %.17g\\n\", out[0], stribeck_shaft_error(x, {t:?})); }}\n",
            x[0], x[1]
        ));
    }
    main.push_str("    return STRIBECK_SHAFT_STATES == 2 ? 0 : 1;\n}\n");
    std::fs::write(dir.join("main.c"), main).unwrap();
    let exe = dir.join("main");
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".into());
    let built = Command::new(cc)
        .args(["-std=c99", "-pedantic", "-Wall", "-Wextra", "-Werror", "-I"])
        .arg(&src)
        .arg(dir.join("main.c"))
        .arg(src.join("stribeck_53.c"))
        .args(["-lm", "-o"])
        .arg(&exe)
        .output()
        .unwrap();
    assert!(
        built.status.success(),
        "{}",
        String::from_utf8_lossy(&built.stderr)
    );
    let run = Command::new(&exe).output().unwrap();
    assert!(run.status.success());
    let text = String::from_utf8(run.stdout).unwrap();
    let mut rows = 0;
    for ((x, t, _), line) in cases.iter().zip(text.lines()) {
        let v: Vec<f64> = line.split(' ').map(|s| s.parse().unwrap()).collect();
        assert_eq!(
            v,
            [
                StribeckShaft::signals(x, *t)[0],
                StribeckShaft::error(x, *t)
            ]
        );
        rows += 1;
    }
    assert_eq!(rows, cases.len());
}

#[test]
fn a_spec_without_a_plant_gets_no_measurement() {
    let spec = "pub controller C {\n    signals v;\n    error e: rate 1;\n    params a;\n    linear a * v;\n    law smooth(eps = 0.1);\n}\n";
    let rust = lac_generator::generate_str("c.lac", spec).unwrap().code;
    assert!(!rust.contains("fn signals") && !rust.contains("PLANT_START"));
    let c = lac_generator::generate_c("c.lac", spec, Default::default(), "c").unwrap();
    assert!(!c.header.contains("_signals(") && !c.header.contains("_STATES"));
}
