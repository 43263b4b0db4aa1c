//! Robot specs: the regressor Y is derived and checked linear in a, mistakes are located.

use lac_generator::diag::short;

const ONE: &str = "pub robot One {
    joints 1;
    params a1, a2;
    inertia [[a1 + a2 * cos(q1)]];
    law lp;
}";

#[test]
fn regressor_of_a_one_joint_arm() {
    let c = lac_generator::robot::compile_str("one.lac", ONE).unwrap_or_else(|d| panic!("{d}"));
    // E = (a1 + a2 cos q1)·q̈_r: Y = [q̈_r, cos(q1)·q̈_r] at q1 = 0.5, q̈_r = 2.
    let r = &c.robot;
    let signals: Vec<f64> = (0..7)
        .map(|k| {
            if k == 0 {
                0.5
            } else if k == 6 {
                2.0
            } else {
                0.0
            }
        })
        .collect();
    let env = lac_generator::ir::eval::Env {
        signals: &signals,
        ..Default::default()
    };
    let y: Vec<f64> = r.regressor[0]
        .iter()
        .map(|&id| lac_generator::ir::eval::eval(&r.graph, id, &env))
        .collect();
    assert_eq!(y, vec![2.0, 0.5f64.cos() * 2.0]);
    assert_eq!(c.law.estimates.len(), 2);
}

#[test]
fn a_model_not_linear_in_a_is_rejected_at_the_matrix() {
    let spec = ONE.replace("a2 * cos(q1)", "a2 * a2 * cos(q1)");
    let err = lac_generator::robot::compile_str("one.lac", &spec)
        .err()
        .expect("a2² is not linear")
        .to_string();
    assert!(short(&err).contains("one.lac:4:13: error: H, C and g must be linear in the dynamic parameters a; row 1 is not linear in `a2`"), "{err}");
    let spec = ONE.replace("a1 + a2", "1 + a1 + a2");
    let err = lac_generator::robot::compile_str("one.lac", &spec)
        .err()
        .expect("a part free of a")
        .to_string();
    assert!(err.contains("has a part free of a"), "{err}");
}

#[test]
fn a_regressor_given_directly_is_checked_against_the_model() {
    let good = ONE.replace(
        "    law lp;",
        "    regressor [[ddqr1, cos(q1) * ddqr1]];\n    law lp;",
    );
    assert!(lac_generator::robot::compile_str("one.lac", &good).is_ok());
    let bad = ONE.replace(
        "    law lp;",
        "    regressor [[ddqr1, sin(q1) * ddqr1]];\n    law lp;",
    );
    let err = lac_generator::robot::compile_str("one.lac", &bad)
        .err()
        .expect("sin is not cos")
        .to_string();
    assert!(
        short(&err).contains(
            "one.lac:5:15: error: row 1 of the regressor does not give H q̈_r + C q̇_r + g"
        ),
        "{err}"
    );
}

#[test]
fn the_derived_regressor_is_printed() {
    let c = lac_generator::robot::compile_str("one.lac", ONE).unwrap_or_else(|d| panic!("{d}"));
    let text = lac_generator::robot::emit::law_text(&c);
    assert!(text.contains("Y = ∂(H·q̈r + C·q̇r + g)/∂(a1, a2):"), "{text}");
    assert!(text.contains("  [q̈r1, cos(q1)·q̈r1]"), "{text}");
}

#[test]
fn the_torque_and_update_laws_are_printed_for_each_law() {
    let laws = [
        (
            "law lp;",
            "τ = −K_D·s + Y·â + Z·α̂",
            "s̄ = s; σ = sgn(s); Y at (q̇r, q̈r)",
        ),
        (
            "law smooth(eps = [0.05]);",
            "â' = −Γ_a·Yᵀ·s̄",
            "s̄ = s_ε = s − c(s)/√3 (eq. 78–79); σ = sat(s/κ)",
        ),
        (
            "law layer(eps = [0.05], gamma = [10], gamma_h = [100]);",
            "estimates and 1 layer states",
            "s̄ = s − u, u̇ = γ(s − u) − γ_h·z(u), z(u) = u − c(u)/√3; σ = sgn(s̄); Y at (q̇r + u, q̈r + u̇)",
        ),
    ];
    let base = "pub robot One { joints 1; params a1; inertia [[a1]]; lambda [2]; kd [3]; LAW }";
    for (law, a, b) in laws {
        let spec = base.replace("LAW", law);
        let c =
            lac_generator::robot::compile_str("one.lac", &spec).unwrap_or_else(|d| panic!("{d}"));
        let text = lac_generator::robot::emit::law_text(&c);
        assert!(text.contains("Λ = diag[2], K_D = diag[3]"), "{law}: {text}");
        assert!(text.contains(a) && text.contains(b), "{law}: {text}");
    }
}

