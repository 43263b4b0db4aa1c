//! Long flat sums and products nest log₂ n deep, not n deep: a long sum lowers, is checked,
//! derives its law and emits code that parses, all on a thread with the default 2 MiB stack of
//! test threads and proc macros. 2 000 terms by default (a right- or left-nested IR overflowed
//! from about 1 660), 10 000 with `LAC_HEAVY=1`.

fn spec(terms: usize, op: &str) -> String {
    let f: Vec<String> = (1..=terms).map(|k| format!("{k} * v")).collect();
    format!(
        "pub controller Long {{ signals v; error e: rate 1; params a;
            linear a * ({});
            law sign; }}",
        f.join(op)
    )
}

#[test]
fn a_long_sum_generates_code_that_parses() {
    let terms = if std::env::var_os("LAC_HEAVY").is_some() {
        10_000
    } else {
        2_000
    };
    let code = std::thread::Builder::new()
        .stack_size(2 << 20)
        .spawn(move || {
            let g = lac_generator::generate_str("long.lac", &spec(terms, " + "))
                .unwrap_or_else(|d| panic!("{d}"));
            syn::parse_file(&g.code).expect("the emitted code parses");
            g.code
        })
        .unwrap()
        .join()
        .expect("no stack overflow");
    // The sum is kept as a balanced tree: no line nests deeper than it would.
    let depth = code
        .lines()
        .map(|l| l.chars().filter(|&c| c == '(').count())
        .max()
        .unwrap_or(0);
    assert!(depth < 200, "parentheses nest {depth} deep");
}

#[test]
fn a_long_sum_means_what_it_says() {
    // Σ_{k=1}^{40} k·v − v = 819·v: the balanced grouping keeps the value.
    let f: Vec<String> = (1..=40).map(|k| format!("{k} * v")).collect();
    let source = format!(
        "pub controller Long {{ signals v; error e: rate 1; params a;
            linear a * ({} - v);
            law sign; }}",
        f.join(" + ")
    );
    let c = lac_generator::compile_str("long.lac", &source).unwrap_or_else(|d| panic!("{d}"));
    let lac_generator::model::TermModel::Linear { f, .. } = &c.model.terms[0].kind else {
        panic!("a linear term")
    };
    let env = lac_generator::ir::eval::Env {
        signals: &[2.0],
        params: &[3.0],
        ..Default::default()
    };
    assert_eq!(
        lac_generator::ir::eval::eval(&c.model.graph, *f, &env),
        3.0 * 819.0 * 2.0
    );
}
