//! Emitting a robot controller: nalgebra fixed-size vectors in and out, every component
//! computed from the IR with shared subexpressions, `no_std`, no allocation, no indexing that
//! could panic (inputs are destructured from their array storage).
//!
//! The items are a controller's ([`crate::emit::rust`]) with vectors, and share its helpers: the
//! struct (`RobotEmitter::struct_item`), `impl Name` (`RobotEmitter::inherent_impl`) with one
//! method per expression of the law and the model, `Default`, and `lac_runtime::Manipulator`
//! (`RobotEmitter::manipulator_impl`).

use std::fmt::Write;

use crate::emit::rust::{
    array, default_impl, doc_attrs, estimate_accessors, estimate_api, estimate_fields,
    estimates_const, impl_block, names_const, new_fn, print_roots, self_fields, spec_const,
    struct_head,
};
use crate::ir::print::{Printer, Style};
use crate::ir::{Id, Var};
use crate::model::{EstimatorKind, Real};

use super::CompiledRobot;
use super::law::RobotLaw;
use super::lower::{Robot, RobotLawKind};
use super::tuning::{Tuning, knob_doc, knobs};

/// The controller's items as Rust source (not formatted), or the error at the robot's name when
/// the code could not compile: a constant beyond f64 that the law made of the spec's numbers
/// (such as a friction weight L·ℓ of a `nonlinear` term).
pub fn emit(c: &CompiledRobot, spec_text: &str) -> Result<String, syn::Error> {
    check_constants(c)?;
    let cx = RobotEmitter::new(&c.robot, &c.law);
    let mut s = cx.struct_item();
    s.push_str(&cx.inherent_impl(spec_text, desired(&c.robot)));
    s.push_str(&default_impl(&cx.name));
    s.push_str(&cx.manipulator_impl());
    Ok(s)
}

/// Every constant the emitted code holds must be finite. The spec's own numbers are checked at
/// their token when lowered, and so are ε and q_d(t) with its derivatives; this catches what the
/// law makes of the rest.
fn check_constants(c: &CompiledRobot) -> Result<(), syn::Error> {
    let (robot, law) = (&c.robot, &c.law);
    let flat = |m: &[Vec<Id>]| m.concat();
    let mut model = [flat(&robot.inertia), flat(&robot.coriolis)].concat();
    model.extend(robot.gravity.iter().chain(&robot.friction).chain(&law.f_n));
    let weights = law.weights.iter().flatten().flat_map(|&(w1, w2)| [w1, w2]);
    let emitted = [
        ("the friction weights (eq. 70)", weights.collect()),
        ("the torque τ", law.torque.clone()),
        ("the update laws", law.rates.clone()),
        ("V", vec![law.lyapunov]),
        ("the model H, C, g and the friction", model),
        ("the desired trajectory", robot.desired.concat()),
    ];
    for (what, roots) in emitted {
        if let Some(shown) = super::unfit_constant(&robot.graph, &roots) {
            return Err(syn::Error::new(
                robot.name.span(),
                format!(
                    "a derived constant overflows f64: {what} would hold {shown}, which emitted code cannot; the spec's numbers, and what the law makes of them (such as the friction weights L·ℓ of a `nonlinear` term), must stay within ±1.7976931348623157e308 (f64::MAX)"
                ),
            ));
        }
    }
    Ok(())
}

/// Every method's inputs, in argument order.
const INPUTS: [&str; 5] = ["q", "dq", "qd", "dqd", "ddqd"];

/// A robot's law on its way to Rust: the names and types everything is printed with.
struct RobotEmitter<'a> {
    robot: &'a Robot,
    law: &'a RobotLaw,
    /// The number of joints.
    n: usize,
    /// The struct's name.
    name: String,
    /// `::nalgebra::SVector<f64, n>`.
    vec_t: String,
    /// The inputs' components (`q1`, …, `ddqdn`), in Signal order.
    inputs: Vec<String>,
    /// The gain fields, one per estimate.
    gains: Vec<String>,
}

impl<'a> RobotEmitter<'a> {
    fn new(robot: &'a Robot, law: &'a RobotLaw) -> Self {
        RobotEmitter {
            robot,
            law,
            n: robot.n,
            name: robot.name.to_string(),
            vec_t: format!("::nalgebra::SVector<f64, {}>", robot.n),
            inputs: robot.input_names(),
            gains: law.estimates.iter().map(|e| gain_name(&e.field)).collect(),
        }
    }

    /// How the emitted code names a variable of the graph.
    fn var_name(&self, v: Var) -> String {
        match v {
            Var::Signal(i) => self
                .inputs
                .get(usize::from(i))
                .cloned()
                .unwrap_or_else(|| format!("x{i}")),
            Var::Param(j) => format!("theta[{j}]"),
            Var::Estimate(k) => format!("self.{}", self.law.estimates[usize::from(k)].field),
            Var::Gain(k) => format!("self.{}", self.gains[usize::from(k)]),
            Var::Time => "t".into(),
            Var::Knob(k, i) => format!("self.{}[{i}]", k.field()),
            other => format!("{other:?}"),
        }
    }

