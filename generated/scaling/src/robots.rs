// The arms of the scaling benchmark, shared by the build script (which generates their
// controllers) and the crate (the benchmark and the driver): `#[path]`-included by both.

/// One arm of the benchmark.
#[derive(Clone, Copy, Debug)]
pub struct Robot {
    /// The spec's file stem: the emitted module, `$OUT_DIR/{stem}.rs`, and the criterion id.
    pub stem: &'static str,
    /// The arm's name in Pinocchio's `timings.json` (`generated/robots/pinocchio_bench/`).
    pub pinocchio: &'static str,
    /// The number of joints.
    pub n: usize,
    /// The spec, relative to the repository's root.
    pub spec: &'static str,
    /// Whether it is one of the synthetic chains the exponents are fitted over.
    pub synthetic: bool,
}

/// The synthetic chains (prefixes of one 7-joint arm, then of that arm with its joints 2–7
/// repeated: `generated/robots/synthetic/`), then the vendored arms.
pub const ROBOTS: [Robot; 12] = [
    chain(
        "chain_2_95",
        "chain_2",
        2,
        "generated/robots/synthetic/chain_2_95.lac",
    ),
    chain(
        "chain_3_95",
        "chain_3",
        3,
        "generated/robots/synthetic/chain_3_95.lac",
    ),
    chain(
        "chain_4_95",
        "chain_4",
        4,
        "generated/robots/synthetic/chain_4_95.lac",
    ),
    chain(
        "chain_6_95",
        "chain_6",
        6,
        "generated/robots/synthetic/chain_6_95.lac",
    ),
    chain(
        "chain_7_95",
        "chain_7",
        7,
        "generated/robots/synthetic/chain_7_95.lac",
    ),
    chain(
        "chain_10_95",
        "chain_10",
        10,
        "generated/robots/synthetic/chain_10_95.lac",
    ),
    chain(
        "chain_13_95",
        "chain_13",
        13,
        "generated/robots/synthetic/chain_13_95.lac",
    ),
    chain(
        "chain_16_95",
        "chain_16",
        16,
        "generated/robots/synthetic/chain_16_95.lac",
    ),
    chain(
        "chain_24_95",
        "chain_24",
        24,
        "generated/robots/synthetic/chain_24_95.lac",
    ),
    chain(
        "chain_32_95",
        "chain_32",
        32,
        "generated/robots/synthetic/chain_32_95.lac",
    ),
    Robot {
        stem: "ur5_95",
        pinocchio: "ur5",
        n: 6,
        spec: "generated/specs/ur5_95.lac",
        synthetic: false,
    },
    Robot {
        stem: "panda_95",
        pinocchio: "panda",
        n: 7,
        spec: "generated/specs/panda_95.lac",
        synthetic: false,
    },
];

const fn chain(stem: &'static str, pinocchio: &'static str, n: usize, spec: &'static str) -> Robot {
    Robot {
        stem,
        pinocchio,
        n,
        spec,
        synthetic: true,
    }
}
