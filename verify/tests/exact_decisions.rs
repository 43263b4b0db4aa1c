//! Decisions on constants are made on their exact values, and the plant is checked where the
//! spec's terms are defined (trust, round three: items 4 and 5).

use lac_generator::{compile_str, warnings_str};

fn errors(spec: &str) -> String {
    match compile_str("t.lac", spec) {
        Ok(_) => String::new(),
        Err(d) => d.to_string(),
    }
}

fn linear(term: &str) -> String {
    format!(
        "pub controller T {{
            signals x;
            error e: rate 1, known e;
            params a;
            linear {term};
            law smooth(eps = 0.05);
        }}"
    )
}

/// 10⁻²⁰⁰·10⁻²⁰⁰ is exactly 10⁻⁴⁰⁰, whose nearest f64 is 0: a linear term with that θ-free
/// part is refused as `… + 0.5` is, and only an exact 0 passes.
#[test]
fn a_theta_free_part_below_the_smallest_f64_is_still_not_zero() {
    let tiny = errors(&linear("a * x + 1e-200 * 1e-200"));
    assert!(tiny.contains("no part free of θ"), "{tiny}");
    let half = errors(&linear("a * x + 0.5"));
    assert!(half.contains("no part free of θ"), "{half}");
    assert_eq!(errors(&linear("a * x + 1e-200 * 0")), "");
    assert_eq!(errors(&linear("a * x")), "");
}

/// A bound of exactly 10⁻⁴⁰⁰ is not "the constant 0": no warning that the parameter cannot be
/// identified; a bound that is exactly 0 gets one.
#[test]
fn a_bound_below_the_smallest_f64_is_not_called_zero() {
    let spec = |bound: &str| {
        format!(
            "pub controller T {{
                signals x;
                error e: rate 1, known e;
                params a;
                lipschitz t: -a * 1e-200 * 1e-200 * sgn(x) bounds {{a: {bound}}};
                law smooth(eps = 0.05);
            }}"
        )
    };
    let identify = |w: &[String]| w.iter().any(|w| w.contains("no term can identify"));
    let tiny = warnings_str("t.lac", &spec("1e-200 * 1e-200"));
    assert!(!identify(&tiny), "{tiny:?}");
    let zero = warnings_str("t.lac", &spec("1e-200 * 0"));
    assert!(identify(&zero), "{zero:?}");
}

/// The tank of the issue: v = h must lie in [0, 10], where √v is defined. The plant is checked
/// at states whose signals lie in their domains, so a consistent plant passes; a plant that
/// differs inside the domain is still caught, with both values printed in full.
#[test]
fn the_plant_is_checked_inside_the_signals_domains() {
    let tank = |der: &str, init: &str| {
        format!(
            "pub controller Tank {{
                signals v in [0, 10];
                error e: rate 1;
                params a in [0, 1];
                lipschitz nl: -a * sqrt(v) bounds {{a: sqrt(v)}};
                law smooth(eps = 0.05);
                plant {{
                    states h = {init};
                    der(h) = {der};
                    signal v = h;
                    error = h - 1;
                    theta a = 0.5;
                }}
            }}"
        )
    };
    assert_eq!(errors(&tank("-(h - 1) + u - a * sqrt(h)", "1")), "");
    let wrong = errors(&tank("-(h - 1) + u - 2 * a * sqrt(h)", "1"));
    assert!(
        wrong.contains("the part of the plant's ė that depends on θ"),
        "{wrong}"
    );
    assert!(!wrong.contains("NaN"), "{wrong}");
    let outside = errors(&tank("-(h - 1) + u - a * sqrt(h)", "50"));
    assert!(
        outside.contains("inside their declared domains"),
        "{outside}"
    );
}
