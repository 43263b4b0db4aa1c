//! The URDF reader: the vendored Panda and UR5 read as Pinocchio reads them (the fixtures'
//! `meta`: joint names, placements, axes, folded inertial parameters), and each mistake
//! reported at its line and column.

use lac_generator::robot::urdf::{Chain, JointKind, UrdfError};
use serde_json::Value;

mod pinocchio;
use pinocchio::{PANDA, UR5, floats, strings};

fn meta(robot: &str) -> Value {
    let mut all = pinocchio::fixtures(robot);
    all["meta"].take()
}

/// Reads `urdf` with the fixtures' locked joints and checks names, placements, axes, parents,
/// limits and the folded parameters against the fixtures' `meta`.
fn agrees_with_pinocchio(robot: &str, urdf: &str) {
    let meta = meta(robot);
    let locked = strings(&meta["locked_joints_at_zero"]);
    let locked: Vec<&str> = locked.iter().map(String::as_str).collect();
    let names = strings(&meta["joint_names"]);
    let chain = Chain::from_urdf(urdf, None, &locked).unwrap_or_else(|e| panic!("{e}"));
    let got: Vec<&str> = chain.joints.iter().map(|j| j.name.as_str()).collect();
    assert_eq!(got, names, "{robot}: the joints in order");

    // The same chain when its joints are named.
    let named: Vec<&str> = names.iter().map(String::as_str).collect();
    let again = Chain::from_urdf(urdf, Some(&named), &locked).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(again, chain, "{robot}: naming the joints changes nothing");

    let placements = meta["joint_placements"].as_array().expect("placements");
    assert_eq!(placements.len(), chain.joints.len());
    for (j, p) in chain.joints.iter().zip(placements) {
        assert_eq!(j.name, p["joint"].as_str().unwrap());
        let parent = j
            .parent
            .map_or("universe", |k| chain.joints[k].name.as_str());
        assert_eq!(parent, p["parent"].as_str().unwrap(), "{}: parent", j.name);
        assert_eq!(j.kind, JointKind::Revolute, "{}", j.name);
        let rotation: Vec<Vec<f64>> = p["rotation"]
            .as_array()
            .unwrap()
            .iter()
            .map(floats)
            .collect();
        assert!(rotation.len() == 3 && rotation.iter().all(|row| row.len() == 3));
        assert_eq!(floats(&p["translation"]).len(), 3);
        assert_eq!(floats(&p["axis"]).len(), 3);
        for (r, (got, want)) in j.rotation.iter().zip(&rotation).enumerate() {
            for (c, (&a, &b)) in got.iter().zip(want).enumerate() {
                assert!(
                    (a - b).abs() <= 1e-12,
                    "{}: R[{r}][{c}] = {a}, Pinocchio {b}",
                    j.name
                );
            }
        }
        for (k, (a, b)) in j
            .translation
            .iter()
            .zip(floats(&p["translation"]))
            .enumerate()
        {
            assert!(
                (a - b).abs() <= 1e-12,
                "{}: p[{k}] = {a}, Pinocchio {b}",
                j.name
            );
        }
        for (k, (a, b)) in j.axis.iter().zip(floats(&p["axis"])).enumerate() {
            assert!(
                (a - b).abs() <= 1e-12,
                "{}: axis[{k}] = {a}, Pinocchio {b}",
                j.name
            );
        }
    }

    for (k, j) in chain.joints.iter().enumerate() {
        let limits = j.limits.expect("revolute joints have limits");
        assert_eq!(
            limits.lower,
            meta["lower_limits"][k].as_f64().unwrap(),
            "{}",
            j.name
        );
        assert_eq!(
            limits.upper,
            meta["upper_limits"][k].as_f64().unwrap(),
            "{}",
            j.name
        );
    }

    // Pinocchio's folded parameters, body by body, to 1e-10 relative to each entry (an entry
    // Pinocchio has at 0 must be 0 to 1e-10 of the body's largest parameter).
    let truth = floats(&meta["parameters"]);
    assert_eq!(truth.len(), 10 * chain.joints.len());
    for (j, want) in chain.joints.iter().zip(truth.chunks(10)) {
        let scale = want.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        for (k, (a, b)) in j.parameters.iter().zip(want).enumerate() {
            let tol = 1e-10 * if *b == 0.0 { scale } else { b.abs() };
            assert!(
                (a - b).abs() <= tol,
                "{}: parameter {k} = {a:e}, Pinocchio {b:e}",
                j.name
            );
        }
    }
}

