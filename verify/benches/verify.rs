//! Proof time per bound (falsifier, side conditions, z3 and, where z3 gives up, intervals, as
//! `lipgen verify` runs them) for every claim of every spec in `generated/specs/`, the
//! throughput of the lemma property tests, and the whole of `lipgen verify` on the machine's
//! cores: every claim of the Panda (`verify/panda_95`), and the sampled-data check at 1 ms as
//! `--dt 0.001` runs it — the check, and where it fails the period and ε searches and the
//! prediction — on the Stribeck shaft, the 2-DOF arm and (2 scenarios of 2 s, the check and the
//! prediction only) the Panda. Run `cargo bench -p lac-verify --bench verify`;
//! `-- prove/stribeck_53` picks one spec, `-- deploy` the sampled checks.

use std::hint::black_box;
use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use lac_generated::stribeck_53::StribeckShaft;
use lac_verify::prove::{Budget, check, check_all, problem};
use lac_verify::simulate::sampled::{self, Options, Spec};

/// The generated specs, by file stem, in name order, with their paths (a spec names its URDF
/// relative to its own file).
fn specs() -> Vec<(String, String, String)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../generated/specs");
    let mut out: Vec<(String, String, String)> = std::fs::read_dir(&dir)
        .expect("generated/specs")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "lac"))
        .map(|p| {
            let stem = p.file_stem().unwrap().to_string_lossy().into_owned();
            let text = std::fs::read_to_string(&p).expect("a spec");
            (stem, p.display().to_string(), text)
        })
        .collect();
    out.sort();
    out
}

fn proofs(c: &mut Criterion) {
    for (stem, path, source) in specs() {
        let (_, pb) = problem(&path, &source).unwrap_or_else(|d| panic!("{d}"));
        let mut group = c.benchmark_group(format!("prove/{stem}"));
        group.sample_size(10);
        for claim in &pb.claims {
            group.bench_function(&claim.name, |b| {
                b.iter(|| black_box(check(&pb, claim, Budget::default())))
            });
        }
        group.finish();
    }
}

fn lemmas(c: &mut Criterion) {
    let mut group = c.benchmark_group("lemmas_53");
    group.sample_size(10);
    group.throughput(criterion::Throughput::Elements(1000));
    group.bench_function("1000 states", |b| {
        b.iter(|| lac_verify::checks::lemmas::check::<StribeckShaft>(1000).unwrap())
    });
    group.finish();
}

/// A generated spec's text by file stem, and its path (the Panda's URDF is relative to it).
fn spec(stem: &str) -> (String, String) {
    let path = format!(
        "{}/../generated/specs/{stem}.lac",
        env!("CARGO_MANIFEST_DIR")
    );
    let text = std::fs::read_to_string(&path).expect("a spec");
    (path, text)
}

/// Every claim of the Panda, decided on every core, as `lipgen verify` does.
fn verify_panda(c: &mut Criterion) {
    let (path, text) = spec("panda_95");
    let mut group = c.benchmark_group("verify");
    group.sample_size(10);
    group.bench_function("panda_95", |b| {
        b.iter(|| {
            let (_, pb) = problem(&path, &text).unwrap_or_else(|d| panic!("{d}"));
            black_box(check_all(&pb, Budget::default()))
        })
    });
    group.finish();
}

/// `lipgen verify --dt`'s sampled-data work at `dt`: the check and, where `dt` fails (and
/// `search`), the largest period from `dt`, the prediction from the largest passing period's
/// runs and the ε that passes; without `search`, the prediction from `dt`'s runs.
fn deploy(spec: Spec, dt: f64, opts: &Options, search: bool) -> usize {
    let at = sampled::check(spec, dt, None, opts).unwrap();
    if search && !at.passed() {
        1 + searches(spec, dt, opts)
    } else {
        black_box(sampled::predict(spec, &at, opts).unwrap());
        1
    }
}

