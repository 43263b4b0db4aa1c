//! Compiles the checked-in C — the emitted `stribeck_53.c` and `arm2_95.c`, CasADi's
//! `casadi_53.c` and `casadi_95.c`, and the loops that drive them (`src/loops.c`) — each its own
//! translation unit at -O3, as a firmware build would; and `src/loops_inline.c`, one unit with
//! the emitted header-only `inline/*.h` and CasADi's sources included, where gcc may inline
//! either's step into its loop (and `src/loops_fixed.c`, the same with (53) of fixed tuning).
//! The objects are position-independent (cc's
//! default, as the benchmark executables are PIE) but without semantic interposition: with it, a
//! call from one of CasADi's exported functions to another goes through the PLT and CasADi's (53)
//! takes twice as long — not how firmware, linked statically, runs it.

fn main() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let emitted = root.join("../c");
    let casadi = root.join("casadi");
    let files = [
        emitted.join("stribeck_53.c"),
        emitted.join("arm2_95.c"),
        casadi.join("casadi_53.c"),
        casadi.join("casadi_95.c"),
        root.join("src/loops.c"),
        root.join("src/loops_inline.c"),
        root.join("src/loops_fixed.c"),
    ];
    let included = [
        root.join("src/loops_body.h"),
        emitted.join("inline/stribeck_53.h"),
        emitted.join("inline/arm2_95.h"),
        emitted.join("inline/stribeck_53_fixed.h"),
    ];
    for f in files.iter().chain(&included) {
        println!("cargo:rerun-if-changed={}", f.display());
    }
    cc::Build::new()
        .files(&files)
        .include(&emitted)
        .include(&casadi)
        .std("c99")
        .opt_level(3)
        .flag_if_supported("-fno-semantic-interposition")
        .warnings(false)
        .compile("lac_peers_c");
    println!("cargo:rustc-link-lib=m");
}
