//! The "emit" stage: plain, formatted, `no_std`, allocation-free Rust for a derived law.

use std::fmt::Write;

use crate::ir::{Constant, Id, Node, Var};
use crate::law::Law;
use crate::model::{LawKind, Model, Real, TermModel};
use crate::print::{Printer, Style, let_lines};
use crate::readable;

/// Emits the controller's items as Rust source (not yet formatted), or the error at the
/// controller's name when the code could not compile: a constant the float type cannot hold, or
/// two estimates with one field name.
pub fn emit(model: &Model, law: &Law, spec_text: &str) -> Result<String, syn::Error> {
    check_constants(model, law)?;
    check_fields(model, law)?;
    let r = match model.real {
        Real::F64 => "f64",
        Real::F32 => "f32",
    };
    let name = model.name.to_string();
    let vis = &model.vis;
    let vis = quote::quote!(#vis).to_string();
    let vis = if vis.is_empty() {
        String::new()
    } else {
        format!("{vis} ")
    };
    let lit = |x: f64| match model.real {
        Real::F64 => format!("{x:?}"),
        Real::F32 => format!("{:?}f32", x as f32),
    };
    let n = law.estimates.len();
    let p = model.params.len();
    let m = law.bounds.len();
    let sig: Vec<String> = model.signals.iter().map(|s| s.to_string()).collect();
    let e = model.error.to_string();
    let gain_field = |k: usize| gain_name(&law.estimates[k].field);
    let smooth = matches!(model.law, LawKind::Smooth { .. });

    let var_name = |v: Var| match v {
        Var::Signal(i) => sig[usize::from(i)].clone(),
        Var::Error => e.clone(),
        Var::Param(j) => format!("theta[{j}]"),
        Var::Estimate(k) => format!("self.{}", law.estimates[usize::from(k)].field),
        Var::Gain(k) => format!("self.{}", gain_field(usize::from(k))),
        Var::Eps => "self.eps".into(),
        // The plant's variables never reach emitted code: the controller sees signals only.
        Var::State(i) => format!("state{i}"),
        Var::Input => "u".into(),
        Var::Time => "t".into(),
    };
    let g = &model.graph;
    let args = |with_e: bool, used: &[Id]| -> String {
        let mut a: Vec<String> = sig
            .iter()
            .enumerate()
            .map(|(i, s)| {
                let u = used
                    .iter()
                    .any(|&id| g.depends_on(id, |v| v == Var::Signal(i as u16)));
                format!("{}{s}: {r}", if u { "" } else { "_" })
            })
            .collect();
        if with_e {
            let u = used.iter().any(|&id| g.depends_on(id, |v| v == Var::Error));
            a.push(format!("{}{e}: {r}", if u { "" } else { "_" }));
        }
        a.join(", ")
    };
    let hints = [
        (law.sigma, "sigma"),
        (law.ebar, "e_bar"),
        (law.abs_ebar, "abs_e_bar"),
    ];
    let body = |roots: &[Id]| -> (String, Vec<String>) {
        let mut pr = Printer::new(g, Style::Rust(model.real), &var_name);
        let lets = pr.lets(roots, &hints);
        (
            let_lines(&lets),
            roots.iter().map(|&id| pr.expr(id)).collect(),
        )
    };
    let readable = readable::law_text(model, law);

    let mut s = String::new();
    // --- the struct
    for d in &model.doc {
        let _ = writeln!(s, "#[doc = {:?}]", d);
    }
    if !model.doc.is_empty() {
        s.push_str("#[doc = \"\"]\n");
    }
    let _ = writeln!(
        s,
        "#[doc = {:?}]",
        format!(
            " Adaptive controller derived by lipschitz-ac from its spec (see [`{name}::SPEC`]): paper {}.",
            law.cites.join(", ")
        )
    );
    s.push_str("#[doc = \"\"]\n#[doc = \" ```text\"]\n");
    for line in readable.lines() {
        let _ = writeln!(s, "#[doc = {:?}]", format!(" {line}"));
    }
    s.push_str("#[doc = \" ```\"]\n");
    let _ = writeln!(
        s,
        "#[derive(Clone, Copy, Debug, PartialEq)]\n{vis}struct {name} {{"
    );
    for est in &law.estimates {
        let _ = writeln!(s, "#[doc = \" {}\"]\npub {}: {r},", est.doc, est.field);
    }
    for (k, est) in law.estimates.iter().enumerate() {
        let _ = writeln!(
            s,
            "#[doc = \" Adaptation gain γ > 0 of `{}`.\"]\npub {}: {r},",
            est.field,
            gain_field(k)
        );
    }
    if smooth {
        let _ = writeln!(
            s,
            "#[doc = \" Boundary-layer width ε > 0 of sat(e/ε), eq. (14).\"]\npub eps: {r},"
        );
    }
    s.push_str(&guard_fields(r));
    s.push_str("}\n\n");

    // --- inherent impl
    let _ = writeln!(s, "impl {name} {{");
    let _ = writeln!(
        s,
        "#[doc = \" The spec this controller was generated from, for re-derivation and proof.\"]\npub const SPEC: &'static str = {};",
        raw_string(spec_text)
    );
    let _ = writeln!(
        s,
        "#[doc = \" The rate k > 0 of ė = −k·e + φ₀ + f + u.\"]\npub const RATE: {r} = {};",
        lit(model.rate)
    );
    let strs = |xs: Vec<String>| {
        xs.iter()
            .map(|x| format!("{x:?}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let _ = writeln!(
        s,
        "#[doc = \" Names of the measured signals, in argument order.\"]\npub const SIGNALS: [&'static str; {}] = [{}];",
        sig.len(),
        strs(sig.clone())
    );
    let _ = writeln!(
        s,
        "#[doc = \" Names of the parameters θ, in the order of `theta` arguments.\"]\npub const PARAMS: [&'static str; {p}] = [{}];",
        strs(model.params.iter().map(|p| p.name.to_string()).collect())
    );
    let _ = writeln!(
        s,
        "#[doc = \" Field names of the estimates, in the order of [`Self::rates`].\"]\npub const ESTIMATES: [&'static str; {n}] = [{}];",
        strs(law.estimates.iter().map(|e| e.field.clone()).collect())
    );
    let _ = writeln!(
        s,
        "#[doc = \" Names of the bounds, in the order of [`Self::bounds`].\"]\npub const BOUNDS: [&'static str; {m}] = [{}];",
        strs(law.bounds.iter().map(|b| b.name.clone()).collect())
    );

    let _ = writeln!(
        s,
        "#[doc = \" The controller with the spec's initial estimates and gains.\"]\npub const fn new() -> Self {{ Self {{"
    );
    for (k, est) in law.estimates.iter().enumerate() {
        let _ = writeln!(
            s,
            "{}: {}, {}: {},",
            est.field,
            lit(est.init),
            gain_field(k),
            lit(est.gain)
        );
    }
    if let LawKind::Smooth { eps } = model.law {
        let _ = writeln!(s, "eps: {},", lit(eps));
    }
    let _ = writeln!(s, "limit: {r}::MAX, u_held: {}, rejected: 0,", lit(0.0));
    s.push_str("} }\n");

    let (lets, exprs) = body(&[law.control]);
    let _ = writeln!(
        s,
        "#[doc = \" The control law u(x, e, θ̂): paper {}.\"]
        #[doc = \"\"]
        #[doc = \" The law itself, not guarded: NaN or infinite where the law is (a sample whose squares\"]
        #[doc = \" overflow); on a controller board call [`Self::step`], which rejects such samples.\"]\n#[inline]\npub fn control(&self, {}) -> {r} {{ {lets} {} }}",
        law.cites.join(", "),
        args(true, &[law.control]),
        exprs[0]
    );

    let (lets, exprs) = body(&law.rates);
    let _ = writeln!(
        s,
        "#[doc = \" The update laws θ̂', in the order of [`Self::ESTIMATES`].\"]\n#[inline]\npub fn rates(&self, {}) -> [{r}; {n}] {{ {lets} {} }}",
        args(true, &law.rates),
        array(&exprs, "r")
    );

    let mut roots = vec![law.control];
    roots.extend(&law.rates);
    let (lets, exprs) = body(&roots);
    s.push_str(&step_fn(model, law, &args(true, &roots), &lets, &exprs, r));

    let (lets, exprs) = body(&[law.lyapunov]);
    let _ = writeln!(
        s,
        "#[doc = \" The Lyapunov function V(e, θ̂; θ) of the law, for the true parameters θ.\"]\npub fn lyapunov(&self, {e}: {r}, theta: &[{r}; {p}]) -> {r} {{ {lets} {} }}",
        exprs[0]
    );

    for (fname, doc, root) in [
        (
            "model",
            "The uncertainty f(x, θ) of the spec, for simulation and verification.",
            law.model,
        ),
        ("known", " The known part φ₀(x, e).", law.known),
    ] {
        let (lets, exprs) = body(&[root]);
        let theta = if fname == "model" {
            format!(", {}theta: &[{r}; {p}]", if p == 0 { "_" } else { "" })
        } else {
            String::new()
        };
        let _ = writeln!(
            s,
            "#[doc = {doc:?}]\npub fn {fname}({}{theta}) -> {r} {{ {lets} {} }}",
            args(true, &[root]),
            exprs[0]
        );
    }
    let broots: Vec<Id> = law.bounds.iter().map(|b| b.expr).collect();
    let (lets, exprs) = body(&broots);
    let _ = writeln!(
        s,
        "#[doc = \" The declared (or derived) bounds L(x), in the order of [`Self::BOUNDS`].\"]\npub fn bounds({}) -> [{r}; {m}] {{ {lets} {} }}",
        args(true, &broots),
        array(&exprs, "l")
    );
    s.push_str("}\n\n");

    let _ = writeln!(
        s,
        "impl Default for {name} {{ fn default() -> Self {{ Self::new() }} }}\n"
    );

    // --- the runtime trait
    let xs = |arr: &str| {
        (0..sig.len())
            .map(|i| format!("{arr}[{i}]"))
            .chain(std::iter::once(e.clone()))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let ns = sig.len();
    let _ = writeln!(s, "impl ::lac_runtime::Controller for {name} {{");
    let _ = writeln!(
        s,
        "type Real = {r}; type Signals = [{r}; {ns}]; type Params = [{r}; {p}]; type Estimates = [{r}; {n}]; type Bounds = [{r}; {m}];"
    );
    let _ = writeln!(
        s,
        "const SPEC: &'static str = Self::SPEC; const RATE: {r} = Self::RATE;"
    );
    let _ = writeln!(
        s,
        "fn control(&self, xs: &[{r}; {ns}], {e}: {r}) -> {r} {{ {name}::control(self, {}) }}",
        xs("xs")
    );
    let _ = writeln!(
        s,
        "fn rates(&self, xs: &[{r}; {ns}], {e}: {r}) -> [{r}; {n}] {{ {name}::rates(self, {}) }}",
        xs("xs")
    );
    let _ = writeln!(
        s,
        "fn step(&mut self, xs: &[{r}; {ns}], {e}: {r}, dt: {r}) -> {r} {{ {name}::step(self, {}, dt) }}",
        xs("xs")
    );
    let _ = writeln!(
        s,
        "fn lyapunov(&self, {e}: {r}, theta: &[{r}; {p}]) -> {r} {{ {name}::lyapunov(self, {e}, theta) }}"
    );
    let _ = writeln!(
        s,
        "fn model(xs: &[{r}; {ns}], {e}: {r}, theta: &[{r}; {p}]) -> {r} {{ {name}::model({}, theta) }}",
        xs("xs")
    );
    let _ = writeln!(
        s,
        "fn known(xs: &[{r}; {ns}], {e}: {r}) -> {r} {{ {name}::known({}) }}",
        xs("xs")
    );
    let _ = writeln!(
        s,
        "fn bounds(xs: &[{r}; {ns}], {e}: {r}) -> [{r}; {m}] {{ {name}::bounds({}) }}",
        xs("xs")
    );
    let fields = |f: &dyn Fn(usize) -> String| (0..n).map(f).collect::<Vec<_>>();
    let _ = writeln!(
        s,
        "fn estimates(&self) -> [{r}; {n}] {{ [{}] }}",
        fields(&|k| format!("self.{}", law.estimates[k].field)).join(", ")
    );
    let _ = writeln!(
        s,
        "fn set_estimates(&mut self, v: &[{r}; {n}]) {{ {} }}",
        fields(&|k| format!("self.{} = v[{k}];", law.estimates[k].field)).join(" ")
    );
    let _ = writeln!(
        s,
        "fn gains(&self) -> [{r}; {n}] {{ [{}] }}",
        fields(&|k| format!("self.{}", gain_field(k))).join(", ")
    );
    let _ = writeln!(
        s,
        "fn set_gains(&mut self, v: &[{r}; {n}]) {{ {} }}",
        fields(&|k| format!("self.{} = v[{k}];", gain_field(k))).join(" ")
    );
    let eps = if smooth { "Some(self.eps)" } else { "None" };
    let _ = writeln!(s, "fn eps(&self) -> Option<{r}> {{ {eps} }}");
    s.push_str("fn rejected(&self) -> u32 { self.rejected }\n");
    s.push_str("}\n\n");
    s.push_str(&terms_impl(model, law, &body, r));
    Ok(s)
}

/// The fields of the bad-sample guard of `step`: the plausibility limit, the held u and the
/// count of rejected samples.
fn guard_fields(r: &str) -> String {
    format!(
        "#[doc = \" Largest |u| and |estimate|: `step` saturates u to ±limit and projects the\"]
        #[doc = \" estimates into [−limit, limit]. `{r}::MAX` by default (nothing clamped); set it to\"]
        #[doc = \" the actuator's range, and above the parameters the plant can plausibly have.\"]\npub limit: {r},
        #[doc = \" The last u `step` accepted (0 before the first): what it returns for a rejected sample.\"]\npub u_held: {r},
        #[doc = \" How many samples `step` has rejected (saturating).\"]\npub rejected: u32,\n"
    )
}

/// `step`: u and the rates from one body of `let`s, u and the new estimates checked (and
/// clamped to the limit) by `lac_runtime::guard` and stored only if they are finite; otherwise
/// the estimates are held, the sample is counted and the last accepted u is returned.
fn step_fn(model: &Model, law: &Law, args: &str, lets: &str, exprs: &[String], r: &str) -> String {
    let next = fresh_local(model, "next");
    let fields: Vec<String> = law
        .estimates
        .iter()
        .map(|est| format!("self.{}", est.field))
        .collect();
    let mut s = format!(
        "#[doc = \" One sample: the control u now, then the estimates integrated over `dt` (forward Euler).\"]
        #[doc = \"\"]
        #[doc = \" A sample is rejected when u or a new estimate is not finite (a NaN or infinite\"]
        #[doc = \" measurement, or one whose squares overflow): the estimates are kept, [`Self::rejected`]\"]
        #[doc = \" counts it, and the last accepted u is returned, so the actuator holds its command as\"]
        #[doc = \" over a missed sample. Otherwise u is saturated and the estimates are projected to\"]
        #[doc = \" ±[`Self::limit`].\"]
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
    let _ = write!(
        s,
        "let mut {next} = [{}];
        if !::lac_runtime::guard(self.limit, &mut u, &mut {next}) {{
            self.rejected = self.rejected.saturating_add(1);
            return self.u_held;
        }}
        [{}] = {next};
        self.u_held = u;
        u }}\n",
        news.join(", "),
        fields.join(", ")
    );
    s
}

/// `base`, or `base` with `_`s appended until no signal or the error has that name.
fn fresh_local(model: &Model, base: &str) -> String {
    let mut name = base.to_owned();
    while model.signals.iter().any(|x| *x == name) || model.error == name {
        name.push('_');
    }
    name
}

/// Every constant the emitted code holds must be finite in its float type. The spec's own
/// numbers are checked at their token when lowered; this catches what the derivation makes of
/// them (L·ℓ of a product term) and what `real f32` cannot hold (beyond f32::MAX).
fn check_constants(model: &Model, law: &Law) -> Result<(), syn::Error> {
    let fits = |x: f64| match model.real {
        Real::F64 => x.is_finite(),
        Real::F32 => (x as f32).is_finite(),
    };
    let limit = match model.real {
        Real::F64 => "±1.7976931348623157e308 (f64::MAX)",
        Real::F32 => "±3.4028235e38 (f32::MAX) under `real f32`",
    };
    let fail = |what: &str, shown: String| {
        Err(syn::Error::new(
            model.name.span(),
            format!(
                "{what} needs the constant {shown}, which emitted code cannot hold: the spec's numbers, and what the law makes of them (such as L·ℓ of a product term), must stay within {limit}"
            ),
        ))
    };
    for (what, roots) in constant_roots(model, law) {
        let live = model.graph.reachable_from(&roots);
        for (i, node) in model.graph.nodes()[..live.len()].iter().enumerate() {
            if let (true, Node::Const(k)) = (live[i], node) {
                let c = model.graph.constant_at(*k);
                if !fits(c.value) {
                    return fail(what, approx(c));
                }
            }
        }
    }
    let eps = match model.law {
        LawKind::Smooth { eps } => eps,
        LawKind::Sign => 1.0,
    };
    let mut scalars = vec![("the rate k".to_owned(), model.rate), ("ε".into(), eps)];
    for est in &law.estimates {
        scalars.push((format!("the initial value of `{}`", est.field), est.init));
        scalars.push((format!("the gain of `{}`", est.field), est.gain));
    }
    match scalars.into_iter().find(|&(_, x)| !fits(x)) {
        Some((what, x)) => fail(&what, format!("{x:e}")),
        None => Ok(()),
    }
}

/// The expressions emitted, by what a reader would call them.
fn constant_roots(model: &Model, law: &Law) -> Vec<(&'static str, Vec<Id>)> {
    let mut factors = Vec::new();
    for term in &model.terms {
        if let TermModel::Product { g, h, .. } = &term.kind {
            factors.extend(g.iter().chain(h));
        }
    }
    vec![
        ("the control law", vec![law.control]),
        ("the update laws", law.rates.clone()),
        ("the Lyapunov function", vec![law.lyapunov]),
        ("the model f", vec![law.model, law.known]),
        ("the bounds", law.bounds.iter().map(|b| b.expr).collect()),
        ("the terms", law.terms.clone()),
        ("the product factors", factors),
        (
            "the product weights",
            law.products.iter().flat_map(|w| [w.w1, w.w2]).collect(),
        ),
    ]
}

/// A constant for a message: its f64 value, or for an exact one beyond f64 its magnitude
/// (`≈ 1.000e400`).
fn approx(c: &Constant) -> String {
    match &c.exact {
        Some(q) if !c.value.is_finite() => {
            let digits = |n: &num_bigint::BigInt| n.magnitude().to_string();
            let (n, d) = (digits(q.numer()), digits(q.denom()));
            let lead = |s: &str| {
                let m = s.len().min(16);
                s[..m].parse::<f64>().unwrap_or(1.0) / 10f64.powi(m as i32 - 1)
            };
            let mut m = lead(&n) / lead(&d);
            let mut exp = n.len() as i64 - d.len() as i64;
            if m < 1.0 {
                m *= 10.0;
                exp -= 1;
            }
            let sign = if q.numer().sign() == num_bigint::Sign::Minus {
                "-"
            } else {
                ""
            };
            format!("≈ {sign}{m:.3}e{exp}")
        }
        _ => format!("{:e}", c.value),
    }
}

/// The struct's field names must be distinct: two estimates can meet in one name (a labeled
/// term's `label_a_hat` and a parameter `label_a`), which no valid Rust struct allows.
fn check_fields(model: &Model, law: &Law) -> Result<(), syn::Error> {
    let mut fields: Vec<String> = law.estimates.iter().map(|e| e.field.clone()).collect();
    fields.extend((0..law.estimates.len()).map(|k| gain_name(&law.estimates[k].field)));
    fields.extend(["eps", "limit", "u_held", "rejected"].map(String::from));
    for (i, f) in fields.iter().enumerate() {
        if fields[..i].contains(f) {
            return Err(syn::Error::new(
                model.name.span(),
                format!(
                    "two of the controller's fields would be named `{f}` (estimates are named after their term's label and parameter): rename a label or a parameter"
                ),
            ));
        }
    }
    Ok(())
}

/// The gain field of an estimate field: `gamma_` and the field without its `_hat`.
fn gain_name(field: &str) -> String {
    format!("gamma_{}", field.strip_suffix("_hat").unwrap_or(field))
}

/// Prints roots as Rust: the `let`s they share and one expression per root.
type Body<'a> = dyn Fn(&[Id]) -> (String, Vec<String>) + 'a;

/// `impl lac_runtime::Terms`: each term's f_t, each product's g_k and h_k, and its weights,
/// selected by index (for the property tests of the lemmas; not on the control path).
fn terms_impl(model: &Model, law: &Law, body: &Body, r: &str) -> String {
    let name = model.name.to_string();
    let ns = model.signals.len();
    let p = model.params.len();
    let e = model.error.to_string();
    let unpack = format!(
        "let [{}] = *xs;",
        model
            .signals
            .iter()
            .map(|s| s.to_string())
            .collect::<Vec<_>>()
            .join(", ")
    );
    let arm = |pat: String, root: Id| {
        let (lets, exprs) = body(&[root]);
        format!("{pat} => {{ {lets} {} }}", exprs[0])
    };
    let mut terms = Vec::new();
    let mut factors = Vec::new();
    let mut weights = Vec::new();
    for (t, &f) in law.terms.iter().enumerate() {
        terms.push(arm(format!("{t}"), f));
        if let TermModel::Product { g, h, .. } = &model.terms[t].kind {
            for (which, comps) in [g, h].into_iter().enumerate() {
                for (k, &c) in comps.iter().enumerate() {
                    factors.push(arm(format!("({t}, {which}, {k})"), c));
                }
            }
        }
    }
    for w in &law.products {
        let (lets, exprs) = body(&[w.w1, w.w2]);
        weights.push(format!("{} => {{ {lets} {} }}", w.term, array(&exprs, "w")));
    }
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
