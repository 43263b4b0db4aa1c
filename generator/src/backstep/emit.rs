//! The "emit" stage of §3: the chain's design as a `no_std` Rust controller (f64, or f32 under
//! `real f32`; math through the runtime's libm), printed from the design's IR nodes with shared
//! subexpressions as `let`s.

use std::fmt::Write;

use crate::backstep::design::{Design, KAPPA};
use crate::backstep::model::Chain;
use crate::ir::print::{Printer, Style};
use crate::ir::{Id, Var};
use crate::model::Real;

/// The Rust items of the controller: the struct, its constants, `errors`, `control`, `rates`,
/// `step`, `lyapunov` and the chain's `dynamics`.
pub fn emit(chain: &Chain, design: &Design, spec: &str) -> String {
    let (n, p, r) = (
        chain.states.len(),
        chain.params.len(),
        rust_type(chain.real),
    );
    let name = chain.name.to_string();
    let vis = &chain.vis;
    let vis = quote::quote!(#vis).to_string();
    let vis = if vis.is_empty() {
        String::new()
    } else {
        format!("{vis} ")
    };
    let mut out = String::new();
    for line in &chain.doc {
        let _ = writeln!(out, "///{line}");
    }
    if !chain.doc.is_empty() {
        out.push_str("///\n");
    }
    let _ = writeln!(
        out,
        "/// Adaptive backstepping controller of a strict-feedback chain, derived by lipschitz-ac \
         from its spec (see [`{name}::SPEC`]): paper §3, tuning functions, one estimate β̂ⱼ of \
         βⱼ = |θⱼ − θ₀ⱼ| per parameter (docs/backstepping.md).\n\
         #[derive(Clone, Copy, Debug, PartialEq)]\n\
         {vis}struct {name} {{\n\
         /// β̂ⱼ, in the order of [`Self::ESTIMATES`].\n\
         pub beta_hat: [{r}; {p}],\n\
         /// The last u `step` accepted (0 before the first): what it returns for a rejected sample.\n\
         pub u_held: {r},\n\
         /// How many samples `step` has rejected (saturating).\n\
         pub rejected: u32,\n\
         }}"
    );
    let _ = writeln!(
        out,
        "#[allow(dead_code, unused_variables, clippy::all)]\nimpl {name} {{"
    );
    out.push_str(&constants(chain, spec));
    out.push_str(&functions(chain, design, n, p));
    out.push_str("}\n");
    let _ = writeln!(
        out,
        "impl Default for {name} {{ fn default() -> Self {{ Self::new() }} }}"
    );
    out
}

/// `f64` or `f32`.
fn rust_type(real: Real) -> &'static str {
    match real {
        Real::F64 => "f64",
        Real::F32 => "f32",
    }
}

