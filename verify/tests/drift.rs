//! Parameter drift under sensor noise, and projection as its cure: the sign law (52) on the
//! shaft with a noisy, quantised sensor at a 2 ms period. Its estimates only rise (θ̂' = γ·|e|·…
//! ≥ 0) and noise keeps |e| > 0, so without ranges they drift until the loop leaves the reals;
//! with declared ranges each is projected into the box of its target and stays there.

use lac_verify::simulate::{Run, Sensor, Setup, simulate};

/// (53)'s shaft with its plant, under the sign law of (52).
fn shaft() -> String {
    let spec = include_str!("../../generated/specs/stribeck_53.lac");
    // A fast adaptation gain for the friction estimates, so that drift shows in 200 s.
    let sign = spec
        .replace("law smooth(eps = 0.05);", "law sign;")
        .replace("hbar: 1;", "hbar: 1 gain 50;");
    assert!(sign.contains("law sign;") && sign.contains("gain 50"));
    sign
}

fn run(spec: &str, samples: usize) -> Run {
    let c = lac_generator::compile_str("SPEC", spec).unwrap_or_else(|d| panic!("{d}"));
    let setup = Setup {
        substeps: 2,
        sensor: Sensor {
            noise: 0.02,
            quantum: 0.005,
        },
        ..Setup::of_plant(&c, 2e-3, 2e-3 * samples as f64).expect("the spec has its plant")
    };
    simulate(&c, &setup).unwrap()
}

#[test]
fn projection_bounds_the_estimates_that_noise_makes_drift() {
    let samples = if std::env::var_os("LAC_HEAVY").is_some() {
        1_000_000
    } else {
        100_000
    };
    let shaft = shaft();
    let ranged = shaft.replace(
        "params fc >= 0, fs >= 0, fv, w >= 0;",
        "params fc in [0, 1], fs in [0, 4], fv in [-1, 1], w in [0, 30];",
    );
    assert_ne!(ranged, shaft);
    let (free, held) = (run(&shaft, samples), run(&ranged, samples));
    let (f, h) = (
        free.summary.estimates.clone(),
        held.summary.estimates.clone(),
    );
    println!(
        "after {samples} samples: without ranges {f:?} (diverged: {:?}), with ranges {h:?}",
        free.diverged
    );
    assert!(held.diverged.is_none(), "{:?}", held.diverged);
    // θ̂_stribeck estimates S = fc + fs + w ≤ 35 (true 32), α̂ estimates S² ≤ 1225.
    assert!(h[2] <= 35.0 && h[1] <= 1225.0, "{h:?}");
    assert!(f[2] > 2.0 * 35.0, "no drift to cure: {f:?}");
}
