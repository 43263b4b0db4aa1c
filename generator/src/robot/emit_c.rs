//! C99 for a robot controller: `name.h` and `name.c` from the same IR the Rust is emitted from
//! ([`super::emit`]), for motor-control boards whose firmware is C.
//!
//! Joint vectors are `const double v[N]` arrays (q, q̇, q_d, q̇_d, q̈_d), τ is written into the
//! caller's `double tau[N]`. The header declares the state struct (estimates, gains, the
//! bad-sample guard) and `prefix_init`, `prefix_torque`, `prefix_rates`, `prefix_step`,
//! `prefix_sliding` and `prefix_lyapunov`; the source defines them with the `static inline`
//! helpers a controller's C uses ([`crate::emit::c::helpers`]). `step` does what the Rust `step`
//! does, operation for operation: τ and the rates from one body of locals, the joints' clip with
//! anti-windup when the spec has `limit tau`, the finiteness test, the ±limit clamp, the
//! projection into the boxes, the store.

use std::fmt::Write;

use crate::emit::c::{
    CFn, CSource, check_keywords, for_each, header_top, limit_project_store, next_estimates, snake,
    struct_open,
};
use crate::ir::print::{Printer, Style};
use crate::ir::{Id, Node, Var};
use crate::model::Real;

use super::CompiledRobot;

/// The joint vectors every law function takes, in argument order.
const INPUTS: [&str; 5] = ["q", "dq", "qd", "dqd", "ddqd"];

/// Emits the robot controller as C99, the files named `{base}.h` and `{base}.c` (the header
/// alone, defining everything `static inline`, when `header_only`); the error at the robot's
/// name when a name the C uses is a C keyword.
pub fn emit(
    c: &CompiledRobot,
    spec_text: &str,
    base: &str,
    header_only: bool,
) -> Result<CSource, syn::Error> {
    let cx = RobotC::new(c, base);
    check_keywords(
        cx.fields.iter().chain(&cx.gains).map(String::as_str),
        &c.robot.name,
    )?;
    let (top, guard) = cx.header_types(spec_text, header_only);
    Ok(crate::emit::c::files(
        top,
        &guard,
        base,
        Real::F64,
        &cx.functions(),
        header_only,
    ))
}

/// A robot's law on its way to C: the names everything is printed with.
struct RobotC<'a> {
    c: &'a CompiledRobot,
    /// The number of joints.
    n: usize,
    /// The struct's type name, the spec's.
    ty: String,
    /// The functions' prefix: the name in snake case.
    prefix: String,
    /// `{base}.h`.
    base: String,
    /// The inputs' components (`q1`, …, `ddqdn`), in Signal order.
    inputs: Vec<String>,
    fields: Vec<String>,
    gains: Vec<String>,
}

impl<'a> RobotC<'a> {
    fn new(c: &'a CompiledRobot, base: &str) -> Self {
        let fields: Vec<String> = c.law.estimates.iter().map(|e| e.field.clone()).collect();
        RobotC {
            c,
            n: c.robot.n,
            ty: c.robot.name.to_string(),
            prefix: snake(&c.robot.name.to_string()),
            base: base.to_owned(),
            inputs: c.robot.input_names(),
            gains: fields.iter().map(|f| super::emit::gain_name(f)).collect(),
            fields,
        }
    }

    fn var_name(&self, v: Var) -> String {
        match v {
            Var::Signal(i) => self.inputs[usize::from(i)].clone(),
            Var::Param(j) => format!("theta[{j}]"),
            Var::Estimate(k) => format!("self->{}", self.fields[usize::from(k)]),
            Var::Gain(k) => format!("self->{}", self.gains[usize::from(k)]),
            Var::Time => "t".into(),
            other => format!("{other:?}"),
        }
    }

