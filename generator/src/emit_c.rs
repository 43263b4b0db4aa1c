//! C99 for a derived controller law: a header and a source file from the same IR the Rust is
//! emitted from, for boards whose firmware is C.
//!
//! The header declares a state struct (estimates, gains, ε, the bad-sample guard) and
//! `prefix_init`, `prefix_control`, `prefix_rates`, `prefix_step` and `prefix_lyapunov`; the
//! source defines them with `static inline` helpers for sgn, sat, the projection, the actuator
//! clip and the guard, each the C twin of `lac_runtime`'s. No allocation, no globals, `double` or
//! `float` as the spec's `real` says, and nothing beyond `<math.h>` and `<stdint.h>`: the code is
//! clean under `-std=c99 -pedantic -Wall -Wextra -Werror`. `step` does what the Rust `step`
//! does, operation for operation: the same expressions in the same order, so the two agree to
//! the last bit wherever the C library's `exp`, `sin`, … agree with `libm`'s.

use std::fmt::Write;

use crate::emit::fresh_local;
use crate::ir::{Id, Var};
use crate::law::Law;
use crate::model::{LawKind, Model, Real};
use crate::print::{Printer, Style};
use crate::readable;

/// A controller as C: `name.h` and `name.c`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CSource {
    /// The header.
    pub header: String,
    /// The source, which includes `{base}.h`.
    pub source: String,
}

/// C keywords (C99) a spec's Rust-valid name may still be: such a name cannot be emitted as C.
const C_KEYWORDS: [&str; 22] = [
    "auto", "char", "default", "double", "extern", "float", "goto", "int", "long", "register",
    "short", "signed", "sizeof", "switch", "typedef", "union", "unsigned", "volatile", "inline",
    "restrict", "case", "void",
];

/// Emits the controller as C99, the files named `{base}.h` and `{base}.c`; the error at the
/// controller's name when a name the C uses is a C keyword.
pub fn emit(model: &Model, law: &Law, spec_text: &str, base: &str) -> Result<CSource, syn::Error> {
    let cx = CEmitter::new(model, law, base);
    cx.check_names()?;
    Ok(CSource {
        header: cx.header(spec_text),
        source: cx.source(),
    })
}

/// A controller's law on its way to C: the names everything is printed with.
struct CEmitter<'a> {
    model: &'a Model,
    law: &'a Law,
    /// `double` or `float`.
    r: &'static str,
    /// The struct's type name, the spec's.
    ty: String,
    /// The functions' prefix: the name in snake case.
    prefix: String,
    /// `{base}.h`.
    base: String,
    sig: Vec<String>,
    e: String,
    /// The estimates' fields, then their gains'.
    fields: Vec<String>,
    gains: Vec<String>,
}

impl<'a> CEmitter<'a> {
    fn new(model: &'a Model, law: &'a Law, base: &str) -> Self {
        let fields: Vec<String> = law.estimates.iter().map(|e| e.field.clone()).collect();
        let gains = fields.iter().map(|f| crate::emit::gain_name(f)).collect();
        CEmitter {
            model,
            law,
            r: match model.real {
                Real::F64 => "double",
                Real::F32 => "float",
            },
            ty: model.name.to_string(),
            prefix: snake(&model.name.to_string()),
            base: base.to_owned(),
            sig: model.signals.iter().map(|s| s.to_string()).collect(),
            e: model.error.to_string(),
            fields,
            gains,
        }
    }

    fn check_names(&self) -> Result<(), syn::Error> {
        let names = self
            .sig
            .iter()
            .chain(std::iter::once(&self.e))
            .chain(&self.fields)
            .chain(&self.gains);
        check_keywords(names.map(String::as_str), &self.model.name)
    }

    /// A literal of the float type.
    fn lit(&self, x: f64) -> String {
        lit(self.model.real, x)
    }

