//! Inputs that used to crash the front end: robot specs of the wrong size (an index out of
//! bounds in lowering or in the law), specs nested deep enough to overflow the parser's stack, a
//! controller that mentions the word `robot`, and files that are not UTF-8; and robot specs
//! that used to generate code that did not compile: a name where the item may not depend on it
//! (a parameter in C, q̇ in H or q_d(t)), a derived constant beyond f64. Each must give a
//! located error (or the right result), never a panic, an abort or code that does not compile.

use std::path::PathBuf;

use lac_generator::Diagnostics;
use lac_generator::diag::short;

mod places;
use places::line_col;

/// A well-formed two-joint robot, the base of the shape mistakes below.
const ROBOT: &str = "pub robot R {
    joints 2;
    params a1, a2;
    inertia [[a1, 0], [0, a2]];
    law lp;
}
";

/// Compiles a robot spec that must fail; its diagnostics.
fn robot_errors(spec: &str) -> Diagnostics {
    match lac_generator::robot::compile_str("r.lac", spec) {
        Ok(_) => panic!("the spec compiled:\n{spec}"),
        Err(d) => d,
    }
}

/// Asserts an error whose message contains `message`, at the token `at`: its first occurrence
/// from the first occurrence of `from` on.
fn assert_error_at(d: &Diagnostics, spec: &str, from: &str, at: &str, message: &str) {
    let start = spec.find(from).expect("`from` is in the spec");
    let offset = start + spec[start..].find(at).expect("`at` follows `from`");
    let (line, col) = line_col(spec, offset);
    assert!(
        d.items
            .iter()
            .any(|(l, c, m)| (*l, *c) == (line, col) && m.contains(message)),
        "no error `{message}` at {line}:{col}:\n{d}"
    );
}

/// The well-formed spec with `old` replaced by `new`: the mistake under test.
fn mutate(old: &str, new: &str) -> String {
    assert!(ROBOT.contains(old), "`{old}` is not in the base spec");
    ROBOT.replacen(old, new, 1)
}

#[test]
fn the_base_robot_compiles() {
    lac_generator::robot::compile_str("r.lac", ROBOT).unwrap_or_else(|d| panic!("{d}"));
}

#[test]
fn an_inertia_smaller_than_the_joints_is_located_at_the_matrix_and_the_row() {
    // The issue's own case: it used to index out of bounds in lowering.
    let spec = mutate("inertia [[a1, 0], [0, a2]]", "inertia [[a1]]");
    let d = robot_errors(&spec);
    assert_error_at(
        &d,
        &spec,
        "inertia",
        "[[",
        "`inertia` must be 2×2: it has 1 row",
    );
    assert_error_at(
        &d,
        &spec,
        "inertia",
        "[a1]",
        "`inertia` must be 2×2: row 1 has 1 entry, one per joint is needed",
    );
}

#[test]
fn too_few_inertia_rows() {
    let spec = mutate("[[a1, 0], [0, a2]]", "[[a1, a2]]");
    let d = robot_errors(&spec);
    assert_error_at(
        &d,
        &spec,
        "inertia",
        "[[",
        "it has 1 row, one per joint is needed",
    );
    assert_eq!(d.items.len(), 1, "{d}");
}

#[test]
fn an_inertia_row_too_long_names_its_row() {
    let spec = mutate("[0, a2]", "[0, a2, a1]");
    let d = robot_errors(&spec);
    assert_error_at(&d, &spec, "inertia", "[0, a2, a1]", "row 2 has 3 entries");
}

#[test]
fn an_extra_inertia_row_is_located_at_that_row() {
    let spec = mutate("[0, a2]]", "[0, a2], [a1, a1]]");
    let d = robot_errors(&spec);
    assert_error_at(&d, &spec, "inertia", "[a1, a1]", "row 3 is one too many");
}

#[test]
fn an_empty_or_short_coriolis() {
    let spec = mutate("    law lp;", "    coriolis [];\n    law lp;");
    let d = robot_errors(&spec);
    assert_error_at(
        &d,
        &spec,
        "coriolis",
        "[]",
        "`coriolis` must be 2×2: it has 0 rows",
    );
    let spec = mutate("    law lp;", "    coriolis [[0, 0], [0]];\n    law lp;");
    let d = robot_errors(&spec);
    assert_error_at(&d, &spec, "coriolis", "[0]]", "row 2 has 1 entry");
}

