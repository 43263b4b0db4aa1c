//! Generates `$OUT_DIR/shaft.rs` from `specs/shaft.lac` after proving every bound the
//! controller rests on: a mistake in the spec, or a bound that z3 or the falsifier refutes,
//! fails the build at its `specs/shaft.lac:line:col`.

fn main() -> Result<(), lipschitz_ac::verify::build::Error> {
    lipschitz_ac::verify::build::Builder::new()
        .spec("specs/shaft.lac")
        .runtime(lipschitz_ac::RUNTIME_PATH)
        .compile()?;
    Ok(())
}