#[test]
fn the_panda_reads_as_pinocchio_reads_it() {
    agrees_with_pinocchio("panda", PANDA);
}

#[test]
fn the_ur5_reads_as_pinocchio_reads_it() {
    agrees_with_pinocchio("ur5", UR5);
}

#[test]
fn the_pandas_hand_and_fingers_are_folded_into_link_7() {
    let chain = Chain::from_urdf(PANDA, None, &["panda_finger_joint1", "panda_finger_joint2"])
        .unwrap_or_else(|e| panic!("{e}"));
    let mut links: Vec<&str> = chain.joints[6]
        .links
        .iter()
        .map(|(l, _)| l.as_str())
        .collect();
    assert_eq!(links[0], "panda_link7", "the joint's own link first");
    links.sort_unstable();
    assert_eq!(
        links,
        [
            "panda_hand",
            "panda_hand_tcp",
            "panda_leftfinger",
            "panda_link7",
            "panda_link8",
            "panda_rightfinger"
        ]
    );
}

// ---- mistakes, each at its line and column -------------------------------------------------

fn err(text: &str) -> UrdfError {
    err_with(text, None, &[])
}

fn err_with(text: &str, joints: Option<&[&str]>, locked: &[&str]) -> UrdfError {
    match Chain::from_urdf(text, joints, locked) {
        Ok(c) => panic!("accepted: {c:?}"),
        Err(e) => e,
    }
}

fn at(e: &UrdfError) -> (u32, u32) {
    (e.line, e.column)
}

const LIMIT: &str = r#"<limit effort="1" velocity="1" lower="-1" upper="1"/>"#;

/// A two-link robot with one revolute joint `j1` from `a` to `b`; `extra` is added inside
/// `<robot>` after it (from line 5).
fn two_links(extra: &str) -> String {
    format!(
        "<robot name=\"r\">\n<link name=\"a\"/>\n<link name=\"b\"/>\n\
         <joint name=\"j1\" type=\"revolute\"><parent link=\"a\"/><child link=\"b\"/>{LIMIT}</joint>\n{extra}</robot>\n"
    )
}

#[test]
fn a_well_formed_two_link_robot_is_read() {
    let chain = Chain::from_urdf(&two_links(""), None, &[]).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(chain.root, "a");
    assert_eq!(chain.joints.len(), 1);
    // No `<axis>`: (1, 0, 0); no `<inertial>`: zero mass, so every parameter is 0.
    assert_eq!(chain.joints[0].axis, [1.0, 0.0, 0.0]);
    assert_eq!(chain.joints[0].parameters, [0.0; 10]);
}

#[test]
fn unreadable_xml_is_located_where_roxmltree_stops() {
    let e = err("<robot name=\"r\">\n  <link name=\"a\">\n</robot>\n");
    // At the closing tag that does not match `<link>`.
    assert_eq!(at(&e), (3, 1), "{e}");
    assert_eq!(
        e.message,
        "not well-formed XML: expected 'link' tag, not 'robot'"
    );
    assert!(
        !e.message.contains(" at 3:3"),
        "the position is not repeated: {e}"
    );
}

#[test]
fn the_root_element_must_be_robot() {
    let e = err("<?xml version=\"1.0\"?>\n<model name=\"r\"/>");
    assert_eq!(e.message, "the root element is `<model>`, not `<robot>`");
    assert_eq!(at(&e), (2, 1));
}

