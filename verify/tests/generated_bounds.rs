//! Every bound of every controller in `generated/` is proved (by z3 or by intervals), and so
//! are the bound at θ = 0 of each Lipschitz term and Lemma 4/5's (62) for each product.

use lac_generated::*;

macro_rules! proved {
    ($($name:ident: $ty:ty),* $(,)?) => {$(
        #[test]
        fn $name() {
            let report = lac_verify::prove(<$ty>::SPEC);
            assert!(!report.verdicts.is_empty());
            report.assert_all_proved();
        }
    )*};
}

proved! {
    stribeck_52: stribeck_52::StribeckShaftSign,
    stribeck_53: stribeck_53::StribeckShaft,
    stribeck_53_f32: stribeck_53_f32::StribeckShaftF32,
    stribeck_55: stribeck_55::StribeckShaftReparam,
    stribeck_56: stribeck_56::StribeckShaftCoulomb,
    lp_34: lp_34::LpPlantSign,
    lp_35: lp_35::LpPlantSmooth,
    full_lipschitz: full_lipschitz::FullLipschitz,
}