    /// A literal of the float type at or beyond `x`: above it when `up`, else below (as the
    /// Rust emitter's, so the boxes are the same).
    fn lit_outward(&self, x: f64, up: bool) -> String {
        match self.model.real {
            Real::F64 => format!("{x:?}"),
            Real::F32 => format!("{:?}f", crate::emit::f32_outward(x, up)),
        }
    }

    fn var_name(&self, v: Var) -> String {
        match v {
            Var::Signal(i) => self.sig[usize::from(i)].clone(),
            Var::Error => self.e.clone(),
            Var::Param(j) => format!("theta[{j}]"),
            Var::Estimate(k) => format!("self->{}", self.fields[usize::from(k)]),
            Var::Gain(k) => format!("self->{}", self.gains[usize::from(k)]),
            Var::Eps => "self->eps".into(),
            Var::State(i) => format!("state{i}"),
            Var::Input => "u".into(),
            Var::Time => "t".into(),
        }
    }

    /// The shared `const` locals of `roots` and one expression per root.
    fn body(&self, roots: &[Id]) -> (String, Vec<String>) {
        let law = self.law;
        let hints = [
            (law.sigma, "sigma"),
            (law.ebar, "e_bar"),
            (law.abs_ebar, "abs_e_bar"),
        ];
        let var_name = |v| self.var_name(v);
        let mut pr = Printer::new(&self.model.graph, Style::C(self.model.real), &var_name);
        let lets = pr.lets(roots, &hints);
        let mut s = String::new();
        for (name, value) in lets {
            let _ = writeln!(s, "    const {} {name} = {value};", self.r);
        }
        (s, roots.iter().map(|&id| pr.expr(id)).collect())
    }

    /// `(void)x;` for each argument, so `-Wextra` does not flag the ones a function ignores.
    fn voids(&self, args: &[&str]) -> String {
        args.iter().map(|a| format!("    (void){a};\n")).collect()
    }

    /// `double v, double e` (every signal, then the error).
    fn signal_args(&self) -> String {
        self.sig
            .iter()
            .chain(std::iter::once(&self.e))
            .map(|s| format!("{} {s}", self.r))
            .collect::<Vec<_>>()
            .join(", ")
    }

    fn signal_names(&self) -> Vec<&str> {
        self.sig
            .iter()
            .chain(std::iter::once(&self.e))
            .map(String::as_str)
            .collect()
    }

    fn signatures(&self) -> [String; 5] {
        let (ty, p, r) = (&self.ty, &self.prefix, self.r);
        let args = self.signal_args();
        [
            format!("void {p}_init({ty} *self)"),
            format!("{r} {p}_control(const {ty} *self, {args})"),
            format!("void {p}_rates(const {ty} *self, {args}, {r} *out)"),
            format!("{r} {p}_step({ty} *self, {args}, {r} dt)"),
            format!(
                "{r} {p}_lyapunov(const {ty} *self, {r} {}, const {r} *theta)",
                self.e
            ),
        ]
    }

