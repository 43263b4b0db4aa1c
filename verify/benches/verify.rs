//! Proof time per bound (falsifier + z3, as `lipgen verify` runs them) for controller (53),
//! and the throughput of the lemma property tests. Run `cargo bench -p lac-verify`.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use lac_generated::stribeck_53::StribeckShaft;
use lac_verify::claim::claims;
use lac_verify::prove::{Budget, check};

fn proofs(c: &mut Criterion) {
    let compiled = lac_generator::compile_str("stribeck_53.lac", StribeckShaft::SPEC).unwrap();
    let pb = claims(&compiled);
    let mut group = c.benchmark_group("prove_53");
    group.sample_size(10);
    for claim in &pb.claims {
        group.bench_function(&claim.name, |b| {
            b.iter(|| black_box(check(&pb, claim, Budget::default())))
        });
    }
    group.finish();
}

fn lemmas(c: &mut Criterion) {
    let mut group = c.benchmark_group("lemmas_53");
    group.sample_size(10);
    group.throughput(criterion::Throughput::Elements(1000));
    group.bench_function("1000 states", |b| {
        b.iter(|| lac_verify::lemmas::check::<StribeckShaft>(1000).unwrap())
    });
    group.finish();
}

criterion_group!(benches, proofs, lemmas);
criterion_main!(benches);
