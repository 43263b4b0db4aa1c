//! What each item of a robot spec may depend on (paper §4: H(q)q̈ + C(q, q̇)q̇ + g(q) + Zα +
//! f_N(x, θ) = τ, with H, C, g linear in a and Z, the bounds and Remark 2's ḡ, h̄ functions of
//! x = (q, q̇) alone), checked on the spec's expressions before they are lowered.
//!
//! The law computes Y = ∂(H q̈_r + C q̇_r + g)/∂a, Z = ∂(Zα)/∂α and the friction weights from
//! measured q, q̇ and the desired trajectory: an α or θ inside H, C or g, an a or θ inside Zα, or
//! a parameter inside a bound would put an unknown into the torque, and H(q) with q̇ or a q_d(t)
//! with q or q̇ would put a variable where the emitted method does not have it. Each is a
//! mistake of the spec, reported at the first offending name of each expression, with what the
//! item may depend on.

use crate::diag::Ctxt;
use crate::ir::Var;
use crate::model::{Resolved, Scope};
use crate::syntax::ast::Expr;

/// The kinds of variable a robot's expressions can name.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Kind {
    /// q_i (`q1`, …).
    Position,
    /// q̇_i (`dq1`, …).
    Velocity,
    /// q̇_r,i and q̈_r,i (`dqr1`, `ddqr1`, …), in a given regressor.
    Reference,
    /// The dynamic parameters a (`params`).
    Dynamic,
    /// The linear friction parameters α (`alpha`).
    Friction,
    /// The nonlinear-friction parameters θ (`theta`).
    Nonlinear,
    /// Time t, in `desired`.
    Time,
}

impl Kind {
    /// The symbol a message names the kind by.
    fn symbol(self) -> &'static str {
        match self {
            Kind::Position => "q",
            Kind::Velocity => "q̇",
            Kind::Reference => "q̇_r or q̈_r",
            Kind::Dynamic => "the parameters a",
            Kind::Friction => "α",
            Kind::Nonlinear => "θ",
            Kind::Time => "t",
        }
    }

    /// What a name of this kind is, and where it belongs.
    fn what(self) -> &'static str {
        match self {
            Kind::Position => "a joint position",
            Kind::Velocity => "a joint velocity",
            Kind::Reference => "a reference signal of the regressor",
            Kind::Dynamic => {
                "a dynamic parameter, which enters through `inertia`, `coriolis` and `gravity` only"
            }
            Kind::Friction => "a linear friction parameter, which enters through `friction` only",
            Kind::Nonlinear => {
                "a parameter of the nonlinear friction, which enters through `nonlinear` terms only"
            }
            Kind::Time => "time",
        }
    }
}

/// How a robot numbers its variables (see [`super::lower`]): n joints, n_a parameters a, n_α
/// parameters α, n_θ parameters θ.
#[derive(Clone, Copy, Debug)]
pub(super) struct Layout {
    /// Joints.
    pub n: usize,
    /// Parameters a.
    pub n_a: usize,
    /// Parameters α.
    pub n_alpha: usize,
    /// Parameters θ.
    pub n_theta: usize,
}

impl Layout {
    /// How many parameters there are: a, α and θ.
    pub(super) fn params(self) -> usize {
        self.n_a + self.n_alpha + self.n_theta
    }

    /// The kind of a variable, if it is one a spec can name.
    pub(super) fn kind(self, v: Var) -> Option<Kind> {
        match v {
            Var::Signal(i) => match usize::from(i) / self.n {
                0 => Some(Kind::Position),
                1 => Some(Kind::Velocity),
                5 | 6 => Some(Kind::Reference),
                _ => None,
            },
            Var::Param(j) if usize::from(j) < self.n_a => Some(Kind::Dynamic),
            Var::Param(j) if usize::from(j) < self.n_a + self.n_alpha => Some(Kind::Friction),
            Var::Param(_) => Some(Kind::Nonlinear),
            Var::Time => Some(Kind::Time),
            _ => None,
        }
    }
}

/// What an item may depend on, and how its error says so.
pub(super) struct Rule {
    /// The message up to the offending name: "H(q) may depend on q and the parameters a only".
    says: &'static str,
    /// "on" or "of": how the message goes on, "…, not on q̇".
    not: &'static str,
    /// The kinds the item may name.
    allowed: &'static [Kind],
    /// For H, C and g: the item's symbol, and that it must be differentiable in q
    /// ([`smooth_in_q`]).
    pub(super) smooth_in_q: Option<&'static str>,
}

/// H(q) (`inertia`): q and a.
pub(super) const INERTIA: Rule = Rule {
    says: "H(q) may depend on q and the parameters a only",
    not: "on",
    allowed: &[Kind::Position, Kind::Dynamic],
    smooth_in_q: Some("H(q)"),
};

/// C(q, q̇) (`coriolis`): q, q̇ and a.
pub(super) const CORIOLIS: Rule = Rule {
    says: "C(q, q̇) may depend on q, q̇ and the parameters a only",
    not: "on",
    allowed: &[Kind::Position, Kind::Velocity, Kind::Dynamic],
    smooth_in_q: Some("C(q, q̇)"),
};

/// g(q) (`gravity`): q and a.
pub(super) const GRAVITY: Rule = Rule {
    says: "g(q) may depend on q and the parameters a only",
    not: "on",
    allowed: &[Kind::Position, Kind::Dynamic],
    smooth_in_q: Some("g(q)"),
};

