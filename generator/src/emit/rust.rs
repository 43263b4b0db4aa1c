//! The "emit" stage: plain, formatted, `no_std`, allocation-free Rust for a derived law.
//!
//! One function per emitted item: the struct (`Emitter::struct_item`), `impl Name` with its
//! constants and one method per expression of the law (`Emitter::inherent_impl`), `Default`,
//! `lac_runtime::Controller` (`Emitter::controller_impl`) and `lac_runtime::Terms`
//! (`Emitter::terms_impl`). The `pub(crate)` helpers serve robot controllers too
//! ([`crate::robot::emit`]).

use std::fmt::Write;

use crate::ir::print::{Printer, Style};
use crate::ir::{Graph, Id, Var};
use crate::law::readable;
use crate::law::{Estimate, Law};
use crate::model::{LawKind, Model, Real, TermModel};
use crate::plan::names;

/// Emits the controller's items as Rust source (not yet formatted), or the error at the
/// controller's name when the code could not compile: a constant the float type cannot hold, or
/// two estimates with one field name.
pub fn emit(model: &Model, law: &Law, spec_text: &str, fixed: bool) -> Result<String, syn::Error> {
    let cx = Emitter::new(model, law, fixed);
    let mut s = cx.struct_item();
    s.push_str(&cx.inherent_impl(spec_text));
    s.push_str(&default_impl(&cx.name));
    s.push_str(&cx.controller_impl());
    s.push_str(&cx.terms_impl());
    let states = names::plant_states(model, &field_names(&law.estimates));
    s.push_str(&super::measure::rust(model, &states));
    Ok(s)
}

/// A controller's law on its way to Rust: the names everything is printed with.
struct Emitter<'a> {
    model: &'a Model,
    law: &'a Law,
    /// The float type, `f64` or `f32`.
    r: &'static str,
    /// The struct's name.
    name: String,
    /// The signals' names in the emitted code, in argument order ([`names::inputs`]).
    sig: Vec<String>,
    /// The error's name in the emitted code.
    e: String,
    /// Fixed tuning ([`crate::Options::fixed_tuning`]): the gains, ε and the guard are
    /// associated constants, not fields.
    fixed: bool,
}

impl<'a> Emitter<'a> {
    fn new(model: &'a Model, law: &'a Law, fixed: bool) -> Self {
        let inputs = names::inputs(model, &field_names(&law.estimates));
        Emitter {
            model,
            law,
            fixed,
            r: match model.real {
                Real::F64 => "f64",
                Real::F32 => "f32",
            },
            name: model.name.to_string(),
            sig: inputs.signals,
            e: inputs.error,
        }
    }

    /// A literal of the float type (`0.5`, or `0.5f32` under `real f32`).
    fn lit(&self, x: f64) -> String {
        match self.model.real {
            Real::F64 => format!("{x:?}"),
            Real::F32 => format!("{:?}f32", x as f32),
        }
    }

    /// The gain fields, one per estimate.
    fn gain_fields(&self) -> Vec<String> {
        self.law
            .estimates
            .iter()
            .map(|est| gain_name(&est.field))
            .collect()
    }

    /// How the emitted code reads a tunable (a gain, `eps`, `guard`): `self.gamma_fv`, or
    /// `Self::GAMMA_FV` under fixed tuning.
    fn tunable(&self, field: &str) -> String {
        if self.fixed {
            format!("Self::{}", field.to_uppercase())
        } else {
            format!("self.{field}")
        }
    }

    /// The tunables' values as `(field, doc, value)`: each gain, ε of the smooth law, the
    /// guard (the type's largest value: nothing clamped).
    fn tunables(&self) -> Vec<(String, String, String)> {
        let mut t: Vec<(String, String, String)> = self
            .law
            .estimates
            .iter()
            .map(|est| {
                (
                    gain_name(&est.field),
                    format!("Adaptation gain γ > 0 of `{}`.", est.field),
                    self.lit(est.gain),
                )
            })
            .collect();
        if let LawKind::Smooth { eps } = self.model.law {
            t.push((
                "eps".into(),
                "Boundary-layer width ε > 0 of sat(e/ε), eq. (14).".into(),
                self.lit(eps),
            ));
        }
        t.push((
            "guard".into(),
            "The plausibility guard: `step` saturates u to ±guard and keeps an estimate whose box has no end within ±guard; the type's largest value, nothing clamped.".into(),
            format!("{}::MAX", self.r),
        ));
        t
    }

    /// The actuator's range `[u_min, u_max]` as `new()` sets it: the spec's `limit u` rounded
    /// outward in the float type, else ±∞.
    fn u_range_init(&self) -> (String, String) {
        match self.model.limit {
            Some((lo, hi)) => (self.lit_outward(lo, true), self.lit_outward(hi, false)),
            None => (
                format!("{}::NEG_INFINITY", self.r),
                format!("{}::INFINITY", self.r),
            ),
        }
    }

