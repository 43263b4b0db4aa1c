//! Property tests (proptest) of Assumptions 2–3 and Lemmas 1–5 on a controller's *emitted*
//! functions: its terms f_t, factors g_k, h_k, weights w₁, w₂ ([`lac_runtime::Terms`]) and
//! bounds L(x) ([`lac_runtime::Controller::bounds`]), with the spec (its `SPEC`) telling which
//! bound belongs to which term.
//!
//! One line adds them to a user's tests: `lac_verify::lemma_tests!(my_lemmas, MyController);`.
//!
//! Checked, with θ ≥ θ̄ meaning θ̄ lowered in the parameters that are ≥ 0:
//! - Assumption 2, eq. (3): |f_t(θ̄) − f_t(θ)| ≤ Σ_j L_j·|θ̄_j − θ_j| for each Lipschitz term;
//! - Lemma 1: f − L·θ is decreasing and f + L·θ increasing in θ;
//! - Lemma 2: e·[f − sgn(e)·L·θ] is decreasing in θ;
//! - Lemma 3: the same with L̄ = max_j L_j and Σ_j θ_j (the scalar estimator's bound);
//! - Assumption 3, eq. (37): each g_k and h_k moves by at most Σ_j L_kj·|Δθ_j|;
//! - Lemma 4, eq. (38): e·[g·h − sgn(e)·(w₁·S² + w₂·S)] is decreasing in θ, S = Σ_j θ_j;
//! - Lemma 5, eq. (62): e·g·h(θ) ≤ e·g·h(0) + |e|·(w₁·S² + w₂·S), S = Σ_j |θ_j|.
//!
//! Tolerance: 1e-9 relative to the magnitudes compared, plus 1e-12.

use lac_generator::model::TermModel;
use lac_generator::model::range::Range;
use lac_runtime::{Controller, Terms, Zeroed};
use proptest::collection::vec;
use proptest::prelude::*;
use proptest::test_runner::{Config, TestCaseError, TestRunner};

/// One sampled state: signals, error, θ and a second θ̄.
#[derive(Clone, Debug)]
pub struct Sample {
    /// Signals x.
    pub x: Vec<f64>,
    /// Error e.
    pub e: f64,
    /// θ (≥ 0 where the spec says so).
    pub theta: Vec<f64>,
    /// θ̄, in the same domain.
    pub theta_bar: Vec<f64>,
}

/// A magnitude over decades, 0 now and then.
fn magnitude() -> impl Strategy<Value = f64> {
    prop_oneof![1 => Just(0.0), 9 => (-4.0..3.0f64).prop_map(|u| 10f64.powf(u))]
}

fn signed() -> impl Strategy<Value = f64> {
    (magnitude(), any::<bool>()).prop_map(|(m, s)| if s { m } else { -m })
}

/// States for a spec with `signals` signals and parameters in `ranges` (each Θ⁰_j, the hull
/// of the declared range and 0): x and e over several decades of both signs, θ and θ̄
/// log-uniform over 10⁻⁴…10³ with either sign, folded into Θ⁰_j ([`Range::fold`]).
pub fn states(signals: usize, ranges: Vec<Range>) -> impl Strategy<Value = Sample> {
    let n = ranges.len();
    let param = move |ranges: Vec<Range>| {
        vec(signed(), n).prop_map(move |v| {
            v.into_iter()
                .zip(&ranges)
                .map(|(t, r)| r.fold(t))
                .collect::<Vec<f64>>()
        })
    };
    (
        vec(signed(), signals),
        signed(),
        param(ranges.clone()),
        param(ranges),
    )
        .prop_map(|(x, e, theta, theta_bar)| Sample {
            x,
            e,
            theta,
            theta_bar,
        })
}

fn le(a: f64, b: f64, scale: f64) -> bool {
    !(a.is_finite() && b.is_finite()) || a <= b + 1e-9 * scale + 1e-12
}

/// (parameter, index of its bound in the emitted `bounds`), per bound of a term or component.
type Indexed = Vec<(u16, usize)>;

struct ProductLayout {
    term: usize,
    components: usize,
    g: Vec<Indexed>,
    h: Vec<Indexed>,
    params: Vec<u16>,
}

