//! What a refuted bound means for the controller, said precisely: the law's Lyapunov argument
//! for a product term g·h rests on Lemma 5's (62) with the law's own weights, so a refuted
//! component bound (`term.g[k].θ`, `term.h[k].θ`) or Remark 2's h̄/ḡ leaves the guarantee
//! standing when that term's (62) is proved — the declared bound is still false and should be
//! fixed. Any other refuted claim (a Lipschitz or linear term's bound, a (62), a robot model
//! property) breaks the argument.

/// Whether the refuted claim `name` leaves the guarantee standing given the `proved` claims,
/// and the sentence that says so.
pub fn consequence(name: &str, proved: &[String]) -> (bool, String) {
    let label = name.split(['.', ':']).next().unwrap_or(name);
    let component = name.contains(".g[") || name.contains(".h[");
    let remark2 = name.ends_with(": h̄") || name.ends_with(": ḡ");
    let lemma5 = format!("{label}: (62)");
    if (component || remark2) && proved.contains(&lemma5) {
        let what = if component {
            "this declared component bound"
        } else {
            "this declared Remark 2 bound"
        };
        return (
            true,
            format!(
                "`{lemma5}`, the bound the law's Lyapunov argument uses for `{label}`, is proved with the law's weights, so the guarantee stands; {what} is false all the same: fix it"
            ),
        );
    }
    let why = if name.ends_with(": (62)") {
        format!("Lemma 5's (62) for `{label}` fails with the law's weights")
    } else if name.starts_with("H") || name.starts_with("Ḣ") {
        "the robot model lacks a property the Lyapunov argument of §4 needs".to_string()
    } else if component || remark2 {
        format!("`{lemma5}` is not proved either")
    } else {
        "the law's adaptation rests on this bound".to_string()
    };
    (
        false,
        format!("{why}: the controller's stability guarantee does not hold"),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_component_bound_is_harmless_only_with_its_terms_62_proved() {
        let proved = vec!["stribeck: (62)".to_string(), "other.a".to_string()];
        let (ok, text) = consequence("stribeck.g[0].fc", &proved);
        assert!(ok, "{text}");
        assert!(text.contains("`stribeck: (62)`"), "{text}");
        assert!(consequence("stribeck: h̄", &proved).0);
        // Another term's (62) does not help; nor does none.
        assert!(!consequence("joint1.h[0].w1", &proved).0);
        assert!(!consequence("stribeck.g[0].fc", &[]).0);
        // A (62), a Lipschitz term's bound and a model property always break the argument.
        assert!(!consequence("stribeck: (62)", &proved).0);
        assert!(!consequence("nl.a", &proved).0);
        let (ok, text) = consequence("Ḣ − 2C: skew 12", &proved);
        assert!(!ok && text.contains("§4"), "{text}");
    }
}