    /// The range `step` clips u to: the fields `self.u_min`, `self.u_max`; under fixed tuning
    /// the spec's `limit u` as literals, or none.
    fn u_range(&self) -> Option<(String, String)> {
        if self.fixed {
            self.model.limit.map(|_| self.u_range_init())
        } else {
            Some(("self.u_min".into(), "self.u_max".into()))
        }
    }

    /// How the emitted code names a variable of the graph.
    fn var_name(&self, v: Var) -> String {
        let estimate = |k: u16| &self.law.estimates[usize::from(k)].field;
        match v {
            Var::Signal(i) => self.sig[usize::from(i)].clone(),
            Var::Error => self.e.clone(),
            Var::Param(j) => format!("theta[{j}]"),
            Var::Estimate(k) => format!("self.{}", estimate(k)),
            Var::Gain(k) => self.tunable(&gain_name(estimate(k))),
            Var::Eps => self.tunable("eps"),
            // The plant's variables never reach emitted code: the controller sees signals only.
            Var::State(i) => format!("state{i}"),
            Var::Input => "u".into(),
            Var::Time => "t".into(),
            // A robot's knobs (its own back end, `robot::emit`); a controller has none.
            Var::Knob(k, i) => format!("self.{}[{i}]", k.field()),
        }
    }

    /// The arguments of a method computing `used`: every signal, then (`with_e`) the error, each
    /// `_`-prefixed where `used` does not depend on it.
    fn args(&self, with_e: bool, used: &[Id]) -> String {
        let (g, r) = (&self.model.graph, self.r);
        let uses = |var: Var| used.iter().any(|&id| g.depends_on(id, |v| v == var));
        let unused = |var: Var| if uses(var) { "" } else { "_" };
        let mut a: Vec<String> = self
            .sig
            .iter()
            .enumerate()
            .map(|(i, s)| format!("{}{s}: {r}", unused(Var::Signal(i as u16))))
            .collect();
        if with_e {
            a.push(format!("{}{}: {r}", unused(Var::Error), self.e));
        }
        a.join(", ")
    }

    /// Prints roots: the `let`s they share (σ, ē and |ē| by name) and one expression per root.
    fn body(&self, roots: &[Id]) -> (String, Vec<String>) {
        let law = self.law;
        let hints = [
            (law.sigma, "sigma"),
            (law.ebar, "e_bar"),
            (law.abs_ebar, "abs_e_bar"),
        ];
        let var_name = |v| self.var_name(v);
        print_roots(&self.model.graph, self.model.real, &var_name, roots, &hints)
    }

    /// The struct: the spec's docs and the law in readable math above a field per estimate, its
    /// gain γ, ε of sat(e/ε) for the smooth law and the fields of `step`'s guard.
    fn struct_item(&self) -> String {
        let (model, law, r) = (self.model, self.law, self.r);
        let mut s = doc_attrs(&model.doc);
        if !model.doc.is_empty() {
            s.push_str("#[doc = \"\"]\n");
        }
        let _ = writeln!(
            s,
            "#[doc = {:?}]",
            format!(
                " Adaptive controller derived by lipschitz-ac from its spec (see [`{}::SPEC`]): paper {}.",
                self.name,
                law.cites.join(", ")
            )
        );
        s.push_str("#[doc = \"\"]\n#[doc = \" ```text\"]\n");
        let readable = readable::law_text(model, law);
        s.push_str(&doc_attrs(readable.lines().map(|line| format!(" {line}"))));
        s.push_str("#[doc = \" ```\"]\n");
        s.push_str(&struct_head(&model.vis, &self.name));
        if self.fixed {
            s.push_str(&estimate_fields(&law.estimates, &[], "", r));
            s.push_str(&held_fields(r));
            s.push_str("}\n\n");
            return s;
        }
        let gains = self.gain_fields();
        s.push_str(&estimate_fields(
            &law.estimates,
            &gains,
            "Adaptation gain γ > 0 of",
            r,
        ));
        if matches!(model.law, LawKind::Smooth { .. }) {
            let _ = writeln!(
                s,
                "#[doc = \" Boundary-layer width ε > 0 of sat(e/ε), eq. (14).\"]\npub eps: {r},"
            );
        }
        let _ = writeln!(
            s,
            "#[doc = \" Lower end of the actuator's range: `step` clips u to [u_min, u_max] and holds the estimates\"]
            #[doc = \" on a sample it clips (anti-windup). The spec's `limit u`, else −∞.\"]\npub u_min: {r},
            #[doc = \" Upper end of the actuator's range (see [`Self::u_min`]); the spec's `limit u`, else +∞.\"]\npub u_max: {r},"
        );
        s.push_str(&guard_fields(r));
        s.push_str("}\n\n");
        s
    }

