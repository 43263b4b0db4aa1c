//! The conditional node `select(c, a, b)` = `if c ≤ 0 { a } else { b }` in every semantics the
//! IR has — evaluation, ∂/∂θ, intervals, z3, derived Lipschitz bounds, printing — each tested so
//! that swapping the branches or flipping the comparison fails it. (The robot laws' c(s) of
//! eq. 79 is built from it.)

use lac_generator::ir::diff::{NotSmooth, derivative};
use lac_generator::ir::eval::{Env, eval};
use lac_generator::ir::print::{Printer, Style};
use lac_generator::ir::{Graph, Id, Var};
use lac_generator::model::Real;
use lac_verify::interval::{Boxed, Interval, eval as enclose};
use lac_verify::prove::smt::{Answer, refute};

/// x − 1, and select(x − 1, a, b).
fn select_in_x(g: &mut Graph, a: Id, b: Id) -> Id {
    let x = g.var(Var::Signal(0));
    let one = g.constant(1.0);
    let c = g.sub(x, one);
    g.select(c, a, b)
}

fn at(g: &Graph, id: Id, x: f64, theta: f64) -> f64 {
    let signals = [x];
    let params = [theta];
    let env = Env {
        signals: &signals,
        params: &params,
        ..Env::default()
    };
    eval(g, id, &env)
}

#[test]
fn evaluation_takes_the_first_branch_where_the_condition_is_at_most_zero() {
    let mut g = Graph::default();
    let (ten, twenty) = (g.constant(10.0), g.constant(20.0));
    let s = select_in_x(&mut g, ten, twenty);
    assert_eq!(at(&g, s, 0.0, 0.0), 10.0);
    assert_eq!(at(&g, s, 1.0, 0.0), 10.0, "c = 0 takes the first branch");
    assert_eq!(at(&g, s, 1.5, 0.0), 20.0);
    assert_eq!(
        at(&g, s, f64::NAN, 0.0),
        20.0,
        "a NaN condition takes the second"
    );
    // Folding: an exact constant condition picks its branch; equal branches are the branch.
    let (m, p) = (g.constant(-1.0), g.constant(2.0));
    assert_eq!(g.select(m, ten, twenty), ten);
    assert_eq!(g.select(p, ten, twenty), twenty);
    let x = g.var(Var::Signal(0));
    assert_eq!(g.select(x, ten, ten), ten);
}

#[test]
fn the_derivative_is_piecewise_and_a_moving_condition_is_a_jump() {
    let mut g = Graph::default();
    let th = g.var(Var::Param(0));
    let sq = g.powi(th, 2);
    let three = g.constant(3.0);
    let lin = g.mul(three, th);
    let s = select_in_x(&mut g, sq, lin);
    let d = derivative(&mut g, s, Var::Param(0)).expect("θ-free condition");
    assert_eq!(at(&g, d, 0.0, 2.0), 4.0, "2θ where x ≤ 1");
    assert_eq!(at(&g, d, 3.0, 2.0), 3.0, "3 where x > 1");
    // A condition in θ: the value can switch branches as θ moves.
    let one = g.constant(1.0);
    let c = g.sub(th, one);
    let x = g.var(Var::Signal(0));
    let jumpy = g.select(c, x, sq);
    assert!(matches!(
        derivative(&mut g, jumpy, Var::Param(0)),
        Err(NotSmooth::Jump(_))
    ));
}

