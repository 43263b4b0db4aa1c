//! The `urdf` item of a robot spec: the Panda's spec in `generated/specs/` wired to the recursion
//! (its H and Y in the robot's own variables against Pinocchio's fixtures), the standard
//! parameters with their ranges, truth and initial estimates, and every mistake reported at the
//! spec's token that made it (a file that is missing or not a URDF, a loop, a floating joint, a
//! joint that does not exist, a mimic joint left free, items the URDF replaces).

mod pinocchio;
mod places;

use std::path::PathBuf;

use lac_generator::Diagnostics;
use lac_generator::ir::eval::{Env, eval_many};
use lac_generator::robot::{self, CompiledRobot};
use pinocchio::{fixtures, floats};
use places::assert_message;

fn panda_spec() -> (String, String) {
    let file = format!(
        "{}/../generated/specs/panda_95.lac",
        env!("CARGO_MANIFEST_DIR")
    );
    let source = std::fs::read_to_string(&file).expect("the Panda's spec");
    (file, source)
}

fn compiled(file: &str, source: &str) -> CompiledRobot {
    robot::compile_str(file, source).unwrap_or_else(|d| panic!("{d}"))
}

#[test]
fn the_pandas_spec_derives_h_and_y_as_pinocchio_has_them() {
    let (file, source) = panda_spec();
    let c = compiled(&file, &source);
    let r = &c.robot;
    let n = r.n;
    assert_eq!((n, r.n_a), (7, 70));
    assert_eq!(r.params[0].name, "m_1");
    assert_eq!(r.params[69].name, "izz_7");
    let all = fixtures("panda");
    let pi = floats(&all["meta"]["parameters"]);
    // The truth of a is the URDF's, to Pinocchio's folding.
    for (j, (t, p)) in r.truth[..70].iter().zip(&pi).enumerate() {
        assert!(
            (t - p).abs() <= 1e-12 * p.abs().max(1.0),
            "a_{j}: {t} vs {p}"
        );
    }
    let mut params = pi.clone();
    params.resize(r.params.len(), 0.0);
    let h: Vec<_> = r.inertia.concat();
    let y: Vec<_> = r.regressor.concat();
    for s in all["states"].as_array().unwrap().iter().take(20) {
        // Signals: q, q̇, then q_d, q̇_d, q̈_d (unused here), then Y's placeholders q̇_r, q̈_r.
        let mut signals = [floats(&s["q"]), floats(&s["dq"])].concat();
        signals.resize(5 * n, 0.0);
        signals.extend(floats(&s["dqr"]));
        signals.extend(floats(&s["ddqr"]));
        let env = Env {
            signals: &signals,
            params: &params,
            ..Env::default()
        };
        let got_h = eval_many(&r.graph, &h, &env);
        let want_h: Vec<f64> = s["H"].as_array().unwrap().iter().flat_map(floats).collect();
        let scale = want_h.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        for (a, b) in got_h.iter().zip(&want_h) {
            assert!((a - b).abs() <= 1e-10 * scale, "H: {a} vs {b}");
        }
        let got_y = eval_many(&r.graph, &y, &env);
        let want = floats(&s["slotine_li"]);
        let scale = want.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        for i in 0..n {
            let ya: f64 = (0..70).map(|j| got_y[i * 70 + j] * pi[j]).sum();
            assert!(
                (ya - want[i]).abs() <= 1e-10 * scale,
                "(Y·a)_{i}: {ya} vs {}",
                want[i]
            );
        }
    }
}

#[test]
fn within_a_percentage_ranges_each_standard_parameter_around_the_urdfs_value() {
    let (file, source) = panda_spec();
    let c = compiled(&file, &source);
    let r = &c.robot;
    for (p, &v) in r.params[..70].iter().zip(&r.truth) {
        let (lo, hi) = p.range.inner();
        let w = 0.5 * v.abs() + 0.5 * lac_generator::robot::from_urdf::SLACK;
        assert!(
            (lo - (v - w)).abs() <= 1e-12 && (hi - (v + w)).abs() <= 1e-12,
            "{}: [{lo}, {hi}] around {v}",
            p.name
        );
        assert!(p.range.admits(v), "{} holds its true value", p.name);
        assert_eq!(p.init, 0.0f64.clamp(lo, hi), "{} starts nearest 0", p.name);
    }
    // Without `within`, no ranges and estimates from 0.
    let plain = source.replace("params standard within 50%;", "params standard;");
    let c = compiled(&file, &plain);
    assert!(
        c.robot.params[..70]
            .iter()
            .all(|p| p.range.lo.is_none() && p.range.hi.is_none() && p.init == 0.0)
    );
}

