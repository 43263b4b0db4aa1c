//! The sampled-data check at a deployment period (issue: deployment on a board): the IR
//! simulation of a manipulator agrees with its compiled controller; the 2-DOF arm's (95) with
//! ε = 0.05 fails at 1 ms and 2 ms, the largest period that passes lies below, and the
//! suggested ε — written into the spec's text and compiled again — passes at that period; the
//! same for the Stribeck shaft's (53) at 0.2 s; and the check's criteria fail where they must.

use lac_generated::arm2_95::Arm2Smooth;
use lac_runtime::Manipulator;
use lac_verify::simulate::arm::{self, ArmSetup};
use lac_verify::simulate::robot::{self, Hardware};
use lac_verify::simulate::sampled::{self, Options, Spec};

const ARM: &str = include_str!("../../generated/specs/arm2_95.lac");
const SHAFT: &str = include_str!("../../generated/specs/stribeck_53.lac");

/// The arm's campaign: the CLI's (4 scenarios of 10 s) under `LAC_HEAVY`, else 2 of 4 s — long
/// enough for ε = 0.05 to diverge at 1 ms (t ≈ 1.9 s) and 2 ms (t ≈ 0.5 s).
fn arm_options() -> Options {
    if std::env::var_os("LAC_HEAVY").is_some() {
        Options::default()
    } else {
        Options {
            t_end: Some(4.0),
            scenarios: 2,
            ..Options::default()
        }
    }
}

fn arm_spec(text: &str) -> lac_generator::robot::CompiledRobot {
    lac_generator::robot::compile_str("arm2_95.lac", text).unwrap_or_else(|d| panic!("{d}"))
}

fn shaft_spec(text: &str) -> lac_generator::Compiled {
    lac_generator::compile_str("stribeck_53.lac", text).unwrap_or_else(|d| panic!("{d}"))
}

/// The spec's text with its `law smooth(…)` line replaced by `line`, as a user applies the
/// suggestion.
fn applied(text: &str, line: &str) -> String {
    let mut found = false;
    let out: Vec<String> = text
        .lines()
        .map(|l| {
            if l.trim_start().starts_with("law smooth") {
                found = true;
                line.to_string()
            } else {
                l.to_string()
            }
        })
        .collect();
    assert!(found, "the spec has a smooth law line");
    out.join("\n")
}

#[test]
fn the_ir_simulation_of_an_arm_is_its_compiled_controllers() {
    let c = arm_spec(ARM);
    let (dt, t_end) = (1e-4, 1.0);
    let ir = arm::simulate(&c, &ArmSetup::of_spec(&c, dt, t_end)).unwrap();
    let desired = |t: f64| {
        let [q, dq, ddq] = Arm2Smooth::desired(t);
        [q.data.0[0], dq.data.0[0], ddq.data.0[0]]
    };
    let compiled = robot::simulate(
        &mut Arm2Smooth::new(),
        &Arm2Smooth::TRUTH,
        desired,
        dt,
        t_end,
        4,
        Hardware::default(),
        1,
    );
    assert_eq!(ir.t.len(), compiled.t.len());
    assert!(ir.diverged.is_none() && compiled.diverged.is_none());
    for k in (0..ir.t.len()).step_by(97) {
        for i in 0..2 {
            let (a, b) = (ir.torque[k][i], compiled.torque[k][i]);
            assert!(
                (a - b).abs() <= 1e-9 * (1.0 + b.abs()),
                "τ{} at t = {}: IR {a}, compiled {b}",
                i + 1,
                ir.t[k]
            );
        }
        let (a, b) = (ir.v[k], compiled.v[k]);
        assert!(
            (a - b).abs() <= 1e-9 * (1.0 + b.abs()),
            "V at {}: {a} vs {b}",
            ir.t[k]
        );
    }
    assert_eq!(Arm2Smooth::EPS, Some([0.05, 0.05]));
}

#[test]
fn the_arm_at_1_ms_and_2_ms_fails_and_the_suggested_eps_passes() {
    let c = arm_spec(ARM);
    let opts = arm_options();
    for dt in [1e-3, 2e-3] {
        let at = sampled::check(Spec::Robot(&c), dt, None, &opts).unwrap();
        let why = at.failure().and_then(|o| o.failure.clone());
        assert!(!at.passed(), "ε = 0.05 at {dt} s: {:?}", at.outcomes);
        let predicted = sampled::predict(Spec::Robot(&c), &at, &opts)
            .unwrap()
            .expect("a period the linearisation holds");
        println!("arm2_95 at {dt} s: {why:?}; predicted limit {predicted:.3e} s");
        assert!(predicted > 0.0 && predicted < dt, "predicted {predicted}");
        let eps = sampled::suggest_eps(Spec::Robot(&c), dt, &opts, |_| {})
            .unwrap()
            .expect("a wider layer passes");
        assert!(eps.iter().all(|&e| e > 0.05), "{eps:?}");
        // Applied as the user would: the printed line in the spec, compiled again.
        let line = Spec::Robot(&c).law_line(&eps);
        let redesigned = arm_spec(&applied(ARM, &format!("    {line}")));
        let v = sampled::check(Spec::Robot(&redesigned), dt, None, &opts).unwrap();
        println!(
            "  suggested `{line}`: {:?}",
            v.failure().map(|o| &o.failure)
        );
        assert!(v.passed(), "`{line}` at {dt} s: {:?}", v.outcomes);
    }
}

