//! The optional `plant { … }` block: states with their derivatives (in the states, the input
//! u, θ and time t), the measured signals and the error as expressions of the states, and the
//! true θ for simulation. The generator checks that the plant's ė has the declared form
//! −k·e + φ₀ + f + u and says which part differs when it does not.

use proc_macro2::Span;
use syn::Ident;

use crate::diag::Ctxt;
use crate::ir::diff::derivative;
use crate::ir::eval::{Env, eval};
use crate::ir::{Graph, Id, Var};
use crate::model::{Model, Param, Resolved, Scope, expr, number};
use crate::syntax::ast::PlantDecl;

/// A lowered plant block.
#[derive(Clone, Debug)]
pub struct Plant {
    /// State names.
    pub states: Vec<Ident>,
    /// s(0) per state.
    pub init: Vec<f64>,
    /// ṡ per state, in states, u, θ and t.
    pub derivs: Vec<Id>,
    /// Each spec signal as an expression of the states and t.
    pub signals: Vec<Id>,
    /// The error as an expression of the states and t.
    pub error: Id,
    /// The true θ, per parameter (NaN where not given).
    pub theta: Vec<f64>,
    /// The `plant` keyword.
    pub span: Span,
    /// Each state's `der(s)` line, at its state name (the `plant` keyword when missing).
    pub der_spans: Vec<Span>,
    /// The `error` keyword of `error = …;` (the `plant` keyword when missing).
    pub error_span: Span,
    /// Each `track s = r(t);` line, in spec order.
    pub tracks: Vec<Track>,
}

/// `track s = r(t);`: the plant's state `s` is meant to follow the reference r(t). Simulations
/// record r and the tracking error s − r beside the states; the law does not read it.
#[derive(Clone, Debug)]
pub struct Track {
    /// The tracked state's index.
    pub state: usize,
    /// r as an expression of t alone.
    pub reference: Id,
}

/// Lowers a plant block; every state needs one `der`, every signal one `signal`.
pub(crate) fn lower(
    p: &PlantDecl,
    scope: &Scope,
    signals: &[Ident],
    params: &[Param],
    graph: &mut Graph,
    cx: &mut Ctxt,
) -> Plant {
    let inner = plant_scope(p, scope, cx);
    let init = p
        .states
        .iter()
        .map(|(_, v)| number(graph, scope, v, cx, "an initial state").unwrap_or(0.0))
        .collect();
    let derivs = derivatives(p, &inner, graph, cx);
    let signals = plant_signals(p, &inner, signals, graph, cx);
    let error = match &p.error {
        Some((_, e)) => expr(graph, &inner, e, cx),
        None => {
            cx.error(
                p.kw.span(),
                "the plant does not define the error: add `error = …;`",
            );
            graph.constant(0.0)
        }
    };
    let theta = true_theta(p, scope, params, graph, cx);
    let der_spans = p
        .states
        .iter()
        .map(|(s, _)| {
            p.derivs
                .iter()
                .find(|(name, _)| name == s)
                .map_or(p.kw.span(), |(name, _)| name.span())
        })
        .collect();
    let tracks = tracks(p, &inner, params, graph, cx);
    Plant {
        tracks,
        der_spans,
        error_span: p.error.as_ref().map_or(p.kw.span(), |(kw, _)| kw.span()),
        states: p.states.iter().map(|(n, _)| n.clone()).collect(),
        init,
        derivs,
        signals,
        error,
        theta,
        span: p.kw.span(),
    }
}

/// The plant's scope: the spec's, less the controller's signals and error (outputs of the
/// plant, not its variables), plus the states, the input u and the time t. A state named `t`
/// or `u`, or like a name of the spec, is an error at it.
fn plant_scope(p: &PlantDecl, scope: &Scope, cx: &mut Ctxt) -> Scope {
    let mut inner = scope.clone();
    inner
        .names
        .retain(|_, r| !matches!(r, Resolved::Var(Var::Signal(_) | Var::Error)));
    for (i, (name, _)) in p.states.iter().enumerate() {
        if name == "t" || name == "u" {
            cx.error(
                name.span(),
                format!(
                    "state `{name}` would be hidden by the plant's {}\nhelp: call it `{name}_`",
                    if name == "t" { "time t" } else { "input u" }
                ),
            );
        } else if inner.names.contains_key(&name.to_string()) {
            cx.error(
                name.span(),
                format!("state `{name}` clashes with a name of the spec"),
            );
        }
        inner
            .names
            .insert(name.to_string(), Resolved::Var(Var::State(i as u16)));
    }
    inner.names.insert("u".into(), Resolved::Var(Var::Input));
    inner.names.insert("t".into(), Resolved::Var(Var::Time));
    inner
}

