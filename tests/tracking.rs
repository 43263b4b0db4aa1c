//! The tracking tutorial (docs/guide.md, "Tracking a reference"): the guide shows the very spec
//! of `examples/tracking/joint.lac`, every bound it rests on is proved, and in closed loop on its
//! plant block e enters its boundary layer and stays there.

use lac_verify::simulate::{Setup, simulate};

const SPEC: &str = include_str!("../examples/tracking/joint.lac");

#[test]
fn the_guide_shows_the_tutorial_spec() {
    let guide = include_str!("../docs/guide.md");
    let start = guide.find("## Tracking a reference").expect("the tutorial");
    let block = &guide[start..];
    let open = block.find("```text\n").expect("the spec's block") + 8;
    let len = block[open..].find("```").expect("the block ends");
    assert_eq!(&block[open..open + len], SPEC);
}

#[test]
fn every_bound_of_the_tutorial_is_proved() {
    lac_verify::prove(SPEC).assert_all_proved();
}

#[test]
fn the_tutorial_loop_tracks_its_reference() {
    let c = lac_generator::compile_str("joint.lac", SPEC).unwrap_or_else(|d| panic!("{d}"));
    let plant = c.model.plant.as_ref().unwrap();
    let setup = Setup {
        theta: plant.theta.clone(),
        dt: 1e-3,
        t_end: 20.0,
        substeps: 4,
        sensor: Default::default(),
        eps: None,
        init: None,
    };
    let run = simulate(&c, &setup).unwrap();
    assert!(run.diverged.is_none());
    let eps = run.eps.unwrap();
    let entered = run.entered().expect("e enters its band");
    assert!(entered < 1.0, "e enters |e| ≤ ε at {entered} s");
    let tail = run.tail_error();
    assert!(tail <= 1.05 * eps, "max |e| over the last quarter: {tail}");
}
