//! The check that rejects a bound seen to be negative samples only inside the declared signal
//! domains: L = x is a fine bound on x ∈ [0, 10], and a bound negative inside its domain is
//! still rejected, at a point of the domain.

fn spec(signals: &str, f: &str, bound: &str) -> String {
    format!(
        "pub controller D {{
            signals {signals};
            error e: rate 1;
            params a >= 0;
            lipschitz nl: {f} bounds {{a: {bound}}};
            law sign;
        }}"
    )
}

fn errors(source: &str) -> String {
    match lac_generator::compile_str("d.lac", source) {
        Ok(_) => String::new(),
        Err(d) => d.to_string(),
    }
}

/// The x of the "is … at x = X" of a negativity error.
fn reported_x(message: &str) -> f64 {
    let at = message
        .find(" at x = ")
        .unwrap_or_else(|| panic!("{message}"));
    let rest = &message[at + " at x = ".len()..];
    let end = rest.find([';', ',']).unwrap_or(rest.len());
    rest[..end]
        .parse()
        .unwrap_or_else(|e| panic!("{rest}: {e}"))
}

#[test]
fn a_bound_nonnegative_on_its_domain_compiles() {
    for (signals, f, bound) in [
        ("x in [0, 10]", "a * x", "x"),
        ("x in [1, 2]", "a * x^3", "3 * x^2 - 2"),
        ("x in [0, 10], y", "a * x * y^2", "x * y^2"),
        ("x in [710, 720]", "a * (x - 700)", "x - 700"),
    ] {
        let text = errors(&spec(signals, f, bound));
        assert!(text.is_empty(), "{signals}: L = {bound} rejected:\n{text}");
    }
}

#[test]
fn a_bound_negative_somewhere_on_all_of_r_is_still_rejected() {
    let text = errors(&spec("x", "a * x", "x"));
    assert!(
        text.contains("the bound for `a` is -") && text.contains("must be ≥ 0"),
        "{text}"
    );
    assert!(reported_x(&text) < 0.0, "{text}");
}

#[test]
fn a_bound_negative_inside_its_domain_is_rejected_at_a_point_of_the_domain() {
    for (signals, bound, lo, hi) in [
        ("x in [0, 10]", "x - 20", 0.0, 10.0),
        // Negative only well inside the domain, where no point of the decade grid lies.
        ("x in [0, 10]", "(x - 5)^2 - 1", 0.0, 10.0),
        ("x in [710, 720]", "x - 715", 710.0, 720.0),
    ] {
        let text = errors(&spec(signals, "a * x", bound));
        assert!(
            text.contains("the bound for `a` is -"),
            "{signals}: L = {bound} accepted:\n{text}"
        );
        let x = reported_x(&text);
        assert!(
            (lo..=hi).contains(&x),
            "{signals}: reported at x = {x}:\n{text}"
        );
    }
}
