//! Property tests of every rule of derivation: over random expressions rooted at each kind of
//! node and random boxes (ranges of a and b, domains of x and y), the derived L_a(x) is at
//! least every sampled |f(x, ā, b) − f(x, a, b)|/|ā − a|, and the values the rules rest on
//! (inf, sup, sup |·|, inf |·| over the box) enclose every sampled value. Samples give lower
//! bounds of the true suprema, so a bound too small — an inverted or wrong rule — fails.

use proptest::prelude::*;
use proptest::strategy::ValueTree;
use proptest::test_runner::{Config, RngSeed, TestRunner};

use super::*;
use crate::ir::eval::{Env, eval, unit_samples};
use crate::model::range::End;

/// A random expression in the signals x, y and the parameters a (θ_0, the one bounds are
/// derived for) and b (θ_1).
#[derive(Clone, Debug)]
enum E {
    /// k/4.
    Const(i8),
    X,
    Y,
    A,
    B,
    Add(Box<E>, Box<E>),
    Mul(Box<E>, Box<E>),
    Div(Box<E>, Box<E>),
    Neg(Box<E>),
    Powi(Box<E>, i32),
    Call(Fun, Box<E>),
    Min(Box<E>, Box<E>),
    Max(Box<E>, Box<E>),
    /// `if c ≤ 0 { then } else { else }`.
    Select(Box<E>, Box<E>, Box<E>),
}

const FUNS: [Fun; 9] = [
    Fun::Exp,
    Fun::Ln,
    Fun::Sqrt,
    Fun::Sin,
    Fun::Cos,
    Fun::Tanh,
    Fun::Abs,
    Fun::Sgn,
    Fun::Sat,
];

fn build(g: &mut Graph, e: &E) -> Id {
    match e {
        E::Const(k) => g.constant(f64::from(*k) / 4.0),
        E::X => g.var(Var::Signal(0)),
        E::Y => g.var(Var::Signal(1)),
        E::A => g.var(Var::Param(0)),
        E::B => g.var(Var::Param(1)),
        E::Add(a, b) => {
            let (a, b) = (build(g, a), build(g, b));
            g.add(a, b)
        }
        E::Mul(a, b) => {
            let (a, b) = (build(g, a), build(g, b));
            g.mul(a, b)
        }
        E::Div(a, b) => {
            let (a, b) = (build(g, a), build(g, b));
            g.div(a, b)
        }
        E::Neg(a) => {
            let a = build(g, a);
            g.neg(a)
        }
        E::Powi(a, k) => {
            let a = build(g, a);
            g.powi(a, *k)
        }
        E::Call(f, a) => {
            let a = build(g, a);
            g.call(*f, a)
        }
        E::Min(a, b) => {
            let (a, b) = (build(g, a), build(g, b));
            g.min(a, b)
        }
        E::Max(a, b) => {
            let (a, b) = (build(g, a), build(g, b));
            g.max(a, b)
        }
        E::Select(c, a, b) => {
            let (c, a, b) = (build(g, c), build(g, a), build(g, b));
            g.select(c, a, b)
        }
    }
}

/// The root of a random expression: one rule each.
#[derive(Clone, Copy, Debug)]
enum Root {
    Add,
    Mul,
    Div,
    Neg,
    /// a positive power, 2 or 3.
    PowPos,
    /// a negative power, −1, −2 or −3.
    PowNeg,
    Call(Fun),
    Min,
    Max,
    Select,
}

/// Leaves, a (the parameter bounds are derived for) twice as likely as the others.
fn leaf() -> impl Strategy<Value = E> {
    prop_oneof![
        (-8i8..=8).prop_map(E::Const),
        Just(E::X),
        Just(E::Y),
        Just(E::A),
        Just(E::A),
        Just(E::B),
    ]
}

