//! C99 for a derived controller law: a header and a source file from the same IR the Rust is
//! emitted from, for boards whose firmware is C.
//!
//! The header declares a state struct (the estimates, then the tunables the Rust has as fields:
//! gains, ε, the actuator range `u_min`/`u_max`, the guard; then the bad-sample guard's state), the
//! estimates' names `PREFIX_ESTIMATE_NAMES` and count `PREFIX_ESTIMATE_COUNT`, and
//! `prefix_init`, `prefix_control`, `prefix_rates`, `prefix_step`, `prefix_lyapunov`,
//! `prefix_estimates` and `prefix_set_estimates` ([`estimate_api`]); the
//! source defines them with `static inline` helpers for sgn, sat, the projection, the actuator
//! clip and the guard, each the C twin of `lac_runtime`'s. No allocation, no globals, `double` or
//! `float` as the spec's `real` says, and nothing beyond `<math.h>` and `<stdint.h>`: the code is
//! clean under `-std=c99 -pedantic -Wall -Wextra -Werror`. `step` does what the Rust `step`
//! does, operation for operation: the same expressions in the same order, so the two agree to
//! the last bit wherever the C library's `exp`, `sin`, … agree with `libm`'s.
//!
//! Header-only ([`crate::Options::c_header_only`]): one `name.h` that defines every function
//! `static inline` after the struct, so a control loop in any file of the firmware can have
//! `step` inlined into it (across two files only link-time optimisation can). The helpers are
//! behind an include guard of their own, so one file may include several such headers.

use std::fmt::Write;

use crate::ir::print::{Printer, Style, helper};
use crate::ir::{Id, Var};
use crate::law::Law;
use crate::law::readable;
use crate::model::{LawKind, Model, Real};
pub use crate::plan::names::snake;

/// A controller as C: `name.h` and `name.c`, or `name.h` alone when header-only.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CSource {
    /// The header.
    pub header: String,
    /// The source, which includes `{base}.h`; `None` when the header defines everything.
    pub source: Option<String>,
}

impl CSource {
    /// Each file's extension and text: `h`, then `c` unless header-only.
    pub fn files(&self) -> Vec<(&'static str, &str)> {
        let mut files = vec![("h", self.header.as_str())];
        if let Some(c) = &self.source {
            files.push(("c", c.as_str()));
        }
        files
    }
}

/// One function of the emitted C: what the header says of it, its signature and its body.
pub(crate) struct CFn {
    pub doc: &'static str,
    pub sig: String,
    pub body: String,
}

impl CFn {
    /// The functions of an emitter, from its signatures, docs and bodies in one order.
    pub(crate) fn all<const N: usize>(
        sigs: [String; N],
        docs: [&'static str; N],
        bodies: [String; N],
    ) -> Vec<CFn> {
        sigs.into_iter()
            .zip(docs)
            .zip(bodies)
            .map(|((sig, doc), body)| CFn { doc, sig, body })
            .collect()
    }
}

/// A constant table of the emitted C (the estimates' names, a robot's true parameters): declared
/// `extern` in the header and defined in the source, or defined `static const` in the header
/// when header-only.
pub(crate) struct CTable {
    pub doc: String,
    /// The element type, const-qualified: `const char *const` or `const double`.
    pub ty: &'static str,
    /// The table's name, `NAME_ESTIMATE_NAMES`.
    pub name: String,
    /// The elements as C source.
    pub items: Vec<String>,
}

impl CTable {
    /// `ty name[len]` (at least one element: C has no empty arrays; a lone `0` then).
    fn declarator(&self) -> String {
        format!("{} {}[{}]", self.ty, self.name, self.items.len().max(1))
    }

    fn initializer(&self) -> String {
        if self.items.is_empty() {
            return "{0}".into();
        }
        let rows: Vec<String> = self.items.iter().map(|x| format!("    {x},\n")).collect();
        format!("{{\n{}}}", rows.concat())
    }

    /// The header's declaration (`header_only`: the definition).
    fn in_header(&self, header_only: bool) -> String {
        let doc = comment_safe(&self.doc);
        if header_only {
            format!(
                "/* {doc} */\nstatic {} = {};\n\n",
                self.declarator(),
                self.initializer()
            )
        } else {
            format!("/* {doc} */\nextern {};\n\n", self.declarator())
        }
    }