    fn header(&self, spec_text: &str) -> String {
        let (model, law, r) = (self.model, self.law, self.r);
        let (mut s, guard) = header_top(
            &self.base,
            &model.doc,
            &format!(
                "Adaptive controller derived by lipschitz-ac: paper {}.",
                law.cites.join(", ")
            ),
            &readable::law_text(model, law),
            spec_text,
        );
        let p = self.prefix.to_uppercase();
        let _ = writeln!(
            s,
            "/* Measured signals, in argument order: {}. */\n#define {p}_SIGNALS {}",
            self.sig.join(", "),
            self.sig.len()
        );
        let params: Vec<String> = model.params.iter().map(|q| q.name.to_string()).collect();
        let _ = writeln!(
            s,
            "/* Parameters θ, in the order of `theta` arguments: {}. */\n#define {p}_PARAMS {}",
            params.join(", "),
            params.len()
        );
        let _ = writeln!(
            s,
            "/* Estimates, in the order of `{}_rates`: {}. */\n#define {p}_ESTIMATES {}\n",
            self.prefix,
            self.fields.join(", "),
            self.fields.len()
        );
        s.push_str(&struct_open(
            r,
            &self.prefix,
            &law.estimates,
            &self.fields,
            &self.gains,
        ));
        if matches!(model.law, LawKind::Smooth { .. }) {
            let _ = writeln!(
                s,
                "    {r} eps; /* boundary-layer width ε > 0 of sat(e/ε), eq. (14) */"
            );
        }
        let _ = writeln!(
            s,
            "    {r} limit; /* largest |u| and |estimate|; the type's largest value: nothing clamped */\n    {r} u_held; /* the last u `step` accepted: what it returns for a rejected sample */\n    uint32_t rejected; /* samples `step` rejected (saturating) */\n}} {};\n",
            self.ty
        );
        let docs = [
            "The spec's initial estimates and gains, its ε, nothing clamped or held.",
            "The control law u(x, e, θ̂), unguarded: NaN or infinite where the law is.",
            "The update laws θ̂' into out[0 .. ESTIMATES).",
            "One sample: u now, then the estimates over dt (forward Euler). A sample whose u or new\n * estimates are not finite is rejected: the estimates are kept, `rejected` counts it and the\n * last accepted u is returned. Otherwise u is clipped to the actuator's range (holding the\n * estimates, when the spec has `limit u`), saturated to ±limit with the estimates, and each\n * estimate projected into its box.",
            "V(e, θ̂; θ) of the law, for the true parameters theta[0 .. PARAMS).",
        ];
        for (sig, doc) in self.signatures().iter().zip(docs) {
            let _ = writeln!(s, "/* {} */\n{sig};\n", comment_safe(doc));
        }
        s.push_str(&header_bottom(&guard));
        s
    }

    fn source(&self) -> String {
        let mut s = format!(
            "/* @generated by lipschitz-ac; do not edit: change the spec and regenerate. */\n#include \"{}.h\"\n\n#include <float.h>\n#include <math.h>\n\n",
            self.base
        );
        s.push_str(&helpers(self.model.real));
        let [init, control, rates, step, lyapunov] = self.signatures();
        let _ = write!(s, "{init}\n{{\n{}}}\n\n", self.init_body());
        let _ = write!(s, "{control}\n{{\n{}}}\n\n", self.control_body());
        let _ = write!(s, "{rates}\n{{\n{}}}\n\n", self.rates_body());
        let _ = write!(s, "{step}\n{{\n{}}}\n\n", self.step_body());
        let _ = write!(s, "{lyapunov}\n{{\n{}}}\n", self.lyapunov_body());
        s
    }

    fn init_body(&self) -> String {
        let mut s = String::new();
        for (est, (f, g)) in self
            .law
            .estimates
            .iter()
            .zip(self.fields.iter().zip(&self.gains))
        {
            let _ = writeln!(s, "    self->{f} = {};", self.lit(est.init));
            let _ = writeln!(s, "    self->{g} = {};", self.lit(est.gain));
        }
        if let LawKind::Smooth { eps } = self.model.law {
            let _ = writeln!(s, "    self->eps = {};", self.lit(eps));
        }
        let max = if self.r == "double" {
            "DBL_MAX"
        } else {
            "FLT_MAX"
        };
        let _ = writeln!(
            s,
            "    self->limit = {max};\n    self->u_held = {};\n    self->rejected = 0;",
            self.lit(0.0)
        );
        s
    }

    fn control_body(&self) -> String {
        let (lets, exprs) = self.body(&[self.law.control]);
        format!(
            "{}{lets}    return {};\n",
            self.voids(&self.signal_names()),
            exprs[0]
        )
    }