#[test]
fn short_or_long_vectors_per_joint() {
    for (item, found) in [
        ("gravity [a1]", 1),
        ("friction []", 0),
        ("lambda [5]", 1),
        ("kd [1, 2, 3]", 3),
    ] {
        let spec = mutate("    law lp;", &format!("    {item};\n    law lp;"));
        let d = robot_errors(&spec);
        let key = item.split(' ').next().unwrap();
        assert_error_at(
            &d,
            &spec,
            item,
            "[",
            &format!("`{key}` needs 2 entries, one per joint, found {found}"),
        );
    }
}

#[test]
fn eps_per_joint_and_gains_per_parameter() {
    let spec = mutate("law lp;", "law smooth(eps = [0.05]);");
    let d = robot_errors(&spec);
    assert_error_at(
        &d,
        &spec,
        "eps",
        "[",
        "ε needs 2 entries, one per joint, found 1",
    );
    let spec = mutate("    law lp;", "    gains a [1, 2, 3];\n    law lp;");
    let d = robot_errors(&spec);
    assert_error_at(
        &d,
        &spec,
        "gains",
        "[",
        "`a` gains need 2 entries (or 1 for all), found 3",
    );
}

#[test]
fn a_regressor_of_the_wrong_shape() {
    let spec = mutate(
        "    law lp;",
        "    regressor [[ddqr1], [ddqr2]];\n    law lp;",
    );
    let d = robot_errors(&spec);
    assert_error_at(
        &d,
        &spec,
        "regressor",
        "[ddqr1]",
        "`regressor` must be 2×2: row 1 has 1 entry",
    );
}

#[test]
fn nonlinear_friction_of_the_wrong_shape() {
    let base = ROBOT
        .replace("params a1, a2;", "params a1, a2;\n    theta d >= 0;")
        .replace("law lp;", "law sign;");
    let product = "nonlinear 1: [d] * [sgn(dq1)] bounds g: [{d: 1}], h: [{d: 0}];";
    let with = |p: &str| base.replace("    law sign;", &format!("    {p}\n    law sign;"));
    lac_generator::robot::compile_str("r.lac", &with(product)).unwrap_or_else(|d| panic!("{d}"));
    let spec = with(&product.replace("g: [{d: 1}]", "g: [{d: 1}, {d: 1}]"));
    let d = robot_errors(&spec);
    assert_error_at(
        &d,
        &spec,
        "bounds",
        "g:",
        "g has 1 component but 2 bound maps are given",
    );
    let spec = with(&format!("{product}\n    {product}"));
    let d = robot_errors(&spec);
    let second = spec.rfind("nonlinear 1").unwrap();
    assert_error_at(
        &d,
        &spec,
        &spec[second..],
        "1:",
        "joint 1 has two `nonlinear` items",
    );
    let spec = with(&product.replace("[sgn(dq1)]", "[sgn(dq1), 1]"));
    let d = robot_errors(&spec);
    assert_error_at(
        &d,
        &spec,
        "nonlinear",
        "[sgn",
        "g has 1 components and h has 2",
    );
    let spec = with(&product.replace("nonlinear 1", "nonlinear 3"));
    let d = robot_errors(&spec);
    assert_error_at(&d, &spec, "nonlinear", "3", "joint must be 1…2");
}

#[test]
fn an_item_given_twice() {
    let spec = mutate(
        "    law lp;",
        "    inertia [[a1, 0], [0, a2]];\n    law lp;",
    );
    let d = robot_errors(&spec);
    let second = spec.rfind("inertia").unwrap();
    assert_error_at(
        &d,
        &spec,
        &spec[second..],
        "inertia",
        "`inertia` is given twice",
    );
}

#[test]
fn the_paper_arm_with_three_joints_is_an_error_not_a_panic() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../generated/specs/arm2_95.lac"
    );
    let spec = std::fs::read_to_string(path)
        .unwrap()
        .replace("joints 2;", "joints 3;");
    let d = robot_errors(&spec);
    for key in ["inertia", "coriolis", "friction", "lambda", "kd"] {
        assert!(
            d.items
                .iter()
                .any(|(_, _, m)| m.contains(&format!("`{key}`"))),
            "no size error for `{key}`:\n{d}"
        );
    }
    assert!(
        d.items
            .iter()
            .any(|(_, _, m)| m.contains("ε needs 3 entries")),
        "{d}"
    );
}

