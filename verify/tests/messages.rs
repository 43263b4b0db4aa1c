//! Messages say what was checked: a refutation names the form its numbers are of, a time-out
//! is told apart from other unknowns, tightness is given for proved bounds only, and constants
//! print in shortest round-trip form (trust, round three).

use lac_generator::compile_str;
use lac_verify::bounds::rows;
use lac_verify::prove::{Budget, Outcome, prove, prove_with};

/// |∂f/∂a| = |cos(a·v)·v| reaches |v|: the declared 0.5·|v| is wrong, and the point found is
/// a two-point one (θ and θ̄), so the headline is the two-point inequality.
#[test]
fn a_refutation_names_the_two_point_form_its_numbers_are_of() {
    let r = prove(
        "pub controller C { signals v; error e: rate 1; params a >= 0;
            lipschitz nl: sin(a * v) bounds {a: 0.5 * abs(v)}; law sign; }",
    );
    let v = r.verdict("nl.a").expect("the claim nl.a");
    assert_eq!(v.claim.what, "|∂f/∂a| ≤ L");
    let Outcome::Refuted(c) = &v.outcome else {
        panic!("{v}")
    };
    assert_eq!(c.checked, "|Δf| ≤ L·|Δa|");
    assert!(!c.theta_bar.is_empty(), "a two-point point has θ̄: {v}");
    let text = r.diagnostics().join("\n");
    assert!(
        text.contains("is refuted: |Δf| ≤ L·|Δa| fails at "),
        "{text}"
    );
    assert!(!text.contains("|∂f/∂a| ≤ L fails"), "{text}");
}

/// f = a·exp(x)·exp(−x): z3 gives a spurious model, the boxes run out. That unknown is not a
/// time-out; with no time for z3 at all it is, and only then is more time suggested.
#[test]
fn only_a_time_out_suggests_more_time() {
    const UNDECIDED: &str = "pub controller U { signals x; error e: rate 1; params a;
        lipschitz nl: a * exp(x) * exp(-x) bounds {a: 1}; law sign; }";
    let fast = Budget {
        boxes: 200,
        ..Budget::default()
    };
    let answered = prove_with(UNDECIDED, fast);
    for v in &answered.verdicts {
        assert!(
            matches!(
                v.outcome,
                Outcome::Unknown {
                    timed_out: false,
                    ..
                }
            ),
            "{v}"
        );
    }
    let text = answered.diagnostics().join("\n");
    assert!(!text.contains("z3_timeout_ms"), "{text}");
    let no_time = prove_with(
        UNDECIDED,
        Budget {
            z3_timeout_ms: 0,
            ..fast
        },
    );
    for v in &no_time.verdicts {
        assert!(
            matches!(
                v.outcome,
                Outcome::Unknown {
                    timed_out: true,
                    ..
                }
            ),
            "{v}"
        );
    }
    let text = no_time.diagnostics().join("\n");
    assert!(text.contains("z3 ran out of time"), "{text}");
}

/// A bound that is not proved gets no tightness: the figure would compare a false L with the
/// supremum. A true one, proved, gets one (|sin x| ≤ sin 1 on [−1, 1]).
#[test]
fn tightness_is_given_for_proved_bounds_only() {
    let spec = |bound: &str| {
        format!(
            "pub controller U {{ signals x in [-1, 1]; error e: rate 1; params a;
                lipschitz nl: a * sin(x) bounds {{a: {bound}}}; law sign; }}"
        )
    };
    let row = |bound: &str| {
        let c = compile_str("u.lac", &spec(bound)).unwrap_or_else(|d| panic!("{d}"));
        let budget = Budget {
            boxes: 200,
            ..Budget::default()
        };
        rows(&c, budget).remove(0)
    };
    let refuted = row("0.5");
    assert!(matches!(refuted.verdict.outcome, Outcome::Refuted(_)));
    let text = refuted.to_string();
    assert!(text.contains("tightness not given"), "{text}");
    let proved = row("1");
    assert!(
        matches!(proved.verdict.outcome, Outcome::Proved { .. }),
        "{proved}"
    );
    assert!(!proved.to_string().contains("not given"), "{proved}");
}

/// 2·10²⁰⁰ prints as `2e200` in the readable law, not as two hundred digits.
#[test]
fn large_constants_print_in_shortest_form() {
    let c = compile_str(
        "b.lac",
        "pub controller B { signals x; error e: rate 1, known 2e200 * x; params a;
            linear a * x; law sign; }",
    )
    .unwrap_or_else(|d| panic!("{d}"));
    let law = lac_generator::law::readable::law_text(&c.model, &c.law);
    assert!(law.contains("2e200"), "{law}");
    assert!(!law.contains("00000000000"), "{law}");
}
