//! A known input gain, ė = −k·e + φ₀ + f + b(x)·u (`error e: …, input b(x)`): the shaft of §2.8
//! with a known mass m = 2 (b = 1/m) is generated with u divided by b, verified (b's sign among
//! the claims), and converges in closed loop; a plant whose u enters with another coefficient,
//! or a b that depends on θ, is a located error.

use lac_verify::checks::lyapunov::{Domain, closed_loop, pointwise};
use lac_verify::prove::prove;

const SHAFT_MASS: &str = include_str!("specs/shaft_mass.lac");

lac_macros::controller! {
    /// The same shaft as `specs/shaft_mass.lac`, through the macro.
    pub controller ShaftMass {
        signals v;
        error e: rate 1, known e + v, input 1 / 2;
        params fc >= 0, fs >= 0, fv, w >= 0;
        linear fv * (-v);
        product stribeck: -[fc, fs] * [sgn(v) * (1 - exp(-v^2 * w)), sgn(v) * exp(-v^2 * w)]
            bounds auto, hbar: 1;
        law smooth(eps = 0.05);
    }
}

#[test]
fn u_is_the_unit_gain_law_divided_by_b() {
    let with = lac_generator::generate_str("SPEC", SHAFT_MASS).unwrap();
    let unit = SHAFT_MASS.replace(", input 1 / 2", "").replace(
        "der(xd) = (u - (2 * fc * sgn(xd) * (1 - exp(-xd^2 * w)) + 2 * fs * sgn(xd) * exp(-xd^2 * w) + 2 * fv * xd)) / 2;",
        "der(xd) = u - (fc * sgn(xd) * (1 - exp(-xd^2 * w)) + fs * sgn(xd) * exp(-xd^2 * w) + fv * xd);",
    );
    let unit = lac_generator::generate_str("SPEC", &unit).unwrap();
    let u = |law: &str| law.lines().next().unwrap().to_string();
    assert_eq!(u(&with.law), format!("u = ({})/0.5", &u(&unit.law)[4..]));
    // The estimates move as with b = 1: the error dynamics are the same after u/b.
    assert_eq!(
        with.law.lines().skip(1).collect::<Vec<_>>(),
        unit.law.lines().skip(1).collect::<Vec<_>>()
    );
}

#[test]
fn the_gain_s_sign_is_proved_with_the_bounds() {
    let report = prove(SHAFT_MASS);
    report.assert_all_proved();
    assert!(report.verdict("input: b(x) > 0").is_some(), "{report}");
    let negative = prove(
        "pub controller C { signals v in [-3, 3]; error e: rate 1, input -1 / (2 + v^2);
            params fv; linear fv * v; law sign; }",
    );
    let v = negative.verdict("input: b(x) < 0").expect("the sign claim");
    assert!(v.outcome.is_proved(), "{negative}");
}

#[test]
fn the_lyapunov_checks_pass_with_the_gain() {
    let r = pointwise::<ShaftMass>(4000, Domain::default(), 3);
    assert!(r.violation.is_none(), "{:?}", r.violation);
    for seed in 0..3 {
        let run = closed_loop::<ShaftMass>(1e-3, 30.0, seed);
        assert!(
            run.entered.is_some(),
            "seed {seed}: e never entered its band"
        );
    }
}

#[test]
fn a_wrong_gain_or_a_gain_with_theta_is_a_located_error() {
    // The plant's u enters with coefficient 1 while the spec says 1/2.
    let wrong = SHAFT_MASS.replace("input 1 / 2", "input 1 / 4");
    let err = lac_generator::compile_str("SPEC", &wrong)
        .err()
        .expect("refused")
        .to_string();
    assert!(
        err.contains("u enters the plant's ė with coefficient 0.5") && err.contains("give 0.25"),
        "{err}"
    );
    let theta = SHAFT_MASS.replace("input 1 / 2", "input 1 / (2 + fv^2)");
    let err = lac_generator::compile_str("SPEC", &theta)
        .err()
        .expect("refused")
        .to_string();
    assert!(
        err.contains("SPEC:5:41") && err.contains("may depend on the signals only"),
        "{err}"
    );
}

/// The spec's own plant, m·ẍ = u − m·F(ẋ) with m = 2, simulated with the generated law: e
/// enters its band and stays there.
#[test]
fn the_shaft_with_a_mass_converges_on_its_plant() {
    use lac_verify::simulate::{Setup, simulate};
    let c = lac_generator::compile_str("shaft_mass.lac", SHAFT_MASS).unwrap();
    let setup = Setup::of_plant(&c, 1e-3, 20.0).expect("the spec has its plant");
    let run = simulate(&c, &setup).unwrap();
    assert!(
        run.entered().is_some_and(|t| t < 10.0),
        "entered at {:?}",
        run.entered()
    );
    assert!(
        run.tail_error() <= 0.05 * 1.02,
        "late |e| {}",
        run.tail_error()
    );
}