/// Every robot spec of `generated/` with each line deleted, and with every joint count from 1
/// to 4: never a panic, always a result or located errors.
#[test]
fn robot_specs_with_items_deleted_or_joints_changed_never_panic() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../generated/specs");
    let mut tried = 0;
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        let text = std::fs::read_to_string(&path).unwrap();
        if !lac_generator::robot::is_robot(&text) {
            continue;
        }
        let lines: Vec<&str> = text.lines().collect();
        let mut mutants: Vec<String> = (0..lines.len())
            .map(|k| {
                let mut l = lines.clone();
                l.remove(k);
                l.join("\n")
            })
            .collect();
        mutants.extend((1..=4).map(|n| text.replace("joints 2;", &format!("joints {n};"))));
        for m in mutants {
            tried += 1;
            let outcome = std::panic::catch_unwind(|| {
                lac_generator::robot::compile_str("m.lac", &m).map(|_| ())
            });
            match outcome {
                Err(_) => panic!("panicked on:\n{m}"),
                Ok(Err(d)) => assert!(d.items.iter().all(|(l, c, _)| *l >= 1 && *c >= 1)),
                Ok(Ok(())) => {}
            }
        }
    }
    assert!(tried > 50, "only {tried} mutants");
}

// ---- what each robot item may depend on ----

/// A two-joint robot with an item of every kind: the base of the mistakes below.
const ARM: &str = "pub robot A {
    joints 2;
    params a1, a2;
    inertia [[a1 + a2 * cos(q2), 0], [0, a2]];
    coriolis [[a2 * sin(q2) * dq2, 0], [0, 0]];
    gravity [a1 * cos(q1), 0];
    alpha fc, fv;
    friction [fc * sgn(dq1), fv * dq2];
    theta d >= 0, w >= 0;
    nonlinear 1: [d] * [sgn(dq1) * exp(-dq1^2 * w)] bounds g: [{d: 1}], h: [{w: dq1^2}], hbar: 1;
    law smooth(eps = [0.05, 0.05]);
    desired q1 = 1 - cos(t), q2 = sin(t);
}
";

/// [`ARM`] with `old` replaced by `new`.
fn arm(old: &str, new: &str) -> String {
    assert!(ARM.contains(old), "`{old}` is not in the base spec");
    ARM.replacen(old, new, 1)
}

/// Asserts that `spec` fails with exactly one error, `message`, at `at` (from `from` on).
fn assert_only_error_at(spec: &str, from: &str, at: &str, message: &str) {
    let d = robot_errors(spec);
    assert_eq!(d.items.len(), 1, "{d}");
    assert_error_at(&d, spec, from, at, message);
}

#[test]
fn the_base_arm_generates() {
    lac_generator::generate_str("r.lac", ARM).unwrap_or_else(|d| panic!("{d}"));
}

