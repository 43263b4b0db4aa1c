//! Checking every claim of a spec: falsify first, then z3, then intervals; each result is
//! `Proved`, `Refuted` with a counterexample that really violates the claim in f64, or
//! `Unknown` with the reason.

pub mod axioms;
pub mod branch;
pub mod diagnose;
pub mod falsify;
pub mod mean_value;
pub mod smt;

use std::fmt;
use std::time::{Duration, Instant};

use lac_generator::Diagnostics;
use lac_generator::ir::{Id, Var};

use crate::claim::{self, Claim, Form, Location, Problem, claims, robot_claims};
pub use crate::number::real;
use crate::prove::falsify::{Point, recheck, search, steps_near, unmoved};
use crate::prove::smt::{Answer, refute, refute_claim};

/// How hard to try.
#[derive(Clone, Copy, Debug)]
pub struct Budget {
    /// Random samples of the falsifier (then 1/16 of it per local refinement of the best 8).
    pub samples: usize,
    /// z3's timeout per claim.
    pub z3_timeout_ms: u32,
    /// Boxes of the interval branch-and-bound.
    pub boxes: usize,
    /// The falsifier's seed.
    pub seed: u64,
}

impl Default for Budget {
    fn default() -> Self {
        Budget {
            samples: 20_000,
            z3_timeout_ms: 10_000,
            boxes: 20_000,
            seed: 0x5EED,
        }
    }
}

/// A counterexample, with names. The named values are those of the variables the claim's
/// two-point form uses; [`Counterexample::point`] holds every variable.
#[derive(Clone, Debug, PartialEq)]
pub struct Counterexample {
    /// The signals and e the claim uses, by name.
    pub x: Vec<(String, f64)>,
    /// The θ_j the claim uses, by name.
    pub theta: Vec<(String, f64)>,
    /// The θ̄_j the claim uses (where θ̄ may differ from θ), by θ_j's name.
    pub theta_bar: Vec<(String, f64)>,
    /// The inequality `lhs` and `rhs` are the sides of, as checked at the point: the two-point
    /// form |Δf| ≤ L·|Δθ| (with θ and θ̄) whenever the claim is stated for ∂f/∂θ.
    pub checked: String,
    /// The checked inequality's left side there.
    pub lhs: f64,
    /// Its right side (the bound).
    pub rhs: f64,
    /// The raw point, for re-evaluation.
    pub point: Point,
    /// Who found it: `search` or `z3`.
    pub by: &'static str,
    /// Why the point counts although a θ_j lies outside its declared range Θ_j.
    pub note: Option<String>,
    /// For a claim in the derivative form, the derivative that was bounded and its bound, in
    /// readable math (`|∂f/∂θ_j| = |…| ≤ L(x) = …`).
    pub bounded: Option<String>,
}

/// The outcome for one claim.
#[derive(Clone, Debug, PartialEq)]
pub enum Outcome {
    /// Shown for every point of the domain.
    Proved {
        /// `z3` or `intervals`.
        by: &'static str,
    },
    /// Violated at a concrete point (re-evaluated in f64).
    Refuted(Box<Counterexample>),
    /// Neither.
    Unknown {
        /// Why not.
        why: String,
        /// Whether z3 ran out of time, so that a larger timeout may decide the claim.
        timed_out: bool,
    },
}

/// One claim's result.
#[derive(Clone, Debug)]
pub struct Verdict {
    /// The claim.
    pub claim: Claim,
    /// What came of it.
    pub outcome: Outcome,
    /// How long it took.
    pub time: Duration,
}

/// Every claim's result for a spec.
#[derive(Clone, Debug)]
pub struct Report {
    /// The controller's name.
    pub name: String,
    /// Where the spec was written, as its diagnostics name it: the file its `SPEC` names
    /// ([`lac_generator::origin`]), else `SPEC`.
    pub file: String,
    /// The spec's text, whose lines the diagnostics show.
    pub source: String,
    /// Results in claim order.
    pub verdicts: Vec<Verdict>,
}

