//! Printing IR expressions: as Rust or C99 (with `let`s — `const` locals in C — for shared
//! subexpressions, so exp(−v²w) is computed once) or as readable math for people (`lipgen
//! generate` and doc comments).

use std::collections::HashMap;
use std::fmt::Write;

use crate::ir::{Fun, Graph, Id, Node, Var};
use crate::model::Real;

/// How to print.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Style {
    /// Rust source for the given float type.
    Rust(Real),
    /// C99 source for the given float type (`double` or `float`, `<math.h>`, the `lac_sgn` and
    /// `lac_sat` helpers [`crate::emit::c`] defines).
    C(Real),
    /// Unicode math: −, ·, ², sat(e/ε).
    Math,
}

/// Prints expressions of one graph in one style, with names for variables.
pub struct Printer<'a> {
    graph: &'a Graph,
    style: Style,
    var_name: &'a dyn Fn(Var) -> String,
    /// Nodes bound to a name by an earlier `let` (or a readable hint).
    bound: HashMap<Id, String>,
}

const ADD: u8 = 1;
const MUL: u8 = 2;
const NEG: u8 = 3;
const ATOM: u8 = 4;

impl<'a> Printer<'a> {
    /// A printer for `graph`.
    pub fn new(graph: &'a Graph, style: Style, var_name: &'a dyn Fn(Var) -> String) -> Self {
        Printer {
            graph,
            style,
            var_name,
            bound: HashMap::new(),
        }
    }

    /// Prints `id` with the names bound so far.
    pub fn expr(&self, id: Id) -> String {
        self.prec(id).0
    }

    /// Gives `id` a name: later prints show the name instead of the expression.
    pub fn bind(&mut self, id: Id, name: impl Into<String>) {
        self.bound.insert(id, name.into());
    }

    /// `let` statements for the subexpressions `roots` share (used twice or more, or expanded
    /// twice by a small power), in dependency order; binds each to a fresh `t{n}` name unless
    /// `hints` names it.
    pub fn lets(&mut self, roots: &[Id], hints: &[(Id, &str)]) -> Vec<(String, String)> {
        self.lets_of(roots, hints)
            .into_iter()
            .map(|(_, name, value)| (name, value))
            .collect()
    }

    /// [`Printer::lets`] as Rust statements. More than [`GROUP_ABOVE`] of them are grouped by
    /// depth — every `let` whose value needs only earlier groups goes into one tuple binding,
    /// `let (t1, t2, …) = (…, …, …);` — so a body of thousands of shared subexpressions (a URDF
    /// arm's H or C) nests as many scopes as the expression is deep rather than one per `let`:
    /// rustc's debug info recurses once per nested scope, and overflows its stack on ~4000.
    pub fn let_statements(&mut self, roots: &[Id], hints: &[(Id, &str)]) -> String {
        let lets = self.lets_of(roots, hints);
        if lets.len() <= GROUP_ABOVE {
            let flat: Vec<(String, String)> = lets.into_iter().map(|(_, n, v)| (n, v)).collect();
            return let_lines(&flat);
        }
        // depth[i]: the deepest group node i's printed expression refers to (0: none); a
        // `let` sits one group deeper than its value.
        let top = lets
            .iter()
            .flat_map(|(ids, _, _)| ids.iter().map(|id| id.0 as usize + 1))
            .max()
            .unwrap_or(0);
        let mut is_let = vec![false; top];
        for (ids, _, _) in &lets {
            for id in ids {
                is_let[id.0 as usize] = true;
            }
        }
        let mut depth = vec![0usize; top];
        for i in 0..top {
            let inner = self.graph.nodes()[i]
                .children()
                .map(|c| depth[c.0 as usize])
                .max()
                .unwrap_or(0);
            depth[i] = inner + usize::from(is_let[i]);
        }
        let mut groups: std::collections::BTreeMap<usize, Vec<(String, String)>> =
            std::collections::BTreeMap::new();
        for ([id, _], name, value) in lets {
            groups
                .entry(depth[id.0 as usize])
                .or_default()
                .push((name, value));
        }
        let mut out = String::new();
        for group in groups.values() {
            if let [(name, value)] = group.as_slice() {
                let _ = writeln!(out, "let {name} = {value};");
            } else {
                let names: Vec<&str> = group.iter().map(|(n, _)| n.as_str()).collect();
                let values: Vec<&str> = group.iter().map(|(_, v)| v.as_str()).collect();
                let _ = writeln!(out, "let ({}) = ({});", names.join(", "), values.join(", "));
            }
        }
        out
    }