#[test]
fn a_name_an_item_may_not_depend_on_is_an_error_at_that_name() {
    let h = "H(q) may depend on q and the parameters a only, not on";
    let c = "C(q, q̇) may depend on q, q̇ and the parameters a only, not on";
    let g = "g(q) may depend on q and the parameters a only, not on";
    let z = "the friction Zα may depend on q, q̇ and the parameters α only, not on";
    let l = "bounds must be functions of q and q̇ alone, not of";
    let bar = "Remark 2's ḡ and h̄ must be functions of q and q̇ alone, not of";
    let qd = "the desired trajectory q_d(t) may depend on t only, not on";
    let velocity = "q̇ (`dq1` is a joint velocity)";
    let theta_d = "θ (`d` is a parameter of the nonlinear friction, which enters through `nonlinear` terms only)";
    let theta_w = "θ (`w` is a parameter of the nonlinear friction";
    let a1 = "the parameters a (`a1` is a dynamic parameter, which enters through `inertia`, `coriolis` and `gravity` only)";
    let fc = "α (`fc` is a linear friction parameter, which enters through `friction` only)";
    // (old, new, the offending name in `new`, the message)
    let cases = [
        (
            "[0, a2]]",
            "[0, a2 * cos(dq1)]]",
            "dq1",
            format!("{h} {velocity}"),
        ),
        (
            "a1 + a2 * cos(q2)",
            "a1 + fc * a2",
            "fc",
            format!("{h} {fc}"),
        ),
        (
            "a2 * sin(q2) * dq2",
            "a2 * sin(q2) * d",
            "d",
            format!("{c} {theta_d}"),
        ),
        (
            "a1 * cos(q1)",
            "a1 * cos(q1) * dq1",
            "dq1",
            format!("{g} {velocity}"),
        ),
        ("fv * dq2", "fv * dq2 * a1", "a1", format!("{z} {a1}")),
        (
            "fc * sgn(dq1)",
            "fc * sgn(w)",
            "w",
            format!("{z} {theta_w}"),
        ),
        (
            "{w: dq1^2}",
            "{w: dq1^2 * d}",
            "d}",
            format!("{l} {theta_d}"),
        ),
        ("{d: 1}", "{d: abs(a1)}", "a1", format!("{l} {a1}")),
        ("hbar: 1", "hbar: w", "w", format!("{bar} {theta_w}")),
        (
            "sin(t)",
            "sin(t) + q1",
            "q1",
            format!("{qd} q (`q1` is a joint position)"),
        ),
        (
            "1 - cos(t)",
            "1 - cos(t * dq1)",
            "dq1",
            format!("{qd} {velocity}"),
        ),
        ("1 - cos(t)", "1 - cos(t * a1)", "a1", format!("{qd} {a1}")),
    ];
    for (old, new, name, message) in cases {
        assert_only_error_at(&arm(old, new), new, name, &message);
    }
}

#[test]
fn a_given_regressor_may_not_depend_on_a_parameter() {
    let y = "regressor [[ddqr1 + cos(q1), cos(q2) * ddqr1 + sin(q2) * dq2 * dqr1], [0, ddqr2]];";
    let good = arm("    law smooth", &format!("    {y}\n    law smooth"));
    lac_generator::robot::compile_str("r.lac", &good).unwrap_or_else(|d| panic!("{d}"));
    for (bad, name, kind) in [
        ("[0, fc * ddqr2]", "fc", "α (`fc`"),
        ("[0, ddqr2 + 0 * w]", "w", "θ (`w`"),
        ("[a2, ddqr2]", "a2", "the parameters a (`a2`"),
    ] {
        let spec = good.replace("[0, ddqr2]", bad);
        assert_only_error_at(
            &spec,
            bad,
            name,
            &format!(
                "the regressor Y may depend on q, q̇, q̇_r (`dqr…`) and q̈_r (`ddqr…`) only, not on {kind}"
            ),
        );
    }
}

#[test]
fn a_friction_with_a_part_free_of_alpha_is_an_error() {
    let spec = arm("fv * dq2]", "fv * dq2 + dq2]");
    assert_only_error_at(
        &spec,
        "fv * dq2 +",
        "fv",
        "joint 2 of the friction Zα has a part free of α",
    );
}

#[test]
fn a_desired_trajectory_needs_two_derivatives_within_f64() {
    let spec = arm("sin(t)", "abs(sin(t))");
    assert_only_error_at(
        &spec,
        "q2 =",
        "abs",
        "q_d(t) must be twice differentiable in t",
    );
    // q̈_d of sin(1e300·t) is −1e600·sin(1e300·t); q̇_d's 1e300 still fits.
    let spec = arm("sin(t)", "sin(1e300 * t)");
    assert_only_error_at(
        &spec,
        "q2 =",
        "sin",
        "a derived constant overflows f64: q̈_d(t) of this trajectory holds",
    );
    let spec = arm("sin(t)", "sin(1e150 * t)");
    lac_generator::generate_str("r.lac", &spec).unwrap_or_else(|d| panic!("{d}"));
}

