//! One control step of the 2-DOF arm's controllers (97), (95) and (89) as generated, and a
//! careful hand-written nalgebra implementation of (95) with the same gains and the same ċ ≈ 0.
//! Run `cargo bench -p lac-generated --bench robot`; docs/performance.md reports the
//! ratios.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use lac_generated::{arm2_89::Arm2Scalar, arm2_95::Arm2Smooth, arm2_97::Arm2Lp};
use nalgebra::{SMatrix, SVector, Vector2};

type V2 = Vector2<f64>;

/// Controller (95) by hand: s, c(s), s_ε, Y_ε, Z, W as nalgebra matrices.
struct Hand95 {
    a: SVector<f64, 3>,
    alpha: SVector<f64, 4>,
    beta: SVector<f64, 4>,
}

const LAMBDA: f64 = 5.0;
const KD: f64 = 10.0;
const EPS: f64 = 0.05;

fn c_of_s(s: f64) -> f64 {
    let r3 = 3f64.sqrt();
    let kappa = (r3 - 1.0) * EPS / 2.0;
    let (r, b) = ((r3 - 1.0) * EPS, (2.0 - r3) * EPS);
    let a = s.abs();
    let m = if a <= kappa {
        r3 * a
    } else if a <= EPS {
        b + (r * r - (a - EPS) * (a - EPS)).sqrt()
    } else {
        EPS
    };
    m.copysign(s)
}

impl Hand95 {
    /// With std's (the platform's) sin and cos.
    #[inline]
    fn step(&mut self, q: &V2, dq: &V2, qd: &V2, dqd: &V2, ddqd: &V2, dt: f64) -> V2 {
        self.step_with(q, dq, qd, dqd, ddqd, dt, (q[1].cos(), q[1].sin()))
    }

    /// With libm's sin and cos, as the `no_std` generated code uses.
    #[inline]
    fn step_libm(&mut self, q: &V2, dq: &V2, qd: &V2, dqd: &V2, ddqd: &V2, dt: f64) -> V2 {
        self.step_with(q, dq, qd, dqd, ddqd, dt, (libm::cos(q[1]), libm::sin(q[1])))
    }

    #[inline]
    #[allow(clippy::too_many_arguments)]
    fn step_with(
        &mut self,
        q: &V2,
        dq: &V2,
        qd: &V2,
        dqd: &V2,
        ddqd: &V2,
        dt: f64,
        (c2, s2): (f64, f64),
    ) -> V2 {
        let r3 = 3f64.sqrt();
        let kappa = (r3 - 1.0) * EPS / 2.0;
        let qt = q - qd;
        let dqt = dq - dqd;
        let s = dqt + LAMBDA * qt;
        let c = s.map(c_of_s);
        let s_eps = s - c / r3;
        let qrd = dqd - LAMBDA * qt + c / r3;
        let qrdd = ddqd - LAMBDA * dqt;
        let y = SMatrix::<f64, 2, 3>::new(
            2.0 * c2 * qrdd[0] + c2 * qrdd[1] - s2 * dq[1] * qrd[0] - s2 * (dq[0] + dq[1]) * qrd[1],
            qrdd[0],
            qrdd[0] + qrdd[1],
            c2 * qrdd[0] + s2 * dq[0] * qrd[0],
            0.0,
            qrdd[0] + qrdd[1],
        );
        let sg = |x: f64| {
            if x > 0.0 {
                1.0
            } else if x < 0.0 {
                -1.0
            } else {
                0.0
            }
        };
        let z = SMatrix::<f64, 2, 4>::new(sg(dq[0]), dq[0], 0.0, 0.0, 0.0, 0.0, sg(dq[1]), dq[1]);
        let w =
            SMatrix::<f64, 2, 4>::new(dq[0] * dq[0], 1.0, 0.0, 0.0, 0.0, 0.0, dq[1] * dq[1], 1.0);
        let sat = s.map(|x| (x / kappa).clamp(-1.0, 1.0));
        let phi = SMatrix::<f64, 2, 4>::from_fn(|i, j| sat[i] * w[(i, j)]);
        let tau = -KD * s + y * self.a + z * self.alpha - phi * self.beta;
        self.a -= dt * 5.0 * y.transpose() * s_eps;
        self.alpha -= dt * 3.0 * z.transpose() * s_eps;
        self.beta += dt * 50.0 * w.transpose() * s_eps.abs();
        tau
    }
}

fn states() -> Vec<[V2; 5]> {
    (0..256)
        .map(|k| {
            let t = f64::from(k) * 0.05;
            let v = |a: f64, b: f64| V2::new(a * t.sin(), b * (1.3 * t).cos());
            [
                v(0.5, 0.7),
                v(0.3, -0.2),
                v(0.51, 0.69),
                v(0.31, -0.21),
                v(0.2, 0.1),
            ]
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let xs = states();
    let mut g = c.benchmark_group("arm2_step_x256");
    macro_rules! generated {
        ($name:literal, $ty:ty) => {
            g.bench_function($name, |b| {
                let mut ctl = <$ty>::new();
                b.iter(|| {
                    let mut acc = V2::zeros();
                    for [q, dq, qd, dqd, ddqd] in black_box(&xs) {
                        acc += ctl.step(q, dq, qd, dqd, ddqd, 1e-5);
                    }
                    black_box(acc)
                })
            });
        };
    }
    generated!("97_generated", Arm2Lp);
    generated!("95_generated", Arm2Smooth);
    generated!("89_generated", Arm2Scalar);
    g.bench_function("95_hand_written", |b| {
        let mut ctl = Hand95 {
            a: SVector::zeros(),
            alpha: SVector::zeros(),
            beta: SVector::zeros(),
        };
        b.iter(|| {
            let mut acc = V2::zeros();
            for [q, dq, qd, dqd, ddqd] in black_box(&xs) {
                acc += ctl.step(q, dq, qd, dqd, ddqd, 1e-5);
            }
            black_box(acc)
        })
    });
    g.bench_function("95_hand_written_libm", |b| {
        let mut ctl = Hand95 {
            a: SVector::zeros(),
            alpha: SVector::zeros(),
            beta: SVector::zeros(),
        };
        b.iter(|| {
            let mut acc = V2::zeros();
            for [q, dq, qd, dqd, ddqd] in black_box(&xs) {
                acc += ctl.step_libm(q, dq, qd, dqd, ddqd, 1e-5);
            }
            black_box(acc)
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