    /// Whether the law reads Λ, K_D and ε from fields (not fixed tuning).
    fn knob_fields(&self) -> bool {
        self.law.tuning == Tuning::Fields
    }

    /// The fields Λ, K_D and ε of a law that reads them ([`Self::knob_fields`]), each an array
    /// over the joints.
    fn knob_field_decls(&self) -> String {
        if !self.knob_fields() {
            return String::new();
        }
        knobs(self.robot)
            .into_iter()
            .map(|(k, _)| {
                format!(
                    "#[doc = \" {}: [`Self::new`] sets the spec's, the law reads it at every call.\"]\npub {}: [f64; {}],\n",
                    knob_doc(k, false),
                    k.field(),
                    self.n
                )
            })
            .collect()
    }

    /// `new()`'s initializers of [`Self::knob_field_decls`]: the spec's values.
    fn knob_field_inits(&self) -> String {
        if !self.knob_fields() {
            return String::new();
        }
        knobs(self.robot)
            .into_iter()
            .map(|(k, v)| {
                let xs: Vec<String> = v.iter().map(|x| format!("{x:?}")).collect();
                format!("{}: [{}], ", k.field(), xs.join(", "))
            })
            .collect()
    }

    /// Prints roots: the `let`s they share and one expression per root.
    fn body(&self, roots: &[Id]) -> (String, Vec<String>) {
        let var_name = |v| self.var_name(v);
        print_roots(&self.robot.graph, Real::F64, &var_name, roots, &[])
    }

    /// Destructures each named input vector into its components (`let [[q1, q2]] = q.data.0;`).
    fn unpack(&self, names: &[&str]) -> String {
        names
            .iter()
            .map(|v| {
                format!(
                    "let [[{}]] = {v}.data.0;",
                    (1..=self.n)
                        .map(|i| format!("{v}{i}"))
                        .collect::<Vec<_>>()
                        .join(", ")
                )
            })
            .collect()
    }