#[test]
fn a_duplicate_link_is_located_at_the_second() {
    let e = err(&two_links("  <link name=\"b\"/>\n"));
    assert_eq!(e.message, "a second link named `b` (the first is at 3:1)");
    assert_eq!(at(&e), (5, 3));
}

#[test]
fn a_duplicate_joint_is_located_at_the_second() {
    let e = err(&two_links(
        "<link name=\"c\"/><joint name=\"j1\" type=\"fixed\"><parent link=\"b\"/><child link=\"c\"/></joint>\n",
    ));
    assert_eq!(e.message, "a second joint named `j1` (the first is at 4:1)");
    assert_eq!(at(&e), (5, 17));
}

#[test]
fn a_joint_naming_a_missing_link_is_located_at_the_name() {
    let e = err(&two_links(
        "<link name=\"c\"/>\n<joint name=\"j2\" type=\"fixed\"><parent link=\"bb\"/><child link=\"c\"/></joint>\n",
    ));
    assert_eq!(
        e.message,
        "joint `j2`: no link named `bb` (did you mean `b`?)"
    );
    assert_eq!(at(&e), (6, 45));
}

#[test]
fn a_joint_without_a_child_element_is_located_at_the_joint() {
    let e = err(&two_links(
        "<joint name=\"j2\" type=\"fixed\"><parent link=\"b\"/></joint>\n",
    ));
    assert_eq!(e.message, "joint `j2` has no `<child>`");
    assert_eq!(at(&e), (5, 1));
}

#[test]
fn a_link_with_two_parents_is_located_at_the_second_joint() {
    let e = err(&two_links(
        "<link name=\"c\"/>\n<joint name=\"j2\" type=\"fixed\"><parent link=\"c\"/><child link=\"b\"/></joint>\n",
    ));
    assert_eq!(
        e.message,
        "link `b` has two parents: joint `j1` (at 4:1) and joint `j2`"
    );
    assert_eq!(at(&e), (6, 1));
}

#[test]
fn a_loop_is_located_at_its_first_joint() {
    // a → b by j1 (the root is `r`, which holds nothing), b → c by j2, c → a by j3: `a`, `b`, `c`
    // are not reached from the root `r`.
    let e = err(
        "<robot name=\"x\">\n<link name=\"r\"/><link name=\"a\"/><link name=\"b\"/><link name=\"c\"/>\n\
         <joint name=\"j1\" type=\"fixed\"><parent link=\"a\"/><child link=\"b\"/></joint>\n\
         <joint name=\"j2\" type=\"fixed\"><parent link=\"b\"/><child link=\"c\"/></joint>\n\
         <joint name=\"j3\" type=\"fixed\"><parent link=\"c\"/><child link=\"a\"/></joint>\n</robot>",
    );
    assert_eq!(
        e.message,
        "the joints j1 → j2 → j3 form a loop (a URDF is a tree)"
    );
    assert_eq!(at(&e), (3, 1));
}

#[test]
fn a_loop_without_any_root_is_found_too() {
    let e = err("<robot name=\"x\"><link name=\"a\"/><link name=\"b\"/>\n\
        <joint name=\"p\" type=\"fixed\"><parent link=\"a\"/><child link=\"b\"/></joint>\n\
        <joint name=\"q\" type=\"fixed\"><parent link=\"b\"/><child link=\"a\"/></joint></robot>");
    assert_eq!(e.message, "the joints p → q form a loop (a URDF is a tree)");
    assert_eq!(at(&e), (2, 1));
}

#[test]
fn two_roots_are_an_error() {
    let e = err(&two_links("<link name=\"lonely\"/>\n"));
    assert_eq!(
        e.message,
        "two root links, `a` and `lonely`: no joint has either as its child (a URDF is one tree)"
    );
    assert_eq!(at(&e), (5, 1));
}

