//! Messages that used to leave a user guessing, each now saying what to write, at the token
//! where the mistake is: `**` for a power, `|x|` for abs, a missing comma in a name list, and an
//! unbalanced bracket (located at the bracket that is not closed, not where the text ends), a
//! product's `gain` among its bounds, a missing component bound (located at its own map), and a
//! misspelt name in a bound map (one error with a suggestion, not a cascade).

use lac_generator::Diagnostics;

mod places;
use places::{assert_message, at};

const BASE: &str = "pub controller C {
    signals v;
    error e: rate 1, known 0;
    params a, b;
    lipschitz nl: a * v^2 + b * v bounds {a: v^2, b: abs(v)};
    law sign;
}
";

fn errors(old: &str, new: &str) -> (String, Diagnostics) {
    assert!(BASE.contains(old), "`{old}` is in the base spec");
    let spec = BASE.replacen(old, new, 1);
    match lac_generator::compile_str("c.lac", &spec) {
        Ok(_) => panic!("compiled:\n{spec}"),
        Err(d) => (spec, d),
    }
}

#[test]
fn the_base_spec_compiles() {
    lac_generator::compile_str("c.lac", BASE).unwrap_or_else(|d| panic!("{d}"));
}

#[test]
fn a_double_star_power_says_to_write_a_caret() {
    let (spec, d) = errors("a * v^2 + b", "a * v ** 2 + b");
    assert_message(
        &d,
        at(&spec, "v **", "* 2"),
        "write powers with `^` and an integer exponent, like `v^2`",
    );
}

#[test]
fn bars_for_abs_say_to_write_abs() {
    let (spec, d) = errors("b: abs(v)", "b: |v|");
    assert_message(&d, at(&spec, "b: |v|", "|v|"), "write |x| as `abs(x)`");
}

#[test]
fn a_missing_comma_between_names_says_so() {
    let (spec, d) = errors("params a, b;", "params a b;");
    assert_message(
        &d,
        at(&spec, "params a b", "b;"),
        "expected `,` between the names of the `params` item",
    );
    let (spec, d) = errors("signals v;", "signals v w;");
    assert_message(
        &d,
        at(&spec, "signals v w", "w;"),
        "expected `,` between the names of the `signals` item",
    );
}

#[test]
fn an_unclosed_bracket_is_located_where_it_opens() {
    let (spec, d) = errors("{a: v^2, b: abs(v)}", "{a: v^2, b: abs(v)");
    assert_message(
        &d,
        at(&spec, "bounds", "{"),
        "this `{` is not closed: the `}` at 7:1 is indented as an outer item's",
    );
}

#[test]
fn brackets_report_where_they_fail_to_pair() {
    let (spec, d) = errors("abs(v)}", "abs(v)]");
    assert_message(
        &d,
        at(&spec, "bounds", "{"),
        "this `{` is not closed: the `]` at 5:60 comes first; add `}` before it",
    );
    let (spec, d) = errors("    law sign;\n}\n", "    law sign;\n}\n}\n");
    assert_message(&d, (8, 1), "this `}` closes nothing");
    let _ = spec;
    let (spec, d) = errors("    law sign;\n}\n", "    law sign;\n");
    assert_message(
        &d,
        at(&spec, "pub controller", "{"),
        "this `{` is never closed: add `}` where it ends",
    );
    // Brackets inside comments do not count.
    let commented = BASE.replace("signals v;", "signals v; // a ( [ { in a comment");
    lac_generator::compile_str("c.lac", &commented).unwrap_or_else(|d| panic!("{d}"));
}

const PLANT: &str = "pub controller S {
    signals v;
    error e: rate 1, known e + v;
    params fv;
    linear fv * (-v);
    law smooth(eps = 0.05);
    plant {
        states x = 1, xd = 0;
        der(x) = xd;
        der(xd) = u - fv * xd;
        signal v = xd;
        error = x + xd;
        theta fv = 0.15;
    }
}
";

