//! C99 for a chain's design (paper §3): `name.h` and `name.c` from the same IR nodes the Rust is
//! printed from ([`super::emit`]), with the helpers, tables and file layout of a controller's C
//! ([`crate::emit::c`]).
//!
//! The state struct holds what the Rust struct holds: the estimates `beta_hat[P]`, the last
//! accepted u and the rejected-sample count. The design's γⱼ, kᵢ, ε and σ are built into the
//! law's code (every partial ∂αᵢ₋₁/∂· is derived with them as numbers), so they are tables and
//! macros to read — `PREFIX_GAINS`, `PREFIX_RATES`, `PREFIX_EPS`, … — not members to set, as a
//! robot's Λ and K_D. A chain has no parameter boxes and no `limit u`: `step` integrates the
//! estimates, rejects a non-finite sample (the estimates kept, `rejected` counted, the last u
//! returned) and stores, operation for operation as the Rust `step`.

use std::fmt::Write;

use crate::backstep::CompiledChain;
use crate::backstep::design::KAPPA;
use crate::emit::c::{
    CFn, CSource, CTable, c_string, check_keywords, estimate_api, estimate_macros, for_each,
    header_top, lit, next_estimates, snake,
};
use crate::ir::print::{Printer, Style, helper};
use crate::ir::{Id, Var};
use crate::model::Real;

/// Emits the chain's controller as C99, the files named `{base}.h` and `{base}.c` (the header
/// alone, defining everything `static inline`, when `header_only`), in the chain's float type;
/// the error at the chain's name when its name is a C keyword.
pub fn emit(
    c: &CompiledChain,
    spec_text: &str,
    base: &str,
    header_only: bool,
) -> Result<CSource, syn::Error> {
    let real = c.chain.real;
    let cx = ChainC::new(c, base, real);
    check_keywords([cx.ty.as_str(), cx.prefix.as_str()], &c.chain.name)?;
    let (top, guard) = cx.header_types(spec_text, header_only);
    let (_, accessors) = estimate_api(&cx.prefix, &cx.ty, cx.r, &cx.fields);
    let mut funs = cx.functions();
    funs.extend(accessors);
    Ok(crate::emit::c::files(
        top,
        &guard,
        base,
        real,
        &cx.tables(),
        &funs,
        header_only,
    ))
}

/// A chain's design on its way to C: the names everything is printed with.
struct ChainC<'a> {
    c: &'a CompiledChain,
    real: Real,
    /// `double` or `float`.
    r: &'static str,
    /// The struct's type name, the spec's.
    ty: String,
    /// The functions' prefix: the name in snake case.
    prefix: String,
    /// `{base}.h`.
    base: String,
    /// n, the states.
    n: usize,
    /// The estimates' members, `beta_hat[j]`.
    fields: Vec<String>,
}

impl<'a> ChainC<'a> {
    fn new(c: &'a CompiledChain, base: &str, real: Real) -> Self {
        let p = c.chain.params.len();
        ChainC {
            c,
            real,
            r: match real {
                Real::F64 => "double",
                Real::F32 => "float",
            },
            ty: c.chain.name.to_string(),
            prefix: snake(&c.chain.name.to_string()),
            base: base.to_owned(),
            n: c.chain.states.len(),
            fields: (0..p).map(|j| format!("beta_hat[{j}]")).collect(),
        }
    }

    fn var_name(v: Var) -> String {
        match v {
            Var::Signal(i) => format!("x[{i}]"),
            Var::Estimate(j) => format!("self->beta_hat[{j}]"),
            Var::Param(j) => format!("theta[{j}]"),
            Var::Time => "t".into(),
            Var::Input => "u".into(),
            other => format!("{other:?}"),
        }
    }

    /// `(void)a;` for each argument: a function may ignore some, which `-Wextra` flags.
    fn voids(args: &[&str]) -> String {
        args.iter().map(|a| format!("    (void){a};\n")).collect()
    }

    /// The shared `const` locals of `roots` and one expression per root.
    fn body(&self, roots: &[Id]) -> (String, Vec<String>) {
        let name = Self::var_name;
        let mut pr = Printer::new(&self.c.chain.graph, Style::C(self.real), &name);
        let mut s = String::new();
        for (name, value) in pr.lets(roots, &[]) {
            let _ = writeln!(s, "    const {} {name} = {value};", self.r);
        }
        (s, roots.iter().map(|&id| pr.expr(id)).collect())
    }

    /// `(void)`s of `args`, the locals of `roots` and `out[k] = root_k;`.
    fn store(&self, args: &[&str], roots: &[Id], out: &str) -> String {
        let (lets, exprs) = self.body(roots);
        let mut s = format!("{}{lets}", Self::voids(args));
        for (k, x) in exprs.iter().enumerate() {
            let _ = writeln!(s, "    {out}[{k}] = {x};");
        }
        s
    }