#[test]
fn floating_and_planar_joints_are_not_supported() {
    for kind in ["floating", "planar"] {
        let e = err(&two_links(&format!(
            "<link name=\"c\"/>\n<joint name=\"j2\" type=\"{kind}\"><parent link=\"b\"/><child link=\"c\"/></joint>\n"
        )));
        assert_eq!(
            e.message,
            format!(
                "joint `j2`: type `{kind}` is not supported (revolute, continuous, prismatic and fixed are)"
            )
        );
        assert_eq!(at(&e), (6, 24), "{kind}");
    }
}

#[test]
fn a_requested_joint_that_does_not_exist_gets_a_suggestion() {
    let e = err_with(&two_links(""), Some(&["j11"]), &[]);
    assert_eq!(e.message, "no joint named `j11` (did you mean `j1`?)");
    assert_eq!(at(&e), (1, 1));
    let e = err_with(&two_links(""), None, &["finger"]);
    assert_eq!(e.message, "no joint named `finger`");
    assert_eq!(at(&e), (1, 1));
}

#[test]
fn a_missing_inertial_is_zero_mass_but_a_partial_one_is_an_error() {
    // `b` has an inertial: 2 kg at (0, 0, 1) — h = (0, 0, 2), I_xx = I_yy = 2 about the origin.
    let text = two_links("").replace(
        "<link name=\"b\"/>",
        "<link name=\"b\"><inertial><origin xyz=\"0 0 1\"/><mass value=\"2\"/>\
         <inertia ixx=\"0\" ixy=\"0\" ixz=\"0\" iyy=\"0\" iyz=\"0\" izz=\"0\"/></inertial></link>",
    );
    let chain = Chain::from_urdf(&text, None, &[]).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(
        chain.joints[0].parameters,
        [2.0, 0.0, 0.0, 2.0, 2.0, 0.0, 2.0, 0.0, 0.0, 0.0]
    );
    let e = err(&two_links("").replace(
        "<link name=\"b\"/>",
        "<link name=\"b\"><inertial><mass value=\"2\"/></inertial></link>",
    ));
    assert_eq!(e.message, "`<inertial>` has no `<inertia>`");
    assert_eq!(at(&e), (3, 16));
}

#[test]
fn a_non_finite_number_is_located_at_its_attribute() {
    let text = two_links("").replace(
        "<parent link=\"a\"/>",
        "<origin xyz=\"0 inf 0\"/><parent link=\"a\"/>",
    );
    let e = err(&text);
    assert_eq!(e.message, "`inf` in `xyz` is not a finite number");
    assert_eq!(at(&e), (4, 47));
    let text = two_links("").replace(
        "<parent link=\"a\"/>",
        "<origin rpy=\"0 0 1e999\"/><parent link=\"a\"/>",
    );
    assert_eq!(
        err(&text).message,
        "`1e999` in `rpy` is not a finite number"
    );
    let text = two_links("").replace(
        "<parent link=\"a\"/>",
        "<origin xyz=\"0 0\"/><parent link=\"a\"/>",
    );
    assert_eq!(err(&text).message, "`xyz` needs 3 numbers, found 2: `0 0`");
    let text = two_links("").replace(
        "<parent link=\"a\"/>",
        "<origin xyz=\"0 0 x\"/><parent link=\"a\"/>",
    );
    assert_eq!(err(&text).message, "`x` in `xyz` is not a number");
}

#[test]
fn a_zero_axis_is_an_error() {
    let text = two_links("").replace(
        "<parent link=\"a\"/>",
        "<axis xyz=\"0 0 0\"/><parent link=\"a\"/>",
    );
    let e = err(&text);
    assert_eq!(e.message, "joint `j1`: the axis is zero");
    assert_eq!(at(&e), (4, 45));
}

