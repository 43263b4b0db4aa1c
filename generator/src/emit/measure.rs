//! What the plant block says the controller measures, emitted beside the controller: the
//! signals and the error e as functions of the plant's states and time t (the spec's
//! `signal x = …;` and `error = …;` lines), so that firmware calls `signals` and `error` on its
//! raw measurements (and a reference in t) instead of re-typing their formulas; in Rust also the
//! plant's own rates (`der(…)` lines) and start, so that a closed loop can be simulated from the
//! spec alone. Nothing is emitted for a spec without a plant block.
//!
//! The states are the plant's, in its `states` order; whatever the firmware measures stands in
//! for them (a state it cannot measure it must estimate — the formulas only say how the
//! controller's inputs are made from them).

use std::fmt::Write;

use crate::ir::print::{Printer, Style};
use crate::ir::{Id, Var};
use crate::model::{Model, Real};

/// The names of the variables as the emitted code spells them: the states as `states`
/// ([`crate::plan::names::plant_states`]), `t`, `u` and `theta`.
fn var_name<'a>(states: &'a [String]) -> impl Fn(Var) -> String + 'a {
    move |v| match v {
        Var::State(i) => states[usize::from(i)].clone(),
        Var::Time => "t".into(),
        Var::Input => "u".into(),
        Var::Param(j) => format!("theta[{j}]"),
        other => format!("{other:?}"),
    }
}

/// The float type's Rust name.
fn rust_real(model: &Model) -> &'static str {
    match model.real {
        Real::F64 => "f64",
        Real::F32 => "f32",
    }
}

/// A Rust function body: the states unpacked (`_`-prefixed where `roots` do not use them), the
/// shared `let`s, then `tail(expressions)`.
fn rust_body(
    model: &Model,
    states: &[String],
    roots: &[Id],
    tail: impl Fn(&[String]) -> String,
) -> String {
    let g = &model.graph;
    let names: Vec<String> = states
        .iter()
        .enumerate()
        .map(|(i, s)| {
            let used = roots
                .iter()
                .any(|&id| g.depends_on(id, |v| v == Var::State(i as u16)));
            if used { s.to_string() } else { format!("_{s}") }
        })
        .collect();
    let namer = var_name(states);
    let mut pr = Printer::new(g, Style::Rust(model.real), &namer);
    let lets = pr.let_statements(roots, &[]);
    let exprs: Vec<String> = roots.iter().map(|&id| pr.expr(id)).collect();
    format!("let [{}] = *x;\n{lets}{}", names.join(", "), tail(&exprs))
}

