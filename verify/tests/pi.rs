//! π is one number in z3: a range end `pi` and a bound written with `pi` speak of the same π
//! (trust, round three: fewer unknowns on easy claims).

use lac_verify::prove::{Outcome, prove};

fn spec(range: &str, bound: &str) -> String {
    format!(
        "pub controller Pi {{ signals x; error e: rate 1; params a in {range};
            lipschitz nl: x * a^2 bounds {{a: {bound}}}; law sign; }}"
    )
}

/// |∂(x·a²)/∂a| = 2|a||x| ≤ 2π|x| on [0, π]: proved, as are π/2 and 1 + π forms of the same
/// bound; a bound short of it at a = π is refuted.
#[test]
fn bounds_written_with_pi_over_ranges_ending_at_pi_are_decided() {
    for (range, bound) in [
        ("[0, pi]", "2 * pi * abs(x)"),
        ("[0, pi / 2]", "pi * abs(x)"),
        ("[-pi, 1]", "abs(x) * (2 * pi)"),
        ("[0, 1 + pi]", "(2 + 2 * pi) * abs(x)"),
    ] {
        let r = prove(&spec(range, bound));
        let v = r.verdict("nl.a").unwrap();
        assert!(v.outcome.is_proved(), "{range} {bound}: {v}");
    }
    let short = prove(&spec("[0, pi]", "1.99 * pi * abs(x)"));
    let v = short.verdict("nl.a").unwrap();
    assert!(matches!(v.outcome, Outcome::Refuted(_)), "{v}");
}

/// A rational bound above 2π|x| over a range ending at π is proved too (2·3.1416 > 2π).
#[test]
fn a_true_bound_above_pi_is_proved_with_the_enclosure() {
    let r = prove(&spec("[0, pi]", "6.2832 * abs(x)"));
    assert!(r.verdict("nl.a").unwrap().outcome.is_proved(), "{r}");
}