#[test]
fn a_zero_axis_on_a_fixed_joint_is_ignored() {
    // As urdfdom does (the Kinova's and TIAGo's URDFs carry such axes): a fixed joint's `axis`
    // is not read, even a malformed one, and `c` folds into j1's body as without it.
    let fixed = |axis: &str| {
        two_links(&format!(
            "<link name=\"c\"><inertial><mass value=\"2\"/>\
             <inertia ixx=\"0\" ixy=\"0\" ixz=\"0\" iyy=\"0\" iyz=\"0\" izz=\"0\"/></inertial></link>\n\
             <joint name=\"f\" type=\"fixed\"><parent link=\"b\"/><child link=\"c\"/>{axis}\
             <origin xyz=\"0 0 1\"/></joint>\n"
        ))
    };
    let without = Chain::from_urdf(&fixed(""), None, &[]).unwrap_or_else(|e| panic!("{e}"));
    for axis in ["<axis xyz=\"0 0 0\"/>", "<axis xyz=\"0 0\"/>"] {
        let chain = Chain::from_urdf(&fixed(axis), None, &[]).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(chain, without, "{axis}");
    }
    assert_eq!(without.joints.len(), 1);
    // 2 kg at (0, 0, 1) in j1's frame: m = 2, h_z = 2, I_xx = I_yy = 2.
    assert_eq!(
        without.joints[0].parameters,
        [2.0, 0.0, 0.0, 2.0, 2.0, 0.0, 2.0, 0.0, 0.0, 0.0]
    );
    // On a movable joint the zero axis stays an error.
    let revolute = fixed("<axis xyz=\"0 0 0\"/>").replace("type=\"fixed\"", "type=\"revolute\"");
    let revolute = revolute.replacen(
        "<origin xyz=\"0 0 1\"/>",
        &format!("<origin xyz=\"0 0 1\"/>{LIMIT}"),
        1,
    );
    assert_eq!(err(&revolute).message, "joint `f`: the axis is zero");
}

#[test]
fn an_unlocked_mimic_joint_on_the_chain_is_an_error() {
    let text = two_links(&format!(
        "<link name=\"c\"/>\n<joint name=\"m\" type=\"prismatic\"><parent link=\"b\"/><child link=\"c\"/>{LIMIT}<mimic joint=\"j1\"/></joint>\n"
    ));
    let e = err_with(&text, Some(&["j1"]), &[]);
    assert_eq!(
        e.message,
        "joint `m` moves a part of joint `j1`'s body but is neither in the chain nor locked (it mimics `j1`: lock it)"
    );
    assert_eq!(at(&e), (6, 1));
    let chain = Chain::from_urdf(&text, Some(&["j1"]), &["m"]).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(chain.joints.len(), 1);
    assert_eq!(chain.joints[0].links.len(), 2);
}

#[test]
fn a_chosen_joint_out_of_order_is_an_error() {
    let text = two_links(
        "<link name=\"c\"/>\n<joint name=\"j2\" type=\"continuous\"><parent link=\"b\"/><child link=\"c\"/></joint>\n",
    );
    let chain = Chain::from_urdf(&text, None, &[]).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(chain.joints[1].parent, Some(0));
    assert_eq!(chain.joints[1].kind, JointKind::Continuous);
    let e = err_with(&text, Some(&["j2", "j1"]), &[]);
    assert_eq!(
        e.message,
        "joint `j2` comes before its parent joint `j1` in the chain's order"
    );
    assert_eq!(at(&e), (6, 1));
}

#[test]
fn rpy_is_yaw_pitch_roll_about_fixed_axes() {
    // roll π/2, pitch π/2, yaw 0: R = R_z(0)·R_y(π/2)·R_x(π/2) sends x ↦ −z, y ↦ x, z ↦ −y (its
    // columns). The other order R_x·R_y, or roll and yaw swapped, send x elsewhere.
    let h = std::f64::consts::FRAC_PI_2;
    let r = lac_generator::robot::urdf::rpy_matrix([h, h, 0.0]);
    let want = [[0.0, 1.0, 0.0], [0.0, 0.0, -1.0], [-1.0, 0.0, 0.0]];
    for i in 0..3 {
        for j in 0..3 {
            assert!((r[i][j] - want[i][j]).abs() < 1e-15, "{r:?}");
        }
    }
}