    /// The source's definition.
    fn in_source(&self) -> String {
        format!("{} = {};\n\n", self.declarator(), self.initializer())
    }
}

/// A C string literal of a name (names are identifiers: nothing to escape).
pub(crate) fn c_string(name: &str) -> String {
    format!("\"{name}\"")
}

/// The names table and the `get`/`set` pair of the estimates shared by controllers and robots:
/// `PREFIX_ESTIMATE_NAMES` and `prefix_estimates(const T *self, r *out)`,
/// `prefix_set_estimates(T *self, const r *in)`, in the state's estimate order (that of
/// `rates`, and of the Rust's `estimates`).
pub(crate) fn estimate_api(
    prefix: &str,
    ty: &str,
    r: &str,
    fields: &[String],
) -> (CTable, [CFn; 2]) {
    let table = CTable {
        doc: format!(
            "The estimates' names, in the order of `{prefix}_estimates` and `{prefix}_set_estimates`."
        ),
        ty: "const char *const",
        name: format!("{}_ESTIMATE_NAMES", prefix.to_uppercase()),
        items: fields.iter().map(|f| c_string(f)).collect(),
    };
    let mut get = String::new();
    let mut set = String::new();
    for (k, f) in fields.iter().enumerate() {
        let _ = writeln!(get, "    out[{k}] = self->{f};");
        let _ = writeln!(set, "    self->{f} = in[{k}];");
    }
    if fields.is_empty() {
        get = "    (void)self;\n    (void)out;\n".into();
        set = "    (void)self;\n    (void)in;\n".into();
    }
    let funs = [
        CFn {
            doc: "The estimates into out[0 .. ESTIMATE_COUNT), in the order of ESTIMATE_NAMES.",
            sig: format!("void {prefix}_estimates(const {ty} *self, {r} *out)"),
            body: get,
        },
        CFn {
            doc: "Sets the estimates from in[0 .. ESTIMATE_COUNT), in the order of ESTIMATE_NAMES.",
            sig: format!("void {prefix}_set_estimates({ty} *self, const {r} *in)"),
            body: set,
        },
    ];
    (table, funs)
}

/// The files: `top` (the header's comment, include guard `guard` and types, from
/// [`header_top`]), `tables` and `funs`, declared there and defined in `{base}.c` — or,
/// `header_only`, defined (`static const`, `static inline`) in the header itself after the
/// helpers.
pub(crate) fn files(
    mut top: String,
    guard: &str,
    base: &str,
    real: Real,
    tables: &[CTable],
    funs: &[CFn],
    header_only: bool,
) -> CSource {
    for t in tables {
        top.push_str(&t.in_header(header_only));
    }
    if header_only {
        top.push_str(&guarded_helpers(real));
        for f in funs {
            let _ = write!(
                top,
                "/* {} */\nstatic inline {}\n{{\n{}}}\n\n",
                comment_safe(f.doc),
                f.sig,
                f.body
            );
        }
        top.push_str(&header_bottom(guard));
        return CSource {
            header: top,
            source: None,
        };
    }
    for f in funs {
        let _ = writeln!(top, "/* {} */\n{};\n", comment_safe(f.doc), f.sig);
    }
    top.push_str(&header_bottom(guard));
    let mut source = format!(
        "/* @generated by lipschitz-ac; do not edit: change the spec and regenerate. */\n#include \"{base}.h\"\n\n#include <float.h>\n#include <math.h>\n\n"
    );
    source.push_str(&helpers(real));
    for t in tables {
        source.push_str(&t.in_source());
    }
    let defs: Vec<String> = funs
        .iter()
        .map(|f| format!("{}\n{{\n{}}}\n", f.sig, f.body))
        .collect();
    source.push_str(&defs.join("\n"));
    CSource {
        header: top,
        source: Some(source),
    }
}

/// C keywords (C99) a spec's Rust-valid name may still be: such a name cannot be emitted as C.
const C_KEYWORDS: [&str; 22] = [
    "auto", "char", "default", "double", "extern", "float", "goto", "int", "long", "register",
    "short", "signed", "sizeof", "switch", "typedef", "union", "unsigned", "volatile", "inline",
    "restrict", "case", "void",
];

/// How the C is laid out and tuned ([`crate::Options`]).
#[derive(Clone, Copy, Debug, Default)]
pub struct Layout {
    /// One header defining everything `static inline`, no source file.
    pub header_only: bool,
    /// The gains, ε and the guard as macros (`NAME_GAMMA_FV`, `NAME_EPS`, `NAME_GUARD`), not
    /// members of the struct: fixed tuning.
    pub fixed: bool,
}

/// Emits the controller as C99, the files named `{base}.h` and `{base}.c` (the header alone,
/// defining everything `static inline`, when `layout.header_only`), with the names of the
/// plan ([`crate::plan::names`]: checked and spelled for both back ends before either prints).
pub fn emit(
    model: &Model,
    law: &Law,
    spec_text: &str,
    base: &str,
    layout: Layout,
) -> Result<CSource, syn::Error> {
    let header_only = layout.header_only;
    let cx = CEmitter::new(model, law, base, layout.fixed);
    let (mut top, guard) = cx.header_types(spec_text, header_only);
    let (names, accessors) = estimate_api(&cx.prefix, &cx.ty, cx.r, &cx.fields);
    let mut funs = cx.functions();
    funs.extend(accessors);
    let spelled = crate::plan::names::plant_states(model, &cx.fields);
    let (states, measure) = super::measure::c(model, &cx.prefix, &spelled);
    top.push_str(&states);
    funs.extend(
        measure
            .into_iter()
            .map(|(sig, doc, body)| CFn { doc, sig, body }),
    );
    Ok(files(
        top,
        &guard,
        base,
        model.real,
        &[names],
        &funs,
        header_only,
    ))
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
    /// The signals as the C spells them, in argument order ([`crate::plan::names::inputs`]).
    sig: Vec<String>,
    /// The error as the C spells it.
    e: String,
    /// The estimates' fields, then their gains'.
    fields: Vec<String>,
    gains: Vec<String>,
    /// Fixed tuning: the gains, ε and the guard are macros.
    fixed: bool,
}

impl<'a> CEmitter<'a> {
    fn new(model: &'a Model, law: &'a Law, base: &str, fixed: bool) -> Self {
        let fields: Vec<String> = law.estimates.iter().map(|e| e.field.clone()).collect();
        let inputs = crate::plan::names::inputs(model, &fields);
        let gains = fields
            .iter()
            .map(|f| crate::emit::rust::gain_name(f))
            .collect();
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
            sig: inputs.signals,
            e: inputs.error,
            fields,
            gains,
            fixed,
        }
    }

