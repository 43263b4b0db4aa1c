//! Chain specs (paper §3): a wrong chain is an error at the level's text saying what the
//! strict-feedback form needs, and a right one compiles to a design of n levels.

use lac_generator::Diagnostics;
use lac_generator::backstep::compile_str;

mod places;
use places::{assert_message, at};

const BASE: &str = "pub chain C {
    states x1, x2, x3;
    params a in [0, 1], b in [1, 2];
    der x1 = x2 + a * sin(x1) bounds {a: 1};
    der x2 = x3 + b * x1 * x2 bounds {b: sqrt(x1^2 * x2^2 + 1)};
    der x3 = u;
    track 0;
    rates 1, 1, 1;
    law smooth(eps = 0.5);
}
";

fn errors(old: &str, new: &str) -> (String, Diagnostics) {
    assert!(BASE.contains(old), "`{old}` is in the base spec");
    let spec = BASE.replacen(old, new, 1);
    match compile_str("c.lac", &spec) {
        Ok(_) => panic!("compiled:\n{spec}"),
        Err(d) => (spec, d),
    }
}

#[test]
fn the_base_chain_compiles_to_three_levels() {
    let c = compile_str("c.lac", BASE).unwrap_or_else(|d| panic!("{d}"));
    assert_eq!(
        (c.design.z.len(), c.design.alpha.len(), c.design.rates.len()),
        (3, 3, 2)
    );
    assert_eq!(
        c.chain
            .references
            .iter()
            .map(|r| r.value)
            .collect::<Vec<_>>(),
        [0.0, 1.0]
    );
}

#[test]
fn a_state_that_skips_a_level_is_located_at_its_level() {
    let (spec, d) = errors("x2 + a * sin(x1)", "x2 + a * sin(x3)");
    assert_message(
        &d,
        at(&spec, "der x1 =", "x2 +"),
        "mentions `x3`, which skips a level",
    );
}

#[test]
fn a_next_state_with_a_coefficient_other_than_one_is_an_error() {
    let (spec, d) = errors("der x2 = x3 +", "der x2 = 2 * x3 +");
    assert_message(&d, at(&spec, "der x2 =", "2 *"), "must read `x3 + f(…)`");
    let (spec, d) = errors("der x2 = x3 +", "der x2 = x3 * x1 +");
    assert_message(&d, at(&spec, "der x2 =", "x3 *"), "coefficient 1");
}

#[test]
fn five_states_are_refused_at_the_fifth() {
    let (spec, d) = errors("states x1, x2, x3;", "states x1, x2, x3, x4, x5;");
    assert_message(
        &d,
        at(&spec, "states", "x5"),
        "a chain has at most 4 states, this one 5",
    );
}

#[test]
fn the_input_before_the_last_level_is_an_error() {
    let (spec, d) = errors("der x2 = x3 +", "der x2 = x3 + u +");
    assert_message(
        &d,
        at(&spec, "der x2 =", "x3 +"),
        "only the last level, `der x3`, takes u",
    );
}

#[test]
fn an_input_gain_with_a_parameter_is_an_error() {
    let (spec, d) = errors("der x3 = u;", "der x3 = a * u;");
    assert_message(&d, at(&spec, "der x3 =", "a *"), "with a gain b free of θ");
}

#[test]
fn a_missing_level_and_a_missing_bound_say_what_to_write() {
    let (spec, d) = errors("    der x3 = u;\n", "");
    assert_message(&d, at(&spec, "states", "states"), "missing `der x3 = …;`");
    let (spec, d) = errors(" bounds {a: 1}", "");
    assert_message(&d, at(&spec, "der x1 =", "x2 +"), "add `bounds {a: L(x)}`");
}

#[test]
fn a_bound_with_a_kink_is_refused_for_the_design() {
    let (spec, d) = errors("{b: sqrt(x1^2 * x2^2 + 1)}", "{b: abs(x1 * x2)}");
    assert_message(&d, at(&spec, "der x2 =", "x3 +"), "write |g| as");
}

#[test]
fn a_sign_law_is_refused_for_a_chain() {
    let (spec, d) = errors("law smooth(eps = 0.5);", "law sign;");
    assert_message(&d, at(&spec, "law", "sign"), "must be C¹ (tanh)");
}

#[test]
fn the_law_is_printed_level_by_level_each_line_naming_the_ones_before_partials_included() {
    let c = compile_str("c.lac", BASE).unwrap_or_else(|d| panic!("{d}"));
    let law = lac_generator::backstep::readable::law_text(&c);
    let heads: Vec<&str> = law
        .lines()
        .map(|l| l.split(" = ").next().expect("a name"))
        .collect();
    assert_eq!(
        heads,
        [
            "z1",
            "M1[a]",
            "α1",
            "∂α1/∂x1",
            "∂α1/∂β̂_a",
            "z2",
            "M2[a]",
            "M2[b]",
            "α2",
            "∂α2/∂x1",
            "∂α2/∂x2",
            "∂α2/∂β̂_a",
            "∂α2/∂β̂_b",
            "z3",
            "M3[a]",
            "M3[b]",
            "α3",
            "u",
            "β̂_a'",
            "β̂_b'"
        ],
        "{law}"
    );
    // The partials are named once and the later lines use the names: α₃'s known part of α̇₂
    // is ∂α2/∂x2 times x3, not the partial written out again.
    let line = |head: &str| {
        law.lines()
            .find(|l| l.starts_with(&format!("{head} = ")))
            .unwrap_or_else(|| panic!("no {head}:\n{law}"))
    };
    assert!(line("α3").contains("∂α2/∂x2"), "{law}");
    assert!(line("M3[a]").contains("∂α2/∂x1"), "{law}");
    // b = 1 and y_d = 0: u is α₃ itself, and the updates are the tuning functions τ₃.
    assert!(law.contains("\nu = α3\n"), "{law}");
    assert!(law.starts_with("z1 = x1\nM1[a] = 1\n"), "{law}");
}

#[test]
fn the_real_item_sets_the_float_type_and_an_unknown_one_is_located() {
    let spec = BASE.replacen("track 0;", "track 0;\n    real f32;", 1);
    let c = compile_str("c.lac", &spec).unwrap_or_else(|d| panic!("{d}"));
    assert_eq!(c.chain.real, lac_generator::model::Real::F32);
    assert_eq!(
        compile_str("c.lac", BASE).map(|c| c.chain.real).ok(),
        Some(lac_generator::model::Real::F64)
    );
    let (spec, d) = errors("track 0;", "track 0;\n    real f16;");
    assert_message(&d, at(&spec, "real", "f16"), "unknown real type `f16`");
    let (spec, d) = errors("track 0;", "track 0;\n    real f32;\n    real f64;");
    assert_message(
        &d,
        at(&spec, "real f64", "real"),
        "this item is given twice",
    );
}