    /// `impl Name`: the constants, `new`, and one method per expression of the law and the model.
    fn inherent_impl(&self, spec_text: &str) -> String {
        let items = [
            self.consts(spec_text),
            self.new_fn(),
            self.control_fn(),
            self.rates_fn(),
            self.step_fn(),
            self.lyapunov_fn(),
            self.model_fn(),
            self.known_fn(),
            self.bounds_fn(),
        ];
        impl_block(&self.name, &items)
    }

    /// SPEC, the rate k of ė = −k·e + φ₀ + f + u, and the names of the signals, parameters,
    /// estimates and bounds.
    fn consts(&self, spec_text: &str) -> String {
        let (model, law, r) = (self.model, self.law, self.r);
        let mut s = spec_const(
            "The spec this controller was generated from, for re-derivation and proof.",
            spec_text,
        );
        let _ = writeln!(
            s,
            "#[doc = \" The rate k > 0 of ė = −k·e + φ₀ + f + u.\"]\npub const RATE: {r} = {};",
            self.lit(model.rate)
        );
        s.push_str(&names_const(
            "Names of the measured signals, in argument order.",
            "SIGNALS",
            model.signals.iter().map(|s| s.to_string()),
        ));
        s.push_str(&names_const(
            "Names of the parameters θ, in the order of `theta` arguments.",
            "PARAMS",
            model.params.iter().map(|p| p.name.to_string()),
        ));
        s.push_str(&estimates_const(&law.estimates));
        s.push_str(&estimate_api(&law.estimates, r));
        s.push_str(&names_const(
            "Names of the bounds, in the order of [`Self::bounds`].",
            "BOUNDS",
            law.bounds.iter().map(|b| b.name.clone()),
        ));
        if self.fixed {
            for (field, doc, value) in self.tunables() {
                let _ = writeln!(
                    s,
                    "#[doc = {:?}]\npub const {}: {r} = {value};",
                    format!(" {doc} Fixed at generation (fixed tuning)."),
                    field.to_uppercase()
                );
            }
        }
        s
    }

    /// `new()`: the spec's initial estimates and gains, its ε, and the guard with nothing
    /// clamped and nothing held.
    fn new_fn(&self) -> String {
        if self.fixed {
            let rest = format!("u_held: {}, rejected: 0,", self.lit(0.0));
            return new_fn(
                "The controller with the spec's initial estimates.",
                &self.law.estimates,
                &[],
                &|x| self.lit(x),
                &rest,
            );
        }
        let mut rest = String::new();
        if let LawKind::Smooth { eps } = self.model.law {
            let _ = writeln!(rest, "eps: {},", self.lit(eps));
        }
        let (lo, hi) = self.u_range_init();
        let _ = writeln!(rest, "u_min: {lo}, u_max: {hi},");
        let _ = writeln!(
            rest,
            "guard: {}::MAX, u_held: {}, rejected: 0,",
            self.r,
            self.lit(0.0)
        );
        new_fn(
            "The controller with the spec's initial estimates and gains.",
            &self.law.estimates,
            &self.gain_fields(),
            &|x| self.lit(x),
            &rest,
        )
    }

    /// `control`: the control law u(x, e, θ̂), unguarded.
    fn control_fn(&self) -> String {
        let law = self.law;
        let (lets, exprs) = self.body(&[law.control]);
        format!(
            "#[doc = \" The control law u(x, e, θ̂): paper {}.\"]
        #[doc = \"\"]
        #[doc = \" The law itself, not guarded: NaN or infinite where the law is (a sample whose squares\"]
        #[doc = \" overflow); on a controller board call [`Self::step`], which rejects such samples.\"]\n#[inline]\npub fn control(&self, {}) -> {} {{ {lets} {} }}\n",
            law.cites.join(", "),
            self.args(true, &[law.control]),
            self.r,
            exprs[0]
        )
    }

    /// `rates`: the update laws θ̂'.
    fn rates_fn(&self) -> String {
        let (law, r) = (self.law, self.r);
        let (lets, exprs) = self.body(&law.rates);
        format!(
            "#[doc = \" The update laws θ̂', in the order of [`Self::ESTIMATES`].\"]\n#[inline]\npub fn rates(&self, {}) -> [{r}; {}] {{ {lets} {} }}\n",
            self.args(true, &law.rates),
            law.estimates.len(),
            array(&exprs, "r")
        )
    }