/// The URDF's `effort` of each joint is the robot's torque range when the spec writes no
/// `limit tau` (87 N·m on the Panda's joints 1–4, 12 on 5–7); a written one replaces it.
#[test]
fn the_urdfs_effort_limits_the_torque_unless_the_spec_writes_limit_tau() {
    let (file, source) = panda_spec();
    let c = compiled(&file, &source);
    let efforts = [87.0, 87.0, 87.0, 87.0, 12.0, 12.0, 12.0];
    let want: Vec<(f64, f64)> = efforts.iter().map(|&e| (-e, e)).collect();
    assert_eq!(c.robot.limits.as_deref(), Some(&want[..]));
    let narrowed = source.replace(
        "    lambda [5",
        "    limit tau in [[-50, 50], [-50, 50], [-50, 50], [-50, 50], [-5, 5], [-5, 5], [-5, 5]];\n    lambda [5",
    );
    assert_ne!(narrowed, source);
    let c = compiled(&file, &narrowed);
    let limits = c.robot.limits.expect("the written limits");
    assert_eq!(limits[0], (-50.0, 50.0));
    assert_eq!(limits[6], (-5.0, 5.0));
}

/// A scratch directory of this test binary's own, holding `files`.
fn scratch(name: &str, files: &[(&str, &str)]) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("lac-urdf-spec-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for (f, text) in files {
        std::fs::write(dir.join(f), text).unwrap();
    }
    dir
}

const TWO_LINKS: &str = r#"<robot name="two">
  <link name="base"/>
  <link name="l1"><inertial><mass value="1"/><origin xyz="0 0 0.1"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="l2"><inertial><mass value="1"/><origin xyz="0 0 0.1"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="10" velocity="2"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/>
    <origin xyz="0 0 0.3"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="10" velocity="2"/></joint>
</robot>
"#;

const SPEC: &str = r#"pub robot Two {
    urdf "arm.urdf" joints [j1, j2];
    params standard within 50%;
    lambda [5, 5];
    kd [10, 10];
    law smooth(eps = [0.05, 0.05]);
}
"#;

/// The diagnostics of `spec` (with `arm.urdf` = `urdf` beside it).
fn errors(name: &str, spec: &str, urdf: &str) -> (String, Diagnostics) {
    let dir = scratch(name, &[("arm.urdf", urdf)]);
    let file = dir.join("two.lac").to_string_lossy().into_owned();
    match robot::compile_str(&file, spec) {
        Ok(_) => panic!("compiled:\n{spec}"),
        Err(d) => (spec.to_string(), d),
    }
}

/// The (line, column) of the first `at` in `spec`.
fn at(spec: &str, at: &str) -> (usize, usize) {
    places::at(spec, at, at)
}

#[test]
fn the_small_arm_compiles_and_is_a_two_link_chain() {
    let dir = scratch("fine", &[("arm.urdf", TWO_LINKS)]);
    let file = dir.join("two.lac").to_string_lossy().into_owned();
    let c = compiled(&file, SPEC);
    assert_eq!((c.robot.n, c.robot.n_a), (2, 20));
    assert_eq!(c.robot.urdf.as_deref(), Some("arm.urdf"));
}

#[test]
fn a_missing_urdf_is_reported_at_its_string() {
    let spec = SPEC.replace("arm.urdf", "nowhere.urdf");
    let (spec, d) = errors("missing", &spec, TWO_LINKS);
    assert_message(
        &d,
        at(&spec, "\"nowhere"),
        "cannot read the URDF `nowhere.urdf`",
    );
}

#[test]
fn a_file_that_is_not_xml_is_reported_with_the_urdfs_line() {
    let (spec, d) = errors(
        "notxml",
        SPEC,
        "<robot name=\"x\">\n  <link name=\"a\">\n</robot>\n",
    );
    assert_message(&d, at(&spec, "\"arm.urdf"), "`arm.urdf`:");
}