    /// A vector of expressions, each bound to a `let` first.
    fn vector(&self, items: &[String]) -> String {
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
            "{lets} ::nalgebra::SVector::<f64, {}>::from([{}])",
            self.n,
            names.join(", ")
        )
    }

    /// An n×n matrix of the model (row-major in `m`), printed column by column as nalgebra
    /// stores it.
    fn matrix(&self, m: &[Vec<Id>]) -> String {
        let n = self.n;
        let roots: Vec<Id> = (0..n)
            .flat_map(|col| (0..n).map(move |row| m[row][col]))
            .collect();
        let (mut lets, exprs) = self.body(&roots);
        // Each entry bound to a `let` first, as in `vector`: a bare `a\n - b` entry reads to
        // clippy as a missing comma in the proc macro's expansion.
        let names: Vec<String> = exprs
            .iter()
            .enumerate()
            .map(|(k, e)| {
                let _ = write!(lets, "let m{k} = {e}; ");
                format!("m{k}")
            })
            .collect();
        let cols: Vec<String> = names
            .chunks(n)
            .map(|c| format!("[{}]", c.join(", ")))
            .collect();
        format!(
            "{lets} ::nalgebra::SMatrix::<f64, {n}, {n}>::from([{}])",
            cols.join(", ")
        )
    }

    /// The struct: the spec's docs and the law's equations above a field per estimate, its
    /// gain and the fields of `step`'s guard.
    fn struct_item(&self) -> String {
        let (robot, law) = (self.robot, self.law);
        let mut s = doc_attrs(&robot.doc);
        let _ = writeln!(
            s,
            "#[doc = \"\"]\n#[doc = \" Manipulator controller derived by lipschitz-ac from its spec: paper {}.\"]",
            law.cites
        );
        match robot.law {
            RobotLawKind::Smooth(_) => s.push_str("#[doc = \"\"]\n#[doc = \" Y_ε takes ċ(s) ≈ 0 inside the transition band (√3−1)ε/2 < |s_i| < ε: the law needs no\"]\n#[doc = \" acceleration; lac-verify measures what the approximation costs.\"]\n"),
            RobotLawKind::Layer(_) => s.push_str("#[doc = \"\"]\n#[doc = \" s̄ = s − u with a state u_i per joint, u̇ = γ(s − u) − γ_h·z(u), and Y at (q̇_r + u, q̈_r + u̇):\"]\n#[doc = \" V = ½s̄ᵀHs̄ + Σ k_i·u_i²/(2γ_i) + ½ãᵀΓ⁻¹ã has V' ≤ −s̄ᵀK_D s̄ everywhere, with no acceleration.\"]\n"),
            _ => {}
        }
        s.push_str(&struct_head(&robot.vis, &self.name));
        s.push_str(&estimate_fields(
            &law.estimates,
            &self.gains,
            "Adaptation gain of",
            "f64",
        ));
        s.push_str(&self.knob_field_decls());
        s.push_str(&guard_fields(self.n));
        s.push_str("}\n\n");
        s
    }

    /// `impl Name`: the constants, `new`, the law's methods (τ, the rates, `step`, V), the
    /// model's (H, C, g, the friction) and, when the spec gives q_d(t), `desired`.
    fn inherent_impl(&self, spec_text: &str, desired: Option<[Vec<Id>; 3]>) -> String {
        let mut items = vec![
            self.consts(spec_text),
            self.new_fn(),
            self.torque_fn(),
            self.rates_fn(),
            self.step_fn(),
            self.sliding_fn(),
            self.lyapunov_fn(),
            self.inertia_fn(),
            self.coriolis_fn(),
            self.gravity_fn(),
            self.bias_fn(),
            self.friction_fn(),
        ];
        items.extend(desired.map(|desired| self.desired_fn(desired)));
        impl_block(&self.name, &items)
    }

    /// SPEC, the number of joints, the names of the estimates and parameters, and the spec's
    /// true parameters.
    fn consts(&self, spec_text: &str) -> String {
        let robot = self.robot;
        let mut s = spec_const("The spec this controller was generated from.", spec_text);
        let _ = writeln!(
            s,
            "#[doc = \" Number of joints.\"]\npub const JOINTS: usize = {};",
            self.n
        );
        s.push_str(&estimates_const(&self.law.estimates));
        s.push_str(&estimate_api(&self.law.estimates, "f64"));
        s.push_str(&names_const(
            "Names of a, α, θ, in the order of `theta` arguments.",
            "PARAMS",
            robot.params.iter().map(|q| q.name.to_string()),
        ));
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
            "#[doc = \" The spec's true parameters (`truth`), NaN where not given.\"]\npub const TRUTH: [f64; {}] = [{}];",
            robot.params.len(),
            truth.join(", ")
        );
        s
    }

    /// `new()`: the spec's initial estimates and gains, and the guard with nothing clamped and
    /// nothing held.
    fn new_fn(&self) -> String {
        let [lo, hi] = joint_ranges(self.robot).map(|ends| {
            ends.iter()
                .map(|&x| rust_f64(x))
                .collect::<Vec<_>>()
                .join(", ")
        });
        let rest = format!(
            "{}tau_min: [{lo}], tau_max: [{hi}], guard: f64::MAX, tau_held: [0.0; {}], rejected: 0,\n",
            self.knob_field_inits(),
            self.n
        );
        let doc = if self.knob_fields() {
            "The spec's initial estimates, gains, Λ, K_D and ε."
        } else {
            "The spec's initial estimates and gains."
        };
        new_fn(
            doc,
            &self.law.estimates,
            &self.gains,
            &|x| format!("{x:?}"),
            &rest,
        )
    }

    /// A method of the vectors `inputs` (unpacked first), with the attributes `doc`.
    fn method(&self, doc: &str, signature: &str, inputs: &[&str], body: &str) -> String {
        format!(
            "{doc}\n#[allow(unused_variables, clippy::manual_clamp)]\npub fn {signature} {{ {} {body} }}\n",
            self.unpack(inputs)
        )
    }

    /// The arguments of the law's methods: q, q̇ and the desired q_d, q̇_d, q̈_d.
    fn law_args(&self) -> String {
        "q: &VEC, dq: &VEC, qd: &VEC, dqd: &VEC, ddqd: &VEC".replace("VEC", &self.vec_t)
    }

    /// `torque`: τ of the law.
    fn torque_fn(&self) -> String {
        let (lets, exprs) = self.body(&self.law.torque);
        self.method(
            &format!("#[doc = \" The torque τ: paper {}.\"]", self.law.cites),
            &format!("torque(&self, {}) -> {}", self.law_args(), self.vec_t),
            &INPUTS,
            &format!("{lets} {}", self.vector(&exprs)),
        )
    }

    /// `rates`: the update laws of the estimates.
    fn rates_fn(&self) -> String {
        let (lets, exprs) = self.body(&self.law.rates);
        self.method(
            "#[doc = \" The update laws, in the order of [`Self::ESTIMATES`].\"]",
            &format!(
                "rates(&self, {}) -> [f64; {}]",
                self.law_args(),
                self.law.estimates.len()
            ),
            &INPUTS,
            &format!("{lets} {}", array(&exprs, "r")),
        )
    }

    /// `step`: τ and the rates from one body of `let`s, then [`guarded_update`].
    fn step_fn(&self) -> String {
        let law = self.law;
        let mut roots = law.torque.clone();
        roots.extend(&law.rates);
        let (lets, exprs) = self.body(&roots);
        let fields = self_fields(&law.estimates);
        let mut doc = format!(
            "{STEP_DOC}\n#[doc = \"\"]\n#[doc = \" Each τ_i is first clipped to its joint's range [[`Self::tau_min`], [`Self::tau_max`]] (the spec's \
             `limit tau`, else each URDF joint's `effort`, else unbounded), and on a sample where any is clipped \
             the estimates are held (anti-windup).\"]"
        );
        let project = projection(&law.projection);
        if !project.is_empty() {
            doc.push_str("\n#[doc = \"\"]\n#[doc = \" Each estimate whose parameters have declared ranges is then projected into the box its \
                 target lies in (the update's projection: V' with it is at most V' without).\"]");
        }
        // `#[inline]`, as a controller's `step`: a control loop that calls it can keep the
        // estimates in registers across samples.
        doc.push_str("\n#[inline]");
        self.method(
            &doc,
            &format!(
                "step(&mut self, {}, dt: f64) -> {}",
                self.law_args(),
                self.vec_t
            ),
            &INPUTS,
            &format!(
                "{lets} {}",
                guarded_update(self.n, &exprs, &fields, &project)
            ),
        )
    }

    /// `sliding`: s and the s̄ the law adapts with.
    fn sliding_fn(&self) -> String {
        let roots: Vec<Id> = self.law.s.iter().chain(&self.law.s_bar).copied().collect();
        let (lets, exprs) = self.body(&roots);
        let n = self.n;
        self.method(
            "#[doc = \" s = q̃' + Λq̃ (eq. 66) and the s̄ the law adapts with (s, s_ε of eq. 78, or s − u for the layer).\"]",
            &format!("sliding(&self, {}) -> [{}; 2]", self.law_args(), self.vec_t),
            &INPUTS,
            &format!(
                "{lets} [{{ {} }}, {{ {} }}]",
                self.vector(&exprs[..n]),
                self.vector(&exprs[n..])
            ),
        )
    }

    /// `lyapunov`: V of the law at the true parameters.
    fn lyapunov_fn(&self) -> String {
        let (lets, exprs) = self.body(&[self.law.lyapunov]);
        self.method(
            "#[doc = \" V of the law at the true parameters θ (a, α, θ in [`Self::PARAMS`] order).\"]",
            &format!(
                "lyapunov(&self, {}, theta: &[f64; {}]) -> f64",
                self.law_args(),
                self.robot.params.len()
            ),
            &INPUTS,
            &format!("{lets} {}", exprs[0]),
        )
    }

    /// `inertia`: H(q, a).
    fn inertia_fn(&self) -> String {
        let (v, p, n) = (&self.vec_t, self.robot.params.len(), self.n);
        self.method(
            "#[doc = \" H(q, a) of the model.\"]",
            &format!("inertia(q: &{v}, theta: &[f64; {p}]) -> ::nalgebra::SMatrix<f64, {n}, {n}>"),
            &["q"],
            &self.matrix(&self.robot.inertia),
        )
    }

    /// `coriolis`: C(q, q̇, a).
    fn coriolis_fn(&self) -> String {
        let (v, p, n) = (&self.vec_t, self.robot.params.len(), self.n);
        self.method(
            "#[doc = \" C(q, q̇, a) of the model.\"]",
            &format!(
                "coriolis(q: &{v}, dq: &{v}, theta: &[f64; {p}]) -> ::nalgebra::SMatrix<f64, {n}, {n}>"
            ),
            &["q", "dq"],
            &self.matrix(&self.robot.coriolis),
        )
    }

    /// `gravity`: g(q, a).
    fn gravity_fn(&self) -> String {
        let (v, p) = (&self.vec_t, self.robot.params.len());
        let (lets, exprs) = self.body(&self.robot.gravity);
        self.method(
            "#[doc = \" g(q, a) of the model.\"]",
            &format!("gravity(q: &{v}, theta: &[f64; {p}]) -> {v}"),
            &["q"],
            &format!("{lets} {}", self.vector(&exprs)),
        )
    }

    /// `bias`: C(q, q̇, a)·q̇ + g(q, a), from the model's own `coriolis` and `gravity` (the C
    /// prints the same entries, [`super::bias`]).
    fn bias_fn(&self) -> String {
        let (v, p) = (&self.vec_t, self.robot.params.len());
        format!(
            "#[doc = \" The bias torque C(q, q̇, a)·q̇ + g(q, a) of the model (the C's `bias`).\"]\npub fn bias(q: &{v}, dq: &{v}, theta: &[f64; {p}]) -> {v} {{ Self::coriolis(q, dq, theta) * dq + Self::gravity(q, theta) }}\n"
        )
    }

    /// `friction`: Zα + f_N(x, θ) per joint.
    fn friction_fn(&self) -> String {
        let (v, p, n) = (&self.vec_t, self.robot.params.len(), self.n);
        let mut roots: Vec<Id> = self.robot.friction[..n].to_vec();
        roots.extend(&self.law.f_n);
        let (lets, exprs) = self.body(&roots);
        let total: Vec<String> = (0..n)
            .map(|i| format!("{} + {}", exprs[i], exprs[n + i]))
            .collect();
        self.method(
            "#[doc = \" The joint friction Zα + f_N(x, θ) of the model.\"]",
            &format!("friction(q: &{v}, dq: &{v}, theta: &[f64; {p}]) -> {v}"),
            &["q", "dq"],
            &format!("{lets} {}", self.vector(&total)),
        )
    }

    /// `desired`: the spec's q_d(t) with q̇_d and q̈_d ([`desired_derivatives`]).
    fn desired_fn(&self, [qd, dqd, ddqd]: [Vec<Id>; 3]) -> String {
        let n = self.n;
        let mut roots = qd;
        roots.extend(&dqd);
        roots.extend(&ddqd);
        let (lets, exprs) = self.body(&roots);
        format!(
            "#[doc = \" The spec's desired trajectory q_d(t) with q̇_d and q̈_d (derived symbolically).\"]\npub fn desired(t: f64) -> [{}; 3] {{ {lets} [{}, {}, {}] }}\n",
            self.vec_t,
            vector_inline(&exprs[..n], n),
            vector_inline(&exprs[n..2 * n], n),
            vector_inline(&exprs[2 * n..], n)
        )
    }

    /// `impl lac_runtime::Manipulator<N>`: the inherent methods with arrays for vectors.
    fn manipulator_impl(&self) -> String {
        let (robot, name, n) = (self.robot, &self.name, self.n);
        let p = robot.params.len();
        let ne = self.law.estimates.len();
        let arr = |v: &[f64]| {
            let xs: Vec<String> = v.iter().map(|x| format!("{x:?}")).collect();
            format!("[{}]", xs.join(", "))
        };
        let eps = match robot.law.eps() {
            Some(e) => format!("Some({})", arr(e)),
            None => "None".to_string(),
        };
        let layer = matches!(robot.law, RobotLawKind::Layer(_));
        // `startup T;`: the blend's duration; without the item the trait's 0 (no blend).
        let startup = robot
            .startup
            .map(|t| format!("const STARTUP: f64 = {t:?};\n        "))
            .unwrap_or_default();
        let v = |x: &str| format!("&::nalgebra::SVector::<f64, {n}>::from(*{x})");
        let five = INPUTS.map(v).join(", ");
        let a = format!("[f64; {n}]");
        let args = format!("q: &{a}, dq: &{a}, qd: &{a}, dqd: &{a}, ddqd: &{a}");
        let rows = |m: &str| {
            format!(
                "{{ let m = {m}; ::core::array::from_fn(|r| ::core::array::from_fn(|c| m[(r, c)])) }}"
            )
        };
        let accessors = estimate_accessors(name, "f64", ne);
        format!(
            "impl ::lac_runtime::Manipulator<{n}> for {name} {{
        type Params = [f64; {p}];
        type Estimates = [f64; {ne}];
        const SPEC: &'static str = Self::SPEC;
        const LAMBDA: [f64; {n}] = {};
        const KD: [f64; {n}] = {};
        const EPS: Option<[f64; {n}]> = {eps};
        const LAYER: bool = {layer};
        {startup}fn torque(&self, {args}) -> {a} {{ {name}::torque(self, {five}).data.0[0] }}
        fn rates(&self, {args}) -> [f64; {ne}] {{ {name}::rates(self, {five}) }}
        fn step(&mut self, {args}, dt: f64) -> {a} {{ {name}::step(self, {five}, dt).data.0[0] }}
        fn lyapunov(&self, {args}, theta: &[f64; {p}]) -> f64 {{ {name}::lyapunov(self, {five}, theta) }}
        fn sliding(&self, {args}) -> [{a}; 2] {{ {name}::sliding(self, {five}).map(|v| v.data.0[0]) }}
        fn inertia(q: &{a}, theta: &[f64; {p}]) -> [{a}; {n}] {}
        fn coriolis(q: &{a}, dq: &{a}, theta: &[f64; {p}]) -> [{a}; {n}] {}
        fn gravity(q: &{a}, theta: &[f64; {p}]) -> {a} {{ {name}::gravity({}, theta).data.0[0] }}
        fn friction(q: &{a}, dq: &{a}, theta: &[f64; {p}]) -> {a} {{ {name}::friction({}, {}, theta).data.0[0] }}
        {accessors}fn rejected(&self) -> u32 {{ self.rejected }}
        }}\n",
            arr(&robot.lambda),
            arr(&robot.kd),
            rows(&format!("{name}::inertia({}, theta)", v("q"))),
            rows(&format!("{name}::coriolis({}, {}, theta)", v("q"), v("dq"))),
            v("q"),
            v("q"),
            v("dq"),
        )
    }
}

