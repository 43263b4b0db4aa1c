//! The spec-level simulation of the §2.8 motor shaft: e enters its boundary layer, and the
//! trajectory through the law's IR is the trajectory of the emitted controller.

use lac_generated::stribeck_53::StribeckShaft;
use lac_generator::ir::eval::{Env, eval, eval_many};
use lac_verify::simulate::{Setup, simulate};

#[test]
fn shaft_53_enters_the_boundary_layer_and_matches_the_emitted_controller() {
    let c = lac_generator::compile_str("stribeck_53.lac", StribeckShaft::SPEC)
        .unwrap_or_else(|d| panic!("{d}"));
    let plant = c.model.plant.clone().expect("the spec has its plant");
    let setup = Setup::of_plant(&c, 1e-3, 20.0).unwrap();
    let run = simulate(&c, &setup).unwrap();
    assert!(
        run.entered().is_some_and(|t| t < 10.0),
        "e entered |e| ≤ ε at {:?}",
        run.entered()
    );
    assert!(
        run.tail_error() <= 0.05 * 1.02,
        "max |e| over the last 5 s: {}",
        run.tail_error()
    );

    // The same loop with the emitted controller in place of the IR.
    let g = &c.model.graph;
    let mut ctl = StribeckShaft::new();
    let mut s = plant.init.clone();
    let h = setup.dt / 4.0;
    for k in 0..run.t.len() {
        let t = k as f64 * setup.dt;
        let env = Env {
            states: &s,
            params: &setup.theta,
            time: t,
            ..Env::default()
        };
        let v = eval(g, plant.signals[0], &env);
        let e = eval(g, plant.error, &env);
        assert!(
            (e - run.e[k]).abs() <= 1e-9 * (1.0 + e.abs()),
            "step {k}: e = {e} vs {}",
            run.e[k]
        );
        let u = ctl.step(v, e, setup.dt);
        assert!(
            (u - run.u[k]).abs() <= 1e-9 * (1.0 + u.abs()),
            "step {k}: u = {u} vs {}",
            run.u[k]
        );
        let d = |s: &[f64]| {
            eval_many(
                g,
                &plant.derivs,
                &Env {
                    states: s,
                    params: &setup.theta,
                    input: u,
                    ..Env::default()
                },
            )
        };
        for _ in 0..4 {
            let add = |a: &[f64], b: &[f64], w: f64| {
                a.iter()
                    .zip(b)
                    .map(|(x, y)| x + w * y)
                    .collect::<Vec<f64>>()
            };
            let k1 = d(&s);
            let k2 = d(&add(&s, &k1, h / 2.0));
            let k3 = d(&add(&s, &k2, h / 2.0));
            let k4 = d(&add(&s, &k3, h));
            for (j, sj) in s.iter_mut().enumerate() {
                *sj += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
            }
        }
    }
}

/// A lagging sensor (`Sensor::filter`, `--velocity-filter`): a lag short against the loop's
/// time scale changes little, a lag of seconds loses the band (measured: the tail of |e| is
/// 0.05 at τ = 0.01 s and 7.5 at τ = 2 s over 40 s).
#[test]
fn a_short_sensor_lag_keeps_the_band_and_a_long_one_loses_it() {
    let c = lac_generator::compile_str("stribeck_53.lac", StribeckShaft::SPEC)
        .unwrap_or_else(|d| panic!("{d}"));
    let tail = |filter: f64| {
        let base = Setup::of_plant(&c, 1e-3, 40.0).unwrap();
        let setup = Setup {
            sensor: lac_verify::simulate::Sensor {
                filter,
                ..base.sensor
            },
            ..base
        };
        simulate(&c, &setup).unwrap().tail_error()
    };
    let (none, short, long) = (tail(0.0), tail(0.01), tail(2.0));
    assert!(short <= 0.05 * 1.01, "τ = 0.01 s: {short}");
    assert!(
        (short - none).abs() < 1e-3,
        "{short} vs {none} without a lag"
    );
    assert!(long > 1.0, "τ = 2 s: {long}");
}