    /// The `let`s of [`Printer::lets`], each with the nodes it binds (one twice, or a `sincos`
    /// pair).
    fn lets_of(&mut self, roots: &[Id], hints: &[(Id, &str)]) -> Vec<([Id; 2], String, String)> {
        let live = self.graph.reachable_from(roots);
        let mut uses = vec![0u32; live.len()];
        for (i, node) in self.graph.nodes()[..live.len()].iter().enumerate() {
            if !live[i] || self.bound.contains_key(&Id(i as u32)) {
                continue;
            }
            for c in node.children() {
                uses[c.0 as usize] += match node {
                    Node::Powi(_, n) if (2..=4).contains(&n.unsigned_abs()) => 2,
                    _ => 1,
                };
            }
        }
        for r in roots {
            uses[r.0 as usize] += 1;
        }
        let mut out = Vec::new();
        let mut fresh = 0;
        for (i, &used) in uses.iter().enumerate() {
            let id = Id(i as u32);
            let leaf = matches!(self.graph.node(id), Node::Const(_) | Node::Var(_));
            if !live[i] || leaf || self.bound.contains_key(&id) {
                continue;
            }
            let hint = hints
                .iter()
                .find(|(h, _)| *h == id)
                .map(|(_, n)| n.to_string());
            if let Some((partner, sin_first)) = self.sincos_partner(id, &live) {
                // sin(x) and cos(x) of one x: one libm::sincos call for both.
                fresh += 2;
                let (a, b) = (format!("t{}", fresh - 1), format!("t{fresh}"));
                let arg = match self.graph.node(id) {
                    Node::Call(_, x) => self.expr(x),
                    _ => unreachable!("sincos_partner only pairs calls"),
                };
                let f32 = self.rust() == Some(Real::F32);
                let call = format!(
                    "::lac_runtime::libm::sincos{}({arg})",
                    if f32 { "f" } else { "" }
                );
                let (sin_id, cos_id) = if sin_first {
                    (id, partner)
                } else {
                    (partner, id)
                };
                self.bind(sin_id, a.clone());
                self.bind(cos_id, b.clone());
                out.push(([id, partner], format!("({a}, {b})"), call));
                continue;
            }
            if used >= 2 || (hint.is_some() && used >= 1) {
                let name = hint.unwrap_or_else(|| {
                    fresh += 1;
                    format!("t{fresh}")
                });
                let value = self.expr(id);
                self.bind(id, name.clone());
                out.push(([id, id], name, value));
            }
        }
        out
    }

    /// For sin(x) (or cos(x)) in Rust style, the live cos(x) (or sin(x)) of the same x, and
    /// whether `id` is the sine.
    fn sincos_partner(&self, id: Id, live: &[bool]) -> Option<(Id, bool)> {
        // C99 has no sincos; each is its own call there.
        if !matches!(self.style, Style::Rust(_)) {
            return None;
        }
        let (f, x) = match self.graph.node(id) {
            Node::Call(f @ (Fun::Sin | Fun::Cos), x) => (f, x),
            _ => return None,
        };
        let other = if f == Fun::Sin { Fun::Cos } else { Fun::Sin };
        let partner = self
            .graph
            .nodes()
            .iter()
            .enumerate()
            .find_map(|(k, n)| (*n == Node::Call(other, x)).then_some(Id(k as u32)))?;
        let is_live = live.get(partner.0 as usize).copied().unwrap_or(false);
        (is_live && !self.bound.contains_key(&partner)).then_some((partner, f == Fun::Sin))
    }