    /// How the C reads a tunable (a gain, `eps`, `guard`): `self->gamma_fv`, or the macro
    /// `STRIBECK_SHAFT_GAMMA_FV` under fixed tuning.
    fn tunable(&self, member: &str) -> String {
        if self.fixed {
            format!("{}_{}", self.prefix.to_uppercase(), member.to_uppercase())
        } else {
            format!("self->{member}")
        }
    }

    /// Fixed tuning's macros, each with its comment: the gains, ε, the guard.
    fn tunable_macros(&self) -> String {
        let mut s = String::new();
        let mut put = |member: &str, doc: &str, value: String| {
            let _ = writeln!(
                s,
                "/* {doc}, fixed at generation (fixed tuning). */\n#define {} ({value})",
                self.tunable(member)
            );
        };
        for (est, (f, g)) in self
            .law
            .estimates
            .iter()
            .zip(self.fields.iter().zip(&self.gains))
        {
            put(g, &format!("Adaptation gain of {f}"), self.lit(est.gain));
        }
        if let LawKind::Smooth { eps } = self.model.law {
            put(
                "eps",
                "Boundary-layer width ε > 0 of sat(e/ε), eq. (14)",
                self.lit(eps),
            );
        }
        let max = match self.model.real {
            Real::F64 => format!("{:?}", f64::MAX),
            Real::F32 => format!("{:?}f", f32::MAX),
        };
        put(
            "guard",
            "The plausibility guard: largest |u|, and the end of an estimate's box where it has none; the type's largest value: nothing clamped",
            max,
        );
        s.push('\n');
        s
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
            Real::F32 => format!("{:?}f", crate::emit::rust::f32_outward(x, up)),
        }
    }

    fn var_name(&self, v: Var) -> String {
        match v {
            Var::Signal(i) => self.sig[usize::from(i)].clone(),
            Var::Error => self.e.clone(),
            Var::Param(j) => format!("theta[{j}]"),
            Var::Estimate(k) => format!("self->{}", self.fields[usize::from(k)]),
            Var::Gain(k) => self.tunable(&self.gains[usize::from(k)]),
            Var::Eps => self.tunable("eps"),
            Var::State(i) => format!("state{i}"),
            Var::Input => "u".into(),
            Var::Time => "t".into(),
            // A robot's knobs (its own back end, `robot::emit_c`); a controller has none.
            Var::Knob(k, i) => format!("self->{}[{i}]", k.field()),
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

    /// `(void)x;` for each argument (and `self` under fixed tuning), so `-Wextra` does not flag
    /// the ones a function ignores.
    fn voids(&self, args: &[&str]) -> String {
        // Under fixed tuning a function may read nothing of the state (rates of a law whose
        // rates depend on the signals alone).
        let state = self.fixed.then_some("self");
        state
            .iter()
            .chain(args)
            .map(|a| format!("    (void){a};\n"))
            .collect()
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

    /// The header up to its functions: the comment, the include guard (returned too), the
    /// counts and the state struct.
    fn header_types(&self, spec_text: &str, header_only: bool) -> (String, String) {
        let (model, law, r) = (self.model, self.law, self.r);
        let (mut s, guard) = header_top(
            header_only,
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
        let signals: Vec<String> = model.signals.iter().map(|x| x.to_string()).collect();
        let _ = writeln!(
            s,
            "/* Measured signals, in argument order: {}. */\n#define {p}_SIGNALS {}",
            signals.join(", "),
            self.sig.len()
        );
        let params: Vec<String> = model.params.iter().map(|q| q.name.to_string()).collect();
        let _ = writeln!(
            s,
            "/* Parameters θ, in the order of `theta` arguments: {}. */\n#define {p}_PARAMS {}",
            params.join(", "),
            params.len()
        );
        s.push_str(&estimate_macros(&p, &self.prefix, &self.fields));
        if self.fixed {
            s.push_str(&self.tunable_macros());
        }
        let gains: &[String] = if self.fixed { &[] } else { &self.gains };
        s.push_str(&struct_open(
            r,
            &self.prefix,
            &law.estimates,
            &self.fields,
            gains,
        ));
        if matches!(model.law, LawKind::Smooth { .. }) && !self.fixed {
            let _ = writeln!(
                s,
                "    {r} eps; /* boundary-layer width ε > 0 of sat(e/ε), eq. (14) */"
            );
        }
        if !self.fixed {
            let _ = writeln!(
                s,
                "    {r} u_min; /* lower end of the actuator's range: `step` clips u to [u_min, u_max] and holds the estimates on a sample it clips; the spec's `limit u`, else -infinity */\n    {r} u_max; /* upper end of the actuator's range; the spec's `limit u`, else +infinity */"
            );
            let _ = writeln!(
                s,
                "    {r} guard; /* the plausibility guard: `step` saturates u to +-guard, and an estimate whose box has no upper (lower) end stays at most guard (at least -guard); the type's largest value: nothing clamped */"
            );
        }
        let _ = writeln!(
            s,
            "    {r} u_held; /* the last u `step` accepted: what it returns for a rejected sample */\n    uint32_t rejected; /* samples `step` rejected (saturating) */\n}} {};\n",
            self.ty
        );
        (s, guard)
    }

    /// init, control, rates, step and lyapunov.
    fn functions(&self) -> Vec<CFn> {
        let docs = [
            "The spec's initial estimates and gains, its ε and actuator range, nothing else clamped or held.",
            "The control law u(x, e, θ̂), unguarded: NaN or infinite where the law is.",
            "The update laws θ̂' into out[0 .. ESTIMATES).",
            "One sample: u now, then the estimates over dt (forward Euler). A sample whose u or new\n * estimates are not finite is rejected: the estimates are kept, `rejected` counts it and the\n * last accepted u is returned. Otherwise u is clipped to the actuator's range [u_min, u_max]\n * (holding the estimates on a sample it clips) and saturated to ±guard, and each estimate\n * projected into its box, whose missing ends are ±guard.",
            "V(e, θ̂; θ) of the law, for the true parameters theta[0 .. PARAMS).",
        ];
        let bodies = [
            self.init_body(),
            self.control_body(),
            self.rates_body(),
            self.step_body(),
            self.lyapunov_body(),
        ];
        CFn::all(self.signatures(), docs, bodies)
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
            if !self.fixed {
                let _ = writeln!(s, "    self->{g} = {};", self.lit(est.gain));
            }
        }
        if self.fixed {
            let _ = writeln!(
                s,
                "    self->u_held = {};\n    self->rejected = 0;",
                self.lit(0.0)
            );
            return s;
        }
        if let LawKind::Smooth { eps } = self.model.law {
            let _ = writeln!(s, "    self->eps = {};", self.lit(eps));
        }
        let max = if self.r == "double" {
            "DBL_MAX"
        } else {
            "FLT_MAX"
        };
        let (lo, hi) = self.u_range_init();
        let _ = writeln!(s, "    self->u_min = {lo};\n    self->u_max = {hi};");
        let _ = writeln!(
            s,
            "    self->guard = {max};\n    self->u_held = {};\n    self->rejected = 0;",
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
    /// the estimates); the finiteness test, then the ±guard clamp of u; the projection of the
    /// estimates into their boxes (±guard where a box has no end); the store.
    fn step_body(&self) -> String {
        let law = self.law;
        let mut roots = vec![law.control];
        roots.extend(&law.rates);
        let (lets, exprs) = self.body(&roots);
        let n = law.estimates.len();
        let next = "next";
        let mut s = format!(
            "{}    (void)dt;\n{lets}    {} u = {};\n",
            self.voids(&self.signal_names()),
            self.r,
            exprs[0]
        );
        let size = n.max(1);
        let _ = writeln!(s, "    {} {next}[{size}];", self.r);
        let held = match self.u_range() {
            Some((l, h)) => {
                let _ = writeln!(
                    s,
                    "    const int clipped = {}(&u, {l}, {h});",
                    helper(self.model.real, "clip")
                );
                true
            }
            None => false,
        };
        s.push_str(&next_estimates(next, &self.fields, &exprs[1..], held));
        let real = self.model.real;
        let [nonfinite, limit] = ["nonfinite", "limit"].map(|h| helper(real, h));
        let _ = writeln!(s, "    uint64_t bad = {nonfinite}(u);");
        s.push_str(&for_each(
            "k",
            n,
            &format!("bad |= {nonfinite}({next}[k]);"),
        ));
        let _ = write!(
            s,
            "    if (bad << 1 != 0) {{\n        if (self->rejected < UINT32_MAX) {{\n            self->rejected++;\n        }}\n        return self->u_held;\n    }}\n    u = {limit}(u, {});\n",
            self.tunable("guard")
        );
        let guard = self.tunable("guard");
        let ends = crate::emit::rust::box_ends(
            &law.projection,
            [&format!("-{guard}"), &guard],
            |v, up| self.lit_outward(v, up),
        );
        s.push_str(&project_store(real, next, &self.fields, &ends));
        s.push_str("    self->u_held = u;\n    return u;\n");
        s
    }

    /// The actuator's range `[u_min, u_max]` as `init` sets it: the spec's `limit u` rounded
    /// outward in the float type (as the Rust's), else ±∞.
    fn u_range_init(&self) -> (String, String) {
        match self.model.limit {
            Some((lo, hi)) => (self.lit_outward(lo, true), self.lit_outward(hi, false)),
            None => (format!("-{}", self.inf()), self.inf()),
        }
    }

    /// The range `step` clips u to: the members `self->u_min`, `self->u_max`; under fixed
    /// tuning the spec's `limit u` as literals, or none.
    fn u_range(&self) -> Option<(String, String)> {
        if self.fixed {
            self.model.limit.map(|_| self.u_range_init())
        } else {
            Some(("self->u_min".into(), "self->u_max".into()))
        }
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

/// After the guard: every new estimate projected into its box (`ends`, from
/// [`crate::emit::rust::box_ends`], ±guard where a box has no end) and stored.
pub(crate) fn project_store(
    real: Real,
    next: &str,
    fields: &[String],
    ends: &[(usize, String, String)],
) -> String {
    let project = helper(real, "project");
    let mut s = String::new();
    for (k, l, h) in ends {
        let _ = writeln!(s, "    {next}[{k}] = {project}({next}[{k}], {l}, {h});");
    }
    for (k, f) in fields.iter().enumerate() {
        let _ = writeln!(s, "    self->{f} = {next}[{k}];");
    }
    s
}

/// A header's opening: the comment (`doc`, `what`, the law, the spec), the include guard (its
/// name is the second value), `<stdint.h>` (with `<float.h>` and `<math.h>` when `header_only`:
/// the definitions need them, and outside `extern "C"`, where C++ wants them) and `extern "C"`.
pub(crate) fn header_top(
    header_only: bool,
    base: &str,
    doc: &[String],
    what: &str,
    law_text: &str,
    spec_text: &str,
) -> (String, String) {
    let guard = include_guard(base);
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
    let includes = if header_only {
        "#include <float.h>\n#include <math.h>\n#include <stdint.h>\n"
    } else {
        "#include <stdint.h>\n"
    };
    let _ = write!(
        s,
        " */\n#ifndef {guard}\n#define {guard}\n\n{includes}\n#ifdef __cplusplus\nextern \"C\" {{\n#endif\n\n"
    );
    (s, guard)
}

/// The estimates' count, twice: `PREFIX_ESTIMATES` (as before) and `PREFIX_ESTIMATE_COUNT`, the
/// length of `PREFIX_ESTIMATE_NAMES` and of the arrays `prefix_estimates` fills.
pub(crate) fn estimate_macros(upper: &str, prefix: &str, fields: &[String]) -> String {
    let n = fields.len();
    format!(
        "/* Estimates, in the order of `{prefix}_rates` and `{prefix}_estimates`: {}. */\n#define {upper}_ESTIMATES {n}\n/* How many estimates `{prefix}_estimates` reads and `{prefix}_set_estimates` writes. */\n#define {upper}_ESTIMATE_COUNT {n}\n\n",
        fields.join(", ")
    )
}

/// The state struct's opening and its estimate members, then the gains' (`r`: the float type;
/// no gain members when `gains` is empty): the Rust struct's order.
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
    for (est, f) in estimates.iter().zip(fields) {
        let _ = writeln!(s, "    {r} {f}; /* {} */", comment_safe(&est.doc));
    }
    for (f, g) in fields.iter().zip(gains) {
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

/// The base name of the C files of a spec whose file stem (or `-o` name) is `stem`: the stem,
/// with `"`, `\\` and control characters, which `#include "…"` cannot hold, as `_`.
pub fn file_base(stem: &str) -> String {
    stem.chars()
        .map(|c| {
            if c == '"' || c == '\\' || c.is_control() {
                '_'
            } else {
                c
            }
        })
        .collect()
}

/// The include guard of `{base}.h`: `LAC_`, the stem in capitals with every character a C
/// identifier cannot hold (a space, `+`, `(`, a non-ASCII letter, …) as `_`, then `_H`.
pub(crate) fn include_guard(base: &str) -> String {
    let stem: String = base
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() {
                c.to_ascii_uppercase()
            } else {
                '_'
            }
        })
        .collect();
    format!("LAC_{stem}_H")
}

/// A C literal of the float type.
pub(crate) fn lit(real: Real, x: f64) -> String {
    match real {
        Real::F64 => format!("{x:?}"),
        Real::F32 => format!("{:?}f", x as f32),
    }
}

/// [`helpers`] behind an include guard of their own (`LAC_HELPERS_DOUBLE`, `LAC_HELPERS_FLOAT`),
/// for a header-only controller: a file may include several.
pub(crate) fn guarded_helpers(real: Real) -> String {
    let g = match real {
        Real::F64 => "LAC_HELPERS_DOUBLE",
        Real::F32 => "LAC_HELPERS_FLOAT",
    };
    format!(
        "#ifndef {g}\n#define {g}\n\n{}#endif /* {g} */\n\n",
        helpers(real)
    )
}

/// The C twins of `lac_runtime::{sgn, sat, project, clip}` and of `guard`'s finiteness test
/// and clamp, for the float type of `real` (named by [`helper`]).
pub(crate) fn helpers(real: Real) -> String {
    let r = match real {
        Real::F64 => "double",
        Real::F32 => "float",
    };
    let [sgn, sat, project, clip, nonfinite, limit] =
        ["sgn", "sat", "project", "clip", "nonfinite", "limit"].map(|n| helper(real, n));
    let (one, zero) = (lit(real, 1.0), lit(real, 0.0));
    let max = if r == "double" { "DBL_MAX" } else { "FLT_MAX" };
    let (bits, shift) = if r == "double" {
        ("uint64_t", "")
    } else {
        ("uint32_t", " << 32")
    };
    format!(
        "/* sgn(x) with sgn(0) = 0; NaN stays NaN. */
static inline {r} {sgn}({r} x) {{ return x > {zero} ? {one} : (x < {zero} ? -{one} : x); }}

/* x clamped to [-1, 1] (eq. 14 is sat(e/eps)); NaN stays NaN. */
static inline {r} {sat}({r} x) {{ return x > {one} ? {one} : (x < -{one} ? -{one} : x); }}

/* x projected into [lo, hi]. */
static inline {r} {project}({r} x, {r} lo, {r} hi) {{ return x < lo ? lo : (x > hi ? hi : x); }}

/* u clipped to [lo, hi]; whether it was outside (a NaN counts as outside). */
static inline int {clip}({r} *u, {r} lo, {r} hi)
{{
    int inside = (*u >= lo) & (*u <= hi);
    if (!inside) {{
        *u = {project}(*u, lo, hi);
    }}
    return !inside;
}}

/* The bits of x - x, the sign in bit 63: no bit but the sign set exactly when x is finite (x - x
 * is +-0 then, NaN for an infinite or NaN x). OR them over every value and shift out the sign:
 * one test for all, as the Rust guard does. */
static inline uint64_t {nonfinite}({r} x)
{{
    union {{
        {r} x;
        {bits} b;
    }} v;
    v.x = x - x;
    return (uint64_t)v.b{shift};
}}

/* x saturated to +-limit (a limit of the type's largest value or beyond clamps nothing). */
static inline {r} {limit}({r} x, {r} limit)
{{
    if (!(limit < {max})) {{
        return x;
    }}
    return x > limit ? limit : (x < -limit ? -limit : x);
}}

"
    )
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
    fn include_guards_are_c_identifiers_whatever_the_stem() {
        assert_eq!(include_guard("stribeck_53"), "LAC_STRIBECK_53_H");
        assert_eq!(include_guard("my spec"), "LAC_MY_SPEC_H");
        assert_eq!(
            include_guard("a+b(c)'d,e#f~g@h=i!j%k\tl"),
            "LAC_A_B_C__D_E_F_G_H_I_J_K_L_H"
        );
        assert_eq!(include_guard("arm-2.v1"), "LAC_ARM_2_V1_H");
        assert_eq!(include_guard("θ"), "LAC___H");
    }

    #[test]
    fn capi_tables_are_extern_or_static_by_layout() {
        let t = CTable {
            doc: "Names.".into(),
            ty: "const char *const",
            name: "N_ESTIMATE_NAMES".into(),
            items: vec![c_string("a_hat"), c_string("b_hat")],
        };
        assert_eq!(
            t.in_header(false),
            "/* Names. */\nextern const char *const N_ESTIMATE_NAMES[2];\n\n"
        );
        assert_eq!(
            t.in_source(),
            "const char *const N_ESTIMATE_NAMES[2] = {\n    \"a_hat\",\n    \"b_hat\",\n};\n\n"
        );
        assert!(
            t.in_header(true)
                .starts_with("/* Names. */\nstatic const char *const N_ESTIMATE_NAMES[2] = {")
        );
        let empty = CTable { items: vec![], ..t };
        assert_eq!(
            empty.in_source(),
            "const char *const N_ESTIMATE_NAMES[1] = {0};\n\n"
        );
    }

    #[test]
    fn capi_the_estimate_api_follows_the_fields_order() {
        let fields = ["fv_hat".to_string(), "s_hat".to_string()];
        let (table, [get, set]) = estimate_api("shaft", "Shaft", "float", &fields);
        assert_eq!(table.name, "SHAFT_ESTIMATE_NAMES");
        assert_eq!(table.items, ["\"fv_hat\"", "\"s_hat\""]);
        assert_eq!(
            get.sig,
            "void shaft_estimates(const Shaft *self, float *out)"
        );
        assert_eq!(
            get.body,
            "    out[0] = self->fv_hat;\n    out[1] = self->s_hat;\n"
        );
        assert_eq!(
            set.sig,
            "void shaft_set_estimates(Shaft *self, const float *in)"
        );
        assert_eq!(
            set.body,
            "    self->fv_hat = in[0];\n    self->s_hat = in[1];\n"
        );
    }

    #[test]
    fn a_c_keyword_as_a_signal_is_spelled_as_the_plan_says() {
        let spec = "pub controller K { signals double; error e: rate 1; params a; linear a * double; law sign; }";
        let c = crate::compile_str("k.lac", spec).expect("valid");
        let out = emit(&c.model, &c.law, spec, "k", Layout::default()).expect("emitted");
        let source = out.source.expect("a source file");
        assert!(
            source.contains("double k_control(const K *self, double double_, double e)"),
            "{source}"
        );
        assert!(
            out.header.contains("in argument order: double."),
            "{}",
            out.header
        );
    }
}