    /// `step`: u and the rates from one body of `let`s, u and the new estimates checked by
    /// `lac_runtime::guard` (u saturated to ±guard) and stored only if they are finite, each
    /// projected into its box; otherwise the estimates are held, the sample is counted and the
    /// last accepted u is returned.
    fn step_fn(&self) -> String {
        let (law, r) = (self.law, self.r);
        let mut roots = vec![law.control];
        roots.extend(&law.rates);
        let (lets, exprs) = self.body(&roots);
        let args = self.args(true, &roots);
        let next = "next";
        let fields = self_fields(&law.estimates);
        let guard_doc = if self.fixed {
            "[`Self::GUARD`]"
        } else {
            "[`Self::guard`]"
        };
        let mut s = format!(
            "#[doc = \" One sample: the control u now, then the estimates integrated over `dt` (forward Euler).\"]
        #[doc = \"\"]
        #[doc = \" A sample is rejected when u or a new estimate is not finite (a NaN or infinite\"]
        #[doc = \" measurement, or one whose squares overflow): the estimates are kept, [`Self::rejected`]\"]
        #[doc = \" counts it, and the last accepted u is returned, so the actuator holds its command as\"]
        #[doc = \" over a missed sample. Otherwise u is saturated to ±{guard_doc}, and each estimate is\"]
        #[doc = \" projected into the box its target lies in when θ ranges over the spec's declared\"]
        #[doc = \" ranges, an end the box does not have being ±{guard_doc} (the update's projection: with the\"]
        #[doc = \" target inside, it only brings the estimate closer, so V does not grow).\"]
        #[inline]\npub fn step(&mut self, {args}, dt: {r}) -> {r} {{ {lets} let mut u = {};",
            exprs[0]
        );
        for (k, est) in law.estimates.iter().enumerate() {
            let _ = writeln!(s, " let r{k} = {}; // {}' ", exprs[k + 1], est.field);
        }
        let news: Vec<String> = fields
            .iter()
            .enumerate()
            .map(|(k, f)| format!("{f} + dt * r{k}"))
            .collect();
        let news = match self.u_range() {
            // Anti-windup: on a sample where u is clipped to the actuator's range, the
            // estimates are held.
            Some((l, h)) => {
                let _ = write!(s, "let clipped = ::lac_runtime::clip(&mut u, {l}, {h});");
                format!(
                    "if clipped {{ [{}] }} else {{ [{}] }}",
                    fields.join(", "),
                    news.join(", ")
                )
            }
            None => format!("[{}]", news.join(", ")),
        };
        let project = self.projection(next);
        let _ = write!(
            s,
            "let mut {next} = {};
        if !::lac_runtime::guard({}, &mut u, &{next}) {{
            self.rejected = self.rejected.saturating_add(1);
            return self.u_held;
        }}
        {project}[{}] = {next};
        self.u_held = u;
        u }}\n",
            news,
            self.tunable("guard"),
            fields.join(", ")
        );
        s
    }

    /// The projection of each new estimate into its target's box (from the declared ranges):
    /// a clamp per finite end, rounded outward in the float type so the target stays inside,
    /// and ±guard where the box has no end.
    fn projection(&self, next: &str) -> String {
        let guard = self.tunable("guard");
        let ends = box_ends(
            &self.law.projection,
            [&format!("-{guard}"), &guard],
            |v, up| self.lit_outward(v, up),
        );
        ends.iter()
            .map(|(k, l, h)| {
                format!("{next}[{k}] = ::lac_runtime::project({next}[{k}], {l}, {h}); ")
            })
            .collect()
    }

    /// A literal of the float type at or beyond `x`: above it when `up`, else below.
    fn lit_outward(&self, x: f64, up: bool) -> String {
        match self.model.real {
            Real::F64 => format!("{x:?}"),
            Real::F32 => format!("{:?}f32", f32_outward(x, up)),
        }
    }

    /// `lyapunov`: V(e, θ̂; θ) of the law at the true parameters.
    fn lyapunov_fn(&self) -> String {
        let (e, r, p) = (&self.e, self.r, self.model.params.len());
        let (lets, exprs) = self.body(&[self.law.lyapunov]);
        format!(
            "#[doc = \" The Lyapunov function V(e, θ̂; θ) of the law, for the true parameters θ.\"]\npub fn lyapunov(&self, {e}: {r}, theta: &[{r}; {p}]) -> {r} {{ {lets} {} }}\n",
            exprs[0]
        )
    }

    /// `model`: the uncertainty f(x, θ).
    fn model_fn(&self) -> String {
        let p = self.model.params.len();
        let theta = format!(
            ", {}theta: &[{}; {p}]",
            if p == 0 { "_" } else { "" },
            self.r
        );
        // The doc without the leading space the others have: emitted as `///The …`.
        self.free_fn(
            "model",
            "The uncertainty f(x, θ) of the spec, for simulation and verification.",
            self.law.model,
            &theta,
        )
    }

    /// `known`: the known part φ₀(x, e); with it, `input`: the known gain b(x) if the spec
    /// has one.
    fn known_fn(&self) -> String {
        let mut s = self.free_fn("known", " The known part φ₀(x, e).", self.law.known, "");
        if let Some((b, _)) = self.model.input {
            s.push_str(&self.free_fn(
                "input",
                " The known input gain b(x) of ė = −k·e + φ₀ + f + b(x)·u; u divides by it.",
                b,
                "",
            ));
        }
        s
    }

    /// An associated function computing one expression from the signals, the error and `theta`
    /// (already an argument list's tail).
    fn free_fn(&self, fname: &str, doc: &str, root: Id, theta: &str) -> String {
        let (lets, exprs) = self.body(&[root]);
        format!(
            "#[doc = {doc:?}]\npub fn {fname}({}{theta}) -> {} {{ {lets} {} }}\n",
            self.args(true, &[root]),
            self.r,
            exprs[0]
        )
    }

    /// `bounds`: the declared (or derived) bounds L(x).
    fn bounds_fn(&self) -> String {
        let r = self.r;
        let roots: Vec<Id> = self.law.bounds.iter().map(|b| b.expr).collect();
        let (lets, exprs) = self.body(&roots);
        format!(
            "#[doc = \" The declared (or derived) bounds L(x), in the order of [`Self::BOUNDS`].\"]\npub fn bounds({}) -> [{r}; {}] {{ {lets} {} }}\n",
            self.args(true, &roots),
            roots.len(),
            array(&exprs, "l")
        )
    }

    /// `impl lac_runtime::Controller`: the inherent methods with the signals in an array, and
    /// the estimates, gains and ε as arrays.
    fn controller_impl(&self) -> String {
        let r = self.r;
        let (ns, p) = (self.sig.len(), self.model.params.len());
        let (n, m) = (self.law.estimates.len(), self.law.bounds.len());
        let mut s = format!("impl ::lac_runtime::Controller for {} {{\n", self.name);
        let _ = writeln!(
            s,
            "type Real = {r}; type Signals = [{r}; {ns}]; type Params = [{r}; {p}]; type Estimates = [{r}; {n}]; type Bounds = [{r}; {m}];"
        );
        let _ = writeln!(
            s,
            "const SPEC: &'static str = Self::SPEC; const RATE: {r} = Self::RATE;"
        );
        s.push_str(&self.controller_methods());
        s.push_str(&estimate_accessors(&self.name, r, n));
        if self.fixed {
            let gains: Vec<String> = self.gain_fields().iter().map(|g| self.tunable(g)).collect();
            let n = gains.len();
            let _ = writeln!(
                s,
                "fn gains(&self) -> [{r}; {n}] {{ [{}] }}
                #[doc = \" The gains are fixed at generation (fixed tuning): this panics unless `v` is them.\"]
                fn set_gains(&mut self, v: &[{r}; {n}]) {{ assert!(*v == self.gains(), \"the gains of `{}` are fixed at generation (fixed tuning): regenerate without it to tune them\"); }}",
                gains.join(", "),
                self.name
            );
        } else {
            s.push_str(&array_accessors(
                "gains",
                "set_gains",
                &self.gain_fields(),
                r,
            ));
        }
        let smooth = matches!(self.model.law, LawKind::Smooth { .. });
        let eps = if smooth {
            format!("Some({})", self.tunable("eps"))
        } else {
            "None".into()
        };
        let _ = writeln!(s, "fn eps(&self) -> Option<{r}> {{ {eps} }}");
        s.push_str("fn rejected(&self) -> u32 { self.rejected }\n");
        s.push_str("}\n\n");
        s
    }

    /// The trait's methods that compute: each calls the inherent one with `xs` unpacked.
    fn controller_methods(&self) -> String {
        let (name, e, r) = (&self.name, &self.e, self.r);
        let (ns, p) = (self.sig.len(), self.model.params.len());
        let (n, m) = (self.law.estimates.len(), self.law.bounds.len());
        let input = if self.model.input.is_some() {
            let e0 = self.lit(0.0);
            let xs = (0..ns)
                .map(|i| format!("xs[{i}]"))
                .chain(std::iter::once(e0))
                .collect::<Vec<_>>()
                .join(", ");
            format!("fn input(xs: &[{r}; {ns}]) -> {r} {{ {name}::input({xs}) }}\n")
        } else {
            String::new()
        };
        let xs = (0..ns)
            .map(|i| format!("xs[{i}]"))
            .chain(std::iter::once(e.clone()))
            .collect::<Vec<_>>()
            .join(", ");
        format!(
            "fn control(&self, xs: &[{r}; {ns}], {e}: {r}) -> {r} {{ {name}::control(self, {xs}) }}
fn rates(&self, xs: &[{r}; {ns}], {e}: {r}) -> [{r}; {n}] {{ {name}::rates(self, {xs}) }}
fn step(&mut self, xs: &[{r}; {ns}], {e}: {r}, dt: {r}) -> {r} {{ {name}::step(self, {xs}, dt) }}
fn lyapunov(&self, {e}: {r}, theta: &[{r}; {p}]) -> {r} {{ {name}::lyapunov(self, {e}, theta) }}
fn model(xs: &[{r}; {ns}], {e}: {r}, theta: &[{r}; {p}]) -> {r} {{ {name}::model({xs}, theta) }}
fn known(xs: &[{r}; {ns}], {e}: {r}) -> {r} {{ {name}::known({xs}) }}
fn bounds(xs: &[{r}; {ns}], {e}: {r}) -> [{r}; {m}] {{ {name}::bounds({xs}) }}
{input}"
        )
    }

    /// `impl lac_runtime::Terms`: each term's f_t, each product's g_k and h_k, and its weights,
    /// selected by index (for the property tests of the lemmas; not on the control path).
    fn terms_impl(&self) -> String {
        let (name, e, r) = (&self.name, &self.e, self.r);
        let (ns, p) = (self.sig.len(), self.model.params.len());
        let unpack = format!("let [{}] = *xs;", self.sig.join(", "));
        let [terms, factors, weights] = self.term_arms();
        let nan = format!("{r}::NAN");
        let dispatch = |on: &str, arms: &[String], default: &str| {
            if arms.is_empty() {
                default.to_owned()
            } else {
                format!(
                    "{unpack} match {on} {{ {} _ => {default} }}",
                    arms.join(" ")
                )
            }
        };
        format!(
            "impl ::lac_runtime::Terms for {name} {{
        #[allow(unused_variables)]
        fn term(t: usize, xs: &[{r}; {ns}], {e}: {r}, theta: &[{r}; {p}]) -> {r} {{ {} }}
        #[allow(unused_variables)]
        fn factor(t: usize, which: usize, k: usize, xs: &[{r}; {ns}], {e}: {r}, theta: &[{r}; {p}]) -> {r} {{ {} }}
        #[allow(unused_variables)]
        fn weights(t: usize, xs: &[{r}; {ns}], {e}: {r}) -> [{r}; 2] {{ {} }}
        }}\n",
            dispatch("t", &terms, &nan),
            dispatch("(t, which, k)", &factors, &nan),
            dispatch("t", &weights, &format!("[{nan}, {nan}]")),
        )
    }

    /// The match arms of [`Self::terms_impl`]: `t => f_t` per term, `(t, which, k) => g_k` (or
    /// h_k) per product component, `t => [w₁, w₂]` per product (eq. 70).
    fn term_arms(&self) -> [Vec<String>; 3] {
        let arm = |pat: String, root: Id| {
            let (lets, exprs) = self.body(&[root]);
            format!("{pat} => {{ {lets} {} }}", exprs[0])
        };
        let mut terms = Vec::new();
        let mut factors = Vec::new();
        for (t, &f) in self.law.terms.iter().enumerate() {
            terms.push(arm(format!("{t}"), f));
            if let TermModel::Product { g, h, .. } = &self.model.terms[t].kind {
                for (which, comps) in [g, h].into_iter().enumerate() {
                    for (k, &c) in comps.iter().enumerate() {
                        factors.push(arm(format!("({t}, {which}, {k})"), c));
                    }
                }
            }
        }
        let weights = self
            .law
            .products
            .iter()
            .map(|w| {
                let (lets, exprs) = self.body(&[w.w1, w.w2]);
                format!("{} => {{ {lets} {} }}", w.term, array(&exprs, "w"))
            })
            .collect();
        [terms, factors, weights]
    }
}

