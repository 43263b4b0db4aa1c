//! Generates the Rust of controller (95) for every arm of `src/robots.rs` into `$OUT_DIR`
//! (`{stem}.rs`), from the specs as they are and with the generator as it is, so the benchmark
//! always times what the generator emits now.

#[allow(dead_code)]
#[path = "src/robots.rs"]
mod robots;

use std::path::Path;

fn main() -> Result<(), lac_generator::builder::Error> {
    let root = Path::new("../..");
    let mut builder = lac_generator::Builder::new();
    for robot in robots::ROBOTS {
        builder = builder.spec(root.join(robot.spec));
    }
    // The builder names each spec; the URDFs they read are named here. (A change to the
    // generator rebuilds this script, a path dependency's, and so regenerates.)
    for dir in ["../robots/synthetic", "../robots/panda", "../robots/ur5"] {
        println!("cargo:rerun-if-changed={dir}");
    }
    builder.compile()?;
    Ok(())
}
