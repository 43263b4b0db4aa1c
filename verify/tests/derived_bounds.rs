//! Bounds derived, not hand-worked: every spec of `generated/specs/` with its bounds removed
//! derives the paper's bounds (the same law), proved; the examples of the bounds issue derive,
//! prove and are tight; where no uniform bound exists, derivation says why.

use lac_generator::{Options, compile_str, generate_with};
use lac_verify::bounds::rows;
use lac_verify::prove::{Budget, prove};

/// The spec with every `bounds {…}` removed and every product's `bounds g: […], h: […]`
/// replaced by `bounds auto` (Remark 2's `hbar:`/`gbar:` kept).
fn without_bounds(spec: &str) -> String {
    let mut out = String::new();
    let mut rest = spec;
    while let Some(at) = rest.find("bounds") {
        out.push_str(&rest[..at]);
        let after = rest[at + "bounds".len()..].trim_start();
        if after.starts_with('{') {
            rest = &after[closing(after, '{', '}')..];
            out = out.trim_end().to_string();
        } else if after.starts_with("g:") {
            let h = after.find("h:").expect("h: after g:");
            let open = h + after[h..].find('[').expect("h's [");
            rest = &after[open + closing(&after[open..], '[', ']')..];
            out.push_str("bounds auto");
        } else {
            out.push_str("bounds");
            rest = &rest[at + "bounds".len()..];
        }
    }
    out.push_str(rest);
    out
}

/// The byte just past the bracket that closes the one `text` starts with.
fn closing(text: &str, open: char, close: char) -> usize {
    let mut depth = 0;
    for (i, c) in text.char_indices() {
        if c == open {
            depth += 1;
        } else if c == close {
            depth -= 1;
            if depth == 0 {
                return i + 1;
            }
        }
    }
    panic!("unbalanced {open}{close} in {text}")
}

/// The controller and robot specs of `generated/specs/`, by name.
fn specs() -> Vec<(String, String)> {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../generated/specs");
    let mut out: Vec<(String, String)> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "lac"))
        .map(|p| {
            let name = p.file_stem().unwrap().to_string_lossy().into_owned();
            (name, std::fs::read_to_string(&p).unwrap())
        })
        // A chain's levels declare their bounds (there is no `bounds auto` in a chain).
        .filter(|(_, text)| !lac_generator::backstep::is_chain(text))
        .collect();
    out.sort();
    out
}

/// The law `lipgen generate` prints for `spec`, as if it were `generated/specs/{name}.lac`
/// (so a robot's `urdf "…"` resolves beside it).
fn law(name: &str, spec: &str) -> String {
    let file =
        concat!(env!("CARGO_MANIFEST_DIR"), "/../generated/specs/").to_string() + name + ".lac";
    let g = generate_with(&file, spec, Options::default()).unwrap_or_else(|d| panic!("{d}"));
    g.law
}

#[test]
fn the_stripper_removes_declared_bounds_only() {
    let s = "lipschitz nl: a * x bounds {a: abs(x)};\nproduct p: [c] * [sin(w * v)] bounds g: [{c: 1}], h: [{w: abs(v)}], hbar: 1;";
    assert_eq!(
        without_bounds(s),
        "lipschitz nl: a * x;\nproduct p: [c] * [sin(w * v)] bounds auto, hbar: 1;"
    );
}

/// The derived law equals the paper's, except where |∂f/∂θ| of a linear f is tighter than the
/// hand bound: stribeck_56's Coulomb term −fc·sgn(v) gets |sgn(v)| where the paper writes 1
/// (they differ only at v = 0).
#[test]
fn every_generated_spec_derives_the_papers_law() {
    let mut stripped = 0;
    for (name, spec) in specs() {
        let auto = without_bounds(&spec);
        if auto == spec {
            continue; // lp_34, lp_35: bounds already derived
        }
        stripped += 1;
        let (hand, derived) = (law(&name, &spec), law(&name, &auto));
        if name == "stribeck_56" {
            assert_eq!(
                derived,
                hand.replace("θ̂_coulomb + ", "|sgn(v)|·θ̂_coulomb + ")
                    .replace("θ̂_coulomb' = |e_ε|", "θ̂_coulomb' = |sgn(v)|·|e_ε|"),
                "{name}"
            );
        } else {
            assert_eq!(derived, hand, "{name}: the derived law differs");
        }
    }
    assert!(stripped >= 10, "only {stripped} specs had bounds to strip");
}

