//! Proof time per bound (falsifier, side conditions, z3 and, where z3 gives up, intervals, as
//! `lipgen verify` runs them) for every claim of every spec in `generated/specs/`, and the
//! throughput of the lemma property tests. Run `cargo bench -p lac-verify --bench verify`;
//! `-- prove/stribeck_53` picks one spec.

use std::hint::black_box;
use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use lac_generated::stribeck_53::StribeckShaft;
use lac_verify::prove::{Budget, check, problem};

/// The generated specs, by file stem, in name order.
fn specs() -> Vec<(String, String)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../generated/specs");
    let mut out: Vec<(String, String)> = std::fs::read_dir(&dir)
        .expect("generated/specs")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "lac"))
        .map(|p| {
            let stem = p.file_stem().unwrap().to_string_lossy().into_owned();
            (stem, std::fs::read_to_string(&p).expect("a spec"))
        })
        .collect();
    out.sort();
    out
}

fn proofs(c: &mut Criterion) {
    for (stem, source) in specs() {
        let (_, pb) = problem(&stem, &source).unwrap_or_else(|d| panic!("{d}"));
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

criterion_group!(benches, proofs, lemmas);
criterion_main!(benches);