/// What `--dt` does after a failing check at `dt`: the largest period from `dt`, the
/// prediction from the largest passing period's runs and the ε that passes; the probes run.
fn searches(spec: Spec, dt: f64, opts: &Options) -> usize {
    let mut probes = 0;
    let mut healthy = None;
    let (pass, _) = sampled::max_dt_from(spec, None, dt, 2.0, &[(dt, false)], opts, |v| {
        probes += 1;
        if v.passed() {
            healthy = Some(v.clone());
        }
    })
    .unwrap();
    if let Some(h) = &healthy {
        black_box(sampled::predict(spec, h, opts).unwrap());
    }
    let first = sampled::eps_factor_guess(dt, pass);
    sampled::suggest_eps_from(spec, dt, first, opts, |_| probes += 1).unwrap();
    probes
}

fn deploy_checks(c: &mut Criterion) {
    let mut group = c.benchmark_group("deploy");
    group.sample_size(10);
    let (path, text) = spec("stribeck_53");
    let shaft = lac_generator::compile_str(&path, &text).unwrap_or_else(|d| panic!("{d}"));
    group.bench_function("stribeck_53 at 1 ms", |b| {
        b.iter(|| {
            black_box(deploy(
                Spec::Controller(&shaft),
                1e-3,
                &Options::default(),
                true,
            ))
        })
    });
    let (path, text) = spec("arm2_95");
    let arm = lac_generator::robot::compile_str(&path, &text).unwrap_or_else(|d| panic!("{d}"));
    group.bench_function("arm2_95 at 1 ms", |b| {
        b.iter(|| black_box(deploy(Spec::Robot(&arm), 1e-3, &Options::default(), true)))
    });
    let (path, text) = spec("panda_95");
    let panda = lac_generator::robot::compile_str(&path, &text).unwrap_or_else(|d| panic!("{d}"));
    let short = Options {
        t_end: Some(2.0),
        scenarios: 2,
        ..Options::default()
    };
    group.bench_function("panda_95 at 1 ms, 2 × 2 s, no search", |b| {
        b.iter(|| black_box(deploy(Spec::Robot(&panda), 1e-3, &short, false)))
    });
    group.finish();
}

/// A spec's text by path relative to this crate, with its path.
fn spec_at(relative: &str) -> (String, String) {
    let path = format!("{}/{relative}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).expect("a spec");
    (path, text)
}

/// All of `lipgen verify SPEC --dt T` (docs/performance.md, "Sampled-data check"): every claim
/// decided on every core, then the check at T and, where T fails, the period search from T,
/// the prediction from the largest passing period's runs and the ε search — the CLI's steps.
fn verify_at(path: &str, text: &str, dt: f64) -> usize {
    let (_, pb) = problem(path, text).unwrap_or_else(|d| panic!("{d}"));
    black_box(check_all(&pb, Budget::default()));
    let opts = Options::default();
    let robot = lac_generator::robot::compile_str(path, text).unwrap_or_else(|d| panic!("{d}"));
    let spec = Spec::Robot(&robot);
    let at = sampled::check(spec, dt, None, &opts).unwrap();
    if at.passed() {
        return 1;
    }
    1 + searches(spec, dt, &opts)
}

/// The four targets on two cores: `verify --dt 0.001` on the 2-DOF arm (≤ 3 s), the
/// Panda (≤ 60 s) and a 1-DOF joint (≤ 1 s), and `verify` on the Panda (≤ 4 s). Run
/// `cargo bench -p lac-verify --bench verify -- targets`.
fn targets(c: &mut Criterion) {
    let mut group = c.benchmark_group("targets");
    group.sample_size(10);
    for (name, relative) in [
        ("joint1_95 --dt 0.001", "tests/specs/joint1_95.lac"),
        ("arm2_95 --dt 0.001", "../generated/specs/arm2_95.lac"),
        ("panda_95 --dt 0.001", "../generated/specs/panda_95.lac"),
    ] {
        let (path, text) = spec_at(relative);
        group.bench_function(name, |b| {
            b.iter(|| black_box(verify_at(&path, &text, 1e-3)))
        });
    }
    let (path, text) = spec("panda_95");
    group.bench_function("panda_95", |b| {
        b.iter(|| {
            let (_, pb) = problem(&path, &text).unwrap_or_else(|d| panic!("{d}"));
            black_box(check_all(&pb, Budget::default()))
        })
    });
    group.finish();
}

criterion_group!(
    benches,
    proofs,
    lemmas,
    verify_panda,
    deploy_checks,
    targets
);
criterion_main!(benches);