/// Each derived bound of the controller specs is proved (the robot specs' friction bounds
/// are the same as the hand ones: the law test above).
#[test]
fn every_derived_bound_of_the_controllers_is_proved() {
    for (name, spec) in specs() {
        if spec.contains("robot") {
            continue;
        }
        let report = prove(&without_bounds(&spec));
        assert!(report.all_proved(), "{name}:\n{report}");
    }
}

/// The 2-DOF arm (95) with its joints' friction bounds removed: every claim, the derived (62)
/// and friction bounds among them, is proved.
#[test]
fn the_arms_derived_friction_bounds_are_proved() {
    let (_, spec) = specs().into_iter().find(|(n, _)| n == "arm2_95").unwrap();
    let auto = without_bounds(&spec);
    assert!(auto.contains("bounds auto") && !auto.contains("bounds g:"));
    let report = prove(&auto);
    assert!(report.all_proved(), "{report}");
}

fn spec(signals: &str, params: &str, f: &str) -> String {
    format!(
        "pub controller C {{ signals {signals}; error e: rate 1; params {params};
            lipschitz nl: {f}; law sign; }}"
    )
}

/// The examples: (signals, params, f, expected L per parameter). Each derived bound
/// is proved, and tight: the median ratio to the sampled supremum is 1 within sampling, and no
/// sample falls below 1 (that would be a false bound; 1e-6 for rounding in the difference
/// quotients of non-smooth terms).
#[test]
fn the_examples_derive_tight_proved_bounds() {
    let cases = [
        (
            "v",
            "a in [0, 2], b >= 0",
            "a * tanh(b * v)",
            vec!["1", "2·|v|"],
        ),
        (
            "v",
            "a in [0, 2], b >= 0",
            "a * v / (1 + b * v^2)",
            vec!["|v|", "v²·(2·|v|)"],
        ),
        (
            "v",
            "a in [0, 2], b >= 0",
            "a * sgn(v) * (1 - exp(-b * abs(v)))",
            vec!["1", "2·|v|"],
        ),
        ("x", "a in [-1, 1], b", "a * sin(x + b)", vec!["1", "1"]),
        (
            "x",
            "a in [0, 3], b >= 0",
            "a * x * exp(-b * x^2)",
            vec!["|x|", "x²·(3·|x|)"],
        ),
        (
            "x in [0, 10]",
            "a in [0, 3], b >= 0",
            "a * (1 - exp(-b * x))",
            vec!["1", "3·x"],
        ),
        (
            "x in [-1, 1]",
            "t in [0, 5]",
            "exp(t * x)",
            vec!["|x|·exp(max(0, 5·x))"],
        ),
        // Not smooth in b: the two-point form, with abs and max 1-Lipschitz.
        (
            "x",
            "a in [0, 2], b in [-1, 1]",
            "a * abs(x - b)",
            vec!["1 + |x|", "2"],
        ),
        ("x", "b", "max(x, b)", vec!["1"]),
    ];
    for (signals, params, f, want) in cases {
        let src = spec(signals, params, f);
        let compiled = compile_str("SPEC", &src).unwrap_or_else(|d| panic!("{f}: {d}"));
        let table = rows(&compiled, Budget::default());
        let got: Vec<&str> = table.iter().map(|r| r.bound.as_str()).collect();
        assert_eq!(got, want, "{f}");
        for r in &table {
            println!(
                "| `{f}` | {} | `{}` | {:.2} | {:.0} ms |",
                r.name.trim_start_matches("nl."),
                r.bound,
                r.tightness.map_or(f64::NAN, |t| t.median),
                r.verdict.time.as_secs_f64() * 1e3
            );
            assert!(r.derived, "{f}: {}", r.name);
            assert!(r.verdict.outcome.is_proved(), "{f}: {}", r.verdict);
            let t = r
                .tightness
                .unwrap_or_else(|| panic!("{f}: {} not measured", r.name));
            assert!(
                t.best >= 1.0 - 1e-6 && t.median <= 1.05,
                "{f}: {} tightness {t:?}",
                r.name
            );
        }
    }
}

/// The paper's Stribeck product (51)/(53) with its bounds removed: h's bounds come out as the
/// paper's v² (and 1 for g), tight.
#[test]
fn the_stribeck_product_derives_the_papers_bounds() {
    let (_, spec) = specs()
        .into_iter()
        .find(|(n, _)| n == "stribeck_53")
        .unwrap();
    let compiled = compile_str("SPEC", &without_bounds(&spec)).unwrap();
    let table = rows(&compiled, Budget::default());
    let got: Vec<(&str, &str)> = table
        .iter()
        .map(|r| (r.name.as_str(), r.bound.as_str()))
        .collect();
    assert_eq!(
        got,
        [
            ("stribeck.g[0].fc", "1"),
            ("stribeck.g[1].fs", "1"),
            ("stribeck.h[0].w", "v²"),
            ("stribeck.h[1].w", "v²"),
        ]
    );
    for r in &table {
        assert!(r.verdict.outcome.is_proved(), "{}", r.verdict);
        let t = r.tightness.expect("measured");
        assert!(
            t.best >= 1.0 - 1e-9 && t.median <= 1.01,
            "{}: {t:?}",
            r.name
        );
    }
}

