//! Backstepping (paper §3, docs/backstepping.md) on the paper's (57) with an NP φ, the spec
//! `generated/specs/backstep_57.lac`: its claims proved (and a bound too small refuted), the
//! emitted controller (`lac_generated::backstep_57`, kept fresh by the golden test and checked
//! here against the spec) checked pointwise against V̇ ≤ −Σkᵢzᵢ² − σΣβ̃ⱼβ̂ⱼ + κ(Σεᵢ)(Σβⱼ) and in
//! closed loop against V(t) ≤ V(0)e^−λt + c/λ, and three wrong designs caught by the same check.
//! The same for the shaft behind an actuator lag ([`lagged_shaft`]) and a third-order chain
//! ([`third_order`]), each from its spec in `generated/specs/`.

use lac_generated::backstep_57 as emitted;
use lac_generated::backstep_lagged_shaft as lagged_shaft_emitted;
use lac_generated::backstep_third as third_order_emitted;
#[path = "backstep/lagged_shaft_tests.rs"]
mod lagged_shaft;
#[path = "backstep/third_order_tests.rs"]
mod third_order;

use emitted::Generalized57;
use lac_generator::backstep::design::Mutation;
use lac_generator::backstep::{CompiledChain, compile_with};
use lac_verify::checks::backstep::{Allowance, ChainLaw, DesignLaw, closed_loop, pointwise};