fn counterexample(
    pb: &Problem,
    claim: &Claim,
    point: Point,
    lhs: f64,
    rhs: f64,
    by: &'static str,
) -> Counterexample {
    let p = pb.p();
    let uses = |var: Var| {
        let (l, r) = claim.falsify;
        pb.graph.depends_on(l, |v| v == var) || pb.graph.depends_on(r, |v| v == var)
    };
    let mut x: Vec<(String, f64)> = (0..pb.signals.len())
        .filter(|&i| uses(Var::Signal(i as u16)))
        .map(|i| (pb.signals[i].clone(), point.signals[i]))
        .collect();
    if uses(Var::Error) {
        x.push((pb.error.clone(), point.error));
    }
    let named = |offset: u16| -> Vec<(String, f64)> {
        (0..p)
            .filter(|&j| uses(Var::Param(offset + j)))
            .map(|j| {
                let j = usize::from(j);
                (
                    pb.params[j].name.clone(),
                    point.params[usize::from(offset) + j],
                )
            })
            .collect()
    };
    let (theta, theta_bar) = (named(0), named(p));
    let note = outside_declared(pb, &theta, &theta_bar);
    Counterexample {
        x,
        theta,
        theta_bar,
        checked: claim::two_point(claim).what,
        lhs,
        rhs,
        point,
        by,
        note,
        bounded: bounded(pb, claim),
    }
}

/// A counterexample of [`mean_value`]: the derivative and the bound at θ, with the segment
/// to θ̄ over which the enclosures show the two-point claim failing.
fn by_mean_value(
    pb: &Problem,
    claim: &Claim,
    point: Point,
    lhs: f64,
    rhs: f64,
    by: &'static str,
) -> Counterexample {
    let mut c = counterexample(pb, claim, point, lhs, rhs, by);
    c.checked = claim.what.clone();
    let two = claim::two_point(claim).what;
    let why = format!(
        "the enclosure of the derivative lies above the bound's all along the segment from θ to θ̄, so {two} fails there by the mean value theorem"
    );
    c.note = Some(match c.note.take() {
        Some(n) => format!("{why}; {n}"),
        None => why,
    });
    c
}

/// The derivative a derivative-form claim bounds and the bound, printed in the spec's names.
fn bounded(pb: &Problem, claim: &Claim) -> Option<String> {
    if claim.form != Form::Derivative {
        return None;
    }
    let names = |v: Var| match v {
        Var::Signal(i) => pb.signals.get(usize::from(i)).cloned().unwrap_or_default(),
        Var::Error => pb.error.clone(),
        Var::Param(j) => match pb.params.get(usize::from(j)) {
            Some(p) => p.name.clone(),
            None => format!(
                "{}̄",
                pb.params[usize::from(j) % pb.params.len().max(1)].name
            ),
        },
        other => format!("{other:?}"),
    };
    let pr = lac_generator::ir::print::Printer::new(
        &pb.graph,
        lac_generator::ir::print::Style::Math,
        &names,
    );
    Some(format!("{} ≤ {}", pr.expr(claim.lhs), pr.expr(claim.rhs)))
}

/// A note for a counterexample whose θ_j (or θ̄_j) lies in Θ⁰_j but not in the declared Θ_j.
fn outside_declared(
    pb: &Problem,
    theta: &[(String, f64)],
    theta_bar: &[(String, f64)],
) -> Option<String> {
    let (name, v) = theta.iter().chain(theta_bar).find(|(n, v)| {
        pb.params
            .iter()
            .any(|d| d.name == *n && !d.declared.admits(*v))
    })?;
    let d = pb.params.iter().find(|d| d.name == *name)?;
    let (point, from) = if d.reference.zero {
        ("0".to_string(), "0".to_string())
    } else {
        (
            "θ₀".to_string(),
            format!("{name}₀ = {}", real(d.reference.value)),
        )
    };
    Some(format!(
        "{name} = {} is outside the declared {}, but the law compares f(x, θ) with f(x, {point}) \
         (eq. 5), so the bound must hold from {from} to the range: {}",
        real(*v),
        d.declared.describe(name),
        d.range.describe(name)
    ))
}

