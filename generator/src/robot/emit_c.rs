//! C99 for a robot controller: `name.h` and `name.c` from the same IR the Rust is emitted from
//! ([`super::emit`]), for motor-control boards whose firmware is C.
//!
//! Joint vectors are `const double v[N]` arrays (q, q̇, q_d, q̇_d, q̈_d), τ is written into the
//! caller's `double tau[N]`. The header declares the state struct (estimates, gains, Λ, K_D and
//! ε per joint as `lambda`, `kd`, `eps`, each joint's torque range `tau_min`/`tau_max`, the
//! bad-sample guard), the tables `PREFIX_ESTIMATE_NAMES` and `PREFIX_TRUTH`, and `prefix_init`,
//! `prefix_torque`, `prefix_rates`, `prefix_step`, `prefix_sliding`, `prefix_lyapunov`,
//! `prefix_estimates`, `prefix_set_estimates`, and the model's `prefix_inertia` (row-major),
//! `prefix_bias` (C·q̇ + g), `prefix_gravity`, `prefix_friction` and, when the spec gives q_d(t),
//! `prefix_desired`; the source defines them with the `static inline` helpers a controller's C
//! uses ([`crate::emit::c::helpers`]). The law reads Λ, K_D and ε from the struct at every call
//! (κ and the arc's constants computed from ε); under fixed tuning they are folded into the
//! law's code instead and the header has them as the read-only tables `PREFIX_LAMBDA`,
//! `PREFIX_KD` (and `PREFIX_EPS`). `step` does what the Rust `step` does, operation for operation: τ
//! and the rates from one body of locals, each joint's clip to its range with anti-windup, the
//! finiteness test, the ±guard clamp of τ, the projection into the boxes (±guard where a box
//! has no end), the store.

use std::fmt::Write;

use crate::emit::c::{
    CFn, CSource, CTable, check_keywords, estimate_api, estimate_macros, for_each, header_top,
    next_estimates, project_store, snake, struct_open,
};
use crate::ir::print::{Printer, Style};
use crate::ir::{Id, Node, Var};
use crate::model::Real;

