//! Assumptions 2–3 and Lemmas 1–5 property-tested on the emitted functions of every f64
//! controller in `generated/`, 1000 random states each, one line per controller.

use lac_verify::lemma_tests;

lemma_tests!(stribeck_52, lac_generated::stribeck_52::StribeckShaftSign);
lemma_tests!(stribeck_53, lac_generated::stribeck_53::StribeckShaft);
lemma_tests!(
    stribeck_55,
    lac_generated::stribeck_55::StribeckShaftReparam
);
lemma_tests!(
    stribeck_56,
    lac_generated::stribeck_56::StribeckShaftCoulomb
);
lemma_tests!(lp_34, lac_generated::lp_34::LpPlantSign);
lemma_tests!(lp_35, lac_generated::lp_35::LpPlantSmooth);
lemma_tests!(full_lipschitz, lac_generated::full_lipschitz::FullLipschitz);

lac_macros::controller! {
    /// The Stribeck shaft with half the true bound of h (ℓ = v²/2): Assumption 3 must fail.
    pub controller HalfBound {
        signals v;
        error e: rate 1, known e + v;
        params fc >= 0, fs >= 0, w >= 0;
        product stribeck: -[fc, fs] * [sgn(v) * (1 - exp(-v^2 * w)), sgn(v) * exp(-v^2 * w)]
            bounds g: [{fc: 1}, {fs: 1}], h: [{w: v^2 / 2}, {w: v^2 / 2}], hbar: 1;
        law smooth(eps = 0.05);
    }
}

#[test]
fn a_wrong_bound_fails_the_property_tests() {
    let err = lac_verify::checks::lemmas::check::<HalfBound>(1000).expect_err("ℓ = v²/2 must fail");
    assert!(err.contains("Assumption 3 fails for h["), "{err}");
    // Named by the term's label, as the spec writes it, at the line of this file where the
    // term is written (the needle is built so that this line does not contain it).
    let source = include_str!("lemmas.rs");
    let needle = ["product stribeck:", "-[fc, fs]"].join(" ");
    let before = &source[..source.find(&needle).expect("the term is in this file")];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().unwrap().chars().count() + 1;
    let at = format!("] of term `stribeck` ({}:{line}:{column}) at", file!());
    assert!(err.contains(&at), "expected `{at}` in: {err}");
}

lac_macros::controller! {
    /// Monod uptake with ks ∈ [0.1, 10], away from 0: the law compares with f(x, θ₀) at
    /// θ₀ = (0, 0.1), and Lemma 5's (62) holds with S = μ + (ks − 0.1).
    pub controller MonodReference {
        signals s in [0, 100];
        error e: rate 1;
        params mu in [0, 10], ks in [0.1, 10];
        product uptake: -[mu] * [s / (ks + s)] bounds auto;
        law smooth(eps = 0.01);
    }
}

lemma_tests!(monod_reference, MonodReference);