/// A random expression of depth at most 3 over every kind of node.
fn expr() -> BoxedStrategy<E> {
    leaf()
        .prop_recursive(3, 16, 3, |inner| {
            let two = (inner.clone(), inner.clone());
            prop_oneof![
                two.clone().prop_map(|(a, b)| E::Add(a.into(), b.into())),
                two.clone().prop_map(|(a, b)| E::Mul(a.into(), b.into())),
                two.clone().prop_map(|(a, b)| E::Div(a.into(), b.into())),
                inner.clone().prop_map(|a| E::Neg(a.into())),
                (inner.clone(), prop::sample::select(vec![-3, -2, -1, 2, 3]))
                    .prop_map(|(a, k)| E::Powi(a.into(), k)),
                (prop::sample::select(FUNS.to_vec()), inner.clone())
                    .prop_map(|(f, a)| E::Call(f, a.into())),
                two.clone().prop_map(|(a, b)| E::Min(a.into(), b.into())),
                two.prop_map(|(a, b)| E::Max(a.into(), b.into())),
                (inner.clone(), inner.clone(), inner).prop_map(|(c, a, b)| E::Select(
                    c.into(),
                    a.into(),
                    b.into()
                )),
            ]
        })
        .boxed()
}

/// A random expression whose root is `root`, its children random expressions.
fn rooted(root: Root) -> BoxedStrategy<E> {
    let c = expr;
    let b = |e: E| Box::new(e);
    match root {
        Root::Add => (c(), c())
            .prop_map(move |(x, y)| E::Add(b(x), b(y)))
            .boxed(),
        Root::Mul => (c(), c())
            .prop_map(move |(x, y)| E::Mul(b(x), b(y)))
            .boxed(),
        Root::Div => (c(), c())
            .prop_map(move |(x, y)| E::Div(b(x), b(y)))
            .boxed(),
        Root::Neg => c().prop_map(move |x| E::Neg(b(x))).boxed(),
        Root::PowPos => (c(), prop::sample::select(vec![2, 3]))
            .prop_map(move |(x, k)| E::Powi(b(x), k))
            .boxed(),
        Root::PowNeg => (c(), prop::sample::select(vec![-3, -2, -1]))
            .prop_map(move |(x, k)| E::Powi(b(x), k))
            .boxed(),
        Root::Call(f) => c().prop_map(move |x| E::Call(f, b(x))).boxed(),
        Root::Min => (c(), c())
            .prop_map(move |(x, y)| E::Min(b(x), b(y)))
            .boxed(),
        Root::Max => (c(), c())
            .prop_map(move |(x, y)| E::Max(b(x), b(y)))
            .boxed(),
        Root::Select => (c(), c(), c())
            .prop_map(move |(k, x, y)| E::Select(b(k), b(x), b(y)))
            .boxed(),
    }
}

/// The box: ranges of a and b, domains of x and y, each [k/4, k/4 + w/4].
#[derive(Clone, Copy, Debug)]
struct Boxes([(f64, f64); 4]);

fn boxes() -> impl Strategy<Value = Boxes> {
    let side = (-12i8..=12, 1i8..=16).prop_map(|(k, w)| {
        let lo = f64::from(k) / 4.0;
        (lo, lo + f64::from(w) / 4.0)
    });
    [side.clone(), side.clone(), side.clone(), side].prop_map(Boxes)
}

/// One case: an expression, a box, and the seed of its sample points.
#[derive(Clone, Debug)]
struct Case {
    e: E,
    boxes: Boxes,
    seed: u64,
}

/// The graph of a case, its root, and what derivation knows.
struct Built {
    g: Graph,
    f: Id,
    ranges: Vec<Range>,
    domains: Vec<Option<(f64, f64)>>,
}

impl Built {
    fn new(case: &Case) -> Built {
        let mut g = Graph::new();
        let f = build(&mut g, &case.e);
        let [a, b, x, y] = case.boxes.0;
        let mut range = |(lo, hi): (f64, f64)| Range {
            lo: Some(End::exact(&mut g, lo)),
            hi: Some(End::exact(&mut g, hi)),
        };
        let ranges = vec![range(a), range(b)];
        Built {
            g,
            f,
            ranges,
            domains: vec![Some(x), Some(y)],
        }
    }
}

const PARAMS: [&str; 2] = ["a", "b"];
const SIGNALS: [&str; 2] = ["x", "y"];

fn names(v: &[&str]) -> Vec<String> {
    v.iter().map(|s| s.to_string()).collect()
}

/// A point of [lo, hi] for a unit sample: either end one time in eight each, else uniform.
fn within((lo, hi): (f64, f64), u: f64, w: f64) -> f64 {
    if w < 0.125 {
        lo
    } else if w < 0.25 {
        hi
    } else {
        lo + u * (hi - lo)
    }
}