impl Counterexample {
    /// The point, as `x = …, e = …, a = …, ā = …`, each value at round-trip precision.
    pub fn assignment(&self) -> String {
        let plain = self.x.iter().chain(&self.theta);
        let plain = plain.map(|(n, v)| format!("{n} = {}", real(*v)));
        let bars = self
            .theta_bar
            .iter()
            .map(|(n, v)| format!("{n}̄ = {}", real(*v)));
        let all: Vec<String> = plain.chain(bars).collect();
        if all.is_empty() {
            "every point".into()
        } else {
            all.join(", ")
        }
    }
}

impl fmt::Display for Counterexample {
    /// `x = …, a = …, ā = …: lhs … > rhs …`, the violation of a non-strict claim (a
    /// [`Verdict`] writes `≥` for a [`Claim::strict`] one, which the counterexample alone
    /// does not know).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}: lhs {} > rhs {}",
            self.assignment(),
            real(self.lhs),
            real(self.rhs)
        )
    }
}

/// Turns a z3 model of a violated derivative bound at ξ into a two-point counterexample,
/// θ = ξ, θ̄ = ξ ± h·e_j for shrinking h, re-checked in f64.
fn two_point_from(pb: &Problem, claim: &Claim, at: &Point) -> Option<(Point, f64, f64)> {
    let p = pb.params.len();
    let base = unmoved(at, p);
    if claim.form == Form::TwoPoint {
        return recheck(pb, claim, at.clone());
    }
    let j = claim.param? as usize;
    for bar in steps_near(base.params[j], 12) {
        if !pb.params[j].admits(bar) {
            continue;
        }
        let mut q = base.clone();
        q.params[p + j] = bar;
        if let Some(hit) = recheck(pb, claim, q) {
            return Some(hit);
        }
    }
    None
}

/// Whether lhs ≤ rhs is proved, by z3 or intervals (no falsifier: a side condition that fails
/// only sends its claim to the two-point form).
fn proved(pb: &Problem, (lhs, rhs): (Id, Id), budget: Budget) -> bool {
    matches!(refute(pb, lhs, rhs, budget.z3_timeout_ms), Answer::Proved)
        || branch::prove(pb, lhs, rhs, budget.boxes)
}

/// The claim as it may be decided: its derivative form when every side condition is proved,
/// else its two-point form.
fn settled(pb: &Problem, claim: &Claim, budget: Budget) -> Claim {
    if claim.side.iter().all(|&s| proved(pb, s, budget)) {
        claim.clone()
    } else {
        claim::two_point(claim)
    }
}

/// Checks one claim.
pub fn check(pb: &Problem, claim: &Claim, budget: Budget) -> Verdict {
    let start = Instant::now();
    let claim = &settled(pb, claim, budget);
    let done = |outcome| Verdict {
        claim: claim.clone(),
        outcome,
        time: start.elapsed(),
    };
    if let Some((pt, l, r)) = search(pb, claim, budget.samples, budget.seed) {
        return done(Outcome::Refuted(Box::new(counterexample(
            pb, claim, pt, l, r, "search",
        ))));
    }
    if let Some((pt, l, r)) = mean_value::corners(pb, claim) {
        return done(Outcome::Refuted(Box::new(by_mean_value(
            pb, claim, pt, l, r, "search",
        ))));
    }
    let z3 = refute_claim(pb, claim, budget.z3_timeout_ms);
    let timed_out = matches!(z3, Answer::TimedOut(_));
    let why = match z3 {
        Answer::Proved => return done(Outcome::Proved { by: "z3" }),
        Answer::Candidate(pt) => {
            if let Some((q, l, r)) = two_point_from(pb, claim, &pt) {
                return done(Outcome::Refuted(Box::new(counterexample(
                    pb, claim, q, l, r, "z3",
                ))));
            }
            if let Some((q, l, r)) = mean_value::refute_at(pb, claim, &pt) {
                return done(Outcome::Refuted(Box::new(by_mean_value(
                    pb, claim, q, l, r, "z3",
                ))));
            }
            "z3's model is spurious (not a counterexample in f64)".to_string()
        }
        Answer::Unknown(why) | Answer::TimedOut(why) => format!("z3: {why}"),
    };
    if branch::prove_claim(pb, claim, budget.boxes) {
        return done(Outcome::Proved { by: "intervals" });
    }
    done(Outcome::Unknown {
        why: format!("{why}; intervals: not shown within {} boxes", budget.boxes),
        timed_out,
    })
}