/// `limit tau in [[lo, hi], …]`: one range per joint, each containing τ = 0, located at the row
/// or the item that is wrong; a correct one is lowered as written.
#[test]
fn torque_limits_are_a_range_per_joint_containing_zero() {
    let with = |item: &str| ONE.replace("    law lp;", &format!("    {item}\n    law lp;"));
    let err = |item: &str| {
        lac_generator::robot::compile_str("one.lac", &with(item))
            .err()
            .unwrap_or_else(|| panic!("`{item}` compiles"))
            .to_string()
    };
    let ok = lac_generator::robot::compile_str("one.lac", &with("limit tau in [[-2.5, 4]];"))
        .unwrap_or_else(|d| panic!("{d}"));
    assert_eq!(ok.robot.limits, Some(vec![(-2.5, 4.0)]));
    assert_eq!(
        lac_generator::robot::compile_str("one.lac", ONE)
            .unwrap()
            .robot
            .limits,
        None
    );
    let e = err("limit tau in [[1, 2]];");
    assert!(
        short(&e).contains("one.lac:5:19: error: joint 1's torque range [1, 2] must contain τ = 0"),
        "{e}"
    );
    let e = err("limit tau in [[0, 0]];");
    assert!(e.contains("must contain τ = 0 and have lo < hi"), "{e}");
    let e = err("limit tau in [[-1, 1], [-1, 1]];");
    assert!(e.contains("`limit` must be 1×2"), "{e}");
    let e = err("limit tau in [[-1]];");
    assert!(e.contains("one per end of [lo, hi] is needed"), "{e}");
    let e = err("limit u in [[-1, 1]];");
    assert!(
        short(&e).contains("one.lac:5:11: error: expected `tau`"),
        "{e}"
    );
}

/// `gains a [g]` is g for every a, as `gains a [g1, g2]` is one each (and the friction sets
/// alike): one gain written is not the first of a list with the rest left at 1.
#[test]
fn one_gain_is_for_the_whole_set() {
    let spec = |gains: &str| {
        format!(
            "pub robot Two {{
    joints 1;
    params a1, a2;
    inertia [[a1 + a2 * cos(q1)]];
    alpha fc1, fv1;
    friction [fc1 * sgn(dq1) + fv1 * dq1];
    gains {gains};
    law lp;
}}"
        )
    };
    let gains_of = |g: &str| -> Vec<f64> {
        let c = lac_generator::robot::compile_str("two.lac", &spec(g))
            .unwrap_or_else(|d| panic!("{d}"));
        c.law.estimates.iter().map(|e| e.gain).collect()
    };
    assert_eq!(gains_of("a [4], alpha [3]"), vec![4.0, 4.0, 3.0, 3.0]);
    assert_eq!(gains_of("a [4, 5], alpha [3, 2]"), vec![4.0, 5.0, 3.0, 2.0]);
}

/// A reference point θ₀ is a controller's: a robot's laws compare with θ = 0, so `ref` on a
/// robot's parameter is an error at it, not silently ignored.
#[test]
fn a_reference_point_on_a_robot_parameter_is_an_error_at_it() {
    let base =
        "pub robot One { joints 1; params a1 PARAM; inertia [[a1]]; lambda [2]; kd [3]; law lp; }";
    let err =
        lac_generator::robot::compile_str("one.lac", &base.replace("PARAM", "in [1, 2] ref 1.5"))
            .err()
            .expect("`ref` on a robot compiles")
            .to_string();
    assert!(err.contains("takes no reference point"), "{err}");
    assert!(err.contains("one.lac:1:"), "{err}");
    lac_generator::robot::compile_str("one.lac", &base.replace("PARAM", "in [1, 2]"))
        .unwrap_or_else(|d| panic!("{d}"));
}