/// The gain field of an estimate field: `gamma_` and the field without its trailing `_hat`s
/// (a controller's [`crate::emit::rust`] strips one).
pub(super) fn gain_name(field: &str) -> String {
    format!("gamma_{}", field.trim_end_matches("_hat"))
}

/// The doc of the emitted `step`.
const STEP_DOC: &str = "#[doc = \" One sample: τ now, then the estimates over `dt` (forward Euler).\"]
#[doc = \"\"]
#[doc = \" A sample is rejected when some τ_i or a new estimate is not finite (a NaN or infinite\"]
#[doc = \" measurement, or one whose squares overflow): the estimates are kept, [`Self::rejected`]\"]
#[doc = \" counts it, and the last accepted τ is returned, so the actuators hold their command as\"]
#[doc = \" over a missed sample. Otherwise each τ_i is saturated to ±[`Self::guard`], and each\"]
#[doc = \" estimate is projected into its box, an end the box does not have being ±[`Self::guard`].\"]";

/// The fields of the bad-sample guard of `step`: the plausibility guard, the held τ and the
/// count of rejected samples.
fn guard_fields(n: usize) -> String {
    format!(
        "#[doc = \" Lower end of each joint's torque range: `step` clips τ_i to [tau_min_i, tau_max_i] and holds\"]
        #[doc = \" the estimates on a sample it clips (the spec's `limit tau`, else the URDF's `effort`, else −∞).\"]\npub tau_min: [f64; {n}],
        #[doc = \" Upper end of each joint's torque range (see [`Self::tau_min`]; +∞ when none is given).\"]\npub tau_max: [f64; {n}],
        #[doc = \" The plausibility guard: `step` saturates each τ_i to ±guard, and an estimate whose box\"]
        #[doc = \" has no upper (lower) end stays at most guard (at least −guard); a box's own ends are\"]
        #[doc = \" kept. `f64::MAX` by default (nothing clamped); set it above any τ_i the actuators\"]
        #[doc = \" should get and any parameter the arm can plausibly have.\"]\npub guard: f64,
        #[doc = \" The last τ `step` accepted (0 before the first): what it returns for a rejected sample.\"]\npub tau_held: [f64; {n}],
        #[doc = \" How many samples `step` has rejected (saturating).\"]\npub rejected: u32,\n"
    )
}