/// Checks every claim of a problem, on every core, in the claims' order.
pub fn check_all(pb: &Problem, budget: Budget) -> Vec<Verdict> {
    let mut out = Vec::with_capacity(pb.claims.len());
    check_each(pb, budget, 0, |v| out.push(v));
    out
}

/// Checks every claim of a problem on `threads` workers (0: every core), calling `emit` with
/// each verdict in the claims' order as soon as it and those before it are decided: the same
/// verdicts, in the same order, as one thread gives. Each worker decides its claims in a z3
/// context of its own (z3's contexts are not `Send`; the z3 crate keeps one per thread).
pub fn check_each(pb: &Problem, budget: Budget, threads: usize, mut emit: impl FnMut(Verdict)) {
    crate::parallel::for_each_ordered(
        &pb.claims,
        threads,
        |_, claim| check(pb, claim, budget),
        |_, v| emit(v),
    );
}

/// The claims of a spec's source text, a controller's or a manipulator's, with its name;
/// `file` names the text in the diagnostics.
pub fn problem(file: &str, source: &str) -> Result<(String, Problem), Diagnostics> {
    if lac_generator::robot::is_robot(source) {
        let robot = lac_generator::robot::compile_str(file, source)?;
        Ok((robot.robot.name.to_string(), robot_claims(&robot)))
    } else if lac_generator::backstep::is_chain(source) {
        let chain = lac_generator::backstep::compile_str(file, source)?;
        let pb = crate::claim::backstep::chain_claims(&chain);
        Ok((chain.chain.name.to_string(), pb))
    } else {
        let compiled = lac_generator::compile_str(file, source)?;
        Ok((compiled.model.name.to_string(), claims(&compiled)))
    }
}

/// Proves or refutes every bound of a spec (its source text, e.g. a generated `SPEC`); a
/// claim that is not proved is located in the file the `SPEC` names
/// ([`Report::diagnostics`]).
pub fn prove(spec: &str) -> Report {
    prove_with(spec, Budget::default())
}

/// [`prove`] with a budget.
pub fn prove_with(spec: &str, budget: Budget) -> Report {
    let file = lac_generator::origin::name(spec);
    let (name, pb) =
        problem(file, spec).unwrap_or_else(|d| panic!("the spec does not compile:\n{d}"));
    Report {
        name,
        file: file.to_owned(),
        source: spec.to_owned(),
        verdicts: check_all(&pb, budget),
    }
}

impl Outcome {
    /// Whether the claim was proved.
    pub fn is_proved(&self) -> bool {
        matches!(self, Outcome::Proved { .. })
    }

    /// Whether the claim was refuted.
    pub fn is_refuted(&self) -> bool {
        matches!(self, Outcome::Refuted(_))
    }

    /// Whether the claim is neither proved nor refuted.
    pub fn is_unknown(&self) -> bool {
        matches!(self, Outcome::Unknown { .. })
    }
}

impl Report {
    /// The verdict on the claim named `claim` (`nl.b`, `nl: θ = 0`, …).
    pub fn verdict(&self, claim: &str) -> Option<&Verdict> {
        self.verdicts.iter().find(|v| v.claim.name == claim)
    }

    /// Panics with the table unless every claim is `Proved`: a refuted or an unknown claim
    /// fails. The panic lists the table, then each claim not proved at its place in the file
    /// the spec was written in ([`Report::diagnostics`]), and names the caller's line.
    #[track_caller]
    pub fn assert_all_proved(&self) {
        assert!(
            self.all_proved(),
            "not every bound of `{}` ({}) is proved:\n{self}\n{}",
            self.name,
            self.file,
            self.diagnostics().join("\n\n")
        );
    }

