//! Generates `$OUT_DIR/shaft.rs` from `specs/shaft.lac` after proving its bounds: a mistake in
//! the spec, or a bound z3 or the falsifier refutes, fails the build with
//! `specs/shaft.lac:line:col: error: …`.

fn main() -> Result<(), lac_verify::build::Error> {
    lac_verify::build::Builder::new()
        .spec("specs/shaft.lac")
        .compile()?;
    Ok(())
}