/// The end of `step`, after the shared `let`s: τ (`exprs[..n]`) and the new estimates
/// (`fields` plus `dt` times `exprs[n..]`) checked by `lac_runtime::guard_all` (τ saturated),
/// stored only if all are finite; otherwise the sample is counted and the held τ returned.
/// Each τ_i is first clipped to its joint's range (the fields `tau_min`, `tau_max`), and on a
/// sample where any is clipped the estimates are held (anti-windup: the law's V argument
/// assumes τ is applied).
fn guarded_update(n: usize, exprs: &[String], fields: &[String], project: &str) -> String {
    let news: Vec<String> = fields
        .iter()
        .zip(&exprs[n..])
        .map(|(f, r)| format!("{{ {f} + dt * ({r}) }}"))
        .collect();
    // Each element in braces, as in `vector_inline`: a bare `a\n - b` element reads to clippy
    // as a missing comma in the proc macro's expansion.
    let taus: Vec<String> = exprs[..n].iter().map(|e| format!("{{ {e} }}")).collect();
    // One statement per joint: every τ_i is clipped, whichever clipped first.
    let clips: String = (0..n)
        .map(|i| {
            format!(
                "clipped |= ::lac_runtime::clip(&mut tau[{i}], self.tau_min[{i}], self.tau_max[{i}]);"
            )
        })
        .collect();
    let clip = format!("let mut clipped = false; {clips}");
    // The new estimates computed whatever the clip, then replaced on a clipped sample: the
    // arithmetic stays straight-line and the rare path is one copy.
    let hold = format!("if clipped {{ next = [{}]; }}", fields.join(", "));
    format!(
        "let mut tau = [{}];
        {clip}
        let mut next = [{}];
        {hold}
        if !::lac_runtime::guard_all(self.guard, &mut tau, &next) {{
            self.rejected = self.rejected.saturating_add(1);
            return ::nalgebra::SVector::<f64, {n}>::from(self.tau_held);
        }}
        {project}[{}] = next;
        self.tau_held = tau;
        ::nalgebra::SVector::<f64, {n}>::from(tau)",
        taus.join(", "),
        news.join(", "),
        fields.join(", ")
    )
}