/// Zα (`friction`): q, q̇ and α.
pub(super) const FRICTION: Rule = Rule {
    says: "the friction Zα may depend on q, q̇ and the parameters α only",
    not: "on",
    allowed: &[Kind::Position, Kind::Velocity, Kind::Friction],
    smooth_in_q: None,
};

/// Y given directly (`regressor`): q, q̇, q̇_r and q̈_r.
pub(super) const REGRESSOR: Rule = Rule {
    says: "the regressor Y may depend on q, q̇, q̇_r (`dqr…`) and q̈_r (`ddqr…`) only",
    not: "on",
    allowed: &[Kind::Position, Kind::Velocity, Kind::Reference],
    smooth_in_q: None,
};

/// A bound L_kj(x) of a `nonlinear` term: q and q̇.
pub(super) const BOUND: Rule = Rule {
    says: "bounds must be functions of q and q̇ alone",
    not: "of",
    allowed: &[Kind::Position, Kind::Velocity],
    smooth_in_q: None,
};

/// Remark 2's ḡ or h̄ of a `nonlinear` term: q and q̇.
pub(super) const BAR: Rule = Rule {
    says: "Remark 2's ḡ and h̄ must be functions of q and q̇ alone",
    not: "of",
    allowed: &[Kind::Position, Kind::Velocity],
    smooth_in_q: None,
};

/// q_d(t) (`desired`): t.
pub(super) const DESIRED: Rule = Rule {
    says: "the desired trajectory q_d(t) may depend on t only",
    not: "on",
    allowed: &[Kind::Time],
    smooth_in_q: None,
};

/// Reports the first name of `e`, in reading order, that `scope` resolves to a variable `rule`
/// does not allow; whether there was one. Unknown names are left to lowering, which reports
/// them with a suggestion. The walk keeps its own stack, so a chain of any length costs no
/// recursion.
pub(super) fn check(e: &Expr, scope: &Scope, layout: Layout, rule: &Rule, cx: &mut Ctxt) -> bool {
    let mut stack = vec![e];
    while let Some(e) = stack.pop() {
        match e {
            Expr::Num(..) => {}
            Expr::Name(id) => {
                let kind = match scope.names.get(&id.to_string()) {
                    Some(Resolved::Var(v)) => layout.kind(*v),
                    _ => None,
                };
                if let Some(kind) = kind.filter(|k| !rule.allowed.contains(k)) {
                    cx.error(
                        id.span(),
                        format!(
                            "{}, not {} {} (`{id}` is {})",
                            rule.says,
                            rule.not,
                            kind.symbol(),
                            kind.what()
                        ),
                    );
                    return true;
                }
            }
            Expr::Neg(_, a) | Expr::Pow(a, ..) => stack.push(a),
            Expr::Bin(_, _, a, b) => {
                stack.push(b);
                stack.push(a);
            }
            Expr::Call(_, args) => stack.extend(args.iter().rev()),
        }
    }
    false
}

/// The spec's functions that are not differentiable where their argument crosses a point:
/// |x| and min/max (a kink), sgn (a jump).
const NON_SMOOTH: [&str; 4] = ["abs", "sgn", "min", "max"];

/// H, C and g must be differentiable in q: Property 2.2 is claimed on Ḣ = Σ_k ∂H/∂q_k·q̇_k, and
/// a kink of H in q (`abs(sin(q1))`) would leave Ḣ − 2C unclaimed where the Lyapunov argument
/// of §4 needs it. Reports the outermost call of `abs`, `sgn`, `min` or `max` whose arguments
/// name a joint position, at the call, with what would be right; whether there was one.
/// (Such calls of q̇ alone are left alone: C may be non-smooth in q̇.)
pub(super) fn smooth_in_q(
    e: &Expr,
    scope: &Scope,
    layout: Layout,
    item: &str,
    cx: &mut Ctxt,
) -> bool {
    let names_q = |e: &Expr| {
        let mut stack = vec![e];
        while let Some(e) = stack.pop() {
            match e {
                Expr::Num(..) => {}
                Expr::Name(id) => {
                    if let Some(Resolved::Var(v)) = scope.names.get(&id.to_string())
                        && layout.kind(*v) == Some(Kind::Position)
                    {
                        return Some(id.to_string());
                    }
                }
                Expr::Neg(_, a) | Expr::Pow(a, ..) => stack.push(a),
                Expr::Bin(_, _, a, b) => {
                    stack.push(b);
                    stack.push(a);
                }
                Expr::Call(_, args) => stack.extend(args.iter().rev()),
            }
        }
        None
    };
    let mut stack = vec![e];
    while let Some(e) = stack.pop() {
        match e {
            Expr::Num(..) | Expr::Name(_) => {}
            Expr::Neg(_, a) | Expr::Pow(a, ..) => stack.push(a),
            Expr::Bin(_, _, a, b) => {
                stack.push(b);
                stack.push(a);
            }
            Expr::Call(f, args) => {
                let q = NON_SMOOTH
                    .contains(&f.to_string().as_str())
                    .then(|| args.iter().find_map(names_q))
                    .flatten();
                if let Some(q) = q {
                    let what = if *f == "sgn" { "jump" } else { "kink" };
                    cx.error(
                        f.span(),
                        format!(
                            "{item} must be differentiable in q (Property 2.2 is claimed on \
                             Ḣ = Σ ∂H/∂q_k·q̇_k), but `{f}` of an expression in `{q}` has a \
                             {what}; write a smooth expression of q here, and put a non-smooth \
                             effect of q in `friction` or a `nonlinear` term"
                        ),
                    );
                    return true;
                }
                stack.extend(args.iter().rev());
            }
        }
    }
    false
}