    /// The header up to its functions: the comment, the include guard (returned too), the
    /// counts, the design's scalars and the state struct.
    fn header_types(&self, spec_text: &str, header_only: bool) -> (String, String) {
        let chain = &self.c.chain;
        let (mut s, guard) = header_top(
            header_only,
            &self.base,
            &chain.doc,
            "Adaptive backstepping controller of a strict-feedback chain, derived by lipschitz-ac: paper §3, tuning functions, one estimate of beta_j = |theta_j - theta0_j| per parameter (docs/backstepping.md).",
            &super::readable::law_text(self.c),
            spec_text,
        );
        let (upper, r, n) = (self.prefix.to_uppercase(), self.r, self.n);
        let states: Vec<String> = chain.states.iter().map(|x| x.to_string()).collect();
        let params: Vec<String> = chain.params.iter().map(|q| q.name.to_string()).collect();
        let _ = writeln!(
            s,
            "/* States x, in the order of `x` arguments: {}. */\n#define {upper}_STATES {n}",
            states.join(", ")
        );
        let _ = writeln!(
            s,
            "/* Parameters theta, in the order of `theta` and `beta` arguments: {}. */\n#define {upper}_PARAMS {}",
            params.join(", "),
            params.len()
        );
        s.push_str(&estimate_macros(&upper, &self.prefix, &params));
        let mut scalar = |name: &str, doc: &str, value: f64| {
            let _ = writeln!(
                s,
                "/* {doc}, fixed at generation (the law's code is built on it). */\n#define {upper}_{name} ({})",
                lit(self.real, value)
            );
        };
        scalar(
            "EPS",
            "epsilon of every level's robust term z*M*tanh(z*M/epsilon)",
            chain.eps,
        );
        scalar(
            "LEAKAGE",
            "sigma of the update beta_hat' = gamma*(tau - sigma*beta_hat)",
            chain.leakage,
        );
        scalar(
            "KAPPA",
            "kappa of |s|*m <= s*m*tanh(s*m/epsilon) + kappa*epsilon",
            KAPPA,
        );
        let p = chain.params.len().max(1);
        let _ = writeln!(
            s,
            "\n/* The controller's state: `{prefix}_init` sets the spec's values. */\ntypedef struct {{\n    {r} beta_hat[{p}]; /* the estimates of beta_j, in the order of {upper}_ESTIMATE_NAMES */\n    {r} u_held; /* the last u `step` accepted (0 before the first): what it returns for a rejected sample */\n    uint32_t rejected; /* samples `step` rejected (saturating) */\n}} {};\n",
            self.ty,
            prefix = self.prefix,
        );
        (s, guard)
    }

    /// The header's tables: the estimates' names (the parameters'), θ₀, γ, β̂(0) and k.
    fn tables(&self) -> Vec<CTable> {
        let chain = &self.c.chain;
        let upper = self.prefix.to_uppercase();
        let ty = match self.real {
            Real::F64 => "const double",
            Real::F32 => "const float",
        };
        let fixed = |what: &str, name: &str, v: Vec<f64>| CTable {
            doc: format!("{what}, fixed at generation (the law's code is built on it)."),
            ty,
            name: format!("{upper}_{name}"),
            items: v.iter().map(|&x| lit(self.real, x)).collect(),
        };
        let names = CTable {
            doc: format!(
                "The parameters whose beta_j = |theta_j - theta0_j| the estimates track, in the order of `{p}_estimates` and `{p}_set_estimates`.",
                p = self.prefix
            ),
            ty: "const char *const",
            name: format!("{upper}_ESTIMATE_NAMES"),
            items: chain
                .params
                .iter()
                .map(|q| c_string(&q.name.to_string()))
                .collect(),
        };
        let params = &chain.params;
        vec![
            names,
            fixed(
                "theta0_j, the reference point of each parameter",
                "REFERENCE",
                chain.references.iter().map(|r| r.value).collect(),
            ),
            fixed(
                "The adaptation gains gamma_j",
                "GAINS",
                params.iter().map(|q| q.gain).collect(),
            ),
            fixed(
                "The initial estimates beta_hat_j(0) >= 0",
                "INIT",
                params.iter().map(|q| q.init).collect(),
            ),
            fixed("The rates k_1 .. k_n", "RATES", chain.rates.clone()),
        ]
    }

    fn signatures(&self) -> [String; 7] {
        let (ty, p, r, n) = (&self.ty, &self.prefix, self.r, self.n);
        let args = format!("const {r} x[{n}], {r} t");
        [
            format!("void {p}_init({ty} *self)"),
            format!("void {p}_errors(const {ty} *self, {args}, {r} z[{n}])"),
            format!("{r} {p}_control(const {ty} *self, {args})"),
            format!("void {p}_rates(const {ty} *self, {args}, {r} *out)"),
            format!("{r} {p}_step({ty} *self, {args}, {r} dt)"),
            format!("{r} {p}_lyapunov(const {ty} *self, {args}, const {r} *beta)"),
            format!("void {p}_dynamics(const {r} x[{n}], const {r} *theta, {r} u, {r} dx[{n}])"),
        ]
    }