#[test]
fn eps_must_keep_the_constants_of_the_smooth_law_within_f64() {
    use lac_generator::robot::arc::Arc;
    let (lo, hi) = Arc::eps_range();
    // The range is exact: its ends fit, the next numbers out do not.
    assert!(Arc::new(lo).fits() && Arc::new(hi).fits(), "{lo:e} {hi:e}");
    assert!(!Arc::new(lo.next_down()).fits() && !Arc::new(hi.next_up()).fits());
    // The limits the messages below show are themselves allowed.
    assert!(Arc::new(2.038e-154).fits() && Arc::new(1.831e154).fits());
    let spec = arm("eps = [0.05, 0.05]", "eps = [0.05, 1e155]");
    assert_only_error_at(
        &spec,
        "eps",
        "1e155",
        "a derived constant overflows f64: ε must be at most 1.831e154, since c(s) of eq. (79) needs ((√3−1)ε)², which is inf for ε = 1e155",
    );
    let spec = arm("eps = [0.05, 0.05]", "eps = [1e-155, 0.05]");
    assert_only_error_at(
        &spec,
        "eps",
        "1e-155",
        "a derived constant underflows f64: ε must be at least 2.038e-154",
    );
    let spec = arm("eps = [0.05, 0.05]", &format!("eps = [{lo:e}, {hi:e}]"));
    let g = lac_generator::generate_str("r.lac", &spec).unwrap_or_else(|d| panic!("{d}"));
    let words = g.code.split(|c: char| !c.is_alphanumeric() && c != '_');
    assert!(!words.clone().any(|w| w == "inf"), "{}", g.code);
}

#[test]
fn a_friction_weight_beyond_f64_is_an_error_at_the_name() {
    // w₂ = ‖h₀‖*·L + ‖g₀‖·ℓ with h̄ = L = 1e300: 1e600.
    let spec = arm("{d: 1}", "{d: 1e300}").replace("hbar: 1;", "hbar: 1e300;");
    lac_generator::robot::compile_str("r.lac", &spec).unwrap_or_else(|d| panic!("{d}"));
    let d = lac_generator::generate_str("r.lac", &spec)
        .err()
        .expect("1e600 is no f64");
    assert_eq!(d.items.len(), 1, "{d}");
    assert_error_at(
        &d,
        &spec,
        "robot",
        "A",
        "a derived constant overflows f64: the friction weights (eq. 70) would hold ≈ 1.000e600",
    );
    let expanded = lac_generator::expand(spec.parse().unwrap()).to_string();
    assert!(
        expanded.contains("compile_error") && expanded.contains("the friction weights"),
        "{expanded}"
    );
    // Each alone fits: 1e300.
    let spec = arm("{d: 1}", "{d: 1e300}");
    lac_generator::generate_str("r.lac", &spec).unwrap_or_else(|d| panic!("{d}"));
}

// ---- one decision point: the item keyword ----

const CONTROLLER_WITH_ROBOT_SIGNAL: &str = "/// Mentions a robot, and has a signal named `robot`.
pub controller Arm {
    signals robot;
    error e: rate 1, known 0;
    params a;
    linear a * robot;
    law sign;
}
";

#[test]
fn a_controller_with_a_signal_named_robot_is_a_controller() {
    assert!(!lac_generator::robot::is_robot(
        CONTROLLER_WITH_ROBOT_SIGNAL
    ));
    let g = lac_generator::generate_str("arm.lac", CONTROLLER_WITH_ROBOT_SIGNAL)
        .unwrap_or_else(|d| panic!("{d}"));
    assert!(g.code.contains("pub struct Arm"), "{}", g.code);
    let tokens = CONTROLLER_WITH_ROBOT_SIGNAL.parse().unwrap();
    let expanded = lac_generator::expand(tokens).to_string();
    assert!(!expanded.contains("compile_error"), "{expanded}");
}

#[test]
fn the_item_keyword_decides_after_docs_and_visibility() {
    use lac_generator::syntax::ast::{ItemKind, item_kind};
    let kind = |s: &str| item_kind(&s.parse().unwrap());
    assert_eq!(
        kind("/// a controller\npub(crate) robot R {}"),
        Some(ItemKind::Robot)
    );
    assert_eq!(
        kind("#[doc = \"robot\"] controller C {}"),
        Some(ItemKind::Controller)
    );
    assert_eq!(kind("pub controller robot {}"), Some(ItemKind::Controller));
    assert_eq!(kind("struct robot {}"), None);
    assert!(lac_generator::robot::is_robot(ROBOT));
    // A robot named after the other keyword is still a robot.
    assert!(lac_generator::robot::is_robot(
        "pub robot controller { joints 1; }"
    ));
}

