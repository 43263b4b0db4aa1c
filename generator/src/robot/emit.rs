//! Emitting a robot controller: nalgebra fixed-size vectors in and out, every component
//! computed from the IR with shared subexpressions, `no_std`, no allocation, no indexing that
//! could panic (inputs are destructured from their array storage).

use std::fmt::Write;

use crate::diff::derivative;
use crate::ir::{Id, Var};
use crate::print::{Printer, Style, let_lines};

use super::CompiledRobot;
use super::lower::RobotLawKind;

/// The controller's items as Rust source (not formatted).
pub fn emit(c: &mut CompiledRobot, spec_text: &str) -> String {
    let desired_rates = desired_derivatives(c);
    let robot = &c.robot;
    let law = &c.law;
    let n = robot.n;
    let name = robot.name.to_string();
    let vis = &robot.vis;
    let vis = quote::quote!(#vis).to_string();
    let vis = if vis.is_empty() {
        String::new()
    } else {
        format!("{vis} ")
    };
    let ne = law.estimates.len();
    let p = robot.params.len();
    let inputs = robot.input_names();
    let gain_field =
        |k: usize| format!("gamma_{}", law.estimates[k].field.trim_end_matches("_hat"));
    let var_name = |v: Var| match v {
        Var::Signal(i) => inputs
            .get(usize::from(i))
            .cloned()
            .unwrap_or_else(|| format!("x{i}")),
        Var::Param(j) => format!("theta[{j}]"),
        Var::Estimate(k) => format!("self.{}", law.estimates[usize::from(k)].field),
        Var::Gain(k) => format!("self.{}", gain_field(usize::from(k))),
        Var::Time => "t".into(),
        other => format!("{other:?}"),
    };
    let g = &robot.graph;
    let body = |roots: &[Id]| -> (String, Vec<String>) {
        let mut pr = Printer::new(g, Style::Rust(crate::model::Real::F64), &var_name);
        let lets = pr.lets(roots, &[]);
        (
            let_lines(&lets),
            roots.iter().map(|&id| pr.expr(id)).collect(),
        )
    };
    let vec_t = format!("::nalgebra::SVector<f64, {n}>");
    let unpack = |names: &[&str]| -> String {
        names
            .iter()
            .map(|v| {
                format!(
                    "let [[{}]] = {v}.data.0;",
                    (1..=n)
                        .map(|i| format!("{v}{i}"))
                        .collect::<Vec<_>>()
                        .join(", ")
                )
            })
            .collect()
    };
    let args = "q: &VEC, dq: &VEC, qd: &VEC, dqd: &VEC, ddqd: &VEC".replace("VEC", &vec_t);
    let all = ["q", "dq", "qd", "dqd", "ddqd"];
    let vector = |items: &[String]| -> String {
        let mut lets = String::new();
        let names: Vec<String> = items
            .iter()
            .enumerate()
            .map(|(k, e)| {
                let _ = write!(lets, "let o{k} = {e}; ");
                format!("o{k}")
            })
            .collect();
        format!(
            "{lets} ::nalgebra::SVector::<f64, {n}>::from([{}])",
            names.join(", ")
        )
    };
    let matrix = |m: &[Vec<Id>]| -> String {
        let roots: Vec<Id> = (0..n)
            .flat_map(|col| (0..n).map(move |row| m[row][col]))
            .collect();
        let (lets, exprs) = body(&roots);
        let cols: Vec<String> = exprs
            .chunks(n)
            .map(|c| format!("[{}]", c.join(", ")))
            .collect();
        format!(
            "{lets} ::nalgebra::SMatrix::<f64, {n}, {n}>::from([{}])",
            cols.join(", ")
        )
    };

    let mut s = String::new();
    for d in &robot.doc {
        let _ = writeln!(s, "#[doc = {d:?}]");
    }
    let _ = writeln!(
        s,
        "#[doc = \"\"]\n#[doc = \" Manipulator controller derived by lipschitz-ac from its spec: paper {}.\"]",
        law.cites
    );
    if matches!(robot.law, RobotLawKind::Smooth(_)) {
        s.push_str("#[doc = \"\"]\n#[doc = \" Y_ε takes ċ(s) ≈ 0 inside the transition band (√3−1)ε/2 < |s_i| < ε: the law needs no\"]\n#[doc = \" acceleration; lac-verify measures what the approximation costs.\"]\n");
    }
    let _ = writeln!(
        s,
        "#[derive(Clone, Copy, Debug, PartialEq)]\n{vis}struct {name} {{"
    );
    for est in &law.estimates {
        let _ = writeln!(s, "#[doc = \" {}\"]\npub {}: f64,", est.doc, est.field);
    }
    for (k, est) in law.estimates.iter().enumerate() {
        let _ = writeln!(
            s,
            "#[doc = \" Adaptation gain of `{}`.\"]\npub {}: f64,",
            est.field,
            gain_field(k)
        );
    }
    s.push_str(&guard_fields(n));
    s.push_str("}\n\n");
    let strs = |xs: Vec<String>| {
        xs.iter()
            .map(|x| format!("{x:?}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let _ = writeln!(s, "impl {name} {{");
    let _ = writeln!(
        s,
        "#[doc = \" The spec this controller was generated from.\"]\npub const SPEC: &'static str = {};",
        crate::emit::raw_string(spec_text)
    );
    let _ = writeln!(
        s,
        "#[doc = \" Number of joints.\"]\npub const JOINTS: usize = {n};"
    );
    let _ = writeln!(
        s,
        "#[doc = \" Field names of the estimates, in the order of [`Self::rates`].\"]\npub const ESTIMATES: [&'static str; {ne}] = [{}];",
        strs(law.estimates.iter().map(|e| e.field.clone()).collect())
    );
    let _ = writeln!(
        s,
        "#[doc = \" Names of a, α, θ, in the order of `theta` arguments.\"]\npub const PARAMS: [&'static str; {p}] = [{}];",
        strs(robot.params.iter().map(|q| q.name.to_string()).collect())
    );
    let truth: Vec<String> = robot
        .truth
        .iter()
        .map(|v| {
            if v.is_finite() {
                format!("{v:?}")
            } else {
                "f64::NAN".into()
            }
        })
        .collect();
    let _ = writeln!(
        s,
        "#[doc = \" The spec's true parameters (`truth`), NaN where not given.\"]\npub const TRUTH: [f64; {p}] = [{}];",
        truth.join(", ")
    );
    let _ = writeln!(
        s,
        "#[doc = \" The spec's initial estimates and gains.\"]\npub const fn new() -> Self {{ Self {{"
    );
    for (k, est) in law.estimates.iter().enumerate() {
        let _ = writeln!(
            s,
            "{}: {:?}, {}: {:?},",
            est.field,
            est.init,
            gain_field(k),
            est.gain
        );
    }
    let _ = writeln!(s, "limit: f64::MAX, tau_held: [0.0; {n}], rejected: 0,");
    s.push_str("} }\n");

    let (lets, exprs) = body(&law.torque);
    let _ = writeln!(
        s,
        "#[doc = \" The torque τ: paper {}.\"]\n#[allow(unused_variables, clippy::manual_clamp)]\npub fn torque(&self, {args}) -> {vec_t} {{ {} {lets} {} }}",
        law.cites,
        unpack(&all),
        vector(&exprs)
    );
    let (lets, exprs) = body(&law.rates);
    let _ = writeln!(
        s,
        "#[doc = \" The update laws, in the order of [`Self::ESTIMATES`].\"]\n#[allow(unused_variables, clippy::manual_clamp)]\npub fn rates(&self, {args}) -> [f64; {ne}] {{ {} {lets} {} }}",
        unpack(&all),
        crate::emit::array(&exprs, "r")
    );
    let mut roots = law.torque.clone();
    roots.extend(&law.rates);
    let (lets, exprs) = body(&roots);
    let fields: Vec<String> = law
        .estimates
        .iter()
        .map(|e| format!("self.{}", e.field))
        .collect();
    let _ = writeln!(
        s,
        "{}\n#[allow(unused_variables, clippy::manual_clamp)]\npub fn step(&mut self, {args}, dt: f64) -> {vec_t} {{ {} {lets} {} }}",
        STEP_DOC,
        unpack(&all),
        guarded_update(n, &exprs, &fields)
    );
    let (lets, exprs) = body(&[law.lyapunov]);
    let _ = writeln!(
        s,
        "#[doc = \" V of the law at the true parameters θ (a, α, θ in [`Self::PARAMS`] order).\"]\n#[allow(unused_variables, clippy::manual_clamp)]\npub fn lyapunov(&self, {args}, theta: &[f64; {p}]) -> f64 {{ {} {lets} {} }}",
        unpack(&all),
        exprs[0]
    );
    let _ = writeln!(
        s,
        "#[doc = \" H(q, a) of the model.\"]\n#[allow(unused_variables, clippy::manual_clamp)]\npub fn inertia(q: &{vec_t}, theta: &[f64; {p}]) -> ::nalgebra::SMatrix<f64, {n}, {n}> {{ {} {} }}",
        unpack(&["q"]),
        matrix(&robot.inertia)
    );
    let _ = writeln!(
        s,
        "#[doc = \" C(q, q̇, a) of the model.\"]\n#[allow(unused_variables, clippy::manual_clamp)]\npub fn coriolis(q: &{vec_t}, dq: &{vec_t}, theta: &[f64; {p}]) -> ::nalgebra::SMatrix<f64, {n}, {n}> {{ {} {} }}",
        unpack(&["q", "dq"]),
        matrix(&robot.coriolis)
    );
    let (lets, exprs) = body(&robot.gravity);
    let _ = writeln!(
        s,
        "#[doc = \" g(q, a) of the model.\"]\n#[allow(unused_variables, clippy::manual_clamp)]\npub fn gravity(q: &{vec_t}, theta: &[f64; {p}]) -> {vec_t} {{ {} {lets} {} }}",
        unpack(&["q"]),
        vector(&exprs)
    );
    let fric: Vec<Id> = (0..n).map(|i| robot.friction[i]).collect();
    let mut roots = fric;
    roots.extend(&law.f_n);
    let (lets, exprs) = body(&roots);
    let total: Vec<String> = (0..n)
        .map(|i| format!("{} + {}", exprs[i], exprs[n + i]))
        .collect();
    let _ = writeln!(
        s,
        "#[doc = \" The joint friction Zα + f_N(x, θ) of the model.\"]\n#[allow(unused_variables, clippy::manual_clamp)]\npub fn friction(q: &{vec_t}, dq: &{vec_t}, theta: &[f64; {p}]) -> {vec_t} {{ {} {lets} {} }}",
        unpack(&["q", "dq"]),
        vector(&total)
    );
    if let Some([qd, dqd, ddqd]) = desired_rates {
        let mut roots = qd.clone();
        roots.extend(&dqd);
        roots.extend(&ddqd);
        let (lets, exprs) = body(&roots);
        let _ = writeln!(
            s,
            "#[doc = \" The spec's desired trajectory q_d(t) with q̇_d and q̈_d (derived symbolically).\"]\npub fn desired(t: f64) -> [{vec_t}; 3] {{ {lets} [{}, {}, {}] }}",
            vector_inline(&exprs[..n], n),
            vector_inline(&exprs[n..2 * n], n),
            vector_inline(&exprs[2 * n..], n)
        );
    }
    s.push_str("}\n\n");
    let _ = writeln!(
        s,
        "impl Default for {name} {{ fn default() -> Self {{ Self::new() }} }}\n"
    );
    s.push_str(&manipulator_impl(c_info(robot, law)));
    s
}

struct Info {
    name: String,
    n: usize,
    p: usize,
    fields: Vec<String>,
    lambda: Vec<f64>,
    kd: Vec<f64>,
    eps: Option<Vec<f64>>,
}

fn c_info(robot: &super::lower::Robot, law: &super::law::RobotLaw) -> Info {
    Info {
        name: robot.name.to_string(),
        n: robot.n,
        p: robot.params.len(),
        fields: law.estimates.iter().map(|e| e.field.clone()).collect(),
        lambda: robot.lambda.clone(),
        kd: robot.kd.clone(),
        eps: match &robot.law {
            RobotLawKind::Smooth(e) => Some(e.clone()),
            _ => None,
        },
    }
}

/// `impl lac_runtime::Manipulator<N>`: the inherent methods with arrays for vectors.
fn manipulator_impl(i: Info) -> String {
    let Info {
        name,
        n,
        p,
        fields,
        lambda,
        kd,
        eps,
    } = i;
    let ne = fields.len();
    let arr = |v: &[f64]| {
        format!(
            "[{}]",
            v.iter()
                .map(|x| format!("{x:?}"))
                .collect::<Vec<_>>()
                .join(", ")
        )
    };
    let eps = eps.map_or("None".to_string(), |e| format!("Some({})", arr(&e)));
    let v = |x: &str| format!("&::nalgebra::SVector::<f64, {n}>::from(*{x})");
    let five = ["q", "dq", "qd", "dqd", "ddqd"].map(v).join(", ");
    let a = format!("[f64; {n}]");
    let args = format!("q: &{a}, dq: &{a}, qd: &{a}, dqd: &{a}, ddqd: &{a}");
    let rows = |m: &str| {
        format!(
            "{{ let m = {m}; ::core::array::from_fn(|r| ::core::array::from_fn(|c| m[(r, c)])) }}"
        )
    };
    let get: Vec<String> = fields.iter().map(|f| format!("self.{f}")).collect();
    let set: String = fields
        .iter()
        .enumerate()
        .map(|(k, f)| format!("self.{f} = v[{k}];"))
        .collect();
    format!(
        "impl ::lac_runtime::Manipulator<{n}> for {name} {{
        type Params = [f64; {p}];
        type Estimates = [f64; {ne}];
        const SPEC: &'static str = Self::SPEC;
        const LAMBDA: [f64; {n}] = {};
        const KD: [f64; {n}] = {};
        const EPS: Option<[f64; {n}]> = {eps};
        fn torque(&self, {args}) -> {a} {{ {name}::torque(self, {five}).data.0[0] }}
        fn rates(&self, {args}) -> [f64; {ne}] {{ {name}::rates(self, {five}) }}
        fn step(&mut self, {args}, dt: f64) -> {a} {{ {name}::step(self, {five}, dt).data.0[0] }}
        fn lyapunov(&self, {args}, theta: &[f64; {p}]) -> f64 {{ {name}::lyapunov(self, {five}, theta) }}
        fn inertia(q: &{a}, theta: &[f64; {p}]) -> [{a}; {n}] {}
        fn coriolis(q: &{a}, dq: &{a}, theta: &[f64; {p}]) -> [{a}; {n}] {}
        fn gravity(q: &{a}, theta: &[f64; {p}]) -> {a} {{ {name}::gravity({}, theta).data.0[0] }}
        fn friction(q: &{a}, dq: &{a}, theta: &[f64; {p}]) -> {a} {{ {name}::friction({}, {}, theta).data.0[0] }}
        fn estimates(&self) -> [f64; {ne}] {{ [{}] }}
        fn set_estimates(&mut self, v: &[f64; {ne}]) {{ {set} }}
        fn rejected(&self) -> u32 {{ self.rejected }}
        }}\n",
        arr(&lambda),
        arr(&kd),
        rows(&format!("{name}::inertia({}, theta)", v("q"))),
        rows(&format!("{name}::coriolis({}, {}, theta)", v("q"), v("dq"))),
        v("q"),
        v("q"),
        v("dq"),
        get.join(", "),
    )
}

/// The doc of the emitted `step`.
const STEP_DOC: &str = "#[doc = \" One sample: τ now, then the estimates over `dt` (forward Euler).\"]
#[doc = \"\"]
#[doc = \" A sample is rejected when some τ_i or a new estimate is not finite (a NaN or infinite\"]
#[doc = \" measurement, or one whose squares overflow): the estimates are kept, [`Self::rejected`]\"]
#[doc = \" counts it, and the last accepted τ is returned, so the actuators hold their command as\"]
#[doc = \" over a missed sample. Otherwise each τ_i is saturated and the estimates are projected\"]
#[doc = \" to ±[`Self::limit`].\"]";

/// The fields of the bad-sample guard of `step`: the plausibility limit, the held τ and the
/// count of rejected samples.
fn guard_fields(n: usize) -> String {
    format!(
        "#[doc = \" Largest |τ_i| and |estimate|: `step` saturates each τ_i to ±limit and projects the\"]
        #[doc = \" estimates into [−limit, limit]. `f64::MAX` by default (nothing clamped); set it to\"]
        #[doc = \" the actuators' range, and above the parameters the arm can plausibly have.\"]\npub limit: f64,
        #[doc = \" The last τ `step` accepted (0 before the first): what it returns for a rejected sample.\"]\npub tau_held: [f64; {n}],
        #[doc = \" How many samples `step` has rejected (saturating).\"]\npub rejected: u32,\n"
    )
}

/// The end of `step`, after the shared `let`s: τ (`exprs[..n]`) and the new estimates
/// (`fields` plus `dt` times `exprs[n..]`) checked and clamped by `lac_runtime::guard_all`,
/// stored only if all are finite; otherwise the sample is counted and the held τ returned.
fn guarded_update(n: usize, exprs: &[String], fields: &[String]) -> String {
    let news: Vec<String> = fields
        .iter()
        .zip(&exprs[n..])
        .map(|(f, r)| format!("{{ {f} + dt * ({r}) }}"))
        .collect();
    // Each element in braces, as in `vector_inline`: a bare `a\n - b` element reads to clippy
    // as a missing comma in the proc macro's expansion.
    let taus: Vec<String> = exprs[..n].iter().map(|e| format!("{{ {e} }}")).collect();
    format!(
        "let mut tau = [{}];
        let mut next = [{}];
        if !::lac_runtime::guard_all(self.limit, &mut tau, &mut next) {{
            self.rejected = self.rejected.saturating_add(1);
            return ::nalgebra::SVector::<f64, {n}>::from(self.tau_held);
        }}
        [{}] = next;
        self.tau_held = tau;
        ::nalgebra::SVector::<f64, {n}>::from(tau)",
        taus.join(", "),
        news.join(", "),
        fields.join(", ")
    )
}

fn vector_inline(items: &[String], n: usize) -> String {
    format!(
        "::nalgebra::SVector::<f64, {n}>::from([{}])",
        items
            .iter()
            .map(|e| format!("{{ {e} }}"))
            .collect::<Vec<_>>()
            .join(", ")
    )
}

/// q_d, q̇_d, q̈_d per joint when the spec gives a desired trajectory.
fn desired_derivatives(c: &mut CompiledRobot) -> Option<[Vec<Id>; 3]> {
    let r = &mut c.robot;
    if r.desired.iter().all(|&d| r.graph.as_const(d) == Some(0.0)) {
        return None;
    }
    let d0 = r.desired.clone();
    let d1: Vec<Id> = d0
        .iter()
        .map(|&d| derivative(&mut r.graph, d, Var::Time).ok())
        .collect::<Option<_>>()?;
    let d2: Vec<Id> = d1
        .iter()
        .map(|&d| derivative(&mut r.graph, d, Var::Time).ok())
        .collect::<Option<_>>()?;
    Some([d0, d1, d2])
}

/// Generates a robot spec's controller, formatted, with the generated-file header.
pub fn generate_str(file: &str, source: &str) -> Result<crate::Generated, crate::Diagnostics> {
    let mut c = super::compile_str(file, source)?;
    let body = emit(&mut c, source.trim());
    let code = crate::finish(file, source, &body)?;
    let law = law_text(&c);
    Ok(crate::Generated {
        code,
        law,
        name: c.robot.name.to_string(),
    })
}

/// The derived structure in readable math: the regressor Y (in q, q̇, q̇_r, q̈_r), Z and the
/// friction weights w_i, as `lipgen generate` prints them.
pub fn law_text(c: &CompiledRobot) -> String {
    let r = &c.robot;
    let n = r.n;
    let names = |v: Var| match v {
        Var::Signal(i) => {
            let (k, j) = (usize::from(i) / n, usize::from(i) % n + 1);
            match k {
                0 => format!("q{j}"),
                1 => format!("q̇{j}"),
                5 => format!("q̇r{j}"),
                6 => format!("q̈r{j}"),
                _ => format!("x{i}"),
            }
        }
        Var::Param(j) => r.params[usize::from(j)].name.to_string(),
        other => format!("{other:?}"),
    };
    let pr = Printer::new(&r.graph, Style::Math, &names);
    let row = |ids: &[Id]| {
        ids.iter()
            .map(|&id| pr.expr(id))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let mut s = format!(
        "robot `{}` ({n} joints), paper {}: {} estimates\n",
        r.name,
        c.law.cites,
        c.law.estimates.len()
    );
    let a: Vec<String> = r.params[..r.n_a]
        .iter()
        .map(|p| p.name.to_string())
        .collect();
    let _ = writeln!(s, "Y = ∂(H·q̈r + C·q̇r + g)/∂({}):", a.join(", "));
    for y in &r.regressor {
        let _ = writeln!(s, "  [{}]", row(y));
    }
    if r.n_alpha > 0 {
        let _ = writeln!(s, "Z = ∂(Zα)/∂α:");
        for z in &r.z {
            let _ = writeln!(s, "  [{}]", row(z));
        }
    }
    for (i, w) in c.law.weights.iter().enumerate() {
        if let Some((w1, w2)) = w {
            let _ = writeln!(s, "w{} = [{}, {}]", i + 1, pr.expr(*w1), pr.expr(*w2));
        }
    }
    s
}
