//! One sample of controller (53) — `step`: control now, then the estimates over `dt` — as
//! generated, against a careful hand-written implementation of the same law with the same
//! gains. Run `cargo bench -p lac-generated --bench step`; docs/performance.md reports
//! the ratio.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use lac_generated::stribeck_53::StribeckShaft;

/// Controller (53) written by hand, as one would for a DSP: sat once, v² once, no branches
/// beyond sat.
struct HandWritten {
    fv: f64,
    alpha: f64,
    theta: f64,
    gamma_fv: f64,
    gamma_alpha: f64,
    gamma_theta: f64,
    eps: f64,
}

impl HandWritten {
    #[inline]
    fn step(&mut self, v: f64, e: f64, dt: f64) -> f64 {
        let s = (e / self.eps).clamp(-1.0, 1.0);
        let e_eps = e - self.eps * s;
        let a = e_eps.abs();
        let v2 = v * v;
        let u = -v - e + self.fv * v - s * (v2 * self.alpha + self.theta);
        self.fv -= dt * self.gamma_fv * v * e_eps;
        self.alpha += dt * self.gamma_alpha * a * v2;
        self.theta += dt * self.gamma_theta * a;
        u
    }
}

fn inputs() -> Vec<(f64, f64)> {
    // A deterministic spread of (v, e), inside and outside the boundary layer.
    (0..1024)
        .map(|i| {
            let t = f64::from(i) * 0.01;
            (2.0 * (1.3 * t).sin(), 0.2 * (0.7 * t).cos())
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let xs = inputs();
    let mut group = c.benchmark_group("step_53_x1024");
    group.bench_function("generated", |b| {
        let mut ctl = StribeckShaft::new();
        b.iter(|| {
            let mut acc = 0.0;
            for &(v, e) in black_box(&xs) {
                acc += ctl.step(v, e, 2e-3);
            }
            black_box(acc)
        })
    });
    group.bench_function("hand_written", |b| {
        let mut ctl = HandWritten {
            fv: 0.0,
            alpha: 0.0,
            theta: 0.0,
            gamma_fv: 1.0,
            gamma_alpha: 1.0,
            gamma_theta: 1.0,
            eps: 0.05,
        };
        b.iter(|| {
            let mut acc = 0.0;
            for &(v, e) in black_box(&xs) {
                acc += ctl.step(v, e, 2e-3);
            }
            black_box(acc)
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
