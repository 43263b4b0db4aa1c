//! Generates `$OUT_DIR/shaft.rs` from `specs/shaft.lac` after proving its bounds: a mistake in
//! the spec, or a bound z3 or the falsifier refutes, fails the build with an error that reads
//! as rustc's: `error: …`, ` --> specs/shaft.lac:line:col`, the line and a caret under it.

fn main() -> Result<(), lac_verify::build::Error> {
    lac_verify::build::Builder::new()
        .spec("specs/shaft.lac")
        .compile()?;
    Ok(())
}