/// Where a rule needs a range end the spec does not give, derivation refuses and says what
/// would help, at the term.
#[test]
fn no_uniform_bound_is_refused_with_the_reason() {
    for (params, f, param, why) in [
        ("t >= 0", "exp(t * x)", "t", "`t` is unbounded above"),
        (
            "a >= 0, b >= 0",
            "a * tanh(b * x)",
            "b",
            "`a` is unbounded above",
        ),
        ("a >= 0", "x / a", "a", "may come arbitrarily close to 0"),
    ] {
        let src = spec("x in [-1, 1]", params, f);
        let err = compile_str("SPEC", &src)
            .err()
            .unwrap_or_else(|| panic!("{f} derives"))
            .to_string();
        assert!(
            err.contains(&format!("cannot derive a bound for `{param}`"))
                && err.contains(why)
                && err.contains("SPEC:2:27"),
            "{f}: {err}"
        );
    }
}

/// An odd negative power of a negative base (issue 22, item 6): (a − 3)⁻¹ over a ∈ [0, 1]
/// lies in [−1/2, −1/3], its sup at a = 0 and its inf at a = 1, not 0. The bounds derived
/// through it are the true suprema (e^{1/2}/4·|x| and |x|), proved, and no sample exceeds them.
#[test]
fn odd_negative_powers_of_a_negative_base_derive_true_bounds() {
    for (f, want, sup) in [
        (
            "x * exp(-(a - 3)^-1)",
            "0.25·exp(0.5)·|x|",
            0.5f64.exp() / 4.0,
        ),
        ("x / ((a - 3)^-1 + 1)", "0.25·|x|/0.25", 1.0),
    ] {
        let src = spec("x in [-1, 1]", "a in [0, 1]", f);
        let compiled = compile_str("SPEC", &src).unwrap_or_else(|d| panic!("{f}: {d}"));
        let table = rows(&compiled, Budget::default());
        assert_eq!(table.len(), 1, "{f}");
        let r = &table[0];
        assert_eq!(r.bound, want, "{f}");
        assert!(r.verdict.outcome.is_proved(), "{f}: {}", r.verdict);
        let t = r.tightness.expect("measured");
        assert!(t.best >= 1.0 - 1e-6, "{f}: a sample above the bound: {t:?}");
        // The derived L at x = 1 is the supremum of |∂f/∂a| there.
        let g = &compiled.model.graph;
        let lipschitz = compiled
            .model
            .terms
            .iter()
            .find_map(|t| match &t.kind {
                lac_generator::model::TermModel::Lipschitz { bounds, .. } => Some(bounds[0].expr),
                _ => None,
            })
            .expect("a Lipschitz term");
        let at_one = lac_generator::ir::eval::eval(
            g,
            lipschitz,
            &lac_generator::ir::eval::Env {
                signals: &[1.0],
                ..Default::default()
            },
        );
        assert!(
            (at_one - sup).abs() < 1e-12,
            "{f}: L(1) = {at_one}, sup = {sup}"
        );
    }
}

/// A derived bound with a pole on the declared domain is a located error that names the
/// floor and the point: over ks ∈ [0, 10] and s ∈ [0, 100], |∂/∂ks (s/(ks + s))| ≤ s/s²,
/// which is unbounded at s = 0 — not a claim left unknown.
#[test]
fn a_derived_bound_with_a_pole_on_the_domain_is_refused_there() {
    let src = spec("s in [0, 100]", "ks in [0, 10]", "s / (ks + s)");
    let err = compile_str("SPEC", &src)
        .err()
        .expect("no bound derives")
        .to_string();
    assert!(
        err.contains("cannot derive a bound for `ks`")
            && err.contains("least |s + ks| over the parameters' ranges, `s`, which is 0 at s = 0")
            && err.contains("unbounded on the signals' domains")
            && err.contains("SPEC:2:27"),
        "{err}"
    );
    // Away from 0 the same term derives a bound and it is proved.
    let src = spec("s in [1, 100]", "ks in [0, 10]", "s / (ks + s)");
    let report = prove(&src);
    assert!(report.all_proved(), "{report}");
}