    /// The float type of code (Rust or C); `None` for math.
    fn rust(&self) -> Option<Real> {
        match self.style {
            Style::Rust(r) | Style::C(r) => Some(r),
            Style::Math => None,
        }
    }

    fn is_c(&self) -> bool {
        matches!(self.style, Style::C(_))
    }

    fn lit(&self, x: f64) -> String {
        if self.is_c() {
            // Shortest round-trip digits; `1.0` rather than `1`, so the literal is a double.
            return match self.rust() {
                Some(Real::F32) => format!("{:?}f", x as f32),
                _ => format!("{x:?}"),
            };
        }
        if let Some(ty) = self
            .rust()
            .map(|r| if r == Real::F64 { "f64" } else { "f32" })
            && let Some(name) = named_constant(x)
        {
            return format!("::core::{ty}::consts::{name}");
        }
        match self.rust() {
            Some(Real::F64) => format!("{x:?}"),
            Some(Real::F32) => format!("{:?}f32", x as f32),
            None if x.fract() == 0.0 && x.abs() < 1e15 => format!("{}", x as i64),
            // Shortest round-trip digits, in exponent form beyond moderate magnitudes: 2e200,
            // not two hundred digits.
            None if x != 0.0 && !(1e-4..1e15).contains(&x.abs()) => format!("{x:e}"),
            None => format!("{x}"),
        }
    }

    fn func(&self, f: Fun) -> String {
        let suffix = if self.rust() == Some(Real::F32) {
            "f"
        } else {
            ""
        };
        // The C math library's names, which `libm` shares.
        let base = match f {
            Fun::Exp => "exp",
            Fun::Ln => "log",
            Fun::Sqrt => "sqrt",
            Fun::Sin => "sin",
            Fun::Cos => "cos",
            Fun::Tanh => "tanh",
            Fun::Abs => "fabs",
            Fun::Sgn => "sgn",
            Fun::Sat => "sat",
        };
        match (self.style, f) {
            (Style::Math, _) => f.name().to_owned(),
            (Style::C(real), Fun::Sgn | Fun::Sat) => helper(real, base),
            (Style::C(_), _) => format!("{base}{suffix}"),
            (Style::Rust(_), Fun::Sgn | Fun::Sat) => format!("::lac_runtime::{base}"),
            (Style::Rust(_), _) => format!("::lac_runtime::libm::{base}{suffix}"),
        }
    }

    fn wrap(&self, (s, p): (String, u8), min: u8) -> String {
        if p < min { format!("({s})") } else { s }
    }

