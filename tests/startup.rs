//! A robot's start: simulation begins at rest on q_d(0); `startup T;` blends the reference in
//! from an offset start, the same in the runtime (Rust), the emitted C and the simulator; joint
//! ranges (`limit q`, a URDF's `lower`/`upper`) and speeds bound the trajectory, with a warning
//! where it leaves them.

use std::path::Path;
use std::process::Command;

use lac_runtime::startup::{self, Startup};
use lac_verify::simulate::arm::{self, ArmSetup};
use lac_verify::simulate::joint_limits;

const ARM2: &str = include_str!("../generated/specs/arm2_95.lac");

/// arm2_95 with `extra` items before its `law`.
fn arm2_with(extra: &str) -> String {
    ARM2.replace("    law smooth(", &format!("    {extra}\n    law smooth("))
}

fn compile(source: &str) -> lac_generator::robot::CompiledRobot {
    lac_generator::robot::compile_str("arm2.lac", source).unwrap_or_else(|d| panic!("{d}"))
}

fn errors(source: &str) -> String {
    match lac_generator::robot::compile_str("arm2.lac", source) {
        Ok(_) => panic!("the spec compiles"),
        Err(d) => d.to_string(),
    }
}

#[test]
fn simulation_starts_at_rest_on_the_trajectory() {
    let c = lac_generator::robot::compile_in(
        include_str!("../generated/specs/ur5_95.lac")
            .parse()
            .unwrap(),
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("generated/specs")
            .as_path(),
    )
    .unwrap();
    let s = ArmSetup::of_spec(&c, 1e-3, 1.0);
    // ur5_95's q_d(0): the cosines vanish at t = 0.
    assert_eq!(s.q0, [0.0, -1.57, 1.57, -1.57, -1.57, 0.0]);
    assert_eq!(s.dq0, [0.0; 6]);
}

#[test]
fn position_limits_and_startup_parse_and_are_checked() {
    let c = compile(&arm2_with(
        "limit q in [[-1, 1], [-2, 2.5]];\n    startup 0.5;",
    ));
    assert_eq!(c.robot.ranges, [Some((-1.0, 1.0)), Some((-2.0, 2.5))]);
    assert_eq!(c.robot.startup, Some(0.5));
    assert_eq!(c.robot.speeds, [None, None]);
    let plain = compile(ARM2);
    assert_eq!(plain.robot.ranges, [None, None]);
    assert_eq!(plain.robot.startup, None);

    let e = errors(&arm2_with("limit q in [[1, -1], [-2, 2]];"));
    assert!(
        e.contains("joint 1's position range [1, -1] needs lo < hi"),
        "{e}"
    );
    let e = errors(&arm2_with("limit q in [[-1, 1]];"));
    assert!(e.contains("limit q"), "{e}");
    let e = errors(&arm2_with("limit speed in [[-1, 1], [-1, 1]];"));
    assert!(e.contains("expected `tau` (torque ranges) or `q`"), "{e}");
    let e = errors(&arm2_with("startup 0;"));
    assert!(e.contains("start-up blend"), "{e}");
    let e = errors(&arm2_with("startup 1;\n    startup 2;"));
    assert!(e.contains("`startup` is given twice"), "{e}");
    let e = errors(&arm2_with(
        "limit q in [[-1, 1], [-2, 2]];\n    limit q in [[-1, 1], [-2, 2]];",
    ));
    assert!(e.contains("`limit q` is given twice"), "{e}");
}

#[test]
fn the_urdf_gives_each_joint_its_range_and_speed() {
    let c = lac_generator::robot::compile_in(
        include_str!("../generated/specs/panda_95.lac")
            .parse()
            .unwrap(),
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("generated/specs")
            .as_path(),
    )
    .unwrap();
    // panda.urdf: joint 4 is limited to [−3.0718, −0.0698] rad at 2.175 rad/s; joint 7 at 2.61.
    assert_eq!(c.robot.ranges[3], Some((-3.0718, -0.0698)));
    assert_eq!(c.robot.speeds[3], Some(2.175));
    assert_eq!(c.robot.speeds[6], Some(2.61));
    assert!(c.robot.ranges.iter().all(Option::is_some));
    // Its trajectory stays inside them, and q = 0 would not.
    assert_eq!(joint_limits::trajectory(&c, 20.0, 1e-3), []);
    let outside = joint_limits::outside(&c, &[0.0; 7]);
    assert_eq!(outside, [(3, (-3.0718, -0.0698))]);
}

