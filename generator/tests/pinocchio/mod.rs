//! The vendored arms and the fixtures Pinocchio wrote for them (`generated/robots/fixtures.py`),
//! shared by the URDF reader's and the recursion's tests.

#![allow(dead_code)]

use serde_json::Value;

/// The Franka Panda's URDF.
pub const PANDA: &str = include_str!("../../../generated/robots/panda/panda.urdf");
/// The UR5's URDF.
pub const UR5: &str = include_str!("../../../generated/robots/ur5/ur5_robot.urdf");

/// A revolute–prismatic–revolute–prismatic chain with a fixed tool
/// (`generated/robots/synthetic/make_chains.py`).
pub const CHAIN_RP: &str = include_str!("../../../generated/robots/synthetic/chain_rp.urdf");

/// A robot's whole fixture file: `meta` and `states` (`chain_rp`: the synthetic chain's).
pub fn fixtures(robot: &str) -> Value {
    let file = match robot {
        "chain_rp" => "synthetic/chain_rp.pinocchio_fixtures.json".to_string(),
        arm => format!("{arm}/pinocchio_fixtures.json"),
    };
    let path = format!("{}/../generated/robots/{file}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    serde_json::from_str(&text).expect("the fixtures are JSON")
}

/// An array of numbers.
pub fn floats(v: &Value) -> Vec<f64> {
    v.as_array()
        .expect("an array")
        .iter()
        .map(|x| x.as_f64().expect("a number"))
        .collect()
}

/// An array of strings.
pub fn strings(v: &Value) -> Vec<String> {
    v.as_array()
        .expect("an array")
        .iter()
        .map(|x| x.as_str().expect("a string").to_string())
        .collect()
}

/// The chain of `urdf` with the joints the fixtures of `robot` lock held at 0.
pub fn chain(robot: &str, urdf: &str) -> lac_generator::robot::urdf::Chain {
    let meta = &fixtures(robot)["meta"];
    let locked = strings(&meta["locked_joints_at_zero"]);
    let locked: Vec<&str> = locked.iter().map(String::as_str).collect();
    lac_generator::robot::urdf::Chain::from_urdf(urdf, None, &locked)
        .unwrap_or_else(|e| panic!("{e}"))
}