struct Layout {
    /// Θ⁰_j per parameter.
    ranges: Vec<Range>,
    /// θ₀_j per parameter, where the laws compare f (0 in the paper's case).
    theta0: Vec<f64>,
    /// δ_j = θ_j − θ₀_j ≥ 0 throughout Θ_j.
    delta_nonneg: Vec<bool>,
    /// Each signal's declared domain (`None`: all of ℝ).
    domains: Vec<Option<(f64, f64)>>,
    lipschitz: Vec<(usize, Indexed)>,
    products: Vec<ProductLayout>,
    /// Each term as the messages name it: its label, as the spec writes it, and where the
    /// term is written (`` `stribeck` (specs/shaft.lac:6:5) ``, the file the `SPEC` names).
    labels: Vec<String>,
}

/// The parameters a product term's bound maps name, each once, in order.
fn term_params(
    g_bounds: &[Vec<lac_generator::model::Bound>],
    h_bounds: &[Vec<lac_generator::model::Bound>],
) -> Vec<u16> {
    let mut ps: Vec<u16> = g_bounds
        .iter()
        .chain(h_bounds)
        .flatten()
        .map(|b| b.param)
        .collect();
    ps.sort_unstable();
    ps.dedup();
    ps
}

/// Reads from the spec which emitted bound (by its index in `bounds`) belongs to which term.
fn layout(spec: &str) -> Result<Layout, String> {
    let c = lac_generator::compile_str(lac_generator::origin::name(spec), spec)
        .map_err(|d| d.to_string())?;
    let index = |name: String| c.law.bounds.iter().position(|b| b.name == name);
    let pname = |j: u16| c.model.params[j as usize].name.to_string();
    let mut lipschitz = Vec::new();
    let mut products = Vec::new();
    for (t, term) in c.model.terms.iter().enumerate() {
        let l = &term.label;
        match &term.kind {
            TermModel::Linear { .. } => {}
            TermModel::Lipschitz { bounds, .. } => {
                let idx = bounds
                    .iter()
                    .filter_map(|b| Some((b.param, index(format!("{l}.{}", pname(b.param)))?)))
                    .collect();
                lipschitz.push((t, idx));
            }
            TermModel::Product {
                g,
                g_bounds,
                h_bounds,
                ..
            } => {
                let maps = |which: &str,
                            ms: &[Vec<lac_generator::model::Bound>]|
                 -> Vec<Vec<(u16, usize)>> {
                    ms.iter()
                        .enumerate()
                        .map(|(k, m)| {
                            m.iter()
                                .filter_map(|b| {
                                    Some((
                                        b.param,
                                        index(format!("{l}.{which}[{k}].{}", pname(b.param)))?,
                                    ))
                                })
                                .collect()
                        })
                        .collect()
                };
                let params = term_params(g_bounds, h_bounds);
                products.push(ProductLayout {
                    term: t,
                    components: g.len(),
                    g: maps("g", g_bounds),
                    h: maps("h", h_bounds),
                    params,
                });
            }
        }
    }
    let file = lac_generator::origin::name(spec);
    let labels = c
        .model
        .terms
        .iter()
        .map(|t| {
            let at = t.span.start();
            format!("`{}` ({file}:{}:{})", t.label, at.line, at.column + 1)
        })
        .collect();
    Ok(Layout {
        labels,
        ranges: {
            let mut g = c.model.graph.clone();
            lac_generator::model::claim_ranges(&c.model.params, &c.model.references, &mut g)
        },
        theta0: c.model.references.iter().map(|r| r.value).collect(),
        delta_nonneg: c.model.references.iter().map(|r| r.nonneg).collect(),
        domains: c.model.domains.clone(),
        lipschitz,
        products,
    })
}

fn arrays<C: Controller<Real = f64>>(s: &Sample) -> (C::Signals, C::Params, C::Params) {
    let mut x = C::Signals::zeroed();
    x.as_mut().copy_from_slice(&s.x);
    let mut th = C::Params::zeroed();
    th.as_mut().copy_from_slice(&s.theta);
    let mut tb = C::Params::zeroed();
    tb.as_mut().copy_from_slice(&s.theta_bar);
    (x, th, tb)
}

/// θ̄ ≤ θ: θ̄ lowered from θ in the parameters that are ≥ 0, equal elsewhere.
fn below(theta: &[f64], bar: &[f64], ranges: &[Range]) -> Vec<f64> {
    theta
        .iter()
        .zip(bar)
        .zip(ranges)
        .map(|((&t, &b), r)| if r.nonneg() { t.min(b) } else { t })
        .collect()
}