    /// The components of the joint vectors `roots` use (`const double q2 = q[1];`), then the
    /// shared `const` locals of `roots`, and one expression per root.
    fn body(&self, roots: &[Id]) -> (String, Vec<String>) {
        let graph = &self.c.robot.graph;
        let live = graph.reachable_from(roots);
        let mut used = vec![false; self.inputs.len()];
        for (node, live) in graph.nodes().iter().zip(&live) {
            if let (Node::Var(Var::Signal(i)), true) = (node, live) {
                used[usize::from(*i)] = true;
            }
        }
        let mut s = String::new();
        for (k, name) in self.inputs.iter().enumerate() {
            if used[k] {
                let _ = writeln!(
                    s,
                    "    const double {name} = {}[{}];",
                    INPUTS[k / self.n],
                    k % self.n
                );
            }
        }
        let var_name = |v| self.var_name(v);
        let mut pr = Printer::new(graph, Style::C(Real::F64), &var_name);
        for (name, value) in pr.lets(roots, &[]) {
            let _ = writeln!(s, "    const double {name} = {value};");
        }
        (s, roots.iter().map(|&id| pr.expr(id)).collect())
    }

    /// `const double q[N], …, const double ddqd[N]`.
    fn law_args(&self) -> String {
        INPUTS
            .iter()
            .map(|v| format!("const double {v}[{}]", self.n))
            .collect::<Vec<_>>()
            .join(", ")
    }

    /// `(void)self; (void)q; … (void)ddqd;`: a law may ignore some inputs, which `-Wextra`
    /// flags.
    fn voids(&self) -> String {
        std::iter::once("self")
            .chain(INPUTS)
            .map(|a| format!("    (void){a};\n"))
            .collect()
    }

    fn signatures(&self) -> [String; 6] {
        let (ty, p, n) = (&self.ty, &self.prefix, self.n);
        let args = self.law_args();
        [
            format!("void {p}_init({ty} *self)"),
            format!("void {p}_torque(const {ty} *self, {args}, double tau[{n}])"),
            format!("void {p}_rates(const {ty} *self, {args}, double *out)"),
            format!("void {p}_step({ty} *self, {args}, double dt, double tau[{n}])"),
            format!("void {p}_sliding(const {ty} *self, {args}, double s[{n}], double s_bar[{n}])"),
            format!("double {p}_lyapunov(const {ty} *self, {args}, const double *theta)"),
        ]
    }