#[test]
fn a_loop_is_reported() {
    let looped = TWO_LINKS.replace(
        "</robot>",
        r#"<joint name="j3" type="fixed"><parent link="l2"/><child link="l1"/></joint>
</robot>"#,
    );
    let (spec, d) = errors("loop", SPEC, &looped);
    let place = at(&spec, "\"arm.urdf");
    assert!(
        d.items.iter().any(|(l, c, m)| (*l, *c) == place
            && m.starts_with("`arm.urdf`:")
            && (m.contains("loop") || m.contains("two parents"))),
        "{d}"
    );
}

#[test]
fn a_floating_joint_is_reported() {
    let floating = TWO_LINKS.replacen("type=\"revolute\"", "type=\"floating\"", 1);
    let (spec, d) = errors("floating", SPEC, &floating);
    assert_message(&d, at(&spec, "\"arm.urdf"), "floating");
}

#[test]
fn a_joint_the_urdf_lacks_is_reported_at_its_name_with_a_suggestion() {
    let spec = SPEC.replace("joints [j1, j2]", "joints [j1, j22]");
    let (spec, d) = errors("unknown", &spec, TWO_LINKS);
    assert_message(
        &d,
        at(&spec, "j22"),
        "`arm.urdf` has no joint named `j22` (did you mean `j2`?)",
    );
}

#[test]
fn a_mimic_joint_left_free_is_reported() {
    let mimic = TWO_LINKS.replace(
        "</robot>",
        r#"<link name="f"/>
  <joint name="finger" type="prismatic"><parent link="l2"/><child link="f"/>
    <axis xyz="1 0 0"/><mimic joint="j2"/><limit lower="0" upper="0.04" effort="1" velocity="1"/></joint>
</robot>"#,
    );
    let (spec, d) = errors("mimic", SPEC, &mimic);
    assert_message(&d, at(&spec, "\"arm.urdf"), "mimics `j2`: lock it");
    // Locked, it folds and the spec compiles.
    let dir = scratch("mimic-locked", &[("arm.urdf", &mimic)]);
    let file = dir.join("two.lac").to_string_lossy().into_owned();
    let locked = SPEC.replace("joints [j1, j2]", "joints [j1, j2] lock [finger]");
    assert_eq!(compiled(&file, &locked).robot.n, 2);
}

#[test]
fn items_the_urdf_replaces_are_errors_at_their_place() {
    let spec = SPEC.replace(
        "    lambda",
        "    inertia [[1, 0], [0, 1]];\n    gravity [0, 0];\n    lambda",
    );
    let (spec, d) = errors("replaced", &spec, TWO_LINKS);
    assert_message(
        &d,
        at(&spec, "[[1, 0]"),
        "`inertia` is derived from the URDF",
    );
    assert_message(
        &d,
        at(&spec, "[0, 0];"),
        "`gravity` is derived from the URDF",
    );

    let spec = SPEC.replace("params standard within 50%;", "params m1, m2;");
    let (spec, d) = errors("named", &spec, TWO_LINKS);
    assert_message(&d, at(&spec, "m1"), "write `params standard;`");

    let spec = SPEC.replacen("    urdf", "    joints 3;\n    urdf", 1);
    let (spec, d) = errors("count", &spec, TWO_LINKS);
    assert_message(&d, at(&spec, "3;"), "the URDF's chain has 2 joints, not 3");
}

#[test]
fn an_unbounded_percentage_is_an_error_at_it() {
    let spec = SPEC.replace("within 50%", "within 1e999%");
    let (spec, d) = errors("percent", &spec, TWO_LINKS);
    assert_message(
        &d,
        at(&spec, "1e999"),
        "the percentage must be a finite number",
    );
}

#[test]
fn params_standard_needs_a_urdf() {
    let spec = "pub robot R {
    joints 1;
    params standard;
    inertia [[1]];
    law lp;
}
";
    let d = robot::compile_str("r.lac", spec).err().expect("an error");
    assert_message(&d, at(spec, "standard"), "add `urdf \"file\";`");
}

#[test]
fn params_base_needs_a_urdf() {
    let spec = "pub robot R {
    joints 1;
    params base within 10%;
    inertia [[1]];
    law lp;
}
";
    let d = robot::compile_str("r.lac", spec).err().expect("an error");
    assert_message(
        &d,
        at(spec, "base"),
        "`params base` names the base parameters",
    );
}
