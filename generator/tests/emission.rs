//! `generate` never hands back Rust that does not compile: every case below either is an error
//! naming what is wrong, or its output parses as a Rust file (and, for the cases that used to
//! break, holds what they broke on).

use lac_generator::{Options, generate_with, model::Real};

/// A one-signal controller around `body` (its terms and law).
fn spec(body: &str) -> String {
    format!("pub controller C {{\n    signals v;\n    error e: rate 1, known v;\n{body}\n}}\n")
}

/// Generates `source` for `real`: the code, which must parse as a file, or the error text.
fn generate(source: &str, real: Real) -> Result<String, String> {
    let out = generate_with(
        "case.lac",
        source,
        Options {
            real: Some(real),
            ..Options::default()
        },
    )
    .map_err(|d| d.to_string())?;
    if let Err(e) = syn::parse_file(&out.code) {
        panic!(
            "generated code does not parse ({e}) for\n{source}\n---\n{}",
            out.code
        );
    }
    Ok(out.code)
}

#[test]
fn a_product_weight_beyond_f64_is_an_error_naming_the_constant() {
    // L·ℓ = 1e200·1e200 = 1e400: each bound is a fine f64, their product in the law is not.
    let source = spec(
        "    params fc >= 0, w >= 0;
    product p: -[fc] * [sgn(v) * exp(-v^2 * w)]
        bounds g: [{fc: 1e200}], h: [{w: 1e200}], hbar: 1;
    law sign;",
    );
    let err = generate(&source, Real::F64).unwrap_err();
    assert!(err.contains("1.000e400"), "{err}");
    assert!(err.contains("f64::MAX"), "{err}");
    assert!(err.contains("case.lac:1:16"), "{err}");
}

#[test]
fn a_constant_beyond_f32_max_is_an_error_under_real_f32_only() {
    let source = spec("    params a;\n    linear a * (1e39 * v);\n    law sign;");
    let err = generate(&source, Real::F32).unwrap_err();
    assert!(err.contains("1e39") && err.contains("f32::MAX"), "{err}");
    let code = generate(&source, Real::F64).unwrap();
    assert!(code.contains("1e39"));
    // Just below f32::MAX is fine in f32.
    let source = spec("    params a;\n    linear a * (3.4e38 * v);\n    law sign;");
    let code = generate(&source, Real::F32).unwrap();
    assert!(!code.contains("inff32"), "{code}");
}

#[test]
fn gains_initial_values_and_eps_beyond_f32_max_are_errors() {
    for (params, law) in [
        ("params a init 1e39;", "law sign;"),
        ("params a gain 1e39;", "law sign;"),
        ("params a;", "law smooth(eps = 1e39);"),
    ] {
        let source = spec(&format!("    {params}\n    linear a * v;\n    {law}"));
        let err = generate(&source, Real::F32).unwrap_err();
        assert!(err.contains("f32::MAX"), "{params} {law}: {err}");
        generate(&source, Real::F64).unwrap();
    }
}

#[test]
fn non_finite_literals_and_folds_are_errors() {
    for body in [
        "    params a;\n    lipschitz a * v bounds {a: 1e309 * abs(v)};\n    law sign;",
        "    params a;\n    linear a * (0 * 1e309 * v);\n    law sign;",
        "    params a;\n    linear a * (1e300 * 1e300 * v);\n    law sign;",
        "    params a;\n    linear a * ((1e308 + 1e308) * v);\n    law sign;",
    ] {
        let source = spec(body);
        for real in [Real::F64, Real::F32] {
            assert!(generate(&source, real).is_err(), "{body}");
        }
    }
}

#[test]
fn a_spec_with_quote_hashes_keeps_its_raw_string_whole() {
    for n in [0, 1, 63, 64, 65, 200] {
        let hashes = "#".repeat(n);
        let source = format!(
            "// a comment with \"{hashes} inside\n{}",
            spec("    params a;\n    linear a * v;\n    law sign;")
        );
        let code = generate(&source, Real::F64).unwrap();
        assert!(code.contains(&format!("\"{hashes} inside")), "{n} hashes");
        // The SPEC constant holds the text exactly, then the line naming its file.
        let file = syn::parse_file(&code).unwrap();
        let text = spec_const(&file).expect("a SPEC constant");
        let tagged = format!(
            "{}\n{}case.lac",
            source.trim_end(),
            lac_generator::origin::MARK
        );
        assert_eq!(text, tagged, "{n} hashes");
    }
}

/// The value of the first `SPEC` string constant of the file.
fn spec_const(file: &syn::File) -> Option<String> {
    file.items.iter().find_map(|item| match item {
        syn::Item::Impl(imp) => imp.items.iter().find_map(|it| match it {
            syn::ImplItem::Const(c) if c.ident == "SPEC" => match &c.expr {
                syn::Expr::Lit(syn::ExprLit {
                    lit: syn::Lit::Str(s),
                    ..
                }) => Some(s.value()),
                _ => None,
            },
            _ => None,
        }),
        _ => None,
    })
}