    fn rates_body(&self) -> String {
        let (lets, exprs) = self.body(&self.law.rates);
        let mut s = format!("{}{lets}", self.voids(&self.signal_names()));
        for (k, x) in exprs.iter().enumerate() {
            let _ = writeln!(s, "    out[{k}] = {x};");
        }
        if exprs.is_empty() {
            s.push_str("    (void)out;\n");
        }
        s
    }

    /// As the Rust `step`: u and the rates from one body of locals; the actuator clip (holding
    /// the estimates); the finiteness test, then the ±limit clamp of u and every new estimate;
    /// the projection into the boxes; the store.
    fn step_body(&self) -> String {
        let law = self.law;
        let mut roots = vec![law.control];
        roots.extend(&law.rates);
        let (lets, exprs) = self.body(&roots);
        let n = law.estimates.len();
        let next = fresh_local(self.model, "next");
        let mut s = format!(
            "{}    (void)dt;\n{lets}    {} u = {};\n",
            self.voids(&self.signal_names()),
            self.r,
            exprs[0]
        );
        let size = n.max(1);
        let _ = writeln!(s, "    {} {next}[{size}];", self.r);
        let held = match self.model.limit {
            Some((lo, hi)) => {
                let (l, h) = (self.lit_outward(lo, true), self.lit_outward(hi, false));
                let _ = writeln!(s, "    const int clipped = lac_clip(&u, {l}, {h});");
                true
            }
            None => false,
        };
        s.push_str(&next_estimates(&next, &self.fields, &exprs[1..], held));
        let _ = writeln!(s, "    uint64_t bad = lac_nonfinite(u);");
        s.push_str(&for_each(
            "k",
            n,
            &format!("bad |= lac_nonfinite({next}[k]);"),
        ));
        let _ = write!(
            s,
            "    if (bad << 1 != 0) {{\n        if (self->rejected < UINT32_MAX) {{\n            self->rejected++;\n        }}\n        return self->u_held;\n    }}\n    u = lac_limit(u, self->limit);\n"
        );
        let inf = self.inf();
        let ends = crate::emit::box_ends(&law.projection, [&format!("-{inf}"), &inf], |v, up| {
            self.lit_outward(v, up)
        });
        s.push_str(&limit_project_store(&next, &self.fields, &ends));
        s.push_str("    self->u_held = u;\n    return u;\n");
        s
    }

    /// ∞ of the float type (C99's `HUGE_VAL`/`HUGE_VALF` from `<math.h>`).
    fn inf(&self) -> String {
        if self.r == "double" {
            "HUGE_VAL".into()
        } else {
            "HUGE_VALF".into()
        }
    }

    fn lyapunov_body(&self) -> String {
        let (lets, exprs) = self.body(&[self.law.lyapunov]);
        format!(
            "{}{lets}    return {};\n",
            self.voids(&[self.e.as_str(), "theta"]),
            exprs[0]
        )
    }
}

/// The new estimates `next[k] = self->f + dt * (rate)`, each held at `self->f` when `held` (a
/// `clipped` flag is then in scope): the update both C `step`s share.
pub(crate) fn next_estimates(
    next: &str,
    fields: &[String],
    rates: &[String],
    held: bool,
) -> String {
    let mut s = String::new();
    for (k, (f, r)) in fields.iter().zip(rates).enumerate() {
        let value = format!("self->{f} + dt * ({r})");
        let value = if held {
            format!("clipped ? self->{f} : {value}")
        } else {
            value
        };
        let _ = writeln!(s, "    {next}[{k}] = {value};");
    }
    s
}

/// `for (int {i} = 0; {i} < n; {i}++) { stmt }` on lines of its own; nothing when n is 0.
pub(crate) fn for_each(i: &str, n: usize, stmt: &str) -> String {
    if n == 0 {
        return String::new();
    }
    format!("    for (int {i} = 0; {i} < {n}; {i}++) {{\n        {stmt}\n    }}\n")
}