#[test]
fn neither_keyword_says_what_was_expected() {
    let d = lac_generator::generate_str("x.lac", "pub struct S { }")
        .err()
        .expect("not a spec");
    assert!(
        short(&d.to_string())
            .contains("x.lac:1:5: error: expected `controller Name { … }` or `robot Name { … }`"),
        "{d}"
    );
}

// ---- depth ----

/// Runs `f` on a thread with the default 2 MiB stack of spawned threads: an overflow aborts the
/// whole test binary, so passing means it did not happen.
fn on_small_stack<T: Send + 'static>(f: impl FnOnce() -> T + Send + 'static) -> T {
    std::thread::Builder::new()
        .stack_size(2 << 20)
        .spawn(f)
        .unwrap()
        .join()
        .expect("no panic")
}

fn controller_with(expr: &str) -> String {
    format!(
        "pub controller Deep {{\n    signals v;\n    error e: rate 1, known 0;\n    params a;\n    linear a * {expr};\n    law sign;\n}}\n"
    )
}

fn deep_inputs() -> Vec<(&'static str, String)> {
    vec![
        (
            "parentheses",
            controller_with(&format!("{}v{}", "(".repeat(9_500), ")".repeat(9_500))),
        ),
        (
            "unary minuses",
            controller_with(&format!("{}v", "-".repeat(14_500))),
        ),
        (
            "abs calls",
            controller_with(&format!("{}v{}", "abs(".repeat(7_000), ")".repeat(7_000))),
        ),
        (
            "minus-parentheses",
            controller_with(&format!("{}v{}", "-(".repeat(5_000), ")".repeat(5_000))),
        ),
    ]
}

#[test]
fn deep_nesting_is_an_error_at_its_place_through_every_entry() {
    for (what, spec) in deep_inputs() {
        let s = spec.clone();
        let (file, check, expanded) = on_small_stack(move || {
            let file = lac_generator::generate_str("deep.lac", &s).err();
            let check = lac_generator::compile_str("deep.lac", &s).err();
            let expanded = lac_generator::expand(s.parse().unwrap()).to_string();
            (file, check, expanded)
        });
        for d in [file, check] {
            let d = d.unwrap_or_else(|| panic!("{what}: compiled"));
            assert_eq!(d.items.len(), 1, "{what}: {d}");
            let (line, col, msg) = &d.items[0];
            assert_eq!(*line, 5, "{what}: {d}");
            assert!(*col > 256, "{what}: {d}");
            assert!(
                msg.contains("nested deeper than 256 levels"),
                "{what}: {msg}"
            );
        }
        assert!(
            expanded.contains("compile_error") && expanded.contains("nested deeper than 256"),
            "{what}: {expanded}"
        );
    }
}

#[test]
fn a_deep_robot_spec_is_an_error_too() {
    let spec = ROBOT.replace("[0, a2]", &format!("[0, {}a2]", "-".repeat(20_000)));
    let d = on_small_stack(move || lac_generator::robot::compile_str("r.lac", &spec).err());
    let d = d.expect("too deep");
    assert!(
        d.to_string().contains("nested deeper than 256 levels"),
        "{d}"
    );
}

#[test]
fn nesting_up_to_the_limit_is_fine() {
    // 200 levels of parentheses and 50 minuses inside the parenthesis at depth 1 of the term.
    let expr = format!("{}{}v{}", "(".repeat(200), "-".repeat(50), ")".repeat(200));
    let spec = controller_with(&expr);
    on_small_stack(move || {
        lac_generator::compile_str("ok.lac", &spec).unwrap_or_else(|d| panic!("{d}"));
    });
}

#[test]
fn lexing_deep_text_does_not_overflow() {
    // proc_macro2 lexes iteratively; the depth check runs on the tokens before syn sees them.
    let text = format!("{}{}", "(".repeat(200_000), ")".repeat(200_000));
    let n = on_small_stack(move || {
        let tokens: proc_macro2::TokenStream = text.parse().unwrap();
        let err = lac_generator::syntax::ast::check_nesting(&tokens).unwrap_err();
        (err.span().start().column, tokens.into_iter().count())
    });
    assert_eq!(n, (256, 1));
}

// ---- not UTF-8 ----

