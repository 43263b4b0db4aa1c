//! `lipgen verify --dt` for a chain spec (paper §3): the sampled-data check of
//! `lac_verify::simulate::chain` — each scenario's verdict, whether the loop passes at the
//! period, and the largest period that passes.

use lac_generator::backstep::CompiledChain;
use lac_verify::simulate::chain::{self, Options};

use crate::period::period;

/// Prints the check of `c` at `dt` and, when it fails (or with `--max-dt`, `max_dt`; never
/// with `--no-search`, `no_search`), the largest period that passes; whether it passed.
pub fn report(c: &CompiledChain, dt: f64, max_dt: bool, no_search: bool) -> bool {
    let opts = Options::default();
    println!(
        "sampled-data check at T = {} ({} scenarios, zero-order hold, the chain by RK4 in {} sub-steps, {} s each):",
        period(dt),
        opts.scenarios,
        opts.substeps,
        opts.t_end
    );
    let verdict = chain::check(c, dt, &opts);
    for o in &verdict.outcomes {
        match &o.failure {
            None => println!("    passes: {}", o.label),
            Some(why) => println!("    FAILS:  {}: {why}", o.label),
        }
    }
    let passed = verdict.passed();
    if passed {
        println!(
            "    the loop passes at {}: V stayed within V(0)·e^−λt + c/λ and the sampling's allowance",
            period(dt)
        );
    } else {
        println!("    the loop fails at {}", period(dt));
    }
    if no_search || (passed && !max_dt) {
        return passed;
    }
    match chain::max_dt(c, dt, &opts) {
        (Some(lo), Some(hi)) => println!(
            "    largest period that passes: {} (simulated, between {} and {})",
            period(lo),
            period(lo),
            period(hi)
        ),
        (Some(lo), None) => println!("    the loop passes up to {} and beyond", period(lo)),
        (None, hi) => println!("    the loop fails even at {}", period(hi.unwrap_or(dt))),
    }
    passed
}