    /// init, errors, control, rates, step, lyapunov and dynamics.
    fn functions(&self) -> Vec<CFn> {
        let docs = [
            "The spec's initial estimates, nothing held or rejected.",
            "The errors z_i = x_i - y_d^(i-1)(t) - alpha_(i-1)(x, beta_hat, t) into z[0 .. STATES).",
            "The control u = (alpha_n + y_d^(n))/b(x), unguarded: NaN or infinite where the law is.",
            "The update laws beta_hat_j' = gamma_j*(tau_nj - sigma*beta_hat_j) into out[0 .. ESTIMATES).",
            "One sample: u now, then the estimates over dt (forward Euler). A sample whose u or new\n * estimates are not finite is rejected: the estimates are kept, `rejected` counts it and the\n * last accepted u is returned.",
            "V = sum z_i^2/2 + sum (beta_hat_j - beta_j)^2/(2 gamma_j) for the true beta[0 .. PARAMS).",
            "The chain x' = f(x, theta, u) as the spec writes it, into dx[0 .. STATES), for simulation.",
        ];
        let (d, chain) = (&self.c.design, &self.c.chain);
        let rhs: Vec<Id> = chain.levels.iter().map(|l| l.rhs).collect();
        let (lets, u) = self.body(&[d.u]);
        let bodies = [
            self.init_body(),
            self.store(&["self", "x", "t"], &d.z, "z"),
            format!(
                "{}{lets}    return {};\n",
                Self::voids(&["self", "x", "t"]),
                u[0]
            ),
            self.rates_body(),
            self.step_body(),
            self.lyapunov_body(),
            self.store(&["x", "theta", "u"], &rhs, "dx"),
        ];
        CFn::all(self.signatures(), docs, bodies)
    }

    fn init_body(&self) -> String {
        let upper = self.prefix.to_uppercase();
        let mut s = for_each(
            "k",
            self.c.chain.params.len(),
            &format!("self->beta_hat[k] = {upper}_INIT[k];"),
        );
        let _ = writeln!(
            s,
            "    self->u_held = {};\n    self->rejected = 0;",
            lit(self.real, 0.0)
        );
        s
    }

    fn rates_body(&self) -> String {
        let s = self.store(&["self", "x", "t"], &self.c.design.rates, "out");
        if self.c.design.rates.is_empty() {
            return format!("{s}    (void)out;\n");
        }
        s
    }

    /// As the Rust `step`: u and the rates from one body of locals, the new estimates, the
    /// finiteness test, the store.
    fn step_body(&self) -> String {
        let d = &self.c.design;
        let mut roots = vec![d.u];
        roots.extend(&d.rates);
        let (lets, exprs) = self.body(&roots);
        let p = d.rates.len();
        let mut s = format!("{}{lets}", Self::voids(&["x", "t"]));
        let _ = writeln!(s, "    const {} u = {};", self.r, exprs[0]);
        if p > 0 {
            let _ = writeln!(s, "    {} next[{p}];", self.r);
        }
        s.push_str(&next_estimates("next", &self.fields, &exprs[1..], false));
        let nonfinite = helper(self.real, "nonfinite");
        let _ = writeln!(s, "    uint64_t bad = {nonfinite}(u);");
        s.push_str(&for_each("k", p, &format!("bad |= {nonfinite}(next[k]);")));
        s.push_str("    if (bad << 1 != 0) {\n        if (self->rejected < UINT32_MAX) {\n            self->rejected++;\n        }\n        return self->u_held;\n    }\n");
        s.push_str(&for_each("k", p, "self->beta_hat[k] = next[k];"));
        s.push_str("    self->u_held = u;\n    return u;\n");
        s
    }

    /// As the Rust `lyapunov`: the errors, then Σ zᵢ²/2 and Σ (β̂ⱼ − βⱼ)²/(2γⱼ) in that order.
    fn lyapunov_body(&self) -> String {
        let (r, n, p) = (self.r, self.n, self.c.chain.params.len());
        let upper = self.prefix.to_uppercase();
        let (half, two) = (lit(self.real, 0.5), lit(self.real, 2.0));
        let mut s = format!(
            "    {r} z[{n}];\n    {prefix}_errors(self, x, t, z);\n    {r} v = {};\n",
            lit(self.real, 0.0),
            prefix = self.prefix
        );
        s.push_str(&for_each("i", n, &format!("v += {half} * z[i] * z[i];")));
        s.push_str(&for_each(
            "j",
            p,
            &format!(
                "const {r} d = self->beta_hat[j] - beta[j];\n        v += d * d / ({two} * {upper}_GAINS[j]);"
            ),
        ));
        if p == 0 {
            s.push_str("    (void)beta;\n");
        }
        s.push_str("    return v;\n");
        s
    }
}