#[test]
fn a_misspelt_plant_parameter_gets_a_suggestion() {
    let spec = PLANT.replace("theta fv = 0.15", "theta bv = 0.15");
    let d = lac_generator::compile_str("s.lac", &spec)
        .err()
        .expect("bv is not a parameter");
    assert_message(
        &d,
        at(&spec, "theta bv", "bv"),
        "`bv` is not a parameter; did you mean `fv`?",
    );
    let spec = PLANT.replace("theta fv = 0.15", "theta zeta = 0.15");
    let d = lac_generator::compile_str("s.lac", &spec)
        .err()
        .expect("zeta is not a parameter");
    assert_message(
        &d,
        at(&spec, "theta zeta", "zeta"),
        "`zeta` is not a parameter; the parameters are fv",
    );
}

#[test]
fn a_plant_without_a_true_value_is_warned_of_at_the_plant() {
    assert!(lac_generator::warnings_str("s.lac", PLANT).is_empty());
    let spec = PLANT.replace("        theta fv = 0.15;\n", "");
    let w = lac_generator::warnings_str("s.lac", &spec);
    assert_eq!(
        w,
        [
            "s.lac:7:5: warning: the plant gives no true value for `fv`: add it to the plant's `theta` item, or give it to `lipgen simulate --theta fv=…`"
        ],
    );
}

/// The base spec's term as a product g·h with declared bounds (`extra` spliced before `;`).
fn product(extra: &str, h_maps: &str) -> (String, Diagnostics) {
    errors(
        "lipschitz nl: a * v^2 + b * v bounds {a: v^2, b: abs(v)};",
        &format!(
            "product nl: [a, 1] * [v^2, sin(b * v)] bounds g: [{{a: 1}}, {{}}], h: [{h_maps}]{extra};"
        ),
    )
}

#[test]
fn a_gain_among_the_bounds_says_where_it_goes() {
    let (spec, d) = product(", gain 2, hbar: 1", "{}, {b: abs(v)}");
    assert_message(
        &d,
        at(&spec, "], gain", "gain"),
        "`gain γ` ends the item, after the bounds and without a comma before it",
    );
    // Where it goes, it compiles.
    let fixed = spec.replace(", gain 2, hbar: 1;", ", hbar: 1 gain 2;");
    lac_generator::compile_str("c.lac", &fixed).unwrap_or_else(|d| panic!("{d}"));
}

#[test]
fn a_missing_component_bound_is_located_at_its_map() {
    let (spec, d) = product("", "{}, {}");
    // h[1] = sin(b·v) uses b; its map is the second `{}` of h, not the term's g.
    assert_message(
        &d,
        at(&spec, "h: [{}, {}]", "{}]"),
        "missing bound for `b` of h[1], which the term uses: add `b: L(x)`",
    );
}

#[test]
fn a_misspelt_bound_name_is_one_error_with_a_suggestion() {
    let (spec, d) = errors("{a: v^2, b: abs(v)}", "{A: v^2, b: abs(v)}");
    assert_eq!(d.items.len(), 1, "one error, not a cascade:\n{d}");
    assert_message(
        &d,
        at(&spec, "{A:", "A:"),
        "unknown parameter `A`; did you mean `a`?",
    );
}

/// A misspelt item or law gets a suggestion, and the list of items is the parser's own
/// (`limit` among them), every one of which the parser accepts as an item.
#[test]
fn a_misspelt_item_or_law_is_told_the_nearest_one() {
    let (_, d) = errors("    error e:", "    eror e:");
    let text = d.to_string();
    assert!(text.contains("unknown item `eror`"), "{text}");
    assert!(text.contains("did you mean `error`?"), "{text}");
    assert!(text.contains("limit"), "{text}");
    let (_, d) = errors("law sign;", "law sigm;");
    assert!(d.to_string().contains("did you mean `sign`?"), "{d}");
    for item in lac_generator::syntax::symbol::ITEMS {
        let spec = BASE.replacen("    law sign;", &format!("    law sign;\n    {item} x;"), 1);
        let text = match lac_generator::compile_str("c.lac", &spec) {
            Ok(_) => String::new(),
            Err(d) => d.to_string(),
        };
        assert!(
            !text.contains("unknown item"),
            "`{item}` is an item:\n{text}"
        );
    }
}