use super::CompiledRobot;
use super::tuning::{Tuning, knob_doc, knobs};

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
    let (names, accessors) = estimate_api(&cx.prefix, &cx.ty, "double", &cx.fields);
    let mut funs = cx.functions();
    funs.extend(accessors);
    funs.extend(cx.model_functions());
    Ok(crate::emit::c::files(
        top,
        &guard,
        base,
        Real::F64,
        &cx.tables(names),
        &funs,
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
            Var::Knob(k, i) => format!("self->{}[{i}]", k.field()),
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
        s.push_str(&estimate_macros(&p, &self.prefix, &self.fields));
        s.push_str(&struct_open(
            "double",
            &self.prefix,
            &law.estimates,
            &self.fields,
            &self.gains,
        ));
        s.push_str(&self.knob_members());
        let _ = writeln!(
            s,
            "    double tau_min[{n}]; /* each joint's lowest torque: `step` clips tau_i to [tau_min_i, tau_max_i] and holds the estimates on a sample it clips (the spec's `limit tau`, else the URDF's `effort`, else -HUGE_VAL) */\n    double tau_max[{n}]; /* each joint's highest torque (HUGE_VAL when none is given) */\n    double guard; /* the plausibility guard: `step` saturates tau_i to +-guard, and an estimate whose box has no upper (lower) end stays at most guard (at least -guard); DBL_MAX: nothing clamped */\n    double tau_held[{}]; /* the last tau `step` accepted: what it returns for a rejected sample */\n    uint32_t rejected; /* samples `step` rejected (saturating) */\n}} {};\n",
            self.n,
            self.ty,
            n = self.n
        );
        s.push_str(&super::startup::c_type(
            &self.ty,
            &self.prefix,
            self.n,
            robot.startup,
        ));
        (s, guard)
    }

    /// Whether the law reads Λ, K_D and ε from the struct (not fixed tuning).
    fn knob_fields(&self) -> bool {
        self.c.law.tuning == Tuning::Fields
    }

    /// The struct's members Λ, K_D and ε of a law that reads them, each an array over the
    /// joints.
    fn knob_members(&self) -> String {
        if !self.knob_fields() {
            return String::new();
        }
        knobs(&self.c.robot)
            .into_iter()
            .map(|(k, _)| {
                format!(
                    "    double {}[{}]; /* {}: `init` sets the spec's, the law reads it at every call */\n",
                    k.field(),
                    self.n,
                    knob_doc(k, true)
                )
            })
            .collect()
    }

    /// init, torque, rates, step, sliding and lyapunov.
    fn functions(&self) -> Vec<CFn> {
        let docs = [
            if self.knob_fields() {
                "The spec's initial estimates (in their boxes), gains, Lambda, K_D and epsilon, each joint's torque range, nothing else clamped or held."
            } else {
                "The spec's initial estimates (in their boxes) and gains, each joint's torque range, nothing else clamped or held."
            },
            "The torque tau of the law into tau[0 .. JOINTS), unguarded.",
            "The update laws into out[0 .. ESTIMATES).",
            "One sample: tau now into tau[0 .. JOINTS), then the estimates over dt (forward Euler).\n * A sample whose tau or new estimates are not finite is rejected: the estimates are kept,\n * `rejected` counts it and the last accepted tau is returned. Otherwise each tau_i is clipped\n * to its joint's range [tau_min_i, tau_max_i] (holding the estimates on a sample any is\n * clipped) and saturated to +-guard, and each estimate projected into its box, whose missing\n * ends are +-guard.",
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
        let mut funs = CFn::all(self.signatures(), docs, bodies);
        funs.extend(super::startup::c_functions(
            &self.ty,
            &self.prefix,
            self.n,
            self.c.robot.startup,
        ));
        funs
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
        if self.knob_fields() {
            for (k, v) in knobs(&self.c.robot) {
                for (i, x) in v.iter().enumerate() {
                    let _ = writeln!(s, "    self->{}[{i}] = {x:?};", k.field());
                }
            }
        }
        let [lo, hi] = super::emit::joint_ranges(&self.c.robot);
        for (i, (lo, hi)) in lo.iter().zip(&hi).enumerate() {
            let _ = writeln!(
                s,
                "    self->tau_min[{i}] = {};\n    self->tau_max[{i}] = {};",
                c_f64(*lo),
                c_f64(*hi)
            );
        }
        let _ = writeln!(
            s,
            "    self->guard = DBL_MAX;\n    for (int i = 0; i < {}; i++) {{\n        self->tau_held[i] = 0.0;\n    }}\n    self->rejected = 0;",
            self.n
        );
        s
    }

    /// The model's functions, from the IR the Rust's `inertia`, `bias`, `gravity` and `desired`
    /// are printed from: H row-major, C·q̇ + g, g, and q_d(t) with its derivatives when the spec
    /// gives it.
    fn model_functions(&self) -> Vec<CFn> {
        let (p, n) = (&self.prefix, self.n);
        let robot = &self.c.robot;
        let mut funs = vec![
            CFn {
                doc: "H(q, a) of the model at the parameters theta[0 .. PARAMS), row-major: H[i*JOINTS + j] = H_ij.",
                sig: format!(
                    "void {p}_inertia(const double q[{n}], const double *theta, double H[{}])",
                    n * n
                ),
                body: self.model_body(&["q", "theta"], &robot.inertia.concat(), "H"),
            },
            CFn {
                doc: "The bias torque C(q, dq, a)·dq + g(q, a) of the model at theta[0 .. PARAMS) into out[0 .. JOINTS).",
                sig: format!(
                    "void {p}_bias(const double q[{n}], const double dq[{n}], const double *theta, double out[{n}])"
                ),
                body: self.bias_body(),
            },
            CFn {
                doc: "g(q, a) of the model at theta[0 .. PARAMS) into g[0 .. JOINTS).",
                sig: format!(
                    "void {p}_gravity(const double q[{n}], const double *theta, double g[{n}])"
                ),
                body: self.model_body(&["q", "theta"], &robot.gravity, "g"),
            },
        ];
        funs.push(CFn {
            doc: "The joint friction Z(dq)·alpha + f_N(x, theta) of the model at theta[0 .. PARAMS) into out[0 .. JOINTS).",
            sig: format!(
                "void {p}_friction(const double q[{n}], const double dq[{n}], const double *theta, double out[{n}])"
            ),
            body: self.friction_body(),
        });
        if let Some([qd, dqd, ddqd]) = super::emit::desired(robot) {
            let roots = [qd, dqd, ddqd].concat();
            let (lets, exprs) = self.body(&roots);
            let mut body = format!("    (void)t;\n{lets}");
            for (k, x) in exprs.iter().enumerate() {
                let out = ["q", "dq", "ddq"][k / n];
                let _ = writeln!(body, "    {out}[{}] = {x};", k % n);
            }
            funs.push(CFn {
                doc: "The spec's desired trajectory at time t: q_d into q, its rate into dq and its acceleration into ddq (each [0 .. JOINTS)), derived symbolically.",
                sig: format!("void {p}_desired(double t, double q[{n}], double dq[{n}], double ddq[{n}])"),
                body,
            });
        }
        funs
    }

    /// `(void)` each of `args`, then the expressions of `roots` into `out[0 ..)`.
    fn model_body(&self, args: &[&str], roots: &[Id], out: &str) -> String {
        let (lets, exprs) = self.body(roots);
        let mut s: String = args.iter().map(|a| format!("    (void){a};\n")).collect();
        s.push_str(&lets);
        for (k, x) in exprs.iter().enumerate() {
            let _ = writeln!(s, "    {out}[{k}] = {x};");
        }
        s
    }

    /// As the Rust `friction`: Zα and f_N(x, θ) per joint, added (each parenthesised: a C
    /// conditional binds looser than `+`).
    fn friction_body(&self) -> String {
        let n = self.n;
        let mut roots: Vec<Id> = self.c.robot.friction[..n].to_vec();
        roots.extend(&self.c.law.f_n);
        let (lets, exprs) = self.body(&roots);
        let mut s = format!("    (void)q;\n    (void)dq;\n    (void)theta;\n{lets}");
        for i in 0..n {
            let _ = writeln!(s, "    out[{i}] = ({}) + ({});", exprs[i], exprs[n + i]);
        }
        s
    }

    /// As the Rust `bias` ([`super::bias`]): each printed C entry and g bound to a local, then
    /// summed per row in the same order.
    fn bias_body(&self) -> String {
        let bias = super::bias::Bias::of(&self.c.robot);
        let (lets, exprs) = self.body(&bias.roots);
        let mut s = format!("    (void)q;\n    (void)dq;\n    (void)theta;\n{lets}");
        for (k, e) in exprs.iter().enumerate() {
            let _ = writeln!(s, "    const double b{k} = {e};");
        }
        for i in 0..self.n {
            let sum = bias.sum(i, |k| format!("b{k}"), |j| format!("dq[{j}]"), "0.0");
            let _ = writeln!(s, "    out[{i}] = {sum};");
        }
        s
    }

    /// The header's tables: the estimates' `names`, the true parameters, and under fixed tuning
    /// Λ, K_D and ε (the law's, built into its code: read-only, for the firmware to see what it
    /// runs).
    fn tables(&self, names: CTable) -> Vec<CTable> {
        let robot = &self.c.robot;
        let upper = self.prefix.to_uppercase();
        let fixed = |what: &str, name: &str, v: &[f64]| CTable {
            doc: format!("{what} per joint, fixed at generation (the law's code is built on it)."),
            ty: "const double",
            name: format!("{upper}_{name}"),
            items: v.iter().map(|x| format!("{x:?}")).collect(),
        };
        if self.knob_fields() {
            return vec![names, self.truth_table()];
        }
        let mut tables = vec![
            names,
            self.truth_table(),
            fixed(
                "Lambda of s = dq~ + Lambda q~ (eq. 66)",
                "LAMBDA",
                &robot.lambda,
            ),
            fixed("K_D of the torque's -K_D s", "KD", &robot.kd),
        ];
        if let Some(eps) = robot.law.eps() {
            tables.push(fixed("The boundary-layer width epsilon", "EPS", eps));
        }
        tables
    }

    /// `PREFIX_TRUTH`: the spec's true parameters (`truth`), NaN where not given, in `theta`
    /// order — an argument for `inertia`, `bias` and `gravity`.
    fn truth_table(&self) -> CTable {
        let items = self
            .c
            .robot
            .truth
            .iter()
            .map(|v| {
                if v.is_finite() {
                    format!("{v:?}")
                } else {
                    "NAN".into()
                }
            })
            .collect();
        CTable {
            doc: "The spec's true parameters (`truth`) in the order of `theta` arguments, NAN where not given: the theta to pass to the model's functions for the nominal model.".into(),
            ty: "const double",
            name: format!("{}_TRUTH", self.prefix.to_uppercase()),
            items,
        }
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
        let _ = writeln!(s, "    int clipped = 0;");
        for i in 0..n {
            let _ = writeln!(
                s,
                "    clipped |= lac_clip(&u[{i}], self->tau_min[{i}], self->tau_max[{i}]);"
            );
        }
        s.push_str(&next_estimates("next", &self.fields, &exprs[n..], true));
        s.push_str("    uint64_t bad = 0;\n");
        s.push_str(&for_each("i", n, "bad |= lac_nonfinite(u[i]);"));
        s.push_str(&for_each("k", m, "bad |= lac_nonfinite(next[k]);"));
        let _ = writeln!(
            s,
            "    if (bad << 1 != 0) {{\n        if (self->rejected < UINT32_MAX) {{\n            self->rejected++;\n        }}\n        for (int i = 0; i < {n}; i++) {{\n            tau[i] = self->tau_held[i];\n        }}\n        return;\n    }}"
        );
        s.push_str(&for_each("i", n, "u[i] = lac_limit(u[i], self->guard);"));
        let ends = crate::emit::rust::box_ends(
            &law.projection,
            ["-self->guard", "self->guard"],
            |v, _| format!("{v:?}"),
        );
        s.push_str(&project_store(Real::F64, "next", &self.fields, &ends));
        let _ = writeln!(
            s,
            "    for (int i = 0; i < {n}; i++) {{\n        self->tau_held[i] = u[i];\n        tau[i] = u[i];\n    }}"
        );
        s
    }
}

/// An f64 as C source: `HUGE_VAL` and `-HUGE_VAL` for the infinities.
fn c_f64(x: f64) -> String {
    match x {
        f64::INFINITY => "HUGE_VAL".into(),
        f64::NEG_INFINITY => "-HUGE_VAL".into(),
        _ => format!("{x:?}"),
    }
}