    /// `id` printed, with the precedence of its outermost operator (ATOM binds tightest).
    fn prec(&self, id: Id) -> (String, u8) {
        if let Some(name) = self.bound.get(&id) {
            return (name.clone(), ATOM);
        }
        let math = self.style == Style::Math;
        let (times, minus) = if math { ("·", "−") } else { (" * ", "-") };
        match self.graph.node(id) {
            Node::Const(k) => {
                let x = self.graph.constant_at(k).value;
                if x < 0.0 {
                    (format!("{minus}{}", self.lit(-x)), NEG)
                } else {
                    (self.lit(x), ATOM)
                }
            }
            Node::Var(v) => ((self.var_name)(v), ATOM),
            Node::Add(..) if math => (self.math_sum(id), ADD),
            Node::Add(a, b) => {
                let l = self.wrap(self.prec(a), ADD);
                match self.negated(b) {
                    Some(m) => (format!("{l} {minus} {m}"), ADD),
                    None => (format!("{l} + {}", self.wrap(self.prec(b), MUL)), ADD),
                }
            }
            Node::Mul(a, b) => {
                // Math reads σ(e)·(…), as the paper writes it.
                let (a, b) = if math && self.is_switch(b) && !self.is_switch(a) {
                    (b, a)
                } else {
                    (a, b)
                };
                let l = self.wrap(self.prec(a), MUL);
                (format!("{l}{times}{}", self.wrap(self.prec(b), NEG)), MUL)
            }
            Node::Div(a, b) => {
                let l = self.wrap(self.prec(a), MUL);
                let d = if math { "/" } else { " / " };
                (format!("{l}{d}{}", self.wrap(self.prec(b), ATOM)), MUL)
            }
            Node::Neg(a) => self.negation(a, minus),
            Node::Powi(a, n) => self.powi(a, n),
            Node::Call(Fun::Sat, a) if math => match self.graph.node(a) {
                Node::Div(x, y) => (
                    format!(
                        "sat({}/{})",
                        self.wrap(self.prec(x), ATOM),
                        self.wrap(self.prec(y), ATOM)
                    ),
                    ATOM,
                ),
                _ => (format!("sat({})", self.expr(a)), ATOM),
            },
            Node::Call(Fun::Abs, a) if math => (format!("|{}|", self.expr(a)), ATOM),
            Node::Call(f, a) => (format!("{}({})", self.func(f), self.expr(a)), ATOM),
            Node::Select(c, a, b) => (self.select(id, c, a, b), ATOM),
            Node::Min(a, b) | Node::Max(a, b) => (self.min_max(id, a, b), ATOM),
        }
    }

    /// A sum in math: its summands in the paper's order — the known part first, then the
    /// estimate terms, the switched term last — negative ones as `− m`.
    fn math_sum(&self, id: Id) -> String {
        let minus = "−";
        let mut terms = Vec::new();
        self.summands(id, &mut terms);
        terms.sort_by_key(|&t| {
            let live = self.graph.reachable(t);
            let has = |p: &dyn Fn(&Node) -> bool| self.graph.nodes().iter().zip(&live).any(|(n, &l)| l && p(n));
            if has(&|n| matches!(n, Node::Call(Fun::Sat | Fun::Sgn, x) if self.graph.depends_on(*x, |v| v == Var::Error))) {
                2
            } else {
                u8::from(has(&|n| matches!(n, Node::Var(Var::Estimate(_)))))
            }
        });
        let mut out = String::new();
        for (i, &t) in terms.iter().enumerate() {
            match (i, self.negated(t)) {
                (0, Some(m)) => out.push_str(&format!("{minus}{m}")),
                (0, None) => out.push_str(&self.wrap(self.prec(t), ADD)),
                (_, Some(m)) => out.push_str(&format!(" {minus} {m}")),
                (_, None) => out.push_str(&format!(" + {}", self.wrap(self.prec(t), MUL))),
            }
        }
        out
    }

    /// −a, with `minus` the style's minus sign.
    fn negation(&self, a: Id, minus: &str) -> (String, u8) {
        if self.is_c() && self.prec(a).0.starts_with('-') {
            // C reads `--x` as a decrement: a negative operand gets parentheses there.
            (format!("-({})", self.prec(a).0), NEG)
        } else if matches!(self.graph.node(a), Node::Mul(..) | Node::Div(..))
            && !self.bound.contains_key(&a)
        {
            // −(a·b) = (−a)·b exactly in IEEE arithmetic, so no parentheses are needed.
            (format!("{minus}{}", self.prec(a).0), MUL)
        } else {
            (format!("{minus}{}", self.wrap(self.prec(a), NEG)), NEG)
        }
    }

    /// The select `id` = (a if c ≤ 0, else b): a Rust `if` chain, a C `?:`, or math's words.
    fn select(&self, id: Id, c: Id, a: Id, b: Id) -> String {
        match self.style {
            Style::Rust(_) => format!("({})", self.rust_chain(id)),
            Style::C(r) => {
                let zero = if r == Real::F32 { "0.0f" } else { "0.0" };
                let (cond, x, y) = (self.expr(c), self.expr(a), self.expr(b));
                format!("({cond} <= {zero} ? {x} : {y})")
            }
            Style::Math => format!(
                "({} if {} ≤ 0, else {})",
                self.expr(a),
                self.expr(c),
                self.expr(b)
            ),
        }
    }