    /// The header up to its functions: the comment, the include guard (returned too), the
    /// counts and the state struct.
    fn header_types(&self, spec_text: &str, header_only: bool) -> (String, String) {
        let (robot, law) = (&self.c.robot, &self.c.law);
        let (mut s, guard) = header_top(
            header_only,
            &self.base,
            &robot.doc,
            &format!(
                "Manipulator controller derived by lipschitz-ac: paper {}.",
                law.cites
            ),
            &super::emit::law_text(self.c),
            spec_text,
        );
        let p = self.prefix.to_uppercase();
        let params: Vec<String> = robot.params.iter().map(|q| q.name.to_string()).collect();
        let _ = writeln!(
            s,
            "/* Joints: q, dq, qd, dqd and ddqd are arrays of this many. */\n#define {p}_JOINTS {}",
            self.n
        );
        let _ = writeln!(
            s,
            "/* Parameters (a, alpha, theta), in the order of `theta` arguments: {}. */\n#define {p}_PARAMS {}",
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
            "double",
            &self.prefix,
            &law.estimates,
            &self.fields,
            &self.gains,
        ));
        let _ = writeln!(
            s,
            "    double limit; /* largest |tau_i| and |estimate|; DBL_MAX: nothing clamped */\n    double tau_held[{}]; /* the last tau `step` accepted: what it returns for a rejected sample */\n    uint32_t rejected; /* samples `step` rejected (saturating) */\n}} {};\n",
            self.n, self.ty
        );
        (s, guard)
    }

    /// init, torque, rates, step, sliding and lyapunov.
    fn functions(&self) -> Vec<CFn> {
        let docs = [
            "The spec's initial estimates (in their boxes) and gains, nothing clamped or held.",
            "The torque tau of the law into tau[0 .. JOINTS), unguarded.",
            "The update laws into out[0 .. ESTIMATES).",
            "One sample: tau now into tau[0 .. JOINTS), then the estimates over dt (forward Euler).\n * A sample whose tau or new estimates are not finite is rejected: the estimates are kept,\n * `rejected` counts it and the last accepted tau is returned. Otherwise each tau_i is clipped\n * to its joint's range (holding the estimates, with the spec's `limit tau` or a URDF's\n * `effort`), saturated to +-limit with the estimates, and each estimate projected into its box.",
            "s = dq~ + Lambda q~ (eq. 66) and the s_bar the law adapts with.",
            "V of the law for the true parameters theta[0 .. PARAMS).",
        ];
        let law = &self.c.law;
        let both: Vec<Id> = law.s.iter().chain(&law.s_bar).copied().collect();
        let (lets, exprs) = self.body(&[law.lyapunov]);
        let bodies = [
            self.init_body(),
            self.store(&law.torque, "tau"),
            self.store(&law.rates, "out"),
            self.step_body(),
            self.sliding_body(&both),
            format!(
                "{}    (void)theta;\n{lets}    return {};\n",
                self.voids(),
                exprs[0]
            ),
        ];
        CFn::all(self.signatures(), docs, bodies)
    }

    fn init_body(&self) -> String {
        let mut s = String::new();
        for (est, (f, g)) in self
            .c
            .law
            .estimates
            .iter()
            .zip(self.fields.iter().zip(&self.gains))
        {
            let _ = writeln!(s, "    self->{f} = {:?};", est.init);
            let _ = writeln!(s, "    self->{g} = {:?};", est.gain);
        }
        let _ = writeln!(
            s,
            "    self->limit = DBL_MAX;\n    for (int i = 0; i < {}; i++) {{\n        self->tau_held[i] = 0.0;\n    }}\n    self->rejected = 0;",
            self.n
        );
        s
    }

    /// The expressions of `roots` into `out[0 ..)`.
    fn store(&self, roots: &[Id], out: &str) -> String {
        let (lets, exprs) = self.body(roots);
        let mut s = format!("{}{lets}", self.voids());
        for (k, x) in exprs.iter().enumerate() {
            let _ = writeln!(s, "    {out}[{k}] = {x};");
        }
        if exprs.is_empty() {
            let _ = writeln!(s, "    (void){out};");
        }
        s
    }

    fn sliding_body(&self, roots: &[Id]) -> String {
        let (lets, exprs) = self.body(roots);
        let mut s = format!("{}{lets}", self.voids());
        for (k, x) in exprs.iter().enumerate() {
            let (out, i) = if k < self.n {
                ("s", k)
            } else {
                ("s_bar", k - self.n)
            };
            let _ = writeln!(s, "    {out}[{i}] = {x};");
        }
        s
    }

    /// As the Rust `step` (`super::emit`'s `guarded_update`).
    fn step_body(&self) -> String {
        let (law, n) = (&self.c.law, self.n);
        let mut roots = law.torque.clone();
        roots.extend(&law.rates);
        let (lets, exprs) = self.body(&roots);
        let m = law.estimates.len();
        let mut s = format!("{}{lets}", self.voids());
        let _ = writeln!(s, "    double u[{n}] = {{{}}};", exprs[..n].join(", "));
        let _ = writeln!(s, "    double next[{}];", m.max(1));
        let held = match &self.c.robot.limits {
            Some(limits) => {
                let _ = writeln!(s, "    int clipped = 0;");
                for (i, (lo, hi)) in limits.iter().enumerate() {
                    let _ = writeln!(s, "    clipped |= lac_clip(&u[{i}], {lo:?}, {hi:?});");
                }
                true
            }
            None => false,
        };
        s.push_str(&next_estimates("next", &self.fields, &exprs[n..], held));
        s.push_str("    uint64_t bad = 0;\n");
        s.push_str(&for_each("i", n, "bad |= lac_nonfinite(u[i]);"));
        s.push_str(&for_each("k", m, "bad |= lac_nonfinite(next[k]);"));
        let _ = writeln!(
            s,
            "    if (bad << 1 != 0) {{\n        if (self->rejected < UINT32_MAX) {{\n            self->rejected++;\n        }}\n        for (int i = 0; i < {n}; i++) {{\n            tau[i] = self->tau_held[i];\n        }}\n        return;\n    }}"
        );
        s.push_str(&for_each("i", n, "u[i] = lac_limit(u[i], self->limit);"));
        let ends =
            crate::emit::rust::box_ends(&law.projection, ["-HUGE_VAL", "HUGE_VAL"], |v, _| {
                format!("{v:?}")
            });
        s.push_str(&limit_project_store(
            Real::F64,
            "self->limit",
            "next",
            &self.fields,
            &ends,
        ));
        let _ = writeln!(
            s,
            "    for (int i = 0; i < {n}; i++) {{\n        self->tau_held[i] = u[i];\n        tau[i] = u[i];\n    }}"
        );
        s
    }
}