/// The text of `generated/specs/<file>`.
fn spec(file: &str) -> String {
    let path = format!("{}/../generated/specs/{file}", env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(path).expect("the example spec")
}

fn source() -> String {
    spec("backstep_57.lac")
}

/// The spec's design, with `mutation`.
fn compile_spec(source: &str, mutation: Mutation) -> CompiledChain {
    let tokens: proc_macro2::TokenStream = source.parse().expect("tokens");
    compile_with(tokens, mutation).unwrap_or_else(|e| panic!("{e}"))
}

fn compiled(mutation: Mutation) -> CompiledChain {
    compile_spec(&source(), mutation)
}

/// The controller generated from `generated/specs/<file>` is the one checked in as
/// `generated/src/<stem>.rs`, the module of `lac_generated` these tests run (the golden test
/// rewrites it with `LAC_BLESS=1`), and its law is printed level by level.
fn assert_fresh(file: &str) {
    let name = format!("generated/specs/{file}");
    let generated =
        lac_generator::generate_str(&name, &spec(file)).unwrap_or_else(|d| panic!("{d}"));
    let stem = file.trim_end_matches(".lac");
    let path = format!("{}/../generated/src/{stem}.rs", env!("CARGO_MANIFEST_DIR"));
    let checked_in = std::fs::read_to_string(&path).expect("the emitted controller");
    assert!(
        checked_in == generated.code,
        "generated/src/{stem}.rs is stale: regenerate with `LAC_BLESS=1 cargo test -p lipschitz-ac --test golden`"
    );
    let law = &generated.law;
    assert!(
        law.starts_with("z1 = ") && law.contains("\nα1 = ") && law.contains("\nu = "),
        "{law}"
    );
}

/// Runs `$body` with an emitted controller `$ty` (n states, p estimates) as the law.
macro_rules! with_emitted_law {
    ($ty:ty, $n:literal, $p:literal, $body:expr) => {{
        let with_hat = |hat: &[f64]| {
            let mut c = <$ty>::new();
            c.beta_hat = hat.try_into().expect("the estimates");
            c
        };
        let xs = |x: &[f64]| -> [f64; $n] { x.try_into().expect("the states") };
        let errors = |x: &[f64], t: f64, hat: &[f64]| with_hat(hat).errors(&xs(x), t).to_vec();
        let control = |x: &[f64], t: f64, hat: &[f64]| with_hat(hat).control(&xs(x), t);
        let rates = |x: &[f64], t: f64, hat: &[f64]| with_hat(hat).rates(&xs(x), t).to_vec();
        let dynamics = |x: &[f64], th: &[f64], u: f64| {
            let th: [f64; $p] = th.try_into().expect("the parameters");
            <$ty>::dynamics(&xs(x), &th, u).to_vec()
        };
        let law = lac_verify::checks::backstep::ChainLaw {
            errors: &errors,
            control: &control,
            rates: &rates,
            dynamics: &dynamics,
        };
        $body(&law)
    }};
}
pub(crate) use with_emitted_law;

fn with_hat(hat: &[f64]) -> Generalized57 {
    let mut c = Generalized57::new();
    c.beta_hat = hat.try_into().expect("two estimates");
    c
}

fn x2(x: &[f64]) -> &[f64; 2] {
    x.try_into().expect("two states")
}

/// Checks `body` with the emitted controller's functions as the law.
fn with_emitted<T>(body: impl FnOnce(&ChainLaw) -> T) -> T {
    let errors = |x: &[f64], t: f64, hat: &[f64]| with_hat(hat).errors(x2(x), t).to_vec();
    let control = |x: &[f64], t: f64, hat: &[f64]| with_hat(hat).control(x2(x), t);
    let rates = |x: &[f64], t: f64, hat: &[f64]| with_hat(hat).rates(x2(x), t).to_vec();
    let dynamics = |x: &[f64], th: &[f64], u: f64| {
        Generalized57::dynamics(x2(x), th.try_into().expect("two parameters"), u).to_vec()
    };
    body(&ChainLaw {
        errors: &errors,
        control: &control,
        rates: &rates,
        dynamics: &dynamics,
    })
}

/// Checks `body` with the (possibly mutated) design's IR as the law.
fn with_design<T>(c: &CompiledChain, body: impl FnOnce(&ChainLaw) -> T) -> T {
    let d = DesignLaw(c);
    let errors = |x: &[f64], t: f64, hat: &[f64]| d.errors(x, t, hat);
    let control = |x: &[f64], t: f64, hat: &[f64]| d.control(x, t, hat);
    let rates = |x: &[f64], t: f64, hat: &[f64]| d.rates(x, t, hat);
    let dynamics = |x: &[f64], th: &[f64], u: f64| d.dynamics(x, th, u);
    body(&ChainLaw {
        errors: &errors,
        control: &control,
        rates: &rates,
        dynamics: &dynamics,
    })
}

#[test]
fn emitted_controller_is_fresh() {
    assert_fresh("backstep_57.lac");
}

#[test]
fn every_claim_of_the_chain_is_proved() {
    let report = lac_verify::prove(Generalized57::SPEC);
    let names: Vec<&str> = report
        .verdicts
        .iter()
        .map(|v| v.claim.name.as_str())
        .collect();
    assert!(
        names.contains(&"x1.th1") && names.contains(&"x1.th2"),
        "{names:?}"
    );
    report.assert_all_proved();
}

#[test]
fn a_bound_too_small_for_the_range_is_refuted() {
    // |∂φ/∂θ₂| = θ₁·x₁²·exp(−θ₂x₁²) reaches 2·x₁²·exp(−0.5·x₁²) > x₁² for small x₁.
    let wrong = source().replace("th2: 2 * x1^2", "th2: x1^2");
    assert_ne!(wrong, source());
    let report = lac_verify::prove(&wrong);
    let v = report.verdict("x1.th2").expect("the claim of θ₂'s bound");
    assert!(v.outcome.is_refuted(), "{:?}", v.outcome);
    assert!(report.verdict("x1.th1").expect("θ₁'s").outcome.is_proved());
}

#[test]
fn emitted_step_meets_the_pointwise_bound() {
    let a = Allowance::of(&compiled(Mutation::None));
    let checked = with_emitted(|law| pointwise(law, &a, 4000, 2.0, 7));
    assert_eq!(checked.map_err(|v| format!("{v:?}")), Ok(4000));
}

#[test]
fn the_design_ir_and_the_emitted_code_agree() {
    let c = compiled(Mutation::None);
    let d = DesignLaw(&c);
    let (x, hat, t) = ([0.7, -1.3], [0.4, 1.9], 0.9);
    let emitted = with_hat(&hat);
    let u = d.control(&x, t, &hat);
    assert!(
        (u - emitted.control(&x, t)).abs() <= 1e-12 * (1.0 + u.abs()),
        "{u}"
    );
    assert_eq!(d.rates(&x, t, &hat), emitted.rates(&x, t).to_vec());
}

fn caught(mutation: Mutation) -> bool {
    let c = compiled(mutation);
    let a = Allowance::of(&c);
    with_design(&c, |law| pointwise(law, &a, 4000, 2.0, 7)).is_err()
}

#[test]
fn the_unmutated_design_passes_the_same_check() {
    assert!(!caught(Mutation::None));
}

#[test]
fn a_flipped_partial_of_alpha_is_caught() {
    assert!(caught(Mutation::FlipPartial { level: 1, state: 0 }));
}

#[test]
fn a_dropped_time_term_of_alpha_dot_is_caught() {
    assert!(caught(Mutation::DropTimeTerm { level: 1 }));
}

#[test]
fn a_dropped_estimate_term_of_alpha_dot_is_caught() {
    assert!(caught(Mutation::DropEstimateTerm { level: 1 }));
}

#[test]
fn the_closed_loop_stays_within_the_lyapunov_bound_and_ends_inside_the_ultimate_bound() {
    let a = Allowance::of(&compiled(Mutation::None));
    let theta = [1.5, 1.2];
    let run =
        with_emitted(|law| closed_loop(law, &a, &[1.0, 0.0], &[0.0, 0.0], &theta, 20.0, 1e-4));
    assert!(run.worst_excess <= 1e-9, "{run:?}");
    assert!(run.final_z1 <= run.ultimate, "{run:?}");
    // The bound is loose: the tracking error itself is far inside it.
    assert!(run.final_z1 < 0.2, "{run:?}");
}

/// At 0.1 ms. At 1 ms this design diverges: near z = 0 the loop's rate grows like β̂·M²/ε
/// (docs/backstepping.md, "Stiffness: the limit of this design"), too fast for a 1 ms hold
/// with these gains.
#[test]
fn the_sampled_step_tracks_the_reference() {
    let theta = [1.5, 1.2];
    let mut c = Generalized57::new();
    let (mut x, dt) = ([1.0, 0.0], 1e-4);
    for k in 0..200_000 {
        let t = k as f64 * dt;
        let u = c.step(&x, t, dt);
        for _ in 0..10 {
            let h = dt / 10.0;
            let d = Generalized57::dynamics(&x, &theta, u);
            x = [x[0] + h * d[0], x[1] + h * d[1]];
        }
    }
    let z1 = c.errors(&x, 20.0)[0];
    assert!(z1.abs() < 0.2, "z1 = {z1}, estimates {:?}", c.beta_hat);
    assert_eq!(c.rejected, 0);
    assert!(c.beta_hat.iter().all(|b| *b >= 0.0), "{:?}", c.beta_hat);
}

#[test]
fn a_bad_sample_is_rejected_and_the_last_u_held() {
    let mut c = Generalized57::new();
    let u = c.step(&[0.5, 0.1], 0.0, 1e-3);
    let before = c.beta_hat;
    assert_eq!(c.step(&[f64::NAN, 0.1], 0.001, 1e-3), u);
    assert_eq!((c.beta_hat, c.rejected), (before, 1));
}