#[test]
fn a_parameter_in_two_linear_terms_is_one_estimate() {
    let source = spec(
        "    params fv;\n    linear fv * (-v);\n    linear fv * v^2;\n    law smooth(eps = 0.05);",
    );
    let code = generate(&source, Real::F64).unwrap();
    assert_eq!(code.matches("pub fv_hat: f64").count(), 1, "{code}");
    assert!(
        code.contains("pub const ESTIMATES: [&'static str; 1]"),
        "{code}"
    );
}

#[test]
fn fields_that_would_clash_are_an_error() {
    // A labeled term's `p_a_hat` and a parameter `p_a`'s `p_a_hat`.
    let source =
        spec("    params a, p_a;\n    linear p: a * v;\n    linear p_a * v^2;\n    law sign;");
    let err = generate(&source, Real::F64).unwrap_err();
    assert!(err.contains("`p_a_hat`"), "{err}");
}

#[test]
fn the_guard_bounds_only_the_ends_a_box_does_not_have() {
    // a in [0, 50]: its box has both ends, and a guard of 10 must not clip it at 10; b has no
    // range: its box has no end, and the guard bounds it on both sides.
    let source = spec("    params a in [0, 50], b;\n    linear a * v + b * v^2;\n    law sign;");
    let code = generate(&source, Real::F64).unwrap();
    let squash = |s: &str| s.split_whitespace().collect::<String>();
    let code = squash(&code);
    assert!(
        code.contains(&squash(
            "next[0] = ::lac_runtime::project(next[0], 0.0, 50.0);"
        )),
        "{code}"
    );
    assert!(
        code.contains(&squash(
            "next[1] = ::lac_runtime::project(next[1], -self.guard, self.guard);"
        )),
        "{code}"
    );
}

#[test]
fn step_guards_every_sample() {
    let source = spec("    params a;\n    linear a * v;\n    law sign;");
    let code = generate(&source, Real::F64).unwrap();
    assert!(
        code.contains("::lac_runtime::guard(self.guard, &mut u, &next)"),
        "{code}"
    );
    assert!(code.contains("self.rejected = self.rejected.saturating_add(1);"));
    // A signal named `next` is spelled out of the local's way.
    let source = "pub controller C {\n    signals next;\n    error e: rate 1, known next;\n    params a;\n    linear a * next;\n    law sign;\n}";
    let code = generate(source, Real::F64).unwrap();
    assert!(
        code.contains("next_: f64") && code.contains("let mut next ="),
        "{code}"
    );
    assert!(
        code.contains(r#"pub const SIGNALS: [&'static str; 1] = ["next"];"#),
        "{code}"
    );
}

#[test]
fn the_joined_estimate_has_the_law_of_one_term_with_phi_summed() {
    // θᵀφ₁ + θᵀφ₂ is the one linear term θᵀ(φ₁ + φ₂): the same u, θ̂' and V at every point.
    let body = |terms: &str| {
        spec(&format!(
            "    params fv, w >= 0;\n{terms}\n    lipschitz l: w * sgn(v) bounds {{w: 1}};\n    law smooth(eps = 0.05);"
        ))
    };
    let two = body("    linear fv * (-v);\n    linear fv * v^2;");
    let one = body("    linear fv * (v^2 - v);");
    let two = lac_generator::compile_str("two.lac", &two).unwrap_or_else(|d| panic!("{d}"));
    let one = lac_generator::compile_str("one.lac", &one).unwrap_or_else(|d| panic!("{d}"));
    assert_eq!(two.law.estimates.len(), 2);
    assert_eq!(
        two.law
            .estimates
            .iter()
            .map(|e| &e.field)
            .collect::<Vec<_>>(),
        one.law
            .estimates
            .iter()
            .map(|e| &e.field)
            .collect::<Vec<_>>()
    );
    let at = |c: &lac_generator::Compiled, id, v: f64, e: f64| {
        lac_generator::ir::eval::eval(
            &c.model.graph,
            id,
            &lac_generator::ir::eval::Env {
                signals: &[v],
                error: e,
                params: &[0.15, 2.0],
                estimates: &[0.4, 1.5],
                gains: &[2.0, 0.5],
                eps: 0.05,
                ..Default::default()
            },
        )
    };
    for v in [-3.0, -0.7, 0.0, 0.2, 1.9] {
        for e in [-1.0, -0.03, 0.0, 0.04, 0.6] {
            let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs().max(1.0);
            let (u2, u1) = (
                at(&two, two.law.control, v, e),
                at(&one, one.law.control, v, e),
            );
            assert!(close(u2, u1), "u at v = {v}, e = {e}: {u2} vs {u1}");
            for (r2, r1) in two.law.rates.iter().zip(&one.law.rates) {
                let (a, b) = (at(&two, *r2, v, e), at(&one, *r1, v, e));
                assert!(close(a, b), "θ̂' at v = {v}, e = {e}: {a} vs {b}");
            }
            let (l2, l1) = (
                at(&two, two.law.lyapunov, v, e),
                at(&one, one.law.lyapunov, v, e),
            );
            assert!(close(l2, l1), "V at v = {v}, e = {e}: {l2} vs {l1}");
        }
    }
}
