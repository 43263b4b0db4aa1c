//! Actuator limits with anti-windup (`limit u in [lo, hi]`): the shaft of (53) starting far
//! from its target with an actuator of ±5 (F_S = 3.5). Clipping u outside the controller
//! lets the estimates wind up while u is saturated; the spec's limit holds them on clipped
//! samples, and e is back in its band once saturation ends.

use lac_verify::simulate::{Run, Setup, simulate};

const SHAFT: &str = include_str!("../../generated/specs/stribeck_53.lac");

fn run(spec: &str) -> Run {
    let c = lac_generator::compile_str("SPEC", spec).unwrap_or_else(|d| panic!("{d}"));
    let setup = Setup::of_plant(&c, 1e-3, 40.0).expect("the spec has its plant");
    simulate(&c, &setup).unwrap()
}

/// The shaft from x = 20, with u clipped to ±5 by the plant (no limit in the law) or by the
/// law's own `limit u in [-5, 5]`.
fn specs() -> (String, String) {
    let far = SHAFT.replace("states x = 1, xd = 0;", "states x = 20, xd = 0;");
    assert_ne!(far, SHAFT, "the initial state was found");
    let clipped = far.replace("der(xd) = u -", "der(xd) = min(max(u, -5), 5) -");
    assert_ne!(clipped, far, "the plant's input was found");
    let limited = clipped.replace(
        "law smooth(eps = 0.05);",
        "law smooth(eps = 0.05);\n    limit u in [-5, 5];",
    );
    (clipped, limited)
}

fn largest_estimate(r: &Run) -> f64 {
    r.estimates
        .iter()
        .flatten()
        .fold(0.0_f64, |m, v| m.max(v.abs()))
}

#[test]
fn held_estimates_do_not_wind_up_and_the_loop_recovers() {
    let (clipped, limited) = specs();
    let (wound, held) = (run(&clipped), run(&limited));
    let (w, h) = (largest_estimate(&wound), largest_estimate(&held));
    assert!(w >= 10.0 * h, "wound up to {w}, held at {h}");
    let entered = held.entered().expect("e enters its band with the limit");
    assert!(
        held.tail_error() <= 0.05 * 1.02,
        "late |e| {}",
        held.tail_error()
    );
    println!(
        "largest estimate: {w:.1} clipped outside the law, {h:.2} with its limit; e enters its band at t = {entered:.2} s"
    );
}

lac_macros::controller! {
    /// A gradient law with an actuator range, through the macro.
    pub controller Limited {
        signals v;
        error e: rate 1, known e + v;
        params fv;
        linear fv * (-v);
        law sign;
        limit u in [-5, 5];
    }
}

/// The emitted `step` clips u to the range and holds the estimate on a clipped sample; within
/// the range it is the law.
#[test]
fn step_clips_u_and_holds_the_estimates_while_clipped() {
    let mut c = Limited::new();
    let u = c.step(10.0, 20.0, 0.01);
    assert_eq!((u, c.fv_hat), (-5.0, 0.0), "clipped: held");
    let free = c.control(0.1, 0.2);
    let rate = c.rates(0.1, 0.2)[0];
    let u = c.step(0.1, 0.2, 0.01);
    assert_eq!(u, free);
    assert!(
        (c.fv_hat - 0.01 * rate).abs() < 1e-15 && rate != 0.0,
        "adapts: {}",
        c.fv_hat
    );
}