#[test]
fn a_movable_joint_left_out_of_the_chain_is_an_error() {
    let e = err_with(
        UR5,
        Some(&["shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint"]),
        &[],
    );
    assert_eq!(
        e.message,
        "joint `wrist_1_joint` moves a part of joint `elbow_joint`'s body but is neither in the \
         chain nor locked (name it among the chain's joints, or lock it)"
    );
    assert_eq!(at(&e), (145, 3));
}

#[test]
fn a_branch_from_the_base_is_ignored_unless_a_chosen_joint_hangs_from_it() {
    let text = two_links(
        "<link name=\"c\"/><link name=\"d\"/>\n\
         <joint name=\"side\" type=\"continuous\"><parent link=\"a\"/><child link=\"c\"/></joint>\n\
         <joint name=\"tip\" type=\"continuous\"><parent link=\"c\"/><child link=\"d\"/></joint>\n",
    );
    let chain = Chain::from_urdf(&text, Some(&["j1"]), &[]).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(chain.joints.len(), 1);
    let e = err_with(&text, Some(&["j1", "tip"]), &[]);
    assert_eq!(
        e.message,
        "joint `tip` hangs from joint `side`, which is neither in the chain nor locked"
    );
    assert_eq!(at(&e), (7, 1));
}

#[test]
fn a_chosen_joint_twice_locked_or_fixed_is_an_error() {
    let text = two_links(
        "<link name=\"c\"/><joint name=\"f\" type=\"fixed\"><parent link=\"b\"/><child link=\"c\"/></joint>\n",
    );
    let e = err_with(&text, Some(&["j1", "j1"]), &[]);
    assert_eq!(
        (e.message.as_str(), at(&e)),
        ("joint `j1` is named twice", (1, 1))
    );
    let e = err_with(&text, Some(&["j1"]), &["j1"]);
    assert_eq!(
        (e.message.as_str(), at(&e)),
        ("joint `j1` is also locked", (1, 1))
    );
    let e = err_with(&text, Some(&["j1", "f"]), &[]);
    assert_eq!((e.message.as_str(), at(&e)), ("joint `f` is fixed", (1, 1)));
}

#[test]
fn a_revolute_joint_needs_a_limit() {
    let e = err(&two_links(
        "<link name=\"c\"/>\n<joint name=\"j2\" type=\"revolute\"><parent link=\"b\"/><child link=\"c\"/></joint>\n",
    ));
    assert_eq!(
        e.message,
        "joint `j2` has no `<limit>` (a revolute or prismatic joint needs one)"
    );
    assert_eq!(at(&e), (6, 1));
}

/// A prismatic joint `j1` (axis (0, 3, 4)) moves `b`; `c` is fixed to `b` at (1, 0, 0) turned by
/// π/2 about z, 2 kg with its centre of mass at (0, 1, 0) in `c` and I_C = [[1, ½, 0], [½, 2, 0],
/// [0, 0, 3]] in axes turned by π/2 about x; `d`
/// hangs from `c` by the revolute `j3`, 1 kg at its origin, (0, 0, 1) in `c`.
const FOLD: &str = r#"<robot name="fold">
  <link name="a"/>
  <link name="b"/>
  <joint name="j1" type="prismatic"><parent link="a"/><child link="b"/><axis xyz="0 3 4"/>
    <limit effort="1" velocity="1"/></joint>
  <link name="c"><inertial><origin xyz="0 1 0" rpy="1.5707963267948966 0 0"/><mass value="2"/>
    <inertia ixx="1" ixy="0.5" ixz="0" iyy="2" iyz="0" izz="3"/></inertial></link>
  <joint name="fix" type="fixed"><parent link="b"/><child link="c"/>
    <origin xyz="1 0 0" rpy="0 0 1.5707963267948966"/></joint>
  <link name="d"><inertial><mass value="1"/>
    <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>
  <joint name="j3" type="revolute"><parent link="c"/><child link="d"/><origin xyz="0 0 1"/>
    <limit effort="1" velocity="1" lower="-1" upper="1"/></joint>