#[test]
fn a_spec_file_that_is_not_utf8_fails_the_build_at_its_first_bad_byte() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("robustness-utf8");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let spec = dir.join("latin1.lac");
    let mut bytes = controller_with("v").into_bytes();
    // `signals v;` (line 2) becomes `signals vé;` in Latin-1: 0xE9 is not UTF-8 there.
    let at = bytes.windows(7).position(|w| w == b"signals").unwrap() + 9;
    bytes.insert(at, 0xE9);
    std::fs::write(&spec, bytes).unwrap();
    let err = lac_generator::Builder::new()
        .spec(&spec)
        .out_dir(&dir)
        .cargo_directives(false)
        .compile()
        .unwrap_err()
        .to_string();
    assert!(
        short(&err).contains(&format!(
            "{}:2:14: error: the spec is not UTF-8 text: byte 0xe9",
            spec.display()
        )),
        "{err}"
    );
}

#[test]
fn a_robot_given_to_the_controller_compiler_says_which_it_is() {
    let d = lac_generator::compile_str("r.lac", ROBOT)
        .err()
        .expect("a robot is not a controller");
    assert!(
        short(&d.to_string()).contains("r.lac:1:5: error: a robot spec, not a controller"),
        "{d}"
    );
}

#[test]
fn the_layer_laws_arguments_are_each_checked_where_they_are() {
    let good = "law layer(eps = [0.05, 0.05], gamma = [10, 10], gamma_h = [100, 100]);";
    lac_generator::robot::compile_str("r.lac", &mutate("law lp;", good))
        .unwrap_or_else(|d| panic!("{d}"));
    let spec = mutate(
        "law lp;",
        "law layer(eps = [0.05, 0.05], gamma = [10, 10]);",
    );
    let d = robot_errors(&spec);
    assert_error_at(
        &d,
        &spec,
        "law",
        "layer",
        "`law layer` needs `gamma_h = […]`",
    );
    let spec = mutate(
        "law lp;",
        "law layer(eps = [0.05, 0.05], gamma = [10], gamma_h = [100, 100]);",
    );
    let d = robot_errors(&spec);
    assert_error_at(
        &d,
        &spec,
        "gamma",
        "[",
        "γ needs 2 entries, one per joint, found 1",
    );
    let spec = mutate(
        "law lp;",
        "law layer(eps = [0.05, 0.05], gamma = [10, -1], gamma_h = [100, 100]);",
    );
    let d = robot_errors(&spec);
    assert_error_at(&d, &spec, "gamma", "-1", "γ");
    let spec = mutate(
        "law lp;",
        "law layer(eps = [0.05, 0.05], gain = [10, 10], gamma_h = [100, 100]);",
    );
    let d = robot_errors(&spec);
    assert_error_at(
        &d,
        &spec,
        "law",
        "gain",
        "`law layer` takes no `gain`; its arguments are `eps = […]`, `gamma = […]`, `gamma_h = […]`",
    );
    let spec = mutate("law lp;", "law smooth(eps = [0.05, 0.05], eps = [1, 1]);");
    let d = robot_errors(&spec);
    assert_error_at(&d, &spec, "eps = [1", "eps", "`eps` is given twice");
    let spec = mutate("law lp;", "law sign(eps = [0.05, 0.05]);");
    let d = robot_errors(&spec);
    assert_error_at(&d, &spec, "law", "eps", "`law sign` takes no arguments");
    let spec = mutate("law lp;", "law smoth(eps = [0.05, 0.05]);");
    let d = robot_errors(&spec);
    assert_error_at(&d, &spec, "law", "smoth", "unknown law `smoth`");
}

#[test]
fn a_parameter_named_like_the_controllers_own_fields_is_an_error() {
    for name in ["beta1_2", "layer_u1"] {
        let spec = mutate("params a1, a2;", &format!("params a1, a2, {name};"));
        let d = robot_errors(&spec);
        assert_error_at(
            &d,
            &spec,
            "params",
            name,
            "the name of a field the generated controller has",
        );
    }
    for fine in ["beta1", "layer_u", "beta_1"] {
        let spec = mutate(
            "params a1, a2;",
            &format!("params a1, a2;\n    alpha {fine};\n    friction [{fine} * dq1, 0];"),
        );
        lac_generator::robot::compile_str("r.lac", &spec).unwrap_or_else(|d| panic!("{fine}: {d}"));
    }
}