/// Each joint's torque range, the lower ends then the upper: the spec's `limit tau` (or the
/// URDF's `effort`), else ±∞. What `new()` and `_init` set `tau_min` and `tau_max` to.
pub(super) fn joint_ranges(robot: &Robot) -> [Vec<f64>; 2] {
    match &robot.limits {
        Some(limits) => [
            limits.iter().map(|l| l.0).collect(),
            limits.iter().map(|l| l.1).collect(),
        ],
        None => [
            vec![f64::NEG_INFINITY; robot.n],
            vec![f64::INFINITY; robot.n],
        ],
    }
}

/// An f64 as Rust source: `f64::INFINITY` and `f64::NEG_INFINITY` for the infinities.
fn rust_f64(x: f64) -> String {
    match x {
        f64::INFINITY => "f64::INFINITY".into(),
        f64::NEG_INFINITY => "f64::NEG_INFINITY".into(),
        _ => format!("{x:?}"),
    }
}

/// The projection of each new estimate `next[k]` into its box, a clamp per finite end (the ends
/// are f64 already, rounded outward, and print exactly), ±guard where the box has none.
fn projection(boxes: &[(Option<f64>, Option<f64>)]) -> String {
    let ends = crate::emit::rust::box_ends(boxes, ["-self.guard", "self.guard"], |v, _| {
        format!("{v:?}")
    });
    ends.iter()
        .map(|(k, l, h)| format!("next[{k}] = ::lac_runtime::project(next[{k}], {l}, {h}); "))
        .collect()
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
pub(super) fn desired(r: &Robot) -> Option<[Vec<Id>; 3]> {
    let given = r.desired[0].iter().any(|&d| !r.graph.is_zero(d));
    given.then(|| r.desired.clone())
}

/// Generates a robot spec's controller, formatted, with the generated-file header.
pub fn generate_str(file: &str, source: &str) -> Result<crate::Generated, crate::Diagnostics> {
    generate_with(file, source, crate::Options::default())
}

/// [`generate_str`] with the runtime reached through `options.runtime`.
pub fn generate_with(
    file: &str,
    source: &str,
    options: crate::Options,
) -> Result<crate::Generated, crate::Diagnostics> {
    let tuning = super::tuning::Tuning::emitted(options.fixed_tuning);
    let c = super::compile_str_with(file, source, tuning)?;
    let body = emit(&c, &crate::origin::tagged(file, source))
        .map_err(|e| crate::Diagnostics::new(file, source, e))?;
    let code = crate::finish(file, source, &body, options)?;
    let law = law_text(&c);
    Ok(crate::Generated {
        code,
        law,
        name: c.robot.name.to_string(),
    })
}

/// The law's torque and update laws as the paper writes them, with the law's s̄, σ and the
/// reference Y is taken at, and the estimates by name.
fn structure(c: &CompiledRobot) -> String {
    let r = &c.robot;
    let vec = |v: &[f64]| {
        let xs: Vec<String> = v.iter().map(|x| format!("{x}")).collect();
        format!("[{}]", xs.join(", "))
    };
    let friction = r.nonlinear.iter().any(Option::is_some);
    let mut s = format!(
        "s = q̃' + Λq̃, q̇r = q̇d − Λq̃, q̈r = q̈d − Λq̃' (eq. 66), Λ = diag{}, K_D = diag{}\n",
        vec(&r.lambda),
        vec(&r.kd)
    );
    let (sbar, sigma, at) = match &r.law {
        RobotLawKind::Lp | RobotLawKind::Sign => ("s̄ = s", "σ = sgn(s)", "(q̇r, q̈r)".to_string()),
        RobotLawKind::Smooth(eps) => (
            "s̄ = s_ε = s − c(s)/√3 (eq. 78–79)",
            "σ = sat(s/κ), κ = (√3−1)ε/2 (eq. 84)",
            format!("(q̇r + c(s)/√3, q̈r) with ċ ≈ 0, ε = {}", vec(eps)),
        ),
        RobotLawKind::Layer(l) => (
            "s̄ = s − u, u̇ = γ(s − u) − γ_h·z(u), z(u) = u − c(u)/√3",
            "σ = sgn(s̄)",
            format!(
                "(q̇r + u, q̈r + u̇), ε = {}, γ = {}, γ_h = {}",
                vec(&l.eps),
                vec(&l.gamma),
                vec(&l.gamma_h)
            ),
        ),
    };
    let compensate = r.law != RobotLawKind::Lp && friction;
    let tau = match (r.estimator, compensate) {
        (EstimatorKind::Full, true) => "τ = −K_D·s + Y·â + Z·α̂ + f_N(x, 0) − σ∘(W·β̂)",
        (EstimatorKind::Full, false) => "τ = −K_D·s + Y·â + Z·α̂",
        (EstimatorKind::Scalar, true) => {
            "τ_i = −k_i·s_i + f_N,i(x, 0) − σ_i·(y_max,i·â + z_max,i·α̂ + w_max,i·β̂)"
        }
        (EstimatorKind::Scalar, false) => "τ_i = −k_i·s_i − σ_i·(y_max,i·â + z_max,i·α̂)",
    };
    let rates = match (r.estimator, compensate) {
        (EstimatorKind::Full, true) => "â' = −Γ_a·Yᵀ·s̄, α̂' = −Γ_α·Zᵀ·s̄, β̂' = Γ_β·Wᵀ·|s̄|",
        (EstimatorKind::Full, false) => "â' = −Γ_a·Yᵀ·s̄, α̂' = −Γ_α·Zᵀ·s̄",
        (EstimatorKind::Scalar, _) => "θ̂' = γ·Σ_i (·)_max,i·|s̄_i| for each scalar estimate",
    };
    let _ = writeln!(s, "{tau}\n{rates}\n{sbar}; {sigma}; Y at {at}");
    let names: Vec<&str> = c.law.estimates.iter().map(|e| e.symbol.as_str()).collect();
    let _ = writeln!(s, "estimates: {}", names.join(", "));
    s
}

/// How many characters of Y's rows [`law_text`] prints; a longer Y is summarised.
const PRINTED_AT_MOST: usize = 20_000;

/// The regressor Y of `r`'s law text, each row as `row` prints it, or its size and source when
/// too long to print.
fn regressor_text(r: &Robot, row: &dyn Fn(&[Id]) -> String) -> String {
    let n = r.n;
    let mut s = String::new();
    let a: Vec<String> = r.params[..r.n_a]
        .iter()
        .map(|p| p.name.to_string())
        .collect();
    // Printed in full, a shared node is printed at every use: count the nodes so first (each
    // prints as at least one character), so that a dense 7-joint Y is not written out to
    // megabytes only to be summarised.
    let entries: Vec<Id> = r.regressor.concat();
    let rows: Vec<String> = if expanded_size(&r.graph, &entries) <= PRINTED_AT_MOST as u64 {
        r.regressor.iter().map(|y| row(y)).collect()
    } else {
        Vec::new()
    };
    if !rows.is_empty() && rows.iter().map(String::len).sum::<usize>() <= PRINTED_AT_MOST {
        let _ = writeln!(s, "Y = ∂(H·q̈r + C·q̇r + g)/∂({}):", a.join(", "));
        for y in &rows {
            let _ = writeln!(s, "  [{y}]");
        }
    } else {
        let nonzero = entries.iter().filter(|&&y| !r.graph.is_zero(y)).count();
        let operations = r
            .graph
            .reachable_from(&entries)
            .iter()
            .filter(|&&l| l)
            .count();
        let from = match &r.urdf {
            Some(file) => format!("derived from `{file}` by the Slotine–Li recursion"),
            None => "derived".to_string(),
        };
        let _ = writeln!(
            s,
            "Y: {n} × {} (a = {} … {}), {nonzero} entries not identically 0, {operations} distinct operations ({from}; too long to print: `lipgen generate` emits it)",
            r.n_a,
            a.first().map_or("", String::as_str),
            a.last().map_or("", String::as_str),
        );
    }
    s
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
    let states = if matches!(r.law, RobotLawKind::Layer(_)) {
        n
    } else {
        0
    };
    let mut s = format!(
        "robot `{}` ({n} joints), paper {}: {} estimates{}\n",
        r.name,
        c.law.cites,
        c.law.estimates.len() - states,
        if states > 0 {
            format!(" and {states} layer states")
        } else {
            String::new()
        }
    );
    s.push_str(&structure(c));
    s.push_str(&regressor_text(r, &row));
    if let (Some(b), Some(chain)) = (&r.base, &r.chain) {
        s.push_str(&base_text(b, chain.joints.len(), &r.params[..r.n_a]));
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

/// What `params base` reduced: how many of the standard parameters are identifiable, how clear
/// the rank was, and each β_j as its combination of them.
fn base_text(b: &super::base::BaseSet, n: usize, beta: &[crate::model::Param]) -> String {
    use super::rnea::{PER_BODY, standard_name as name};
    let mut s = format!(
        "base parameters: {} of the {} standard ones (Y at {} random states: a dependent column keeps at most {:.1e} of its norm, an independent one at least {:.1e}; tolerance {:e}):\n",
        b.kept.len(),
        PER_BODY * n,
        super::base::STATES,
        b.gap.0,
        b.gap.1,
        super::base::TOLERANCE
    );
    for ((&k, group), p) in b.kept.iter().zip(&b.grouped).zip(beta) {
        let mut line = format!("  {} = {}", p.name, name(k));
        for &(d, c) in group {
            let sign = if c < 0.0 { '−' } else { '+' };
            let mag = c.abs();
            if mag == 1.0 {
                let _ = write!(line, " {sign} {}", name(d));
            } else {
                let _ = write!(line, " {sign} {mag}·{}", name(d));
            }
        }
        s.push_str(&line);
        s.push('\n');
    }
    s
}

/// How many nodes `roots` have when every shared node is counted at each use (saturating).
fn expanded_size(graph: &crate::ir::Graph, roots: &[Id]) -> u64 {
    let Some(top) = roots.iter().map(|r| r.0).max() else {
        return 0;
    };
    let mut size: Vec<u64> = Vec::with_capacity(top as usize + 1);
    for node in &graph.nodes()[..=top as usize] {
        let below = node
            .children()
            .fold(1u64, |acc, c| acc.saturating_add(size[c.0 as usize]));
        size.push(below);
    }
    roots
        .iter()
        .fold(0u64, |acc, r| acc.saturating_add(size[r.0 as usize]))
}