</robot>"#;

fn close(got: &[f64], want: &[f64]) {
    assert_eq!(got.len(), want.len());
    for (a, b) in got.iter().zip(want) {
        assert!((a - b).abs() < 1e-14, "{got:?} against {want:?}");
    }
}

#[test]
fn fixed_and_locked_links_fold_by_hand() {
    // `c`'s centre of mass lands on b's origin: (1, 0, 0) + R_z(π/2)(0, 1, 0) = 0; its inertia
    // turned by R = R_z(π/2)·R_x(π/2) (x ↦ y, y ↦ z, z ↦ x), R I Rᵀ is
    // [[3, 0, 0], [0, 1, ½], [0, ½, 2]].
    let chain = Chain::from_urdf(FOLD, None, &[]).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(chain.joints.len(), 2);
    let j1 = &chain.joints[0];
    assert_eq!(j1.kind, JointKind::Prismatic);
    close(&j1.axis, &[0.0, 0.6, 0.8]);
    close(
        &j1.parameters,
        &[2.0, 0.0, 0.0, 0.0, 3.0, 0.0, 1.0, 0.0, 0.5, 2.0],
    );
    // j3's frame in j1's: (1, 0, 0) + R_z(π/2)(0, 0, 1) = (1, 0, 1), turned by π/2 about z.
    let j3 = &chain.joints[1];
    assert_eq!(j3.parent, Some(0));
    close(&j3.translation, &[1.0, 0.0, 1.0]);
    close(
        &j3.rotation.concat(),
        &[0.0, -1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0],
    );
    close(
        &j3.parameters,
        &[1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    );

    // j3 locked: `d`'s 1 kg at (1, 0, 1) joins j1's body — h = (1, 0, 1), and
    // m·(|c|²·1 − c cᵀ) = [[1, 0, −1], [0, 2, 0], [−1, 0, 1]] joins the inertia.
    let chain = Chain::from_urdf(FOLD, None, &["j3"]).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(chain.joints.len(), 1);
    close(
        &chain.joints[0].parameters,
        &[3.0, 1.0, 0.0, 1.0, 4.0, 0.0, 3.0, -1.0, 0.5, 3.0],
    );
    let links: Vec<&str> = chain.joints[0]
        .links
        .iter()
        .map(|(l, _)| l.as_str())
        .collect();
    assert_eq!(links, ["b", "c", "d"]);
}

#[test]
fn no_prefix_of_the_panda_panics() {
    // Every prefix (at a step, on character boundaries) is read to an error or a chain, never a
    // panic; the whole file too, with and without its fingers locked.
    for end in (0..PANDA.len())
        .step_by(7)
        .filter(|&e| PANDA.is_char_boundary(e))
    {
        let text = &PANDA[..end];
        let _ = Chain::from_urdf(text, None, &["panda_finger_joint1", "panda_finger_joint2"]);
        let _ = Chain::from_urdf(text, Some(&["panda_joint1"]), &[]);
    }
    // Unlocked, the fingers are movable joints on link 7's body: an error, not a panic.
    let arm: Vec<String> = (1..=7).map(|k| format!("panda_joint{k}")).collect();
    let arm: Vec<&str> = arm.iter().map(String::as_str).collect();
    let e = err_with(PANDA, Some(&arm), &[]);
    assert_eq!(
        e.message,
        "joint `panda_finger_joint1` moves a part of joint `panda_joint7`'s body but is neither in \
         the chain nor locked (name it among the chain's joints, or lock it)"
    );
    let e = err_with(PANDA, Some(&arm), &["panda_finger_joint1"]);
    assert_eq!(
        e.message,
        "joint `panda_finger_joint2` moves a part of joint `panda_joint7`'s body but is neither in \
         the chain nor locked (it mimics `panda_finger_joint1`: lock it)"
    );
}