/// Whether every node of `nodes` has a finite value at `env`: the expression is defined there
/// as a real (f64's min and max drop a NaN, sat clamps an infinity).
fn defined(g: &Graph, nodes: &[Id], env: &Env) -> bool {
    crate::ir::eval::eval_many(g, nodes, env)
        .iter()
        .all(|v| v.is_finite())
}

/// The nodes `f` is built of.
fn parts(g: &Graph, f: Id) -> Vec<Id> {
    let reach = g.reachable(f);
    (0..reach.len() as u32)
        .filter(|&k| reach[k as usize])
        .map(Id)
        .collect()
}

/// `a` within a relative tolerance of `b` or below it.
fn at_most(a: f64, b: f64, scale: f64) -> bool {
    a <= b + 1e-9 * (b.abs() + scale.abs()) + 1e-300
}

/// Samples per case.
const SAMPLES: usize = 48;

/// L_a(x) derived for the case's f, checked against two-point slopes along segments where f
/// is defined; `Ok(false)` where no bound was derived (nothing to check).
fn check_lipschitz(case: &Case) -> Result<bool, String> {
    let mut b = Built::new(case);
    let (params, signals) = (names(&PARAMS), names(&SIGNALS));
    let cx = Context {
        ranges: &b.ranges,
        domains: &b.domains,
        params: &params,
        signals: &signals,
    };
    let Ok(l) = lipschitz_bound(&mut b.g, b.f, 0, &cx) else {
        return Ok(false);
    };
    if b.g.depends_on(l, |v| matches!(v, Var::Param(_))) {
        return Err("the derived L depends on θ".into());
    }
    let nodes = parts(&b.g, b.f);
    let [ra, rb, rx, ry] = case.boxes.0;
    let mut next = unit_samples(case.seed | 1);
    let mut checked = false;
    for _ in 0..SAMPLES {
        let (x, y) = (within(rx, next(), next()), within(ry, next(), next()));
        let pb = within(rb, next(), next());
        let (a0, a1) = (within(ra, next(), next()), within(ra, next(), next()));
        if a0 == a1 {
            continue;
        }
        let s = [x, y];
        let at = |a: f64| {
            let p = [a, pb];
            let e = Env {
                signals: &s,
                params: &p,
                ..Env::default()
            };
            (defined(&b.g, &nodes, &e), eval(&b.g, b.f, &e))
        };
        // f defined along the segment (the bound is for the segment, not its ends only).
        if (0..=8).any(|k| !at(a0 + (a1 - a0) * f64::from(k) / 8.0).0) {
            continue;
        }
        let (f0, f1) = (at(a0).1, at(a1).1);
        let lx = eval(
            &b.g,
            l,
            &Env {
                signals: &[x, y],
                ..Env::default()
            },
        );
        let slope = (f1 - f0).abs();
        let allowed = lx * (a1 - a0).abs();
        if lx.is_nan() || !at_most(slope, allowed, f0.abs() + f1.abs()) {
            return Err(format!(
                "at x = {x}, y = {y}, b = {pb}: |f(a = {a1}) − f(a = {a0})| = {slope:e} > L·|Δa| = {allowed:e} (L = {lx:e})"
            ));
        }
        checked = true;
    }
    Ok(checked)
}

