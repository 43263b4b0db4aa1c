//! The four implementations the benchmark times compute the same law: sample by sample, the
//! emitted Rust, the emitted C, CasADi's C and the hand-written reference give the same u (τ)
//! and, after every sample, the same estimates — so the benchmark compares like with like.
//! The emitted C runs the Rust's operations in the Rust's order (1e-12); CasADi and the hand
//! order them their own way (1e-9, relative, over 256 samples of a moving estimate). The C built
//! for inlining (the emitted header-only C, with fixed tuning too, CasADi's source in the
//! loops' unit) computes what the C built apart does (1e-12).

use lac_generated::{arm2_95::Arm2Smooth, stribeck_53::StribeckShaft};
use lac_peers::{CPeers, arm_states, hand, shaft_states};
use nalgebra::Vector2;

fn close(a: f64, b: f64, tol: f64, what: &str) {
    assert!(
        (a - b).abs() <= tol * a.abs().max(b.abs()).max(1.0),
        "{what}: {a} vs {b}"
    );
}

/// A sample period long enough that the estimates move well away from zero.
const DT: f64 = 2e-3;

#[test]
fn the_four_implementations_of_53_agree() {
    let mut rust = StribeckShaft::new();
    let mut c = CPeers::new();
    let mut casadi = CPeers::new();
    let mut est = [0.0; 3];
    for (k, x) in shaft_states().iter().enumerate() {
        let [v, e] = *x;
        let u = rust.step(v, e, DT);
        close(c.c53(&[*x], DT), u, 1e-12, &format!("C, sample {k}"));
        close(
            casadi.casadi53(&[*x], DT),
            u,
            1e-9,
            &format!("CasADi, sample {k}"),
        );
        let (uh, r) = hand::stribeck53(e, v, 0.05, &est);
        for (e, r) in est.iter_mut().zip(r) {
            *e += DT * r;
        }
        close(uh, u, 1e-9, &format!("hand, sample {k}"));
        let want = [
            rust.fv_hat,
            rust.stribeck_alpha_hat,
            rust.stribeck_theta_hat,
        ];
        let (ce, ke) = (c.estimates().c53, casadi.estimates().casadi53);
        for j in 0..3 {
            close(
                ce[j],
                want[j],
                1e-12,
                &format!("C estimate {j}, sample {k}"),
            );
            close(
                ke[j],
                want[j],
                1e-9,
                &format!("CasADi estimate {j}, sample {k}"),
            );
            close(
                est[j],
                want[j],
                1e-9,
                &format!("hand estimate {j}, sample {k}"),
            );
        }
    }
    assert!(
        rust.stribeck_theta_hat > 0.03,
        "the estimates moved: {}",
        rust.stribeck_theta_hat
    );
}

#[test]
fn the_four_implementations_of_95_agree() {
    let mut rust = Arm2Smooth::new();
    let mut c = CPeers::new();
    let mut casadi = CPeers::new();
    let (mut ah, mut alh, mut bh) = ([0.0; 3], [0.0; 4], [0.0; 4]);
    for (k, x) in arm_states().iter().enumerate() {
        let v = |i: usize| Vector2::new(x[2 * i], x[2 * i + 1]);
        let tau = rust.step(&v(0), &v(1), &v(2), &v(3), &v(4), DT);
        let p = |i: usize| [x[2 * i], x[2 * i + 1]];
        let (th, da, dal, db) = hand::robot95(&p(0), &p(1), &p(2), &p(3), &p(4), &ah, &alh, &bh);
        for j in 0..3 {
            ah[j] += DT * da[j];
        }
        for j in 0..4 {
            alh[j] += DT * dal[j];
            bh[j] += DT * db[j];
        }
        let (tc, tk) = (c.c95(&[*x], DT), casadi.casadi95(&[*x], DT));
        for i in 0..2 {
            close(tc[i], tau[i], 1e-12, &format!("C τ{i}, sample {k}"));
            close(tk[i], tau[i], 1e-9, &format!("CasADi τ{i}, sample {k}"));
            close(th[i], tau[i], 1e-9, &format!("hand τ{i}, sample {k}"));
        }
        let want = [
            rust.a1_hat,
            rust.a2_hat,
            rust.a3_hat,
            rust.fc1_hat,
            rust.fv1_hat,
            rust.fc2_hat,
            rust.fv2_hat,
            rust.beta1_1_hat,
            rust.beta1_2_hat,
            rust.beta2_1_hat,
            rust.beta2_2_hat,
        ];
        let hand_est: Vec<f64> = ah.iter().chain(&alh).chain(&bh).copied().collect();
        let (ce, ke) = (c.estimates().c95, casadi.estimates().casadi95);
        for j in 0..11 {
            close(
                ce[j],
                want[j],
                1e-12,
                &format!("C estimate {j}, sample {k}"),
            );
            close(
                ke[j],
                want[j],
                1e-9,
                &format!("CasADi estimate {j}, sample {k}"),
            );
            close(
                hand_est[j],
                want[j],
                1e-9,
                &format!("hand estimate {j}, sample {k}"),
            );
        }
    }
    assert!(
        rust.beta1_2_hat > 0.1,
        "the estimates moved: {}",
        rust.beta1_2_hat
    );
}

#[test]
fn reset_restores_the_initial_estimates() {
    let mut c = CPeers::new();
    let fresh = c.estimates();
    c.c95(&arm_states(), DT);
    c.casadi53(&shaft_states(), DT);
    assert_ne!(c.estimates(), fresh);
    c.reset();
    assert_eq!(c.estimates(), fresh);
}

#[test]
fn the_c_built_for_inlining_computes_what_the_c_built_apart_does() {
    for make in [CPeers::inlined, CPeers::fixed_inlined] {
        inlined_agrees(make());
    }
}

/// `inlined` against the C built apart, sample by sample.
fn inlined_agrees(mut inlined: CPeers) {
    let mut apart = CPeers::new();
    for (k, x) in shaft_states().iter().enumerate() {
        let what = format!("(53), sample {k}");
        close(inlined.c53(&[*x], DT), apart.c53(&[*x], DT), 1e-12, &what);
        let u = apart.casadi53(&[*x], DT);
        close(inlined.casadi53(&[*x], DT), u, 1e-12, &what);
    }
    for (k, x) in arm_states().iter().enumerate() {
        let what = format!("(95), sample {k}");
        let (a, b) = (apart.c95(&[*x], DT), inlined.c95(&[*x], DT));
        let (c, d) = (apart.casadi95(&[*x], DT), inlined.casadi95(&[*x], DT));
        for i in 0..2 {
            close(b[i], a[i], 1e-12, &what);
            close(d[i], c[i], 1e-12, &what);
        }
    }
    let (a, b) = (apart.estimates(), inlined.estimates());
    let pairs = [
        (&a.c53[..], &b.c53[..]),
        (&a.casadi53[..], &b.casadi53[..]),
        (&a.c95[..], &b.c95[..]),
        (&a.casadi95[..], &b.casadi95[..]),
    ];
    for (x, y) in pairs {
        for (p, q) in x.iter().zip(y) {
            close(*q, *p, 1e-12, "estimates after every sample");
        }
    }
    assert_ne!(a, CPeers::new().estimates(), "the estimates moved");
}