fn check_sample<C: Controller<Real = f64> + Terms>(
    lay: &Layout,
    s: &Sample,
) -> Result<(), TestCaseError> {
    let (x, th, tb) = arrays::<C>(s);
    let bounds = C::bounds(&x, s.e);
    let lower = below(&s.theta, &s.theta_bar, &lay.ranges);
    let mut lo = C::Params::zeroed();
    lo.as_mut().copy_from_slice(&lower);
    let at = At::<C> {
        x,
        th,
        tb,
        lo,
        lower,
        l: bounds.as_ref(),
    };
    for (t, idx) in &lay.lipschitz {
        lipschitz_lemmas(lay, s, &at, *t, idx)?;
    }
    for pl in &lay.products {
        product_lemmas(lay, s, &at, pl)?;
    }
    Ok(())
}

/// A sample's arrays as the controller takes them: x, θ, θ̄, the lower of θ and θ̄ (as an
/// array and a vector) and the bounds L at (x, e).
struct At<'a, C: Controller<Real = f64>> {
    x: C::Signals,
    th: C::Params,
    tb: C::Params,
    lo: C::Params,
    lower: Vec<f64>,
    l: &'a [f64],
}

/// Assumption 2 and Lemmas 1–3 for the Lipschitz term `t` with bounds at `idx`.
fn lipschitz_lemmas<C: Controller<Real = f64> + Terms>(
    lay: &Layout,
    s: &Sample,
    at: &At<C>,
    t: usize,
    idx: &Indexed,
) -> Result<(), TestCaseError> {
    let At {
        x,
        th,
        tb,
        lo,
        lower,
        l,
    } = at;
    let e = s.e;
    let dot = |idx: &[(u16, usize)], th: &[f64]| {
        idx.iter().map(|&(j, i)| l[i] * th[j as usize]).sum::<f64>()
    };
    let label = &lay.labels[t];
    let (f, fb, fl) = (
        C::term(t, x, e, th),
        C::term(t, x, e, tb),
        C::term(t, x, e, lo),
    );
    let scale = f.abs() + fb.abs() + fl.abs();
    // Assumption 2, eq. (3).
    let rhs: f64 = idx
        .iter()
        .map(|&(j, i)| l[i] * (s.theta_bar[j as usize] - s.theta[j as usize]).abs())
        .sum();
    prop_assert!(
        le((fb - f).abs(), rhs, scale + rhs),
        "Assumption 2 fails for term {label}: |Δf| = {} > {rhs} at {s:?}",
        (fb - f).abs()
    );
    // Lemma 1: f − Lθ decreasing, f + Lθ increasing (θ ≥ θ̄ = lower).
    let (lt, ll) = (dot(idx, &s.theta), dot(idx, lower));
    let sc = scale + lt.abs() + ll.abs();
    prop_assert!(
        le(f - lt, fl - ll, sc),
        "Lemma 1 (f − Lθ decreasing) fails for term {label} at {s:?}"
    );
    prop_assert!(
        le(fl + ll, f + lt, sc),
        "Lemma 1 (f + Lθ increasing) fails for term {label} at {s:?}"
    );
    // Lemma 2: e·[f − sgn(e)·Lθ] decreasing.
    let sg = lac_runtime::sgn(e);
    prop_assert!(
        le(e * (f - sg * lt), e * (fl - sg * ll), e.abs() * sc),
        "Lemma 2 fails for term {label} at {s:?}"
    );
    // Lemma 3: with L̄ = max_j L_j and Σθ.
    let lbar = idx.iter().map(|&(_, i)| l[i]).fold(0.0, f64::max);
    let sum = |th: &[f64]| idx.iter().map(|&(j, _)| th[j as usize]).sum::<f64>();
    let (st, sl) = (lbar * sum(&s.theta), lbar * sum(lower));
    let sc = scale + st.abs() + sl.abs();
    prop_assert!(
        le(f - st, fl - sl, sc) && le(fl + sl, f + st, sc),
        "Lemma 3 fails for term {label} at {s:?}"
    );
    Ok(())
}

