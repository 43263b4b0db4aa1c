//! Λ, K_D and ε as a robot law reads them: either the spec's numbers folded into the law's
//! constants (the law the provers and the simulations take, and the code `--fixed-tuning`
//! emits), or the controller's run-time fields `lambda`, `kd` and `eps` ([`Var::Knob`]), from
//! which the emitted code computes what the law derives from them: κ = (√3−1)ε/2 of eq. (84)
//! and the arc's r² and b of eq. (79).
//!
//! The fields' law builds each derived constant by the same f64 operations [`Arc::new`] folds
//! it with ((√3−1)·ε, then /2, r·r, (2−√3)·ε, then /√3), so at the spec's values the emitted
//! code computes the folded law's numbers bit for bit.

use crate::ir::{Graph, Id, Knob, Var};

use super::arc::Arc;
use super::lower::Robot;

/// Where a robot law takes Λ, K_D and ε from.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Tuning {
    /// The spec's numbers, folded into the law's constants.
    #[default]
    Folded,
    /// The controller's fields, one per joint, set by `new`/`init` to the spec's numbers.
    Fields,
}

impl Tuning {
    /// The law emitted code runs: folded under fixed tuning ([`crate::Options::fixed_tuning`]),
    /// else the fields'.
    pub fn emitted(fixed_tuning: bool) -> Tuning {
        if fixed_tuning {
            Tuning::Folded
        } else {
            Tuning::Fields
        }
    }

    /// Λ_i.
    pub(super) fn lambda(self, g: &mut Graph, robot: &Robot, i: usize) -> Id {
        match self {
            Tuning::Folded => g.constant(robot.lambda[i]),
            Tuning::Fields => g.var(Var::Knob(Knob::Lambda, i as u16)),
        }
    }

    /// −K_D,i, the coefficient of s_i in τ_i.
    pub(super) fn minus_kd(self, g: &mut Graph, robot: &Robot, i: usize) -> Id {
        match self {
            Tuning::Folded => g.constant(-robot.kd[i]),
            Tuning::Fields => {
                let k = g.var(Var::Knob(Knob::Kd, i as u16));
                g.neg(k)
            }
        }
    }

    /// K_D,i.
    pub(super) fn kd(self, g: &mut Graph, robot: &Robot, i: usize) -> Id {
        match self {
            Tuning::Folded => g.constant(robot.kd[i]),
            Tuning::Fields => g.var(Var::Knob(Knob::Kd, i as u16)),
        }
    }

    /// Joint i's ε, `eps` being the spec's.
    pub(super) fn width(self, eps: f64, i: usize) -> Width {
        match self {
            Tuning::Folded => Width::Folded(eps),
            Tuning::Fields => Width::Field(i as u16),
        }
    }
}

/// One joint's ε and the constants of c(s) (eq. 79) and sat(s/κ) (eq. 84) made of it, each a
/// node of the law: a constant, or computed from the field `eps[i]`.
#[derive(Clone, Copy, Debug)]
pub enum Width {
    /// The spec's ε, folded.
    Folded(f64),
    /// The field `eps[i]` of joint i.
    Field(u16),
}

impl Width {
    /// ε.
    pub(super) fn eps(self, g: &mut Graph) -> Id {
        match self {
            Width::Folded(e) => g.constant(e),
            Width::Field(i) => g.var(Var::Knob(Knob::Eps, i)),
        }
    }

    /// r = (√3−1)ε, the arc's radius.
    fn radius(self, g: &mut Graph) -> Id {
        let c = g.constant(3f64.sqrt() - 1.0);
        let e = self.eps(g);
        g.mul(c, e)
    }

    /// κ = (√3−1)ε/2, where the line meets the arc and the width of sat(s/κ).
    pub(super) fn kappa(self, g: &mut Graph) -> Id {
        match self {
            Width::Folded(e) => g.constant(Arc::new(e).kappa),
            Width::Field(_) => {
                let r = self.radius(g);
                let two = g.constant(2.0);
                g.div(r, two)
            }
        }
    }

    /// r², the arc's squared radius.
    pub(super) fn r2(self, g: &mut Graph) -> Id {
        match self {
            Width::Folded(e) => g.constant(Arc::new(e).r2),
            Width::Field(_) => {
                let r = self.radius(g);
                g.mul(r, r)
            }
        }
    }

    /// b/√3, the arc's centre height b = (2−√3)ε over √3.
    pub(super) fn b_over_root3(self, g: &mut Graph) -> Id {
        let r3 = 3f64.sqrt();
        match self {
            Width::Folded(e) => g.constant(Arc::new(e).b / r3),
            Width::Field(_) => {
                let c = g.constant(2.0 - r3);
                let e = self.eps(g);
                let b = g.mul(c, e);
                let root3 = g.constant(r3);
                g.div(b, root3)
            }
        }
    }

    /// ε/√3, the plateau of c(s)/√3.
    pub(super) fn plateau(self, g: &mut Graph) -> Id {
        let r3 = 3f64.sqrt();
        match self {
            Width::Folded(e) => g.constant(e / r3),
            Width::Field(_) => {
                let e = self.eps(g);
                let root3 = g.constant(r3);
                g.div(e, root3)
            }
        }
    }
}

/// The fields a robot controller keeps its tuning in, with the spec's values `new`/`init` set
/// them to: Λ and K_D always, ε for the continuous laws (smooth and layer).
pub fn knobs(robot: &Robot) -> Vec<(Knob, Vec<f64>)> {
    let mut out = vec![
        (Knob::Lambda, robot.lambda.clone()),
        (Knob::Kd, robot.kd.clone()),
    ];
    if let Some(eps) = robot.law.eps() {
        out.push((Knob::Eps, eps.to_vec()));
    }
    out
}

/// What a knob's field holds, for the emitted docs (`c` for the C's ASCII comments).
pub fn knob_doc(k: Knob, c: bool) -> &'static str {
    match (k, c) {
        (Knob::Lambda, false) => "Λ_i of s = q̃' + Λq̃ (eq. 66) per joint",
        (Knob::Lambda, true) => "Lambda_i of s = dq~ + Lambda q~ (eq. 66) per joint",
        (Knob::Kd, false) => "K_D,i of the torque's −K_D s per joint",
        (Knob::Kd, true) => "K_D,i of the torque's -K_D s per joint",
        (Knob::Eps, false) => {
            "The boundary-layer width ε_i per joint (eqs. 78–79; κ_i = (√3−1)ε_i/2 of eq. 84 is computed from it)"
        }
        (Knob::Eps, true) => {
            "the boundary-layer width eps_i per joint (eqs. 78-79; kappa_i = (sqrt 3 - 1) eps_i / 2 of eq. 84 is computed from it)"
        }
    }
}