    /// The min or max `id` of a and b: C's fmin/fmax, Rust's `f64::min`/`max`, or math's one
    /// flattened list.
    fn min_max(&self, id: Id, a: Id, b: Id) -> String {
        let name = if matches!(self.graph.node(id), Node::Min(..)) {
            "min"
        } else {
            "max"
        };
        let ty = match (self.style, self.rust()) {
            // fmin/fmax return the other operand for a NaN, as Rust's min/max do.
            (Style::C(_), Some(r)) => {
                let f = if r == Real::F32 { "f" } else { "" };
                return format!("f{name}{f}({}, {})", self.expr(a), self.expr(b));
            }
            (_, Some(Real::F64)) => "f64::",
            (_, Some(Real::F32)) => "f32::",
            (_, None) => "",
        };
        if self.style == Style::Math {
            // Flatten nested max/min into one list, as the paper writes max_j L_j.
            let mut items = Vec::new();
            self.flatten(id, &mut items);
            let parts: Vec<String> = items.iter().map(|&i| self.expr(i)).collect();
            return format!("{name}({})", parts.join(", "));
        }
        format!("{ty}{name}({}, {})", self.expr(a), self.expr(b))
    }

    /// A Rust `if … { … } else if … { … } else { … }` for a select, its else-branch selects
    /// (not bound to a name) continuing the chain: no parentheses inside, which rustc would
    /// call unused.
    fn rust_chain(&self, id: Id) -> String {
        let Node::Select(c, a, b) = self.graph.node(id) else {
            return self.expr(id);
        };
        let zero = if self.rust() == Some(Real::F32) {
            "0.0f32"
        } else {
            "0.0"
        };
        let head = format!("if {} <= {zero} {{ {} }}", self.expr(c), self.expr(a));
        if matches!(self.graph.node(b), Node::Select(..)) && !self.bound.contains_key(&b) {
            format!("{head} else {}", self.rust_chain(b))
        } else {
            format!("{head} else {{ {} }}", self.expr(b))
        }
    }

    /// The printed magnitude of a term that reads as negative: −x, a negative constant, or a
    /// product with a negative constant factor (all exact to print as `a − m`).
    fn negated(&self, id: Id) -> Option<String> {
        if self.bound.contains_key(&id) {
            return None;
        }
        let times = if self.style == Style::Math {
            "·"
        } else {
            " * "
        };
        match self.graph.node(id) {
            Node::Neg(x) => Some(self.wrap(self.prec(x), MUL)),
            Node::Const(k) if self.graph.constant_at(k).value < 0.0 => {
                Some(self.lit(-self.graph.constant_at(k).value))
            }
            Node::Mul(c, rest) if self.graph.is_negative(c) && !self.bound.contains_key(&c) => {
                let r = self.wrap(self.prec(rest), NEG);
                Some(if self.graph.is_int(c, -1) {
                    r
                } else {
                    // An evaluation: the printed digits of the coefficient's magnitude.
                    let k = self.graph.constant_of(c).map_or(f64::NAN, |c| c.value);
                    format!("{}{times}{r}", self.lit(-k))
                })
            }
            _ => None,
        }
    }

    /// σ(e): sat or sgn of an expression in e.
    fn is_switch(&self, id: Id) -> bool {
        matches!(self.graph.node(id), Node::Call(Fun::Sat | Fun::Sgn, x) if self.graph.depends_on(x, |v| v == Var::Error))
            || self.bound.get(&id).is_some_and(|n| n == "sigma")
    }

    fn summands(&self, id: Id, out: &mut Vec<Id>) {
        match self.graph.node(id) {
            Node::Add(a, b) if !self.bound.contains_key(&id) => {
                self.summands(a, out);
                self.summands(b, out);
            }
            _ => out.push(id),
        }
    }