/// Assumption 3 and Lemmas 4–5 for the product term `pl`.
fn product_lemmas<C: Controller<Real = f64> + Terms>(
    lay: &Layout,
    s: &Sample,
    at: &At<C>,
    pl: &ProductLayout,
) -> Result<(), TestCaseError> {
    let At {
        x,
        th,
        tb,
        lo,
        lower,
        l,
    } = at;
    let e = s.e;
    let (t, m, params) = (&pl.term, &pl.components, &pl.params);
    let label = &lay.labels[*t];
    // Assumption 3, eq. (37), per component.
    for (which, maps) in [(0, &pl.g), (1, &pl.h)] {
        for (k, idx) in maps.iter().enumerate().take(*m) {
            let (a, b) = (
                C::factor(*t, which, k, x, e, th),
                C::factor(*t, which, k, x, e, tb),
            );
            let rhs: f64 = idx
                .iter()
                .map(|&(j, i)| l[i] * (s.theta_bar[j as usize] - s.theta[j as usize]).abs())
                .sum();
            prop_assert!(
                le((b - a).abs(), rhs, a.abs() + b.abs() + rhs),
                "Assumption 3 fails for {}[{k}] of term {label} at {s:?}",
                ["g", "h"][which]
            );
        }
    }
    let [w1, w2] = C::weights(*t, x, e);
    let f = C::term(*t, x, e, th);
    let mut theta0 = C::Params::zeroed();
    theta0.as_mut().copy_from_slice(&lay.theta0);
    let f0 = C::term(*t, x, e, &theta0);
    // Lemma 5, eq. (62), with S = Σ|θ_j − θ₀_j| (Σ|θ_j| in the paper's case).
    let delta = |th: &[f64], j: u16| th[j as usize] - lay.theta0[j as usize];
    let s_abs: f64 = params.iter().map(|&j| delta(&s.theta, j).abs()).sum();
    let rhs = e * f0 + e.abs() * (w1 * s_abs * s_abs + w2 * s_abs);
    prop_assert!(
        le(e * f, rhs, e.abs() * (f.abs() + f0.abs()) + rhs.abs()),
        "Lemma 5 (62) fails for term {label} at {s:?}"
    );
    // Lemma 4, eq. (38), on R₊^p in δ: only where every δ_j of the term is ≥ 0.
    if params.iter().all(|&j| lay.delta_nonneg[j as usize]) {
        let sum = |th: &[f64]| params.iter().map(|&j| delta(th, j)).sum::<f64>();
        let k_at = |fv: f64, sv: f64| e * (fv - lac_runtime::sgn(e) * (w1 * sv * sv + w2 * sv));
        let fl = C::term(*t, x, e, lo);
        let (kt, kl) = (k_at(f, sum(&s.theta)), k_at(fl, sum(lower)));
        prop_assert!(
            le(kt, kl, kt.abs() + kl.abs()),
            "Lemma 4 (38) fails for term {label} at {s:?}"
        );
    }
    Ok(())
}

/// Runs the property tests on `cases` random states; `Err` names the first failure.
pub fn check<C: Controller<Real = f64> + Terms>(cases: u32) -> Result<(), String> {
    let lay = layout(C::SPEC)?;
    let n = C::Signals::zeroed().as_ref().len();
    let domains = lay.domains.clone();
    // The signals brought into their declared domains, where the bounds are claimed.
    let strategy = states(n, lay.ranges.clone()).prop_map(move |mut s| {
        for (x, d) in s.x.iter_mut().zip(&domains) {
            if let Some((lo, hi)) = *d {
                let mut v = *x;
                if v < lo {
                    v = lo + (lo - v);
                }
                if v > hi {
                    v = hi - (v - hi);
                }
                *x = v.clamp(lo, hi);
            }
        }
        s
    });
    let mut runner = TestRunner::new(Config {
        cases,
        failure_persistence: None,
        ..Config::default()
    });
    runner
        .run(&strategy, |s| check_sample::<C>(&lay, &s))
        .map_err(|e| e.to_string())
}

/// `lemma_tests!(name, Controller)`: a `#[test]` running [`check`] on 1000 states (100 000
/// with `LAC_HEAVY` set).
#[macro_export]
macro_rules! lemma_tests {
    ($name:ident, $ty:ty) => {
        #[test]
        fn $name() {
            if let Err(e) = $crate::checks::lemmas::check::<$ty>($crate::cases(1000, 100_000)) {
                panic!("{e}");
            }
        }
    };
}