/// Prints roots as Rust of the float type `real`: the `let`s they share (`hints` name some) and
/// one expression per root.
pub(crate) fn print_roots(
    g: &Graph,
    real: Real,
    var_name: &dyn Fn(Var) -> String,
    roots: &[Id],
    hints: &[(Id, &str)],
) -> (String, Vec<String>) {
    let mut pr = Printer::new(g, Style::Rust(real), var_name);
    let lets = pr.let_statements(roots, hints);
    (lets, roots.iter().map(|&id| pr.expr(id)).collect())
}

/// One `#[doc = "…"]` line per line of text.
pub(crate) fn doc_attrs(lines: impl IntoIterator<Item = impl AsRef<str>>) -> String {
    let mut s = String::new();
    for line in lines {
        let _ = writeln!(s, "#[doc = {:?}]", line.as_ref());
    }
    s
}

/// The struct's `derive` and its opening line, with the spec's visibility.
pub(crate) fn struct_head(vis: &syn::Visibility, name: &str) -> String {
    let vis = quote::quote!(#vis).to_string();
    let vis = if vis.is_empty() {
        String::new()
    } else {
        format!("{vis} ")
    };
    format!("#[derive(Clone, Copy, Debug, PartialEq)]\n{vis}struct {name} {{\n")
}

/// A field per estimate, then a field per gain (`gains`, documented as `gain_doc` of the
/// estimate), of the float type `r`.
pub(crate) fn estimate_fields(
    estimates: &[Estimate],
    gains: &[String],
    gain_doc: &str,
    r: &str,
) -> String {
    let mut s = String::new();
    for est in estimates {
        let _ = writeln!(s, "#[doc = \" {}\"]\npub {}: {r},", est.doc, est.field);
    }
    for (est, gain) in estimates.iter().zip(gains) {
        let _ = writeln!(
            s,
            "#[doc = \" {gain_doc} `{}`.\"]\npub {gain}: {r},",
            est.field
        );
    }
    s
}

/// `SPEC`: the spec's text as a raw string.
pub(crate) fn spec_const(doc: &str, spec_text: &str) -> String {
    format!(
        "#[doc = \" {doc}\"]\npub const SPEC: &'static str = {};\n",
        raw_string(spec_text)
    )
}

/// A constant array of names.
pub(crate) fn names_const(
    doc: &str,
    name: &str,
    items: impl IntoIterator<Item = String>,
) -> String {
    let items: Vec<String> = items.into_iter().map(|x| format!("{x:?}")).collect();
    format!(
        "#[doc = \" {doc}\"]\npub const {name}: [&'static str; {}] = [{}];\n",
        items.len(),
        items.join(", ")
    )
}

/// `ESTIMATES`: the estimates' field names.
pub(crate) fn estimates_const(estimates: &[Estimate]) -> String {
    names_const(
        "Field names of the estimates, in the order of [`Self::rates`].",
        "ESTIMATES",
        field_names(estimates),
    )
}

/// The estimate API shared by controllers and robots, in the state's estimate order (that of
/// [`estimates_const`] and of the rates): `ESTIMATE_NAMES`, `ESTIMATE_COUNT`, and `estimates` /
/// `set_estimates` reading and writing them as one array of the float type `r`.
pub(crate) fn estimate_api(estimates: &[Estimate], r: &str) -> String {
    let fields = field_names(estimates);
    let n = fields.len();
    let reads: Vec<String> = fields.iter().map(|f| format!("self.{f}")).collect();
    let writes: Vec<String> = fields
        .iter()
        .enumerate()
        .map(|(k, f)| format!("self.{f} = v[{k}];"))
        .collect();
    format!(
        "#[doc = \" The estimates' names, in the order of [`Self::estimates`] (the C's `ESTIMATE_NAMES`).\"]
        pub const ESTIMATE_NAMES: [&'static str; {n}] = Self::ESTIMATES;
        #[doc = \" How many estimates the state holds.\"]
        pub const ESTIMATE_COUNT: usize = {n};
        #[doc = \" The estimates, in the order of [`Self::ESTIMATE_NAMES`].\"]
        #[inline]
        pub fn estimates(&self) -> [{r}; {n}] {{ [{}] }}
        #[doc = \" Sets the estimates, in the order of [`Self::ESTIMATE_NAMES`] (as [`Self::estimates`] reads them).\"]
        #[inline]
        pub fn set_estimates(&mut self, v: &[{r}; {n}]) {{ {} }}\n",
        reads.join(", "),
        writes.join(" ")
    )
}

/// A trait's `estimates` and `set_estimates`, calling the inherent ones of `name`
/// ([`estimate_api`]).
pub(crate) fn estimate_accessors(name: &str, r: &str, n: usize) -> String {
    format!(
        "fn estimates(&self) -> [{r}; {n}] {{ {name}::estimates(self) }}\nfn set_estimates(&mut self, v: &[{r}; {n}]) {{ {name}::set_estimates(self, v) }}\n"
    )
}

/// The estimates' field names.
pub(crate) fn field_names(estimates: &[Estimate]) -> Vec<String> {
    estimates.iter().map(|est| est.field.clone()).collect()
}

/// `new()`: each estimate's initial value and gain (`lit` prints them; no gains when `gains` is
/// empty), then `rest`, the other fields' initializers.
pub(crate) fn new_fn(
    doc: &str,
    estimates: &[Estimate],
    gains: &[String],
    lit: &dyn Fn(f64) -> String,
    rest: &str,
) -> String {
    let mut s = format!("#[doc = \" {doc}\"]\npub const fn new() -> Self {{ Self {{\n");
    for (k, est) in estimates.iter().enumerate() {
        let _ = write!(s, "{}: {},", est.field, lit(est.init));
        if let Some(gain) = gains.get(k) {
            let _ = write!(s, " {gain}: {},", lit(est.gain));
        }
        s.push('\n');
    }
    s.push_str(rest);
    s.push_str("} }\n");
    s
}

/// `impl Name { items }`.
/// `impl Name { … }`. Dead code is allowed in it: a user's binary crate that calls only `step`
/// must not be warned of the constants and helpers it does not use (`-D warnings` would fail
/// the build).
pub(crate) fn impl_block(name: &str, items: &[String]) -> String {
    format!(
        "#[allow(dead_code)]\nimpl {name} {{\n{}}}\n\n",
        items.concat()
    )
}

/// `impl Default` by `new()`.
pub(crate) fn default_impl(name: &str) -> String {
    format!("impl Default for {name} {{ fn default() -> Self {{ Self::new() }} }}\n\n")
}

/// A trait's getter and setter of `fields` as one array of the float type `r`.
pub(crate) fn array_accessors(get: &str, set: &str, fields: &[String], r: &str) -> String {
    let n = fields.len();
    let reads: Vec<String> = fields.iter().map(|f| format!("self.{f}")).collect();
    let writes: Vec<String> = fields
        .iter()
        .enumerate()
        .map(|(k, f)| format!("self.{f} = v[{k}];"))
        .collect();
    format!(
        "fn {get}(&self) -> [{r}; {n}] {{ [{}] }}\nfn {set}(&mut self, v: &[{r}; {n}]) {{ {} }}\n",
        reads.join(", "),
        writes.join(" ")
    )
}

/// `self.field` per estimate.
pub(crate) fn self_fields(estimates: &[Estimate]) -> Vec<String> {
    estimates
        .iter()
        .map(|est| format!("self.{}", est.field))
        .collect()
}

/// The fields of the bad-sample guard of `step`: the plausibility guard, the held u and the
/// count of rejected samples.
fn guard_fields(r: &str) -> String {
    format!(
        "#[doc = \" The plausibility guard: `step` saturates u to ±guard, and an estimate whose box\"]
        #[doc = \" has no upper (lower) end stays at most guard (at least −guard); a box's own ends\"]
        #[doc = \" are kept. `{r}::MAX` by default (nothing clamped); set it above any u the actuator\"]
        #[doc = \" should get and any parameter the plant can plausibly have.\"]\npub guard: {r},
        {}",
        held_fields(r)
    )
}

/// The held u and the count of rejected samples (the guard's fields but its bound).
fn held_fields(r: &str) -> String {
    format!(
        "#[doc = \" The last u `step` accepted (0 before the first): what it returns for a rejected sample.\"]\npub u_held: {r},
        #[doc = \" How many samples `step` has rejected (saturating).\"]\npub rejected: u32,\n"
    )
}

/// `base`, or `base` with `_`s appended until no signal or the error has that name.
/// Per estimate, (index, lower end, upper end) as literals: `lit(end, up)` for an end (rounded
/// outward: `up` for the upper one), `missing[0]`/`missing[1]` for an absent lower/upper end
/// (the guard's −guard and guard). What each emitter's projection clamps to.
pub(crate) fn box_ends(
    boxes: &[(Option<f64>, Option<f64>)],
    missing: [&str; 2],
    lit: impl Fn(f64, bool) -> String,
) -> Vec<(usize, String, String)> {
    boxes
        .iter()
        .enumerate()
        .map(|(k, &(lo, hi))| {
            let l = lo.map_or_else(|| missing[0].to_string(), |v| lit(v, false));
            let h = hi.map_or_else(|| missing[1].to_string(), |v| lit(v, true));
            (k, l, h)
        })
        .collect()
}

/// The f32 at or beyond `x`: above it when `up`, else below (a box's end rounded outward). An
/// end beyond f32's range is ±f32::MAX: no f32 estimate lies past it, so the box is the same,
/// and the literal stays finite.
pub(crate) fn f32_outward(x: f64, up: bool) -> f32 {
    if x.abs() > f64::from(f32::MAX) {
        return if x > 0.0 { f32::MAX } else { -f32::MAX };
    }
    let mut y = x as f32;
    if up && f64::from(y) < x {
        y = y.next_up();
    } else if !up && f64::from(y) > x {
        y = y.next_down();
    }
    y
}

pub use crate::plan::names::gain_name;

/// Formats emitted source with prettyplease.
pub fn format(source: &str) -> Result<String, syn::Error> {
    let file: syn::File = syn::parse_str(source)?;
    Ok(prettyplease::unparse(&file))
}

/// An array of expressions, each non-trivial one bound to a `let` first (`let r0 = …; [r0, …]`)
/// so every element reads on its own line.
pub(crate) fn array(exprs: &[String], prefix: &str) -> String {
    let simple = |e: &str| {
        e.chars()
            .all(|c| c.is_alphanumeric() || c == '_' || c == '.')
    };
    let mut lets = String::new();
    let mut items = Vec::new();
    for (k, e) in exprs.iter().enumerate() {
        if simple(e) {
            items.push(e.clone());
        } else {
            let _ = write!(lets, "let {prefix}{k} = {e}; ");
            items.push(format!("{prefix}{k}"));
        }
    }
    format!("{lets}[{}]", items.join(", "))
}

/// `text` as a raw string literal with enough `#`s.
pub(crate) fn raw_string(text: &str) -> String {
    let mut n = 0;
    while text.contains(&format!("\"{}", "#".repeat(n))) {
        n += 1;
    }
    let h = "#".repeat(n);
    format!("r{h}\"{text}\"{h}")
}