/// ṡ per state from the `der(s) = …;` lines: one per state (a second, one for a non-state,
/// or none is an error; a missing one reads 0).
fn derivatives(p: &PlantDecl, inner: &Scope, graph: &mut Graph, cx: &mut Ctxt) -> Vec<Id> {
    let mut derivs = vec![None; p.states.len()];
    for (name, e) in &p.derivs {
        let id = expr(graph, inner, e, cx);
        match p.states.iter().position(|(s, _)| s == name) {
            Some(i) if derivs[i].is_some() => {
                cx.error(name.span(), format!("two `der({name})` lines"))
            }
            Some(i) => derivs[i] = Some(id),
            None => cx.error(
                name.span(),
                format!("`{name}` is not a state; declare it in `states`"),
            ),
        }
    }
    derivs
        .into_iter()
        .zip(&p.states)
        .map(|(d, (name, _))| {
            d.unwrap_or_else(|| {
                cx.error(
                    name.span(),
                    format!("state `{name}` has no `der({name}) = …;`"),
                );
                graph.constant(0.0)
            })
        })
        .collect()
}

/// Each spec signal as the plant's `signal x = …;` defines it (a missing one is an error at
/// `plant` and reads 0).
fn plant_signals(
    p: &PlantDecl,
    inner: &Scope,
    signals: &[Ident],
    graph: &mut Graph,
    cx: &mut Ctxt,
) -> Vec<Id> {
    let mut sig = vec![None; signals.len()];
    for (name, e) in &p.signals {
        let id = expr(graph, inner, e, cx);
        match signals.iter().position(|s| s == name) {
            Some(i) => sig[i] = Some(id),
            None => cx.error(name.span(), format!("`{name}` is not a signal of the spec")),
        }
    }
    sig.into_iter()
        .zip(signals)
        .map(|(s, name)| {
            s.unwrap_or_else(|| {
                cx.error(
                    p.kw.span(),
                    format!(
                        "the plant does not define the signal `{name}`: add `signal {name} = …;`"
                    ),
                );
                graph.constant(0.0)
            })
        })
        .collect()
}

/// The true θ per parameter (NaN where not given); a value outside the parameter's declared
/// range, or a name that is no parameter, is an error at the name.
fn true_theta(
    p: &PlantDecl,
    scope: &Scope,
    params: &[Param],
    graph: &mut Graph,
    cx: &mut Ctxt,
) -> Vec<f64> {
    let mut theta = vec![f64::NAN; params.len()];
    for (name, v) in &p.theta {
        let value = number(graph, scope, v, cx, "a true parameter").unwrap_or(f64::NAN);
        match params.iter().position(|q| q.name == *name) {
            Some(j) => {
                if !params[j].range.admits(value) {
                    cx.error(
                        name.span(),
                        format!(
                            "`{name}` is declared {} but its true value is {value}",
                            params[j].range.describe(&name.to_string())
                        ),
                    );
                }
                theta[j] = value;
            }
            None => {
                let names: Vec<String> = params.iter().map(|q| q.name.to_string()).collect();
                let hint =
                    match crate::diag::suggest(&name.to_string(), names.iter().map(String::as_str))
                    {
                        Some(near) => format!("; did you mean `{near}`?"),
                        None => format!("; the parameters are {}", names.join(", ")),
                    };
                cx.error(name.span(), format!("`{name}` is not a parameter{hint}"));
            }
        }
    }
    theta
}