    fn flatten(&self, id: Id, out: &mut Vec<Id>) {
        let kind = std::mem::discriminant(&self.graph.node(id));
        match self.graph.node(id) {
            Node::Min(a, b) | Node::Max(a, b) if !self.bound.contains_key(&id) => {
                for c in [a, b] {
                    if std::mem::discriminant(&self.graph.node(c)) == kind {
                        self.flatten(c, out);
                    } else {
                        out.push(c);
                    }
                }
            }
            _ => out.push(id),
        }
    }

    fn powi(&self, a: Id, n: i32) -> (String, u8) {
        if self.style == Style::Math {
            let sup: String = n.to_string().chars().map(superscript).collect();
            return (format!("{}{sup}", self.wrap(self.prec(a), ATOM)), ATOM);
        }
        let base = self.wrap(self.prec(a), ATOM);
        let k = n.unsigned_abs();
        if (2..=4).contains(&k) {
            let prod = vec![base; k as usize].join(" * ");
            if n > 0 {
                (prod, MUL)
            } else {
                (format!("{} / ({prod})", self.lit(1.0)), MUL)
            }
        } else {
            let f = if self.rust() == Some(Real::F32) {
                "powf"
            } else {
                "pow"
            };
            let path = if self.is_c() {
                ""
            } else {
                "::lac_runtime::libm::"
            };
            (
                format!("{path}{f}({base}, {})", self.lit(f64::from(n))),
                ATOM,
            )
        }
    }
}

/// The name of a `core::f64::consts` constant equal to `x`, so emitted code says `PI` rather
/// than a literal a reader (and clippy) would take for a rounded π.
fn named_constant(x: f64) -> Option<&'static str> {
    use std::f64::consts as c;
    [
        (c::PI, "PI"),
        (c::TAU, "TAU"),
        (c::FRAC_PI_2, "FRAC_PI_2"),
        (c::FRAC_PI_3, "FRAC_PI_3"),
        (c::FRAC_PI_4, "FRAC_PI_4"),
        (c::FRAC_PI_6, "FRAC_PI_6"),
        (c::FRAC_PI_8, "FRAC_PI_8"),
        (c::FRAC_1_PI, "FRAC_1_PI"),
        (c::FRAC_2_PI, "FRAC_2_PI"),
        (c::E, "E"),
        (c::SQRT_2, "SQRT_2"),
        (c::FRAC_1_SQRT_2, "FRAC_1_SQRT_2"),
        (c::LN_2, "LN_2"),
        (c::LN_10, "LN_10"),
    ]
    .into_iter()
    .find(|&(v, _)| v == x)
    .map(|(_, n)| n)
}

fn superscript(c: char) -> char {
    match c {
        '-' => '⁻',
        '0' => '⁰',
        '1' => '¹',
        '2' => '²',
        '3' => '³',
        '4' => '⁴',
        '5' => '⁵',
        '6' => '⁶',
        '7' => '⁷',
        '8' => '⁸',
        _ => '⁹',
    }
}

/// How many `let`s a Rust body may have before [`Printer::let_statements`] groups them.
pub const GROUP_ABOVE: usize = 256;

/// Renders `let` statements followed by nothing: `let t1 = …;` lines for Rust bodies.
pub fn let_lines(lets: &[(String, String)]) -> String {
    let mut s = String::new();
    for (name, value) in lets {
        let _ = writeln!(s, "let {name} = {value};");
    }
    s
}

/// The name of helper `lac_{name}` for the float type: `lac_sat` for `double`, `lac_satf` for
/// `float` (as `<math.h>` names `exp` and `expf`), so that a file may include header-only
/// controllers of both types.
pub(crate) fn helper(real: Real, name: &str) -> String {
    match real {
        Real::F64 => format!("lac_{name}"),
        Real::F32 => format!("lac_{name}f"),
    }
}