/// `impl NAME { … }` with `STATES`, `PLANT_START`, `PLANT_THETA`, `signals`, `error` and
/// `plant_rate`, the states spelled `states`; empty for a spec without a plant block.
pub(crate) fn rust(model: &Model, states: &[String]) -> String {
    let Some(plant) = &model.plant else {
        return String::new();
    };
    let r = rust_real(model);
    let ns = plant.states.len();
    let nx = plant.signals.len();
    let np = model.params.len();
    let g = &model.graph;
    let uses_t = |roots: &[Id]| roots.iter().any(|&id| g.depends_on(id, |v| v == Var::Time));
    let t_arg = |roots: &[Id]| if uses_t(roots) { "t" } else { "_t" };
    let public: Vec<String> = plant
        .states
        .iter()
        .map(|s| format!("{:?}", s.to_string()))
        .collect();
    let start: Vec<String> = plant.init.iter().map(|v| format!("{v:?}")).collect();
    let truth: Vec<String> = plant
        .theta
        .iter()
        .map(|v| {
            if v.is_finite() {
                format!("{v:?}")
            } else {
                format!("{r}::NAN")
            }
        })
        .collect();
    let signals = rust_body(model, states, &plant.signals, |e| {
        format!("[{}]", e.join(", "))
    });
    let error = rust_body(model, states, &[plant.error], |e| e[0].clone());
    let rates = rust_body(model, states, &plant.derivs, |e| {
        format!("[{}]", e.join(", "))
    });
    let uses_theta = plant
        .derivs
        .iter()
        .any(|&id| g.depends_on(id, |v| matches!(v, Var::Param(_))));
    let uses_u = plant
        .derivs
        .iter()
        .any(|&id| g.depends_on(id, |v| v == Var::Input));
    let name = &model.name;
    let mut s = String::new();
    let _ = write!(
        s,
        "#[allow(dead_code)]
impl {name} {{
    #[doc = \" The plant block's states, in the order `signals`, `error` and `plant_rate` take them.\"]
    pub const STATES: [&'static str; {ns}] = [{}];
    #[doc = \" The plant block's initial state (its `states` item).\"]
    pub const PLANT_START: [{r}; {ns}] = [{}];
    #[doc = \" The plant block's true parameters (its `theta` item; NaN where it gives none).\"]
    pub const PLANT_THETA: [{r}; {np}] = [{}];
    #[doc = \" The controller's signals from the plant's states `x` at time `t`: the spec's `signal` lines.\"]
    pub fn signals(x: &[{r}; {ns}], {}: {r}) -> [{r}; {nx}] {{ {signals} }}
    #[doc = \" The error e from the plant's states `x` at time `t`: the spec's `error =` line.\"]
    pub fn error(x: &[{r}; {ns}], {}: {r}) -> {r} {{ {error} }}
    #[doc = \" The plant's rates ẋ at the states `x`, the input `u`, time `t` and the true parameters\"]
    #[doc = \" `theta`: its `der(…)` lines, for simulating the closed loop.\"]
    pub fn plant_rate(x: &[{r}; {ns}], {}: {r}, {}: {r}, {}: &[{r}; {np}]) -> [{r}; {ns}] {{ {rates} }}
}}\n",
        public.join(", "),
        start.join(", "),
        truth.join(", "),
        t_arg(&plant.signals),
        t_arg(&[plant.error]),
        if uses_u { "u" } else { "_u" },
        t_arg(&plant.derivs),
        if uses_theta { "theta" } else { "_theta" },
    );
    s
}

/// The C declarations' lead (`{PREFIX}_STATES` and the state names) for the header, and the
/// functions `{prefix}_signals` and `{prefix}_error` as (signature, doc, body); nothing for a
/// spec without a plant block. The states are spelled `names`.
pub(crate) fn c(
    model: &Model,
    prefix: &str,
    names: &[String],
) -> (String, Vec<(String, &'static str, String)>) {
    let Some(plant) = &model.plant else {
        return (String::new(), Vec::new());
    };
    let r = match model.real {
        Real::F64 => "double",
        Real::F32 => "float",
    };
    let ns = plant.states.len();
    let nx = plant.signals.len();
    let p = prefix.to_uppercase();
    let public: Vec<String> = plant.states.iter().map(|s| s.to_string()).collect();
    let header = format!(
        "/* The plant block's states, in the order `{prefix}_signals` and `{prefix}_error` take them:\n * {}. */\n#define {p}_STATES {ns}\n\n",
        public.join(", ")
    );
    let g = &model.graph;
    let body = |roots: &[Id], finish: &dyn Fn(&[String]) -> String| {
        let namer = var_name(names);
        let mut pr = Printer::new(g, Style::C(model.real), &namer);
        let lets = pr.lets(roots, &[]);
        let mut s = String::new();
        for (i, n) in names.iter().enumerate() {
            let used = roots
                .iter()
                .any(|&id| g.depends_on(id, |v| v == Var::State(i as u16)));
            if used {
                let _ = writeln!(s, "    const {r} {n} = lac_x[{i}];");
            }
        }
        if !roots.iter().any(|&id| g.depends_on(id, |v| v == Var::Time)) {
            s.push_str("    (void)t;\n");
        }
        if !roots
            .iter()
            .any(|&id| (0..ns).any(|i| g.depends_on(id, |v| v == Var::State(i as u16))))
        {
            s.push_str("    (void)lac_x;\n");
        }
        for (name, value) in lets {
            let _ = writeln!(s, "    const {r} {name} = {value};");
        }
        let exprs: Vec<String> = roots.iter().map(|&id| pr.expr(id)).collect();
        s.push_str(&finish(&exprs));
        s
    };
    let signals = body(&plant.signals, &|e| {
        e.iter()
            .enumerate()
            .map(|(k, v)| format!("    out[{k}] = {v};\n"))
            .collect()
    });
    let error = body(&[plant.error], &|e| format!("    return {};\n", e[0]));
    let funs = vec![
        (
            format!(
                "void {prefix}_signals(const {r} lac_x[{ns}], {r} t, {r} out[{}])",
                nx.max(1)
            ),
            "The controller's signals from the plant's states x at time t into out[0 .. SIGNALS): the spec's `signal` lines.",
            signals,
        ),
        (
            format!("{r} {prefix}_error(const {r} lac_x[{ns}], {r} t)"),
            "The error e from the plant's states x at time t: the spec's `error =` line.",
            error,
        ),
    ];
    (header, funs)
}