/// The `track s = r(t);` lines: `s` must be a state, tracked once, and r a function of t and
/// constants only (a reference does not depend on what follows it).
fn tracks(
    p: &PlantDecl,
    inner: &Scope,
    params: &[Param],
    graph: &mut Graph,
    cx: &mut Ctxt,
) -> Vec<Track> {
    let states: Vec<String> = p.states.iter().map(|(s, _)| s.to_string()).collect();
    let mut out: Vec<Track> = Vec::new();
    for (name, e) in &p.tracks {
        let reference = expr(graph, inner, e, cx);
        let Some(state) = states.iter().position(|s| *name == s) else {
            let hint =
                match crate::diag::suggest(&name.to_string(), states.iter().map(String::as_str)) {
                    Some(near) => format!("did you mean `{near}`?"),
                    None => format!("the states are {}", states.join(", ")),
                };
            cx.error(
                name.span(),
                format!("`track {name}` names no state of the plant; {hint}"),
            );
            continue;
        };
        if out.iter().any(|t| t.state == state) {
            cx.error(name.span(), format!("two `track {name}` lines"));
        }
        if let Some(what) = non_time_variable(graph, reference, &states, params) {
            cx.error(
                name.span(),
                format!(
                    "the reference of `track {name}` depends on {what}; it must be a function of the time t alone, like `track {name} = 0.5 * sin(2 * t);`"
                ),
            );
        }
        out.push(Track { state, reference });
    }
    out
}

/// A variable other than t that `id` reads (a state first, then u, then a parameter), as a
/// person names it; the plant's scope has no other variables.
fn non_time_variable(graph: &Graph, id: Id, states: &[String], params: &[Param]) -> Option<String> {
    let state = (0..states.len()).find(|&i| graph.depends_on(id, |v| v == Var::State(i as u16)));
    if let Some(i) = state {
        return Some(format!("the state `{}`", states[i]));
    }
    if graph.depends_on(id, |v| v == Var::Input) {
        return Some("the input `u`".into());
    }
    let param = (0..params.len()).find(|&j| graph.depends_on(id, |v| v == Var::Param(j as u16)));
    param.map(|j| format!("the parameter `{}`", params[j].name))
}

/// ė of the plant: Σ_i ∂e/∂s_i · ṡ_i + ∂e/∂t.
pub fn error_rate(graph: &mut Graph, plant: &Plant) -> Option<Id> {
    let mut terms = Vec::new();
    for (i, &d) in plant.derivs.iter().enumerate() {
        let de = derivative(graph, plant.error, Var::State(i as u16)).ok()?;
        terms.push(graph.mul(de, d));
    }
    terms.push(derivative(graph, plant.error, Var::Time).ok()?);
    Some(graph.sum(terms))
}

/// The declared ė = −k·e + φ₀(x, e) + f(x, θ) + u with x and e replaced by the plant's
/// expressions of the states.
fn declared_rate(model: &mut Model, plant: &Plant) -> Id {
    let f = model.f();
    let g = &mut model.graph;
    let k = g.constant(-model.rate);
    let ke = g.mul(k, plant.error);
    let u = g.var(Var::Input);
    let bu = match model.input {
        Some((b, _)) => g.mul(b, u),
        None => u,
    };
    let sum = g.sum([ke, model.known, f, bu]);
    g.substitute(sum, &mut |_, v| match v {
        Var::Signal(i) => Some(plant.signals[usize::from(i)]),
        Var::Error => Some(plant.error),
        _ => None,
    })
}

/// Checks the plant against the declared error dynamics at sample points: the coefficient of
/// u, the part that depends on θ, and the rest, each reported where it differs.
pub fn check(model: &mut Model, cx: &mut Ctxt) {
    let Some(plant) = model.plant.clone() else {
        return;
    };
    let Some(plant_rate) = error_rate(&mut model.graph, &plant) else {
        cx.error(plant.span, "the error is not differentiable in the states (abs, sgn, min or max of a state); ė cannot be checked");
        return;
    };
    let declared = declared_rate(model, &plant);
    let domains = model.domains.clone();
    let has_input = model.input.is_some();
    let g = &mut model.graph;
    let rates = Rates::new(g, plant_rate, declared);
    let names: Vec<String> = plant.states.iter().map(|s| s.to_string()).collect();
    let mut next = crate::ir::eval::unit_samples(0x2545_F491_4F6C_DD1D);
    let (mut checked, mut tries) = (0, 0);
    while checked < SAMPLES && tries < SAMPLES * 20 {
        tries += 1;
        // Around the declared start at three scales, so that a narrow signal domain is met too.
        let scale = [3.0, 0.3, 30.0][tries % 3];
        let states: Vec<f64> = plant
            .init
            .iter()
            .map(|x0| x0 + scale * (2.0 * next() - 1.0))
            .collect();
        let params: Vec<f64> = model
            .params
            .iter()
            .map(|p| p.range.sample(next()))
            .collect();
        let env = Env {
            states: &states,
            params: &params,
            input: 4.0 * next() - 2.0,
            time: 10.0 * next(),
            ..Env::default()
        };
        if !in_domains(g, &plant.signals, &domains, &env) {
            continue;
        }
        let at = |id: Id| eval(g, id, &env);
        let (pr, dr) = (at(plant_rate), at(declared));
        if !(pr.is_finite() && dr.is_finite()) {
            // An overflow far from the start is no evidence either way.
            continue;
        }
        checked += 1;
        let scale = 1.0 + pr.abs() + dr.abs();
        if (at(rates.diff)).abs() <= 1e-9 * scale {
            continue;
        }
        let (span, why) = mismatch(g, &plant, &names, &rates, has_input, &env, scale);
        cx.error(span, why);
        return;
    }
    if checked < SAMPLES / 10 {
        cx.error(
            plant.span,
            format!(
                "only {checked} of {tries} states drawn around the plant's start give signals inside their declared domains (and finite rates), too few to check the plant against the spec; start the plant (`init`) inside the domains"
            ),
        );
    }
}