#[test]
fn intervals_take_the_decided_branch_or_the_hull() {
    let mut g = Graph::default();
    let x = g.var(Var::Signal(0));
    let five = g.constant(5.0);
    let s = select_in_x(&mut g, x, five);
    let over = |lo: f64, hi: f64| {
        let b = Boxed {
            signals: vec![Interval::new(lo, hi)],
            error: None,
            params: Vec::new(),
        };
        enclose(&g, &[s], &b)[0]
    };
    let below = over(0.0, 0.5);
    assert!(
        below.lo <= 0.0 && below.hi >= 0.5 && below.hi < 1.0,
        "{below:?}"
    );
    let above = over(1.5, 2.0);
    assert!(above.lo == 5.0 && above.hi == 5.0, "{above:?}");
    let across = over(0.5, 1.5);
    assert!(across.lo <= 0.5 && across.hi >= 5.0, "{across:?}");
    // Every sampled value lies in its box's enclosure.
    for k in 0..=40 {
        let v = -2.0 + 0.1 * f64::from(k);
        let e = over(v - 0.05, v + 0.05);
        for p in [v - 0.05, v, v + 0.05] {
            let y = at(&g, s, p, 0.0);
            assert!(e.contains(y), "x = {p}: {y} not in {e:?}");
        }
    }
}

#[test]
fn z3_reads_the_select_as_an_if_then_else() {
    let spec = "pub controller C { signals x in [-2, 2]; error e: rate 1; params a; lipschitz a * x bounds {a: abs(x)}; law sign; }";
    let (_, mut pb) = lac_verify::prove::problem("c.lac", spec).unwrap_or_else(|d| panic!("{d}"));
    let g = &mut pb.graph;
    let x = g.var(Var::Signal(0));
    let (zero, one, five) = (g.constant(0.0), g.constant(1.0), g.constant(5.0));
    // select(x − 1, x, 0) ≤ 1 on [−2, 2]: x ≤ 1 where taken, 0 elsewhere — true.
    let held = select_in_x(g, x, zero);
    // select(x − 1, x, 5) ≤ 1: 5 > 1 wherever x > 1 — false.
    let broken = select_in_x(g, x, five);
    assert!(matches!(refute(&pb, held, one, 5000), Answer::Proved));
    match refute(&pb, broken, one, 5000) {
        Answer::Candidate(p) => assert!(p.signals[0] > 1.0, "{:?}", p.signals),
        other => panic!("expected a counterexample, got {other:?}"),
    }
}

#[test]
fn derived_bounds_take_the_larger_branch_and_refuse_a_moving_condition() {
    let spec = "pub controller C { signals x in [-2, 2]; error e: rate 1; params a; lipschitz a * x bounds {a: abs(x)}; law sign; }";
    let c = lac_generator::compile_str("c.lac", spec).unwrap_or_else(|d| panic!("{d}"));
    let mut g = c.model.graph.clone();
    let ranges: Vec<_> = c.model.params.iter().map(|p| p.range).collect();
    let cx = lac_generator::model::auto::Context {
        ranges: &ranges,
        domains: &[Some((-2.0, 2.0))],
        params: &["a".to_string()],
        signals: &["x".to_string()],
    };
    let th = g.var(Var::Param(0));
    let three = g.constant(3.0);
    let a3 = g.mul(three, th);
    let s = select_in_x(&mut g, th, a3);
    let l = lac_generator::model::auto::lipschitz_bound(&mut g, s, 0, &cx).expect("a bound");
    assert_eq!(
        at(&g, l, 0.0, 0.0),
        3.0,
        "max of the branches' slopes, 1 and 3"
    );
    let one = g.constant(1.0);
    let c = g.sub(th, one);
    let x = g.var(Var::Signal(0));
    let jumpy = g.select(c, x, th);
    assert!(lac_generator::model::auto::lipschitz_bound(&mut g, jumpy, 0, &cx).is_err());
}

#[test]
fn each_style_prints_the_branch_for_the_condition() {
    let mut g = Graph::default();
    let x = g.var(Var::Signal(0));
    let five = g.constant(5.0);
    let s = select_in_x(&mut g, x, five);
    let names = |_: Var| "x".to_string();
    let print = |style| Printer::new(&g, style, &names).expr(s);
    assert_eq!(
        print(Style::Rust(Real::F64)),
        "(if x - 1.0 <= 0.0 { x } else { 5.0 })"
    );
    assert_eq!(print(Style::C(Real::F32)), "(x - 1.0f <= 0.0f ? x : 5.0f)");
    assert_eq!(print(Style::Math), "(x if x − 1 ≤ 0, else 5)");
}