/// After the guard: every new estimate saturated to ±limit, projected into its box (`ends`,
/// from [`crate::emit::box_ends`]) and stored.
pub(crate) fn limit_project_store(
    next: &str,
    fields: &[String],
    ends: &[(usize, String, String)],
) -> String {
    let mut s = for_each(
        "k",
        fields.len(),
        &format!("{next}[k] = lac_limit({next}[k], self->limit);"),
    );
    for (k, l, h) in ends {
        let _ = writeln!(s, "    {next}[{k}] = lac_project({next}[{k}], {l}, {h});");
    }
    for (k, f) in fields.iter().enumerate() {
        let _ = writeln!(s, "    self->{f} = {next}[{k}];");
    }
    s
}

/// A header's opening: the comment (`doc`, `what`, the law, the spec), the include guard (its
/// name is the second value), `<stdint.h>` and `extern "C"`.
pub(crate) fn header_top(
    base: &str,
    doc: &[String],
    what: &str,
    law_text: &str,
    spec_text: &str,
) -> (String, String) {
    let guard = format!("LAC_{}_H", base.to_uppercase().replace(['-', '.'], "_"));
    let mut s = String::from(
        "/* @generated by lipschitz-ac from its spec; do not edit: change the spec and regenerate.\n *\n",
    );
    for line in doc {
        let _ = writeln!(s, " *{}", comment_safe(line));
    }
    let _ = writeln!(s, " *\n * {what}\n *");
    for line in law_text.lines() {
        let _ = writeln!(s, " *   {}", comment_safe(line));
    }
    let _ = writeln!(s, " *\n * The spec:\n *");
    for line in spec_text.lines() {
        let _ = writeln!(s, " *   {}", comment_safe(line));
    }
    let _ = write!(
        s,
        " */\n#ifndef {guard}\n#define {guard}\n\n#include <stdint.h>\n\n#ifdef __cplusplus\nextern \"C\" {{\n#endif\n\n"
    );
    (s, guard)
}

/// The state struct's opening and its estimate and gain members (`r`: the float type).
pub(crate) fn struct_open(
    r: &str,
    prefix: &str,
    estimates: &[crate::law::Estimate],
    fields: &[String],
    gains: &[String],
) -> String {
    let mut s = format!(
        "/* The controller's state: `{prefix}_init` sets the spec's values. */\ntypedef struct {{\n"
    );
    for (est, (f, g)) in estimates.iter().zip(fields.iter().zip(gains)) {
        let _ = writeln!(s, "    {r} {f}; /* {} */", comment_safe(&est.doc));
        let _ = writeln!(s, "    {r} {g}; /* adaptation gain of {f} */");
    }
    s
}

/// A header's end: `extern "C"` and the include guard closed.
pub(crate) fn header_bottom(guard: &str) -> String {
    format!("#ifdef __cplusplus\n}}\n#endif\n\n#endif /* {guard} */\n")
}

/// The error at `at` when one of `names` is a C keyword (so it cannot be emitted as C).
pub(crate) fn check_keywords<'n>(
    names: impl IntoIterator<Item = &'n str>,
    at: &syn::Ident,
) -> Result<(), syn::Error> {
    match names.into_iter().find(|n| C_KEYWORDS.contains(n)) {
        Some(n) => Err(syn::Error::new(
            at.span(),
            format!("`{n}` is a C keyword: rename it to emit C"),
        )),
        None => Ok(()),
    }
}

/// A C literal of the float type.
pub(crate) fn lit(real: Real, x: f64) -> String {
    match real {
        Real::F64 => format!("{x:?}"),
        Real::F32 => format!("{:?}f", x as f32),
    }
}