/// The plant's ė and the spec's declared one, and the parts they are compared by.
struct Rates {
    /// The plant's ė minus the declared.
    diff: Id,
    /// ∂ė/∂u of the plant (`None`: not differentiable).
    du: Option<Id>,
    /// ∂ė/∂u of the declared, the gain b(x).
    gain: Option<Id>,
    /// The plant's ė at u = 0 and θ = 0.
    p00: Id,
    /// The declared ė at u = 0 and θ = 0.
    d00: Id,
    /// The plant's ė at u = 0, less its value at θ = 0: its part in θ.
    p_theta: Id,
    /// The declared part in θ, f(x, θ) − f(x, 0).
    d_theta: Id,
}

impl Rates {
    /// The parts of the plant's `plant_rate` and the spec's `declared` ė.
    fn new(g: &mut Graph, plant_rate: Id, declared: Id) -> Rates {
        let diff = g.sub(plant_rate, declared);
        let du = derivative(g, plant_rate, Var::Input).ok();
        let gain = derivative(g, declared, Var::Input).ok();
        let zero_u = |g: &mut Graph, id: Id| {
            g.substitute(id, &mut |g, v| (v == Var::Input).then(|| g.constant(0.0)))
        };
        let p0 = zero_u(g, plant_rate);
        let p00 = g.at_theta_zero(p0);
        let d0 = zero_u(g, declared);
        let d00 = g.at_theta_zero(d0);
        let p_theta = g.sub(p0, p00);
        let d_theta = g.sub(d0, d00);
        Rates {
            diff,
            du,
            gain,
            p00,
            d00,
            p_theta,
            d_theta,
        }
    }
}

/// Where and why the plant's ė differs from the spec's at `env` (`scale` the size of the
/// rates there): the first part that differs — the coefficient of u, then the part in θ,
/// then the rest — located by [`locate`].
fn mismatch(
    g: &mut Graph,
    plant: &Plant,
    names: &[String],
    rates: &Rates,
    has_input: bool,
    env: &Env,
    scale: f64,
) -> (Span, String) {
    let at = |g: &Graph, id: Id| eval(g, id, env);
    let point: Vec<String> = names
        .iter()
        .zip(env.states)
        .map(|(n, v)| format!("{n} = {v}"))
        .collect();
    let point = point.join(", ");
    let coef = rates.du.map_or(f64::NAN, |id| at(g, id));
    let want = rates.gain.map_or(f64::NAN, |id| at(g, id));
    let (pt, dt) = (at(g, rates.p_theta), at(g, rates.d_theta));
    let part = if (coef - want).abs() > 1e-9 * (1.0 + want.abs()) {
        Part::Input
    } else if (pt - dt).abs() > 1e-9 * scale {
        Part::Theta
    } else {
        Part::Rest
    };
    let (p_rest, d_rest) = (at(g, rates.p00), at(g, rates.d00));
    let lines = contributions(g, plant, part, env);
    let (message, what) = match part {
        Part::Input => {
            let item = if has_input {
                "the error item's `input` b(x)"
            } else {
                "1; a known gain is written `error e: rate k, input b(x)`"
            };
            (
                format!(
                    "u enters the plant's ė with coefficient {coef} at {point}; the spec's error dynamics ė = … + b(x)·u give {want} (b is {item})"
                ),
                "u",
            )
        }
        Part::Theta => (
            format!(
                "the part of the plant's ė that depends on θ is {pt} at {point}, but the spec's terms f(x, θ) − f(x, 0) give {dt}"
            ),
            "θ",
        ),
        Part::Rest => (
            format!(
                "the part of the plant's ė free of θ and u is {p_rest} at {point}, but −k·e + φ₀ + f(x, 0) gives {d_rest}"
            ),
            "the rest",
        ),
    };
    locate(plant, names, &lines, message, what)
}

