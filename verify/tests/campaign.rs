//! The differential soundness campaign (see `lac_verify::campaign`): random claims decided by
//! the verifier and cross-examined; any disagreement fails and is shrunk to a minimal spec.
//!
//! `cargo test -p lac-verify --test campaign` runs a bounded campaign (proptest: it stops at
//! the first disagreement and shrinks it); `LAC_CAMPAIGN_CASES=n` and `LAC_CAMPAIGN_SEED=s`
//! run another count or seed (without the time limit when a count is given). `LAC_HEAVY=1`
//! adds the survey: the same random cases until at least 10 000 claims are decided, without
//! stopping or shrinking, every disagreement printed as its spec and counted, and a failure at
//! the end if there is any. The minimal failing specs found so far are kept in `campaign-corpus/`, each
//! re-examined here.

use std::cell::RefCell;
use std::path::Path;
use std::time::{Duration, Instant};

use lac_verify::campaign::{
    Attack, Disagreement, Examination, Tally, Watchdog, case, cross_examine, examine, small_budget,
};
use lac_verify::claim::claims;
use lac_verify::prove::falsify::Point;
use lac_verify::prove::{Counterexample, Outcome, Verdict};
use proptest::test_runner::{Config, FileFailurePersistence, RngSeed, TestCaseError, TestRunner};

/// Cases of the bounded run (about 40 s in a debug build on a loaded two-core machine).
const LIGHT: u32 = 120;
/// Claims of the heavy survey, at least.
const HEAVY_CLAIMS: u64 = 10_000;
/// The bounded run stops drawing new cases after this long, whatever the count.
const LIGHT_TIME: Duration = Duration::from_secs(45);

fn report(spec: &str, ex: &Examination) -> String {
    let mut s = spec.to_string();
    for d in ex.disagreements() {
        s.push_str(&format!("  DISAGREEMENT: {d}\n"));
    }
    if let Examination::Checked(v) = ex {
        for e in v {
            s.push_str(&format!("  {}\n", e.verdict));
        }
    }
    s
}

#[test]
fn campaign() {
    let env = |name: &str| std::env::var(name).ok().and_then(|v| v.parse::<u64>().ok());
    let count = env("LAC_CAMPAIGN_CASES");
    let unbounded = std::env::var_os("LAC_HEAVY").is_some() || count.is_some();
    let config = Config {
        cases: count.map_or(LIGHT, |n| n as u32),
        failure_persistence: Some(Box::new(FileFailurePersistence::Direct(
            "proptest-regressions/campaign.txt",
        ))),
        source_file: Some(file!()),
        rng_seed: RngSeed::Fixed(env("LAC_CAMPAIGN_SEED").unwrap_or(0x1AC_CA4A)),
        max_shrink_iters: 400,
        max_shrink_time: if unbounded { 120_000 } else { 30_000 },
        ..Config::default()
    };
    let mut runner = TestRunner::new(config);
    let tally = RefCell::new(Tally::default());
    let failed = RefCell::new(false);
    let watchdog = Watchdog::start(Duration::from_secs(120));
    let start = Instant::now();
    let result = runner.run(&case(), |c| {
        if !unbounded && !*failed.borrow() && start.elapsed() > LIGHT_TIME {
            return Ok(()); // time is up: the rest of the bounded run is skipped
        }
        let spec = c.spec();
        let ex = watchdog.watch(&spec, || examine(&spec, small_budget(), Attack::default()));
        if !*failed.borrow() {
            tally.borrow_mut().record(&c, &ex);
        }
        let derived_refuted = c.derived && !ex.refuted_bounds().is_empty();
        if ex.disagreements().is_empty() && !derived_refuted {
            Ok(())
        } else {
            *failed.borrow_mut() = true;
            let why = if derived_refuted {
                format!("a derived bound is refuted: {:?}\n", ex.refuted_bounds())
            } else {
                String::new()
            };
            Err(TestCaseError::fail(format!("{why}{}", report(&spec, &ex))))
        }
    });
    let tally = tally.into_inner();
    println!("{tally}");
    println!("({:.1} s)", start.elapsed().as_secs_f64());
    if let Err(e) = result {
        panic!("the campaign found a disagreement; minimal case:\n{e}\n{tally}");
    }
}

#[test]
fn survey() {
    use proptest::strategy::{Strategy, ValueTree};
    if std::env::var_os("LAC_HEAVY").is_none() {
        return;
    }
    let seed = std::env::var("LAC_CAMPAIGN_SEED")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(0x5_0A7E);
    let mut runner = TestRunner::new(Config {
        rng_seed: RngSeed::Fixed(seed),
        ..Config::default()
    });
    let watchdog = Watchdog::start(Duration::from_secs(120));
    let mut tally = Tally::default();
    let mut found = Vec::new();
    let start = Instant::now();
    while tally.claims < HEAVY_CLAIMS {
        let c = case().new_tree(&mut runner).expect("a case").current();
        let spec = c.spec();
        let ex = watchdog.watch(&spec, || examine(&spec, small_budget(), Attack::default()));
        tally.record(&c, &ex);
        if !ex.disagreements().is_empty() || (c.derived && !ex.refuted_bounds().is_empty()) {
            println!(
                "survey: disagreement {}:\n{}",
                found.len() + 1,
                report(&spec, &ex)
            );
            found.push(spec);
        }
        if tally.cases % 500 == 0 {
            println!(
                "survey: {} cases, {} claims, {:.0} s",
                tally.cases,
                tally.claims,
                start.elapsed().as_secs_f64()
            );
        }
    }
    println!("{tally}");
    println!("({:.1} s)", start.elapsed().as_secs_f64());
    assert!(
        found.is_empty(),
        "the survey found {} case(s) with disagreements",
        found.len()
    );
}

