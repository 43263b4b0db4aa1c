//! Inputs that used to crash the front end: robot specs of the wrong size (an index out of
//! bounds in lowering or in the law), specs nested deep enough to overflow the parser's stack, a
//! controller that mentions the word `robot`, and files that are not UTF-8. Each must give a
//! located error (or the right result), never a panic or an abort.

use std::path::PathBuf;

use lac_generator::Diagnostics;

/// A well-formed two-joint robot, the base of the shape mistakes below.
const ROBOT: &str = "pub robot R {
    joints 2;
    params a1, a2;
    inertia [[a1, 0], [0, a2]];
    law lp;
}
";

/// 1-based line and column of byte `at` of `text`.
fn line_col(text: &str, at: usize) -> (usize, usize) {
    let before = &text[..at];
    let line = before.matches('\n').count() + 1;
    let col = before[before.rfind('\n').map_or(0, |i| i + 1)..]
        .chars()
        .count()
        + 1;
    (line, col)
}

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
    use lac_generator::ast::{ItemKind, item_kind};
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
        d.to_string()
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
        let err = lac_generator::ast::check_nesting(&tokens).unwrap_err();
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
        err.contains(&format!(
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
        d.to_string()
            .contains("r.lac:1:5: error: a robot spec, not a controller"),
        "{d}"
    );
}