/// The part of ė in which the plant and the spec differ.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Part {
    /// The coefficient of u.
    Input,
    /// What depends on θ (at u = 0): f(x, θ) − f(x, 0).
    Theta,
    /// What is free of θ and u: −k·e + φ₀ + f(x, 0).
    Rest,
}

/// Each `der` line's share of `part` of the plant's ė at `env`, ∂e/∂s_i times that part of
/// ṡ_i (the u coefficient, the θ-dependent part or the rest), then ∂e/∂t's for the rest.
fn contributions(g: &mut Graph, plant: &Plant, part: Part, env: &Env) -> Vec<f64> {
    let zero = |g: &mut Graph, id: Id, theta_too: bool| {
        let id = g.substitute(id, &mut |g, v| (v == Var::Input).then(|| g.constant(0.0)));
        if theta_too { g.at_theta_zero(id) } else { id }
    };
    let mut out = Vec::new();
    for (i, &d) in plant.derivs.iter().enumerate() {
        let Ok(de) = derivative(g, plant.error, Var::State(i as u16)) else {
            out.push(f64::NAN);
            continue;
        };
        let share = match part {
            Part::Input => derivative(g, d, Var::Input).unwrap_or(d),
            Part::Theta => {
                let (u0, both) = (zero(g, d, false), zero(g, d, true));
                g.sub(u0, both)
            }
            Part::Rest => zero(g, d, true),
        };
        let c = g.mul(de, share);
        out.push(eval(g, c, env));
    }
    if part == Part::Rest {
        let dt = derivative(g, plant.error, Var::Time).unwrap_or(plant.error);
        out.push(eval(g, dt, env));
    }
    out
}

/// Where to report a mismatch in `what` (u, θ or the rest) and the message with its help: at
/// the one `der` line that carries that part of ė, or — when none or several do — at the
/// `error =` line, with every line's share listed.
fn locate(
    plant: &Plant,
    names: &[String],
    shares: &[f64],
    message: String,
    what: &str,
) -> (Span, String) {
    let carrying: Vec<usize> = (0..plant.derivs.len())
        .filter(|&i| shares[i] != 0.0)
        .collect();
    let listed: Vec<String> = shares
        .iter()
        .enumerate()
        .map(|(i, v)| match names.get(i) {
            Some(n) => format!("der({n}) gives {v}"),
            None => format!("∂e/∂t gives {v}"),
        })
        .collect();
    let listed = listed.join(", ");
    match (carrying.as_slice(), what) {
        ([i], "u") => (
            plant.der_spans[*i],
            format!(
                "{message}\nhelp: u reaches ė through this line only ({listed}): check how u enters it"
            ),
        ),
        ([i], "θ") => (
            plant.der_spans[*i],
            format!(
                "{message}\nhelp: θ reaches ė through this line only ({listed}): check its terms in θ against the spec's `linear`, `lipschitz` and `product` terms"
            ),
        ),
        ([], "u" | "θ") => (
            plant.error_span,
            format!(
                "{message}\nhelp: {what} enters no `der` line the error depends on ({listed}): the spec's ė has it, the plant's does not"
            ),
        ),
        _ => (
            plant.error_span,
            format!(
                "{message}\nhelp: by line, {listed}; compare each with the spec's −k·e + φ₀ (`known`) and its terms at θ = 0"
            ),
        ),
    }
}

/// Points the plant is checked at.
const SAMPLES: usize = 200;

/// Whether every signal of the plant lies in its declared domain at `env`: the spec's terms
/// need hold only there (`sqrt(v)` with `v in [0, 10]` is NaN below 0).
fn in_domains(g: &Graph, signals: &[Id], domains: &[Option<(f64, f64)>], env: &Env) -> bool {
    signals.iter().zip(domains).all(|(&s, d)| {
        let v = eval(g, s, env);
        v.is_finite() && d.is_none_or(|(lo, hi)| lo <= v && v <= hi)
    })
}