/// inf, sup, sup |·| and inf |·| over the box of every sub-expression that moves with θ,
/// checked against sampled values; `Ok(false)` where none was derived.
fn check_extremes(case: &Case) -> Result<bool, String> {
    let mut b = Built::new(case);
    let (params, signals) = (names(&PARAMS), names(&SIGNALS));
    let cx = Context {
        ranges: &b.ranges,
        domains: &b.domains,
        params: &params,
        signals: &signals,
    };
    let all = parts(&b.g, b.f);
    let nodes: Vec<Id> = all
        .iter()
        .copied()
        .filter(|&n| b.g.depends_on(n, |v| matches!(v, Var::Param(_))))
        .collect();
    let mut derived = Vec::new();
    {
        let mut bd = Bounder::new(&mut b.g, &cx, 0);
        for &n in &nodes {
            let got = [bd.lower(n), bd.upper(n), bd.mag(n), bd.floor(n)];
            derived.push((n, got.map(Result::ok)));
        }
    }
    let [ra, rb, rx, ry] = case.boxes.0;
    let mut next = unit_samples(case.seed | 1);
    let mut checked = false;
    for _ in 0..SAMPLES {
        let s = [within(rx, next(), next()), within(ry, next(), next())];
        let p = [within(ra, next(), next()), within(rb, next(), next())];
        let env = Env {
            signals: &s,
            params: &p,
            ..Env::default()
        };
        let free = Env {
            signals: &s,
            ..Env::default()
        };
        for (n, [lo, hi, mag, floor]) in &derived {
            if !defined(&b.g, &parts(&b.g, *n), &env) {
                continue;
            }
            let v = eval(&b.g, *n, &env);
            let bound = |id: &Option<Id>| id.map(|id| eval(&b.g, id, &free));
            let fail = |what: &str, w: f64| {
                Err(format!(
                    "{what} = {w:e} at x = {}, y = {}, but the value is {v:e} at a = {}, b = {}",
                    s[0], s[1], p[0], p[1]
                ))
            };
            for id in [lo, hi, mag, floor].into_iter().flatten() {
                if b.g.depends_on(*id, |v| matches!(v, Var::Param(_))) {
                    return Err("a derived extreme depends on θ".into());
                }
            }
            if let Some(w) = bound(lo)
                && (w.is_nan() || !at_most(w, v, v))
            {
                return fail("inf", w);
            }
            if let Some(w) = bound(hi)
                && (w.is_nan() || !at_most(v, w, v))
            {
                return fail("sup", w);
            }
            if let Some(w) = bound(mag)
                && (w.is_nan() || !at_most(v.abs(), w, v))
            {
                return fail("sup |·|", w);
            }
            if let Some(w) = bound(floor)
                && (w.is_nan() || w <= 0.0 || !at_most(w, v.abs(), v))
            {
                return fail("inf |·|", w);
            }
            checked = true;
        }
    }
    Ok(checked)
}

/// Runs `check` on `cases` random cases rooted at `root` (a fixed seed: the same cases every
/// run), failing on the first violation and unless at least a quarter of the cases derived
/// something to check (a rule that always refuses is not tested).
fn run(root: Root, check: fn(&Case) -> Result<bool, String>) {
    let cases = 160;
    let config = Config {
        cases,
        failure_persistence: None,
        rng_seed: RngSeed::Fixed(0xA070 ^ u64::from(root_tag(root))),
        ..Config::default()
    };
    let strategy =
        (rooted(root), boxes(), any::<u64>()).prop_map(|(e, boxes, seed)| Case { e, boxes, seed });
    let mut runner = TestRunner::new(config);
    let mut checked = 0;
    for _ in 0..cases {
        let case = strategy.new_tree(&mut runner).expect("a case").current();
        match check(&case) {
            Ok(true) => checked += 1,
            Ok(false) => {}
            Err(why) => panic!("{root:?}: {why}\n{case:?}"),
        }
    }
    assert!(
        checked * 4 >= cases,
        "{root:?}: only {checked} of {cases} cases derived a bound to check"
    );
}

fn root_tag(root: Root) -> u8 {
    match root {
        Root::Add => 1,
        Root::Mul => 2,
        Root::Div => 3,
        Root::Neg => 4,
        Root::PowPos => 5,
        Root::PowNeg => 6,
        Root::Call(f) => 16 + FUNS.iter().position(|&g| g == f).unwrap_or(0) as u8,
        Root::Min => 7,
        Root::Max => 8,
        Root::Select => 9,
    }
}

macro_rules! rule_tests {
    ($($name:ident: $root:expr,)*) => {
        mod lipschitz {
            use super::*;
            $(#[test] fn $name() { run($root, check_lipschitz); })*
        }
        mod extremes {
            use super::*;
            $(#[test] fn $name() { run($root, check_extremes); })*
        }
    };
}

rule_tests! {
    sum: Root::Add,
    product: Root::Mul,
    quotient: Root::Div,
    negation: Root::Neg,
    positive_power: Root::PowPos,
    negative_power: Root::PowNeg,
    exp: Root::Call(Fun::Exp),
    ln: Root::Call(Fun::Ln),
    sqrt: Root::Call(Fun::Sqrt),
    sin: Root::Call(Fun::Sin),
    cos: Root::Call(Fun::Cos),
    tanh: Root::Call(Fun::Tanh),
    abs: Root::Call(Fun::Abs),
    sgn: Root::Call(Fun::Sgn),
    sat: Root::Call(Fun::Sat),
    min: Root::Min,
    max: Root::Max,
    select: Root::Select,
}
