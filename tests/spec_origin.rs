//! Where `prove(C::SPEC)` in a user's test locates a bound it does not prove: in the user's
//! file. A `controller! { … }` carries its Rust file and its tokens' lines and columns in its
//! `SPEC` (rustc ≥ 1.88 tells a proc macro where its tokens are), so a refutation points at the
//! line of this file where the wrong bound is written; a controller generated from a spec file
//! points at that file's line, blank lines at its top included.

use lipschitz_ac::verify::prove;

lipschitz_ac::controller! {
    /// (53) with h[0]'s bound wrong: |∂h[0]/∂w| = v²·exp(−v²·w) is not ≤ |v| (at v = 4).
    pub controller WrongShaft {
        signals v;
        error e: rate 1, known e + v;
        params fc >= 0, fs >= 0, fv, w >= 0;
        linear fv * (-v);   // a comment the spec keeps
        product stribeck: -[fc, fs] * [sgn(v) * (1 - exp(-v^2 * w)), sgn(v) * exp(-v^2 * w)]
            bounds g: [{fc: 1}, {fs: 1}], h: [{w: abs(v)}, {w: v^2}], hbar: 1;
        law smooth(eps = 0.05);
    }
}

/// The 1-based line and column (in characters) of the one occurrence of `needle` in `text`.
fn position(text: &str, needle: &str) -> (usize, usize) {
    assert_eq!(
        text.matches(needle).count(),
        1,
        "`{needle}` must occur once"
    );
    let before = &text[..text.find(needle).unwrap()];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().unwrap().chars().count() + 1;
    (line, column)
}

/// Every not-proved claim of `spec` rendered, after checking `claim` is refuted.
fn refutation(spec: &str, claim: &str) -> (lipschitz_ac::verify::prove::Report, String) {
    let report = prove(spec);
    let verdict = report
        .verdict(claim)
        .unwrap_or_else(|| panic!("no claim `{claim}` in:\n{report}"));
    assert!(verdict.outcome.is_refuted(), "{report}");
    let rendered = report.diagnostics().join("\n\n");
    (report, rendered)
}

#[test]
fn a_refutation_of_a_macro_spec_is_located_where_this_file_writes_the_bound() {
    let (report, rendered) = refutation(WrongShaft::SPEC, "stribeck.h[0].w");
    let source = include_str!("spec_origin.rs");
    // (The needle is built so that this line does not contain it.)
    let (line, column) = position(source, &["w: abs(v)}", "{w: v^2}]"].join(", "));
    let at = format!("--> {}:{line}:{column}", file!());
    assert_eq!(report.file, file!(), "SPEC must name the file of the macro");
    assert!(
        rendered.contains(&at),
        "the refutation must be at `{at}`, where this file writes h[0]'s bound; got:\n{rendered}\nSPEC:\n{}",
        WrongShaft::SPEC
    );
    // The line shown under the location is this file's line, as written.
    let written = source.lines().nth(line - 1).unwrap();
    assert!(
        rendered.contains(&format!("{line} | {written}")),
        "the rendering must show line {line} as written (`{written}`):\n{rendered}"
    );
    // The panic of `assert_all_proved` carries the same location.
    let message = std::panic::catch_unwind(|| report.assert_all_proved())
        .expect_err("a refuted bound fails assert_all_proved");
    let message = message
        .downcast_ref::<String>()
        .expect("the panic message is a String");
    assert!(message.contains(&at), "{message}");
}

#[test]
fn the_macro_spec_keeps_the_lines_and_comments_of_this_file() {
    let source = include_str!("spec_origin.rs");
    let (line, _) = position(source, &["linear fv * (-v);", "// a comment"].join("   "));
    assert_eq!(
        WrongShaft::SPEC.lines().nth(line - 1),
        source.lines().nth(line - 1),
        "line {line} of SPEC must be this file's line {line}:\n{}",
        WrongShaft::SPEC
    );
    assert_eq!(
        lipschitz_ac::generator::origin::file(WrongShaft::SPEC),
        Some(file!())
    );
}

/// The text of the `SPEC` constant in generated code (a raw string).
fn spec_const(code: &str) -> String {
    let start = code
        .find("pub const SPEC: &'static str = r")
        .expect("generated code has a SPEC constant")
        + "pub const SPEC: &'static str = r".len();
    let hashes = code[start..].chars().take_while(|&c| c == '#').count();
    let open = start + hashes + 1;
    let close = format!("\"{}", "#".repeat(hashes));
    let end = open + code[open..].find(&close).expect("the raw string ends");
    code[open..end].to_string()
}

#[test]
fn a_refutation_of_a_spec_file_is_located_at_its_line_in_that_file() {
    let file = "tests/specs/half_bound.lac";
    // Two blank lines on top: the lines of the SPEC must still be the file's.
    let source = format!("\n\n{}", std::fs::read_to_string(file).unwrap());
    let generated =
        lipschitz_ac::generator::generate_str(file, &source).unwrap_or_else(|d| panic!("{d}"));
    let spec = spec_const(&generated.code);
    let (report, rendered) = refutation(&spec, "stribeck.h[0].w");
    let (line, column) = position(&source, "w: v^2 / 2}, {w: v^2 / 2}]");
    let at = format!("--> {file}:{line}:{column}");
    assert_eq!(report.file, file);
    assert!(
        rendered.contains(&at),
        "the refutation must be at `{at}`; got:\n{rendered}"
    );
}