#[test]
fn the_arms_largest_period_lies_below_1_ms_and_passes() {
    let c = arm_spec(ARM);
    let opts = arm_options();
    let (lo, hi) = sampled::max_dt(Spec::Robot(&c), None, 1e-3, &opts, |_| {}).unwrap();
    let (lo, hi) = (lo.expect("some period passes"), hi.expect("1 ms fails"));
    println!("arm2_95, ε = 0.05: largest period between {lo:.4e} and {hi:.4e} s");
    assert!(lo < hi && hi <= 1e-3 && hi / lo <= 1.03 + 1e-12);
    assert!(
        sampled::check(Spec::Robot(&c), lo, None, &opts)
            .unwrap()
            .passed()
    );
    assert!(
        !sampled::check(Spec::Robot(&c), hi, None, &opts)
            .unwrap()
            .passed()
    );
}

#[test]
fn the_shaft_at_a_fifth_of_a_second_fails_and_the_suggested_eps_passes() {
    let c = shaft_spec(SHAFT);
    let opts = Options::default();
    assert!(
        sampled::check(Spec::Controller(&c), 1e-3, None, &opts)
            .unwrap()
            .passed()
    );
    let dt = 0.2;
    let at = sampled::check(Spec::Controller(&c), dt, None, &opts).unwrap();
    assert!(!at.passed(), "{:?}", at.outcomes);
    let k = 2.0 / at.continuous_limit();
    // Inside the band k_eff = k + σ′·Σβ̂w: well above the rate k = 1 of the error dynamics.
    assert!(k > 10.0, "k_eff = {k}");
    let eps = sampled::suggest_eps(Spec::Controller(&c), dt, &opts, |_| {})
        .unwrap()
        .expect("a wider layer passes");
    let line = Spec::Controller(&c).law_line(&eps);
    let redesigned = shaft_spec(&applied(SHAFT, &format!("    {line}")));
    let v = sampled::check(Spec::Controller(&redesigned), dt, None, &opts).unwrap();
    println!("stribeck_53 at {dt} s: fails with ε = 0.05, `{line}` passes");
    assert!(v.passed(), "`{line}`: {:?}", v.outcomes);
}

#[test]
fn a_loop_that_never_reaches_its_band_fails_and_the_sign_law_has_no_eps_to_suggest() {
    // The shaft for 0.5 s only: e(0) = 1 cannot reach |e| ≤ 0.05 at rate 1, at any period.
    let c = shaft_spec(SHAFT);
    let short = Options {
        t_end: Some(0.5),
        ..Options::default()
    };
    let v = sampled::check(Spec::Controller(&c), 1e-3, None, &short).unwrap();
    let why = v.failure().and_then(|o| o.failure.clone()).expect("fails");
    assert!(why.contains("never entered its band"), "{why}");
    let sign = shaft_spec(&applied(SHAFT, "    law sign;"));
    assert_eq!(Spec::Controller(&sign).eps(), None);
    assert_eq!(
        sampled::suggest_eps(Spec::Controller(&sign), 0.2, &Options::default(), |_| {}).unwrap(),
        None
    );
}

/// What a verdict says, to compare: each scenario's label, failure and largest k_eff, bit
/// for bit, and the fastest mode.
fn reading(v: &sampled::Verdict) -> Vec<(String, Option<String>, u64, Option<String>)> {
    v.outcomes
        .iter()
        .map(|o| {
            let mode = o.mode.as_ref().map(|m| m.sentence());
            (o.label.clone(), o.failure.clone(), o.k_eff.to_bits(), mode)
        })
        .collect()
}

#[test]
fn the_verdict_is_the_same_on_any_number_of_threads() {
    let c = arm_spec(ARM);
    let base = Options {
        t_end: Some(2.5),
        scenarios: 4,
        ..Options::default()
    };
    for dt in [1e-3, 5e-4] {
        let on = |threads: usize| {
            let opts = Options {
                threads,
                ..base.clone()
            };
            sampled::check(Spec::Robot(&c), dt, None, &opts).unwrap()
        };
        let one = on(1);
        for threads in [2, 3, 4] {
            assert_eq!(
                reading(&on(threads)),
                reading(&one),
                "{dt} s, {threads} threads"
            );
        }
        // The searches' early stop gives the same pass or fail.
        let early = Options {
            stop_at_failure: true,
            threads: 2,
            ..base.clone()
        };
        let stopped = sampled::check(Spec::Robot(&c), dt, None, &early).unwrap();
        assert_eq!(stopped.passed(), one.passed(), "{dt} s");
    }
}

#[test]
fn a_failing_period_names_the_knob_of_the_fastest_mode() {
    let c = arm_spec(ARM);
    let v = sampled::check(Spec::Robot(&c), 1e-3, None, &arm_options()).unwrap();
    assert!(!v.passed());
    let m = v.fastest_mode().expect("the arm has a fastest mode");
    println!("arm2_95 at 1 ms: {}", m.sentence());
    assert!(m.joint < 2);
    assert_eq!(m.kd, 10.0, "the spec's K_D");
    assert!(m.gain >= m.kd * (1.0 - 1e-6), "−∂τ/∂q̇ holds K_D: {m:?}");
    // Within the proved m·I ⪯ H ⪯ M·I (m = 0.0084, M = 0.58 at the true a).
    assert!((0.0084..=0.58).contains(&m.lambda_min_h), "{m:?}");
    assert!(m.k_eff >= m.gain / 0.58 * 0.5, "{m:?}");
    assert!(m.sentence().contains(&format!("joint {}", m.joint + 1)));
}