    /// Each claim that is not proved, rendered as rustc renders an error at its bound
    /// ([`crate::prove::diagnose`]): ` --> file:line:col` in the file the spec was written in, the
    /// line, a caret, the notes and what to do.
    pub fn diagnostics(&self) -> Vec<String> {
        use lac_generator::diag::{Severity, render};
        let diagnostic = |v: &Verdict| match &v.outcome {
            Outcome::Proved { .. } => None,
            Outcome::Refuted(c) => {
                let mut d = crate::prove::diagnose::refuted(&v.claim, c);
                d.help.push(crate::prove::diagnose::RAISE_BOUND.into());
                Some(d)
            }
            Outcome::Unknown { why, timed_out } => {
                let mut d = crate::prove::diagnose::unknown(&v.claim, why, Severity::Error);
                d.help.push(if *timed_out {
                    "z3 ran out of time: a larger `prove_with(SPEC, Budget { z3_timeout_ms: …, .. })` may decide it".into()
                } else {
                    "more interval boxes (`Budget { boxes: …, .. }`) or a simpler bound may decide it".into()
                });
                Some(d)
            }
        };
        self.verdicts
            .iter()
            .filter_map(diagnostic)
            .map(|d| render(&self.file, &self.source, &d))
            .collect()
    }

    /// Whether every claim was proved.
    pub fn all_proved(&self) -> bool {
        self.verdicts.iter().all(|v| v.outcome.is_proved())
    }

    /// Whether any claim was refuted.
    pub fn any_refuted(&self) -> bool {
        self.verdicts.iter().any(|v| v.outcome.is_refuted())
    }

    /// Whether any claim is unknown.
    pub fn any_unknown(&self) -> bool {
        self.verdicts.iter().any(|v| v.outcome.is_unknown())
    }
}

fn fmt_at(at: Location) -> String {
    if at.line == 0 {
        String::new()
    } else {
        format!("{}:{}", at.line, at.column)
    }
}

/// The header of the verification table.
pub const HEADER: &str =
    "bound                    at      claim                          method        time  result";

/// `REFUTED at x = …: lhs … > rhs …`, with `≥` for a strict claim, and the form checked there
/// when it is not the claim's own.
fn refuted(claim: &Claim, c: &Counterexample) -> String {
    let mut notes: Vec<&str> = c.note.iter().map(String::as_str).collect();
    if c.checked != claim.what {
        notes.insert(0, &c.checked);
    }
    let note = if notes.is_empty() {
        String::new()
    } else {
        format!(" ({})", notes.join("; "))
    };
    format!(
        "REFUTED at {}: lhs {} {} rhs {}{note}",
        c.assignment(),
        real(c.lhs),
        claim.violation(),
        real(c.rhs)
    )
}

impl fmt::Display for Verdict {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (method, result) = match &self.outcome {
            Outcome::Proved { by } => (by.to_string(), "proved".to_string()),
            Outcome::Refuted(c) => (c.by.to_string(), refuted(&self.claim, c)),
            Outcome::Unknown { why, .. } => ("-".into(), format!("unknown: {why}")),
        };
        let ms = self.time.as_secs_f64() * 1e3;
        write!(
            f,
            "{} {:<7} {} {:<10} {:>7.1}ms  {result}",
            pad(&self.claim.name, 24),
            fmt_at(self.claim.at),
            pad(&self.claim.what, 30),
            method,
            ms
        )
    }
}

/// `s` padded with spaces to `width` columns, not counting combining marks (the bar of h̄).
fn pad(s: &str, width: usize) -> String {
    let combining = |c: char| ('\u{300}'..='\u{36f}').contains(&c);
    let cols = s.chars().filter(|&c| !combining(c)).count();
    format!("{s}{}", " ".repeat(width.saturating_sub(cols)))
}

impl fmt::Display for Report {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "{HEADER}")?;
        for v in &self.verdicts {
            writeln!(f, "{v}")?;
        }
        Ok(())
    }
}