#[test]
fn a_trajectory_that_leaves_a_range_is_found_where_it_leaves() {
    // q_d1 = π/6·(1 − cos t) passes 1 when cos t = 1 − 6/π, at t ≈ 2.7155 s, and peaks at π/3.
    let c = compile(&arm2_with("limit q in [[-1, 1], [-2, 2]];"));
    let found = joint_limits::trajectory(&c, 5.0, 1e-3);
    assert_eq!(found.len(), 1, "{found:?}");
    let e = &found[0];
    let leaves = (1.0 - 6.0 / std::f64::consts::PI).acos();
    assert_eq!((e.joint, e.what), (0, "position"));
    assert!(
        e.first >= leaves && e.first < leaves + 1e-3,
        "{} vs {leaves}",
        e.first
    );
    assert!(
        (e.worst - std::f64::consts::PI / 3.0).abs() < 1e-6,
        "{}",
        e.worst
    );
    assert!(
        e.to_string()
            .contains("q_d1 leaves its range [-1, 1] at t = 2.71"),
        "{e}"
    );
    // Over a shorter time it does not leave.
    assert_eq!(joint_limits::trajectory(&c, 2.7, 1e-3), []);
}

#[test]
fn the_simulator_blends_from_an_offset_start() {
    let plain = compile(ARM2);
    let blended = compile(&arm2_with("startup 1;"));
    let offset = |c| ArmSetup {
        q0: vec![0.6, -0.5],
        ..ArmSetup::of_spec(c, 2e-4, 3.0)
    };
    let mut first_error = Vec::new();
    let run = arm::simulate_with(&blended, &offset(&blended), |_, s| {
        if s.k == 0 {
            // q, q̇, q_d, q̇_d, q̈_d as the law sees them: the reference starts at the arm.
            first_error = (0..2).map(|i| s.inputs[i] - s.inputs[4 + i]).collect();
        }
    })
    .unwrap();
    assert!(
        first_error.iter().all(|e| e.abs() < 1e-15),
        "{first_error:?}"
    );
    let without = arm::simulate(&plain, &offset(&plain)).unwrap();
    assert!(run.diverged.is_none(), "{:?}", run.diverged);
    assert!(without.diverged.is_none(), "{:?}", without.diverged);
    // The blend asks for far less torque at the start: the law meets no step in q̃.
    for i in 0..2 {
        let (a, b) = (run.max_torque(i).unwrap(), without.max_torque(i).unwrap());
        assert!(
            a < 0.5 * b,
            "joint {}: {a} with the blend, {b} without",
            i + 1
        );
    }
    // From T on both track the same trajectory; by 3 s the blended run is on it.
    assert!(
        run.max_error(0, 2.5).unwrap() < 0.05,
        "{:?}",
        run.max_error(0, 2.5)
    );
}

#[test]
fn the_emitted_rust_carries_the_duration() {
    let code = lac_generator::generate_str("arm2.lac", &arm2_with("startup 0.25;"))
        .unwrap_or_else(|d| panic!("{d}"))
        .code;
    assert!(
        code.contains("const STARTUP: f64 = 0.25;"),
        "no STARTUP in the Rust"
    );
    let plain = lac_generator::generate_str("arm2.lac", ARM2).unwrap().code;
    assert!(!plain.contains("STARTUP"));
}

