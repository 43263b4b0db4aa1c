//! Controllers past 32 parameters and estimates (issue 24, repro 6): Rust implements `Default`
//! for arrays of at most 32 entries, so the emitted code and the runtime's `Controller` must not
//! need it (the runtime's `Zeroed` serves any length). Each spec compiles in every output mode.

mod support;

use support::{MODES, compile, generate};

/// A controller with `n` signals and `n` parameters, each in a linear term of its own: `n`
/// estimates and `n` bounds.
fn wide(n: usize) -> String {
    let list = |p: &str| {
        (0..n)
            .map(|j| format!("{p}{j}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let terms: String = (0..n)
        .map(|j| format!("    linear a{j} * v{j};\n"))
        .collect();
    format!(
        "pub controller Wide {{\n    signals {};\n    error e: rate 1, known e;\n    params {};\n{terms}    law smooth(eps = 0.05);\n}}\n",
        list("v"),
        list("a")
    )
}

#[test]
fn thirty_three_signals_parameters_and_estimates_compile_in_every_mode() {
    for n in [32, 33, 40] {
        let source = wide(n);
        let compiled =
            lac_generator::compile_str("wide.lac", &source).unwrap_or_else(|d| panic!("{d}"));
        assert_eq!(compiled.model.signals.len(), n);
        assert_eq!(compiled.model.params.len(), n);
        assert_eq!(compiled.law.estimates.len(), n);
        for mode in MODES {
            let out = generate(mode, "wide.lac", &source).unwrap_or_else(|d| panic!("{d}"));
            if let Err(e) = compile(&format!("wide_{n}_{}", mode.name()), &out) {
                panic!("{n} parameters in {}: does not compile:\n{e}", mode.name());
            }
        }
    }
}
