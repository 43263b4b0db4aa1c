//! Generates `$OUT_DIR/shaft.rs` from `specs/shaft.lac`; a mistake in the spec fails the build
//! with `specs/shaft.lac:line:col: error: …`.

fn main() -> Result<(), lac_generator::builder::Error> {
    lac_generator::Builder::new()
        .spec("specs/shaft.lac")
        .compile()?;
    Ok(())
}
