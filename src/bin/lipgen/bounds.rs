//! `lipgen bounds SPEC`: every bound of a controller spec, derived or declared, with ∂f/∂θ_j,
//! the prover's verdict and the tightness against the sampled supremum (1.0 = tight).

use std::path::Path;

use lac_verify::prove::Budget;

/// Prints the table; the status is `verify`'s (refuted before unknown).
pub fn run(spec: &Path, timeout_ms: u32) -> Result<(usize, usize), String> {
    let source = super::read_source(spec)?;
    let file = spec.display().to_string();
    if lac_generator::robot::is_robot(&source) {
        return Err(format!(
            "{file}: `lipgen bounds` reads controller specs; verify a robot with `lipgen verify`"
        ));
    }
    if lac_generator::backstep::is_chain(&source) {
        return Err(format!(
            "{file}: `lipgen bounds` reads controller specs; a chain's bounds are among its claims, which `lipgen verify` proves"
        ));
    }
    let compiled = lac_generator::compile_str(&file, &source).map_err(|d| d.to_string())?;
    println!(
        "{file}: the bounds of `{}` (tightness: median (largest) of L / sup|∂f/∂θ| over θ at {} x samples; 1.00 = tight)",
        compiled.model.name, 64
    );
    let budget = Budget {
        z3_timeout_ms: timeout_ms,
        ..Budget::default()
    };
    let (mut refuted, mut unknown) = (0, 0);
    for row in lac_verify::bounds::rows(&compiled, budget) {
        println!("{row}");
        refuted += usize::from(row.verdict.outcome.is_refuted());
        unknown += usize::from(row.verdict.outcome.is_unknown());
    }
    Ok((refuted, unknown))
}
