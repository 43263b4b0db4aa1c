//! Hand-written reference implementations to benchmark the emitted controllers against.
//!
//! (The project's opponent, kept as it was written — rustfmt aside — but for one change:
//! `robot95_with` takes the sine-cosine function, so that `robot95` uses std's and
//! `robot95_libm` the libm crate's, as a `no_std` board would.)
//!
//! Plain arrays, one pass, the way one would write them for a DSP. Same laws as the generated
//! `stribeck_53` (control and rates; gains 1, eps 0.05) and `arm2_95` (torque and rates; Table 1
//! gains, eps 0.05, lambda 5, K_D 10, Y_eps with q_r' including c(s)/sqrt(3)). At the states tried,
//! `robot95`'s torque was bit-identical to `Arm2Smooth::torque` with the same estimates; since the
//! emitted c(s)/sqrt(3) divides by nothing, the two agree to rounding instead (`tests/agree.rs`).
//! A step is the law plus forward Euler on the estimates:
//!
//! ```text
//! let (tau, da, dal, db) = robot95(&q, &dq, &qd, &dqd, &ddqd, &ah, &alh, &bh);
//! for k in 0..3 { ah[k] += dt * da[k]; }
//! for k in 0..4 { alh[k] += dt * dal[k]; bh[k] += dt * db[k]; }
//! ```
//!
//! Arguments of `robot95`: q, q', desired q, q', q'' (each [f64; 2]), then the estimates a (3),
//! alpha (4: fc1, fv1, fc2, fv2), beta (4: beta1_1, beta1_2, beta2_1, beta2_2).

#[inline(never)]
pub fn stribeck53(e: f64, v: f64, eps: f64, est: &[f64; 3]) -> (f64, [f64; 3]) {
    let s = (e / eps).clamp(-1.0, 1.0);
    let ee = e - eps * s;
    let u = -v - e + est[0] * v - s * (v * v * est[1] + est[2]);
    let a = ee.abs();
    (u, [-v * ee, a * v * v, a])
}
const R3: f64 = 1.7320508075688772;
pub fn cfun(s: f64, eps: f64) -> f64 {
    let k = (R3 - 1.0) / 2.0 * eps;
    let r = (R3 - 1.0) * eps;
    let b = (2.0 - R3) * eps;
    if s.abs() <= k {
        R3 * s
    } else if s.abs() > eps {
        eps * s.signum()
    } else if s > 0.0 {
        b + (r * r - (s - eps) * (s - eps)).max(0.0).sqrt()
    } else {
        -b - (r * r - (s + eps) * (s + eps)).max(0.0).sqrt()
    }
}
pub fn sgn(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}
#[inline(never)]
pub fn robot95(
    q: &[f64; 2],
    qd: &[f64; 2],
    qdes: &[f64; 2],
    qdes_d: &[f64; 2],
    qdes_dd: &[f64; 2],
    ah: &[f64; 3],
    alh: &[f64; 4],
    bh: &[f64; 4],
) -> ([f64; 2], [f64; 3], [f64; 4], [f64; 4]) {
    robot95_with(q, qd, qdes, qdes_d, qdes_dd, ah, alh, bh, f64::sin_cos)
}
#[inline(never)]
pub fn robot95_libm(
    q: &[f64; 2],
    qd: &[f64; 2],
    qdes: &[f64; 2],
    qdes_d: &[f64; 2],
    qdes_dd: &[f64; 2],
    ah: &[f64; 3],
    alh: &[f64; 4],
    bh: &[f64; 4],
) -> ([f64; 2], [f64; 3], [f64; 4], [f64; 4]) {
    robot95_with(q, qd, qdes, qdes_d, qdes_dd, ah, alh, bh, libm::sincos)
}
#[inline(always)]
fn robot95_with(
    q: &[f64; 2],
    qd: &[f64; 2],
    qdes: &[f64; 2],
    qdes_d: &[f64; 2],
    qdes_dd: &[f64; 2],
    ah: &[f64; 3],
    alh: &[f64; 4],
    bh: &[f64; 4],
    sin_cos: fn(f64) -> (f64, f64),
) -> ([f64; 2], [f64; 3], [f64; 4], [f64; 4]) {
    let (lam, kd, eps) = (5.0, 10.0, 0.05);
    let k = (R3 - 1.0) / 2.0 * eps;
    let mut s = [0.0; 2];
    let mut qrd = [0.0; 2];
    let mut qrdd = [0.0; 2];
    for i in 0..2 {
        let qt = q[i] - qdes[i];
        let qtd = qd[i] - qdes_d[i];
        s[i] = qtd + lam * qt;
        qrd[i] = qdes_d[i] - lam * qt + cfun(s[i], eps) / R3;
        qrdd[i] = qdes_dd[i] - lam * qtd;
    }
    let (s2, c2) = sin_cos(q[1]);
    let y00 = 2.0 * c2 * qrdd[0] + c2 * qrdd[1] - s2 * (qd[1] * qrd[0] + (qd[0] + qd[1]) * qrd[1]);
    let y01 = qrdd[0];
    let y02 = qrdd[0] + qrdd[1];
    let y10 = c2 * qrdd[0] + s2 * qd[0] * qrd[0];
    let y12 = y02;
    let z = [[sgn(qd[0]), qd[0]], [sgn(qd[1]), qd[1]]];
    let w = [[qd[0] * qd[0], 1.0], [qd[1] * qd[1], 1.0]];
    let se = [s[0] - cfun(s[0], eps) / R3, s[1] - cfun(s[1], eps) / R3];
    let sat = [(s[0] / k).clamp(-1.0, 1.0), (s[1] / k).clamp(-1.0, 1.0)];
    let tau = [
        -kd * s[0] + y00 * ah[0] + y01 * ah[1] + y02 * ah[2] + z[0][0] * alh[0] + z[0][1] * alh[1]
            - sat[0] * (w[0][0] * bh[0] + w[0][1] * bh[1]),
        -kd * s[1] + y10 * ah[0] + y12 * ah[2] + z[1][0] * alh[2] + z[1][1] * alh[3]
            - sat[1] * (w[1][0] * bh[2] + w[1][1] * bh[3]),
    ];
    let dah = [
        -5.0 * (y00 * se[0] + y10 * se[1]),
        -5.0 * (y01 * se[0]),
        -5.0 * (y02 * se[0] + y12 * se[1]),
    ];
    let dal = [
        -3.0 * z[0][0] * se[0],
        -3.0 * z[0][1] * se[0],
        -3.0 * z[1][0] * se[1],
        -3.0 * z[1][1] * se[1],
    ];
    let dbh = [
        50.0 * w[0][0] * se[0].abs(),
        50.0 * w[0][1] * se[0].abs(),
        50.0 * w[1][0] * se[1].abs(),
        50.0 * w[1][1] * se[1].abs(),
    ];
    (tau, dah, dal, dbh)
}
