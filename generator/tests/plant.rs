//! The plant block is checked against the declared error dynamics ė = −k·e + φ₀ + f + u, and a
//! mismatch is reported with the part that differs.

const SHAFT: &str = "pub controller Shaft {
    signals v;
    error e: rate 1, known e + v;
    params fc >= 0, fv;
    linear fv * (-v);
    lipschitz coulomb: -fc * sgn(v) bounds {fc: 1};
    law smooth(eps = 0.05);
    plant {
        states x = 1, xd = 0;
        der(x) = xd;
        der(xd) = u - (fc * sgn(xd) + fv * xd);
        signal v = xd;
        error = x + xd;
        theta fc = 0.5, fv = 0.1;
    }
}";

fn errors(spec: &str) -> String {
    match lac_generator::compile_str("shaft.lac", spec) {
        Ok(_) => String::new(),
        Err(d) => d.to_string(),
    }
}

#[test]
fn a_consistent_plant_compiles() {
    let c = lac_generator::compile_str("shaft.lac", SHAFT).unwrap_or_else(|d| panic!("{d}"));
    let plant = c.model.plant.expect("the plant is kept");
    assert_eq!(plant.init, vec![1.0, 0.0]);
    assert_eq!(plant.theta, vec![0.5, 0.1]);
}

#[test]
fn each_kind_of_mismatch_is_named() {
    let cases = [
        (
            "der(xd) = u - (fc",
            "der(xd) = 2 * u - (fc",
            "u enters the plant's ė with coefficient 2",
        ),
        (
            "u - (fc * sgn(xd) + fv * xd)",
            "u - (fc * sgn(xd) - fv * xd)",
            "the part of the plant's ė that depends on θ",
        ),
        (
            "error = x + xd;",
            "error = 2 * x + xd;",
            "the part of the plant's ė free of θ and u",
        ),
        (
            "signal v = xd;",
            "",
            "the plant does not define the signal `v`",
        ),
        ("der(x) = xd;", "", "state `x` has no `der(x) = …;`"),
    ];
    for (from, to, message) in cases {
        let spec = SHAFT.replace(from, to);
        let text = errors(&spec);
        assert!(text.contains(message), "{message:?} not in:\n{text}");
        assert!(text.contains("shaft.lac:"), "errors are located: {text}");
    }
}

/// The 1-based line of the first line of `spec` containing `needle`.
fn line_of(spec: &str, needle: &str) -> usize {
    1 + spec.lines().position(|l| l.contains(needle)).unwrap()
}

#[test]
fn a_mismatch_is_located_at_the_line_that_carries_it_with_help() {
    // u and θ reach ė only through der(xd): a wrong u or θ term is reported there.
    for (from, to, first) in [
        ("der(xd) = u - (fc", "der(xd) = 2 * u - (fc", "u enters"),
        (
            "u - (fc * sgn(xd) + fv * xd)",
            "u - (fc * sgn(xd) - fv * xd)",
            "the part of the plant's ė that depends on θ",
        ),
    ] {
        let spec = SHAFT.replace(from, to);
        let text = errors(&spec);
        let at = format!("shaft.lac:{}:13", line_of(&spec, "der(xd)"));
        assert!(text.contains(&at), "{first}: not at {at}:\n{text}");
        assert!(
            text.contains("= help: ") && text.contains("reaches ė through this line only"),
            "{text}"
        );
    }
    // θ missing from every line: reported at `error =`, saying so.
    let spec = SHAFT.replace("u - (fc * sgn(xd) + fv * xd)", "u");
    let text = errors(&spec);
    let at = format!("shaft.lac:{}:9", line_of(&spec, "error = x"));
    assert!(text.contains(&at), "not at {at}:\n{text}");
    assert!(
        text.contains("θ enters no `der` line the error depends on"),
        "{text}"
    );
    // A mismatch free of θ and u spreads over lines: at `error =`, each line's share listed.
    let spec = SHAFT.replace("error = x + xd;", "error = 2 * x + xd;");
    let text = errors(&spec);
    let at = format!("shaft.lac:{}:9", line_of(&spec, "error = 2"));
    assert!(text.contains(&at), "not at {at}:\n{text}");
    assert!(text.contains("help: by line, der(x) gives "), "{text}");
    assert!(
        text.contains("der(xd) gives ") && text.contains("∂e/∂t gives 0"),
        "{text}"
    );
}

#[test]
fn a_track_line_keeps_its_state_and_reference() {
    let spec = SHAFT.replace("theta fc", "track x = 0.5 * sin(2 * t);\n        theta fc");
    let c = lac_generator::compile_str("shaft.lac", &spec).unwrap_or_else(|d| panic!("{d}"));
    let plant = c.model.plant.expect("the plant is kept");
    assert_eq!(plant.tracks.len(), 1);
    assert_eq!(plant.tracks[0].state, 0, "x is the first state");
    let env = lac_generator::ir::eval::Env {
        time: 0.3,
        ..Default::default()
    };
    let r = lac_generator::ir::eval::eval(&c.model.graph, plant.tracks[0].reference, &env);
    assert_eq!(r, 0.5 * (0.6f64).sin());
}

#[test]
fn a_track_line_of_no_state_or_not_of_t_alone_is_a_located_error() {
    for (line, message) in [
        (
            "track xx = sin(t);",
            "`track xx` names no state of the plant\n",
        ),
        (
            "track speed = sin(t);",
            "`track speed` names no state of the plant; the states are x, xd",
        ),
        (
            "track x = sin(t) + xd;",
            "the reference of `track x` depends on the state `xd`; it must be a function of the time t alone",
        ),
        (
            "track x = fv * t;",
            "the reference of `track x` depends on the parameter `fv`",
        ),
        ("track x = u;", "depends on the input `u`"),
    ] {
        let spec = SHAFT.replace("theta fc", &format!("{line}\n        theta fc"));
        let text = errors(&spec);
        assert!(
            text.contains(message),
            "{line}: {message:?} not in:\n{text}"
        );
        let at = format!("shaft.lac:{}:15", line_of(&spec, "track "));
        assert!(text.contains(&at), "{line}: not at {at}:\n{text}");
    }
    // A second `track x` is located at its own name.
    let spec = SHAFT.replace("theta fc", "track x = t, x = 2 * t;\n        theta fc");
    let text = errors(&spec);
    let at = format!("shaft.lac:{}:22", line_of(&spec, "track "));
    assert!(
        text.contains("two `track x` lines") && text.contains(&at),
        "{text}"
    );
    let spec = SHAFT.replace("theta fc", "track xx = sin(t);\n        theta fc");
    assert!(errors(&spec).contains("= help: did you mean `x`?"));
}
