//! The `build.rs` path: a good spec becomes `<stem>.rs` in the output directory; a spec with
//! mistakes fails with a rustc-style error (` --> file:line:col`, the line, a caret) for each
//! one and writes nothing.

use std::path::PathBuf;

use lac_generator::diag::short;

fn temp_dir(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

const GOOD: &str = "pub controller Lp {
    signals x1, x2;
    error e: rate 1, known 0;
    params a, b;
    lipschitz a * x1 + b * x2;
    law sign;
    estimator scalar;
}
";

const BAD: &str = "pub controller Lp {
    signals x1, x2;
    error e: rate 1, known 0;
    params a, b;
    lipschitz a * x3 + b * x2;
    law smooth(eps = 0);
}
";

#[test]
fn good_and_bad_specs() {
    let dir = temp_dir("builder");
    std::fs::write(dir.join("good.lac"), GOOD).unwrap();
    std::fs::write(dir.join("bad.lac"), BAD).unwrap();
    let out = dir.join("out");
    std::fs::create_dir_all(&out).unwrap();

    let written = lac_generator::Builder::new()
        .spec(dir.join("good.lac"))
        .out_dir(&out)
        .cargo_directives(false)
        .compile()
        .unwrap();
    assert_eq!(written, vec![out.join("good.rs")]);
    let code = std::fs::read_to_string(out.join("good.rs")).unwrap();
    assert!(code.contains("pub struct Lp"));
    std::fs::remove_file(out.join("good.rs")).unwrap();

    let err = lac_generator::Builder::new()
        .spec(dir.join("good.lac"))
        .spec(dir.join("bad.lac"))
        .out_dir(&out)
        .cargo_directives(false)
        .compile()
        .unwrap_err();
    let text = err.to_string();
    let bad = dir.join("bad.lac").display().to_string();
    assert!(
        short(&text).contains(&format!("{bad}:5:19: error: unknown name `x3`")),
        "{text}"
    );
    assert!(text.contains("  = help: did you mean `x1`?"), "{text}");
    assert!(
        short(&text).contains(&format!("{bad}:6:22: error: ε must be > 0, found 0")),
        "{text}"
    );
    assert!(
        !out.join("good.rs").exists(),
        "nothing is written when any spec fails"
    );
}

/// `GOOD` built into a fresh `name/out` by a Builder that `with` configures: the directory and
/// the paths written.
fn build_good(
    name: &str,
    with: impl FnOnce(lac_generator::Builder) -> lac_generator::Builder,
) -> (PathBuf, Vec<PathBuf>) {
    let dir = temp_dir(name);
    std::fs::write(dir.join("good.lac"), GOOD).unwrap();
    let out = dir.join("out");
    std::fs::create_dir_all(&out).unwrap();
    let builder = lac_generator::Builder::new()
        .spec(dir.join("good.lac"))
        .out_dir(&out)
        .cargo_directives(false);
    let written = with(builder).compile().unwrap();
    (out, written)
}

#[test]
fn c_output_writes_the_header_and_source_beside_the_rust() {
    let (out, written) = build_good("builder-c", |b| b.c_output(true));
    assert_eq!(
        written,
        vec![out.join("good.rs"), out.join("good.h"), out.join("good.c")]
    );
    let c = lac_generator::generate_c("good.lac", GOOD, Default::default(), "good").unwrap();
    assert_eq!(
        std::fs::read_to_string(out.join("good.h")).unwrap(),
        c.header
    );
    let source = c.source.expect("a source file");
    assert_eq!(std::fs::read_to_string(out.join("good.c")).unwrap(), source);
    assert!(source.contains("#include \"good.h\""));
    assert!(
        c.header
            .contains("double lp_step(Lp *self, double x1, double x2, double e, double dt);")
    );
}

#[test]
fn c_header_only_writes_one_header_that_defines_everything() {
    let (out, written) = build_good("builder-c-inline", |b| b.c_header_only(true));
    assert_eq!(written, vec![out.join("good.rs"), out.join("good.h")]);
    let options = lac_generator::Options {
        c_header_only: true,
        ..Default::default()
    };
    let c = lac_generator::generate_c("good.lac", GOOD, options, "good").unwrap();
    assert_eq!(c.source, None);
    let header = std::fs::read_to_string(out.join("good.h")).unwrap();
    assert_eq!(header, c.header);
    assert!(header.contains(
        "static inline double lp_step(Lp *self, double x1, double x2, double e, double dt)\n{"
    ));
    assert!(
        !header.contains("double lp_step(Lp *self, double x1, double x2, double e, double dt);")
    );
}