#[test]
fn the_emitted_c_blends_as_the_runtime_does() {
    let source = arm2_with("startup 0.8;");
    let c = lac_generator::generate_c("arm2.lac", &source, Default::default(), "arm2")
        .unwrap_or_else(|d| panic!("{d}"));
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("startup_c");
    std::fs::create_dir_all(&dir).unwrap();
    for (ext, text) in c.files() {
        std::fs::write(dir.join(format!("arm2.{ext}")), text).unwrap();
    }
    let (q, dq, qd0, dqd0) = ([0.3, -0.7], [0.1, 0.0], [0.0, 0.05], [0.2, -0.4]);
    let main = format!(
        "#include <stdio.h>\n#include \"arm2.h\"\nint main(void)\n{{\n    Arm2SmoothStartup b;\n    const double q[2] = {{{}, {}}}, dq[2] = {{{}, {}}}, qd0[2] = {{{}, {}}}, dqd0[2] = {{{}, {}}};\n    arm2_smooth_startup_begin(&b, q, dq, qd0, dqd0);\n    for (int k = -1; k < 12; k++) {{\n        const double t = 0.075 * k;\n        double a[2] = {{1.0, -2.0}}, v[2] = {{0.5, 0.25}}, w[2] = {{-1.0, 3.0}};\n        arm2_smooth_startup_apply(&b, t, a, v, w);\n        printf(\"%.17g %.17g %.17g %.17g %.17g %.17g\\n\", a[0], a[1], v[0], v[1], w[0], w[1]);\n    }}\n    return 0;\n}}\n",
        q[0], q[1], dq[0], dq[1], qd0[0], qd0[1], dqd0[0], dqd0[1]
    );
    std::fs::write(dir.join("main.c"), main).unwrap();
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".into());
    let exe = dir.join("main");
    let built = Command::new(&cc)
        .args([
            "-std=c99",
            "-pedantic",
            "-Wall",
            "-Wextra",
            "-Werror",
            "-O2",
        ])
        .arg(dir.join("main.c"))
        .arg(dir.join("arm2.c"))
        .arg("-lm")
        .arg("-o")
        .arg(&exe)
        .output()
        .unwrap();
    assert!(
        built.status.success(),
        "{}",
        String::from_utf8_lossy(&built.stderr)
    );
    let out = Command::new(&exe).output().unwrap();
    let text = String::from_utf8(out.stdout).unwrap();
    let b = Startup::begin(0.8, &q, &dq, &qd0, &dqd0);
    let mut rows = 0;
    for (k, line) in (-1..12).zip(text.lines()) {
        let t = 0.075 * f64::from(k);
        let (mut a, mut v, mut w) = ([1.0, -2.0], [0.5, 0.25], [-1.0, 3.0]);
        b.apply(t, &mut a, &mut v, &mut w);
        let c: Vec<f64> = line.split(' ').map(|x| x.parse().unwrap()).collect();
        let rust = [a[0], a[1], v[0], v[1], w[0], w[1]];
        for (x, y) in c.iter().zip(rust) {
            assert!(
                (x - y).abs() <= 1e-14 * y.abs().max(1.0),
                "t = {t}: C {x}, Rust {y}"
            );
        }
        rows += 1;
    }
    assert_eq!(rows, 13);
    // The slice form the simulator uses is the same blend.
    let (mut a, mut v, mut w) = (vec![1.0, -2.0], vec![0.5, 0.25], vec![-1.0, 3.0]);
    startup::apply(0.8, &b.offset, &b.rate, 0.3, &mut a, &mut v, &mut w);
    let (mut a2, mut v2, mut w2) = ([1.0, -2.0], [0.5, 0.25], [-1.0, 3.0]);
    b.apply(0.3, &mut a2, &mut v2, &mut w2);
    assert_eq!((a, v, w), (a2.to_vec(), v2.to_vec(), w2.to_vec()));
}

#[test]
fn a_robot_has_at_most_sixty_four_joints() {
    let e = errors(&ARM2.replace("joints 2;", "joints 65;"));
    assert!(
        e.contains("joints must be a whole number from 1 to 64"),
        "{e}"
    );
    // 32 joints (a humanoid's) pass the joint count; the spec then fails on its 2-joint rows.
    let e = errors(&ARM2.replace("joints 2;", "joints 32;"));
    assert!(!e.contains("joints must be"), "{e}");
    assert!(e.contains("32"), "{e}");
}