fn corpus() -> Vec<(String, String)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/campaign-corpus");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .map(|d| d.filter_map(Result::ok).map(|e| e.path()).collect())
        .unwrap_or_default();
    files.retain(|p| p.extension().is_some_and(|e| e == "lac"));
    files.sort();
    files
        .into_iter()
        .map(|p| {
            let name = p
                .file_name()
                .unwrap_or_default()
                .to_string_lossy()
                .into_owned();
            let text = std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{name}: {e}"));
            (name, text)
        })
        .collect()
}

#[test]
fn corpus_cases_agree() {
    let mut bad = Vec::new();
    for (name, spec) in corpus() {
        let ex = examine(&spec, small_budget(), Attack::default());
        if let Examination::Rejected(why) = &ex {
            println!("{name}: rejected by the generator: {why}");
            continue;
        }
        let ds = ex.disagreements();
        if ds.is_empty() {
            println!("{name}: ok");
        } else {
            println!(
                "{name}: {} disagreement(s)\n{}",
                ds.len(),
                report(&spec, &ex)
            );
            bad.push(name);
        }
    }
    assert!(bad.is_empty(), "corpus cases with disagreements: {bad:?}");
}

const FALSE_BOUND: &str = "pub controller C {
    signals x;
    error e: rate 1;
    params a;
    lipschitz nl: a * x + sin(x) bounds {a: 0.5 * abs(x)};
    law sign;
}";

const TRUE_BOUND: &str = "pub controller C {
    signals x in [-1, 1];
    error e: rate 1;
    params a >= 0;
    lipschitz nl: x * sin(a * x) bounds {a: 1.1 * abs(x * x)};
    law sign;
}";

fn problem(spec: &str) -> lac_verify::claim::Problem {
    claims(&lac_generator::compile_str("t.lac", spec).unwrap_or_else(|d| panic!("{d}")))
}

#[test]
fn a_false_proof_is_caught() {
    let pb = problem(FALSE_BOUND);
    for claim in &pb.claims {
        let fake = Verdict {
            claim: claim.clone(),
            outcome: Outcome::Proved { by: "fake" },
            time: Duration::ZERO,
        };
        let d = cross_examine(&pb, &fake, Attack::default());
        assert!(
            matches!(d, Some(Disagreement::ProvedButViolated { .. })),
            "a fake proof of `{}` was not caught: {d:?}",
            claim.name
        );
    }
}

#[test]
fn a_false_counterexample_is_caught() {
    let pb = problem(TRUE_BOUND);
    let claim = &pb.claims[0];
    let fake = |signals: Vec<f64>, params: Vec<f64>| Verdict {
        claim: claim.clone(),
        outcome: Outcome::Refuted(Box::new(Counterexample {
            x: Vec::new(),
            theta: Vec::new(),
            theta_bar: Vec::new(),
            checked: claim.what.clone(),
            lhs: 1.0,
            rhs: 0.0,
            point: Point {
                signals,
                error: 0.0,
                params,
            },
            by: "fake",
            note: None,
            bounded: None,
        })),
        time: Duration::ZERO,
    };
    // Not a violation, outside the domain, and a negative θ̄ for a ≥ 0 parameter.
    for v in [
        fake(vec![0.5], vec![1.0, 2.0]),
        fake(vec![3.0], vec![1.0, 2.0]),
        fake(vec![0.5], vec![1.0, -2.0]),
    ] {
        let d = cross_examine(&pb, &v, Attack::default());
        assert!(
            matches!(d, Some(Disagreement::BogusCounterexample { .. })),
            "a fake counterexample was not caught: {d:?}"
        );
    }
    // And the true bound is not attacked successfully.
    let honest = Verdict {
        claim: claim.clone(),
        outcome: Outcome::Proved { by: "fake" },
        time: Duration::ZERO,
    };
    assert_eq!(cross_examine(&pb, &honest, Attack::default()), None);
}

#[test]
fn generated_specs_compile_often_enough() {
    use proptest::strategy::{Strategy, ValueTree};
    let mut runner = TestRunner::new(Config {
        rng_seed: RngSeed::Fixed(7),
        ..Config::default()
    });
    let mut compiled = 0;
    for _ in 0..200 {
        let c = case().new_tree(&mut runner).expect("a case").current();
        if lac_generator::compile_str("t.lac", &c.spec()).is_ok() {
            compiled += 1;
        }
    }
    assert!(
        compiled >= 60,
        "only {compiled} of 200 random specs compile"
    );
}

/// A proved, true and tight claim where f64 overflows: exp(709.15)·2 encloses as [∞, ∞] today
/// (not [f64::MAX, ∞)), which once passed for a certain violation. Such a point is no evidence.
#[test]
fn an_overflowed_enclosure_is_no_evidence() {
    let spec = "pub controller C {
        signals x;
        error e: rate 1;
        params a;
        lipschitz nl: (-exp(x)) * min(a, x^2) bounds {a: exp(x)};
        law sign;
    }";
    let pb = problem(spec);
    let pt = Point {
        signals: vec![709.1510918183479],
        error: -2.0,
        params: vec![-1.999999998, -0.7743824576479871],
    };
    let e = lac_verify::campaign::enclose(&pb, &pb.claims[0], &pt);
    assert_eq!(e.state, lac_verify::campaign::State::Overflow, "{e:?}");
    assert!(lac_verify::campaign::certain(&pb, &pb.claims[0], &pt).is_none());
}