/// The C twins of `lac_runtime::{sgn, sat, project, clip}` and of `guard`'s finiteness test
/// and clamp, for the float type of `real`.
pub(crate) fn helpers(real: Real) -> String {
    let r = match real {
        Real::F64 => "double",
        Real::F32 => "float",
    };
    let (one, zero) = (lit(real, 1.0), lit(real, 0.0));
    let max = if r == "double" { "DBL_MAX" } else { "FLT_MAX" };
    let (bits, shift) = if r == "double" {
        ("uint64_t", "")
    } else {
        ("uint32_t", " << 32")
    };
    format!(
        "/* sgn(x) with sgn(0) = 0; NaN stays NaN. */
static inline {r} lac_sgn({r} x) {{ return x > {zero} ? {one} : (x < {zero} ? -{one} : x); }}

/* x clamped to [-1, 1] (eq. 14 is sat(e/eps)); NaN stays NaN. */
static inline {r} lac_sat({r} x) {{ return x > {one} ? {one} : (x < -{one} ? -{one} : x); }}

/* x projected into [lo, hi]. */
static inline {r} lac_project({r} x, {r} lo, {r} hi) {{ return x < lo ? lo : (x > hi ? hi : x); }}

/* u clipped to [lo, hi]; whether it was outside (a NaN counts as outside). */
static inline int lac_clip({r} *u, {r} lo, {r} hi)
{{
    int inside = (*u >= lo) & (*u <= hi);
    if (!inside) {{
        *u = lac_project(*u, lo, hi);
    }}
    return !inside;
}}

/* The bits of x - x, the sign in bit 63: no bit but the sign set exactly when x is finite (x - x
 * is +-0 then, NaN for an infinite or NaN x). OR them over every value and shift out the sign:
 * one test for all, as the Rust guard does. */
static inline uint64_t lac_nonfinite({r} x)
{{
    union {{
        {r} x;
        {bits} b;
    }} v;
    v.x = x - x;
    return (uint64_t)v.b{shift};
}}

/* x saturated to +-limit (a limit of the type's largest value or beyond clamps nothing). */
static inline {r} lac_limit({r} x, {r} limit)
{{
    if (!(limit < {max})) {{
        return x;
    }}
    return x > limit ? limit : (x < -limit ? -limit : x);
}}

"
    )
}

/// `StribeckShaft` → `stribeck_shaft`: the prefix of a controller's C functions.
pub fn snake(name: &str) -> String {
    let mut s = String::new();
    for (i, c) in name.chars().enumerate() {
        if c.is_ascii_uppercase() {
            if i > 0 {
                s.push('_');
            }
            s.push(c.to_ascii_lowercase());
        } else {
            s.push(c);
        }
    }
    s
}

/// Text that cannot close a C comment.
pub(crate) fn comment_safe(text: &str) -> String {
    text.replace("*/", "* /")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_in_snake_case() {
        assert_eq!(snake("StribeckShaft"), "stribeck_shaft");
        assert_eq!(snake("Arm2Lp"), "arm2_lp");
        assert_eq!(snake("lower"), "lower");
    }

    #[test]
    fn a_double_minus_is_parenthesised() {
        let c = crate::compile_str(
            "t.lac",
            "pub controller N { signals v; error e: rate 1; params a; linear a * (-(-2 * v)) * v; law sign; }",
        )
        .expect("compiles");
        let g = &c.model.graph;
        let names = |v: Var| format!("{v:?}");
        let pr = Printer::new(g, Style::C(Real::F64), &names);
        for id in 0..g.nodes().len() {
            let text = pr.expr(Id(id as u32));
            assert!(!text.contains("--"), "{text}");
        }
    }

    #[test]
    fn a_c_keyword_as_a_name_is_an_error() {
        let spec = "pub controller K { signals double; error e: rate 1; params a; linear a * double; law sign; }";
        let c = crate::compile_str("k.lac", spec).expect("valid as Rust");
        let err = emit(&c.model, &c.law, spec, "k").expect_err("`double` is a C keyword");
        assert!(err.to_string().contains("`double` is a C keyword"), "{err}");
        let fine = spec.replace("double", "speed");
        let c = crate::compile_str("k.lac", &fine).expect("compiles");
        assert!(emit(&c.model, &c.law, &fine, "k").is_ok());
    }
}