fn constants(chain: &Chain, spec: &str) -> String {
    let (n, p, r) = (
        chain.states.len(),
        chain.params.len(),
        rust_type(chain.real),
    );
    let hashes = "#".repeat(hashes_needed(spec));
    let names: Vec<String> = chain
        .params
        .iter()
        .map(|q| format!("\"{}\"", q.name))
        .collect();
    let list = |v: Vec<f64>| {
        v.iter()
            .map(|x| format!("{x:?}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let gains = list(chain.params.iter().map(|q| q.gain).collect());
    let inits = list(chain.params.iter().map(|q| q.init).collect());
    let refs = list(chain.references.iter().map(|r| r.value).collect());
    let rates = list(chain.rates.clone());
    format!(
        "/// The spec this controller was generated from.\n\
         pub const SPEC: &'static str = r{hashes}\"{spec}\"{hashes};\n\
         /// The parameters θⱼ whose βⱼ = |θⱼ − θ₀ⱼ| the estimates track.\n\
         pub const ESTIMATES: [&'static str; {p}] = [{names}];\n\
         /// θ₀ⱼ, the reference point of each parameter.\n\
         pub const REFERENCE: [{r}; {p}] = [{refs}];\n\
         /// The adaptation gains γⱼ.\n\
         pub const GAINS: [{r}; {p}] = [{gains}];\n\
         /// The initial estimates β̂ⱼ(0) ≥ 0.\n\
         pub const INIT: [{r}; {p}] = [{inits}];\n\
         /// The rates k₁ … kₙ.\n\
         pub const RATES: [{r}; {n}] = [{rates}];\n\
         /// ε of every level's robust term z·M·tanh(z·M/ε).\n\
         pub const EPS: {r} = {eps:?};\n\
         /// σ of the update β̂̇ = γ(τ − σβ̂).\n\
         pub const LEAKAGE: {r} = {sigma:?};\n\
         /// κ of |s|·m ≤ s·m·tanh(s·m/ε) + κ·ε.\n\
         pub const KAPPA: {r} = {KAPPA:?};\n\
         /// The controller with its estimates at [`Self::INIT`].\n\
         pub const fn new() -> Self {{ Self {{ beta_hat: Self::INIT, u_held: 0.0, rejected: 0 }} }}\n",
        names = names.join(", "),
        eps = chain.eps,
        sigma = chain.leakage,
    )
}

fn hashes_needed(spec: &str) -> usize {
    (1..)
        .find(|&k| !spec.contains(&format!("\"{}", "#".repeat(k))))
        .unwrap_or(1)
}

/// A variable as the emitted code names it.
fn var_name(v: Var) -> String {
    match v {
        Var::Signal(i) => format!("x[{i}]"),
        Var::Estimate(j) => format!("self.beta_hat[{j}]"),
        Var::Param(j) => format!("theta[{j}]"),
        Var::Time => "t".into(),
        Var::Input => "u".into(),
        other => format!("{other:?}"),
    }
}

/// `let`s of the shared subexpressions of `roots`, then `tail` with each root printed.
fn body(chain: &Chain, roots: &[Id], tail: impl Fn(&[String]) -> String) -> String {
    let mut pr = Printer::new(&chain.graph, Style::Rust(chain.real), &var_name);
    let lets = pr.let_statements(roots, &[]);
    let printed: Vec<String> = roots.iter().map(|&r| pr.expr(r)).collect();
    format!("{lets}{}", tail(&printed))
}

fn functions(chain: &Chain, d: &Design, n: usize, p: usize) -> String {
    let r = rust_type(chain.real);
    let array = |v: &[String]| format!("[{}]", v.join(", "));
    let errors = body(chain, &d.z, array);
    let control = body(chain, &[d.u], |v| v[0].clone());
    let rates = body(chain, &d.rates, array);
    let rhs: Vec<Id> = chain.levels.iter().map(|l| l.rhs).collect();
    let dynamics = body(chain, &rhs, array);
    let mut both = vec![d.u];
    both.extend(&d.rates);
    let step = body(chain, &both, |v| {
        format!("let u = {};\nlet r = [{}];", v[0], v[1..].join(", "))
    });
    format!(
        "/// The errors zᵢ = xᵢ − y_d⁽ⁱ⁻¹⁾ − αᵢ₋₁(x̄ᵢ₋₁, β̂, t).\n\
         #[inline]\npub fn errors(&self, x: &[{r}; {n}], t: {r}) -> [{r}; {n}] {{\n{errors}\n}}\n\
         /// The control u = (αₙ + y_d⁽ⁿ⁾)/b(x).\n\
         #[inline]\npub fn control(&self, x: &[{r}; {n}], t: {r}) -> {r} {{\n{control}\n}}\n\
         /// The update laws β̂̇ⱼ = γⱼ·(τₙⱼ − σ·β̂ⱼ), in the order of [`Self::ESTIMATES`].\n\
         #[inline]\npub fn rates(&self, x: &[{r}; {n}], t: {r}) -> [{r}; {p}] {{\n{rates}\n}}\n\
         /// One sample: u now, then the estimates integrated over `dt` (forward Euler). A sample \
         whose u or new estimates are not finite is rejected: the estimates are kept, \
         [`Self::rejected`] counts it, and the last accepted u is returned.\n\
         #[inline]\npub fn step(&mut self, x: &[{r}; {n}], t: {r}, dt: {r}) -> {r} {{\n{step}\n\
         let mut next = self.beta_hat;\n\
         for (b, r) in next.iter_mut().zip(r) {{ *b += dt * r; }}\n\
         if !u.is_finite() || next.iter().any(|b| !b.is_finite()) {{\n\
         self.rejected = self.rejected.saturating_add(1);\nreturn self.u_held;\n}}\n\
         self.beta_hat = next;\nself.u_held = u;\nu\n}}\n\
         /// V = Σᵢ zᵢ²/2 + Σⱼ (β̂ⱼ − βⱼ)²/(2γⱼ) for the true βⱼ = |θⱼ − θ₀ⱼ|.\n\
         pub fn lyapunov(&self, x: &[{r}; {n}], t: {r}, beta: &[{r}; {p}]) -> {r} {{\n\
         let z = self.errors(x, t);\nlet mut v = 0.0;\n\
         for zi in z {{ v += 0.5 * zi * zi; }}\n\
         for j in 0..{p} {{ let d = self.beta_hat[j] - beta[j]; v += d * d / (2.0 * Self::GAINS[j]); }}\n\
         v\n}}\n\
         /// The chain ẋ(x, θ, u) as the spec writes it, for simulation.\n\
         pub fn dynamics(x: &[{r}; {n}], theta: &[{r}; {p}], u: {r}) -> [{r}; {n}] {{\n{dynamics}\n}}\n"
    )
}
