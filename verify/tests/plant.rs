//! A plant that is not the model (issue 13): the Franka Panda's controller (95) on the Panda's
//! URDF dynamics with a payload the model does not know, and with friction it lacks.
//!
//! The payload is checked first, independently of the recursion that derives H, C and g: a
//! point mass m_p at c in the last link's frame must change H(q) by m_p·J_pᵀJ_p, g(q) by
//! m_p·g₀·∂z_p/∂q and C(q, q̇)q̇ by m_p·J_pᵀ(J̇_p q̇), with p(q) the point's position from the
//! URDF's joint placements written out below and its derivatives by finite differences.

use lac_generated::panda_95::Panda95;
use lac_runtime::Manipulator;
use lac_verify::rng::Rng;
use lac_verify::simulate::plant::{ExtraFriction, Model, Plant, add_point_mass};
use lac_verify::simulate::robot::{Held, Run, simulate_on};

type Theta = [f64; 98];

/// The Panda's joints as its URDF places them: `<origin xyz … rpy="roll 0 0">` of each joint
/// (every rpy of this chain is a rotation about x), each joint then turning about its z axis.
const JOINTS: [([f64; 3], f64); 7] = {
    const H: f64 = std::f64::consts::FRAC_PI_2;
    [
        ([0.0, 0.0, 0.333], 0.0),
        ([0.0, 0.0, 0.0], -H),
        ([0.0, -0.316, 0.0], H),
        ([0.0825, 0.0, 0.0], H),
        ([-0.0825, 0.384, 0.0], -H),
        ([0.0, 0.0, 0.0], H),
        ([0.088, 0.0, 0.0], H),
    ]
};

/// The flange (`panda_link8`'s origin, 0.107 m along link 7's z axis), where the payload sits.
const FLANGE: [f64; 3] = [0.0, 0.0, 0.107];

/// The world position of the point `c` of link 7's frame at q: forward kinematics alone, no
/// dynamics.
fn point(q: &[f64; 7], c: [f64; 3]) -> [f64; 3] {
    // The frame's rotation R (rows) and origin r in the base, parents first.
    let mut r = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    let mut o = [0.0; 3];
    let times = |a: &[[f64; 3]; 3], b: &[[f64; 3]; 3]| -> [[f64; 3]; 3] {
        std::array::from_fn(|i| std::array::from_fn(|j| (0..3).map(|k| a[i][k] * b[k][j]).sum()))
    };
    let apply = |a: &[[f64; 3]; 3], x: &[f64; 3]| -> [f64; 3] {
        std::array::from_fn(|i| (0..3).map(|k| a[i][k] * x[k]).sum())
    };
    for ((xyz, roll), qi) in JOINTS.iter().zip(q) {
        let d = apply(&r, xyz);
        o = std::array::from_fn(|i| o[i] + d[i]);
        let (s, c) = roll.sin_cos();
        r = times(&r, &[[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]]);
        let (s, c) = qi.sin_cos();
        r = times(&r, &[[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]);
    }
    let d = apply(&r, &c);
    std::array::from_fn(|i| o[i] + d[i])
}

/// J_p = ∂p/∂q by central differences: rows x, y, z.
fn jacobian(q: &[f64; 7], c: [f64; 3]) -> [[f64; 7]; 3] {
    let h = 1e-6;
    let mut j = [[0.0; 7]; 3];
    for k in 0..7 {
        let (mut a, mut b) = (*q, *q);
        a[k] += h;
        b[k] -= h;
        let (pa, pb) = (point(&a, c), point(&b, c));
        for i in 0..3 {
            j[i][k] = (pa[i] - pb[i]) / (2.0 * h);
        }
    }
    j
}

/// J̇_p q̇ = d²/dt² p(q + t q̇) at t = 0, by central differences.
fn jdot_dq(q: &[f64; 7], dq: &[f64; 7], c: [f64; 3]) -> [f64; 3] {
    let h = 1e-4;
    let at = |t: f64| point(&std::array::from_fn(|k| q[k] + t * dq[k]), c);
    let (p, a, b) = (at(0.0), at(h), at(-h));
    std::array::from_fn(|i| (a[i] - 2.0 * p[i] + b[i]) / (h * h))
}

/// Link 7's 10 standard parameters start at `m_7`.
fn last_body() -> usize {
    index("m_7")
}

/// The Panda's true θ with `mass` at `at` on link 7.
fn with_payload(mass: f64, at: [f64; 3]) -> Theta {
    let mut theta = Panda95::TRUTH;
    add_point_mass(&mut theta, last_body(), mass, at).expect("a payload the body can carry");
    theta
}

/// The largest |difference| between what the model at `with` adds to H, g and C q̇ over the
/// model at `without`, and the point mass's own m·J_pᵀJ_p, m·g₀·∂z_p/∂q and m·J_pᵀ(J̇_p q̇), at
/// `states` random states: (H, g, C q̇).
fn payload_mismatch(
    without: &Theta,
    with: &Theta,
    mass: f64,
    c: [f64; 3],
    states: usize,
) -> [f64; 3] {
    let mut rng = Rng::new(7);
    let mut worst = [0.0f64; 3];
    for _ in 0..states {
        let q: [f64; 7] = std::array::from_fn(|_| rng.uniform(-3.0, 3.0));
        let dq: [f64; 7] = std::array::from_fn(|_| rng.uniform(-2.0, 2.0));
        let j = jacobian(&q, c);
        let a = jdot_dq(&q, &dq, c);
        let (h0, h1) = (
            <Panda95 as Manipulator<7>>::inertia(&q, without),
            <Panda95 as Manipulator<7>>::inertia(&q, with),
        );
        let (g0, g1) = (
            <Panda95 as Manipulator<7>>::gravity(&q, without),
            <Panda95 as Manipulator<7>>::gravity(&q, with),
        );
        let cdq = |theta: &Theta| -> [f64; 7] {
            let m = <Panda95 as Manipulator<7>>::coriolis(&q, &dq, theta);
            std::array::from_fn(|i| (0..7).map(|k| m[i][k] * dq[k]).sum())
        };
        let (c0, c1) = (cdq(without), cdq(with));
        for r in 0..7 {
            for k in 0..7 {
                let point_h = mass * (0..3).map(|i| j[i][r] * j[i][k]).sum::<f64>();
                worst[0] = worst[0].max((h1[r][k] - h0[r][k] - point_h).abs());
            }
            // Gravity is 9.81 m/s² along −z: the point's potential energy is m·9.81·z_p.
            worst[1] = worst[1].max((g1[r] - g0[r] - mass * 9.81 * j[2][r]).abs());
            let point_c = mass * (0..3).map(|i| j[i][r] * a[i]).sum::<f64>();
            worst[2] = worst[2].max((c1[r] - c0[r] - point_c).abs());
        }
    }
    worst
}

/// What the finite differences allow (the measured mismatches are 100× smaller or less: printed
/// by the test).
const TOLERANCE: [f64; 3] = [1e-7, 1e-6, 1e-5];

#[test]
fn a_payload_changes_h_g_and_c_as_its_point_mass_does() {
    // Off every axis, so each of the 10 increments is non-zero.
    let (mass, c) = (1.3, [0.05, -0.03, 0.2]);
    let truth = Panda95::TRUTH;
    let loaded = with_payload(mass, c);
    let worst = payload_mismatch(&truth, &loaded, mass, c, 40);
    println!("payload vs the point mass's J_pᵀmJ_p, g and C q̇: worst |difference| {worst:?}");
    for (w, tol) in worst.iter().zip(TOLERANCE) {
        assert!(*w < tol, "{worst:?} against {TOLERANCE:?}");
    }
    // The check sees every one of the 10 increments: leaving any one out (or, equally, giving
    // it the wrong sign or index) breaks it by far more than the tolerance.
    let first = last_body();
    for k in 0..10 {
        let mut wrong = loaded;
        wrong[first + k] = truth[first + k];
        let miss = payload_mismatch(&truth, &wrong, mass, c, 10);
        let ratio = (0..3)
            .map(|i| miss[i] / TOLERANCE[i])
            .fold(0.0f64, f64::max);
        assert!(
            ratio > 100.0,
            "{}'s increment left out: mismatch {miss:?} is only {ratio:.1}× the tolerance",
            Panda95::PARAMS[first + k]
        );
    }
}

#[test]
fn unmodelled_friction_is_the_plant_torque_the_model_lacks() {
    let theta = Panda95::TRUTH;
    let model = Model::<Panda95, 7>::new(theta);
    let extra = ExtraFriction::new(model.clone(), [0.5; 7], [1.0; 7], [0.01; 7]).unwrap();
    let mut rng = Rng::new(3);
    for _ in 0..20 {
        let q: [f64; 7] = std::array::from_fn(|_| rng.uniform(-3.0, 3.0));
        let dq: [f64; 7] = std::array::from_fn(|_| rng.uniform(-2.0, 2.0));
        let tau: [f64; 7] = std::array::from_fn(|_| rng.uniform(-20.0, 20.0));
        let (a0, a1) = (
            model.acceleration(&q, &dq, &tau),
            extra.acceleration(&q, &dq, &tau),
        );
        // H (q̈_model − q̈_plant) = f_u(q̇).
        let h = <Panda95 as Manipulator<7>>::inertia(&q, &theta);
        let f = extra.torque(&dq);
        for i in 0..7 {
            let hd: f64 = (0..7).map(|k| h[i][k] * (a0[k] - a1[k])).sum();
            assert!(
                (hd - f[i]).abs() < 1e-9 * (1.0 + f[i].abs()),
                "{hd} vs {}",
                f[i]
            );
        }
    }
}

/// q_d,i(t) = A_i (1 − cos t) about the zero configuration (as in `panda.rs`), so the arm
/// starts on the trajectory at rest.
fn desired(t: f64) -> [[f64; 7]; 3] {
    const A: [f64; 7] = [0.4, 0.3, 0.3, 0.4, 0.3, 0.3, 0.4];
    let (s, c) = t.sin_cos();
    [A.map(|a| a * (1.0 - c)), A.map(|a| a * s), A.map(|a| a * c)]
}

const T_END: f64 = 12.0;
const AFTER: f64 = 8.0;

/// 12 s at a 1 ms zero-order hold, RK4 in 4 sub-steps, on `theta`'s dynamics (V recorded there).
fn run<M: Manipulator<7, Params = Theta>>(ctl: &mut M, theta: &Theta) -> Run {
    let plant = Model::<Panda95, 7>::new(*theta);
    let r = simulate_on(
        ctl,
        &plant,
        Some(theta),
        desired,
        1e-3,
        T_END,
        4,
        Default::default(),
        1,
    );
    assert!(r.diverged.is_none(), "{}", r.summary(AFTER));
    r
}

/// The largest |q̃_i| over joints for t ≥ 8 s.
fn late_error(r: &Run) -> f64 {
    (0..7)
        .map(|i| r.max_error(i, AFTER).expect("a finite run reaches t = 8 s"))
        .fold(0.0, f64::max)
}

/// Where the parameter `name` is in θ (and its estimate in the estimates).
fn index(name: &str) -> usize {
    Panda95::PARAMS
        .iter()
        .position(|p| *p == name)
        .expect("a parameter of the Panda's spec")
}

/// An inertial parameter's index and the ends of its projection range, as the spec's
/// `params standard within 50%` derives them: [v − 0.5|v| − 0.005, v + 0.5|v| + 0.005], v the
/// URDF's value.
fn range_of(name: &str) -> (usize, f64, f64) {
    let k = index(name);
    let v = Panda95::TRUTH[k];
    let w = 0.5 * v.abs() + 0.005;
    (k, v - w, v + w)
}

/// The Panda's (95) from zero estimates (the ends of their ranges nearest 0) on the URDF's
/// dynamics with 1 kg at the flange that the model does not know. Measured (12 s, 1 ms):
///
/// | controller, plant | max \|q̃\| for t ≥ 8 s |
/// |---|---|
/// | (95) adapting, 1 kg payload | 1.20e-2 |
/// | (95) adapting, no payload (`panda.rs`) | 1.19e-2 |
/// | held at the URDF's a and α (β̂ = 0), no payload | 2.89e-3 |
/// | held at the URDF's a and α, 1 kg payload | 2.99e-2 |
/// | (95) adapting, 5 kg payload | 5.93e-2 |
///
/// The adaptive law is as good with the payload as without (ε/λ = 0.01 is its design), while
/// a fixed model that is exact without the payload loses 10× to it; 5 kg breaks the bound,
/// because the projection holds m̂_7 and ĥ_z,7 at the upper ends of their ±50% ranges, below
/// the loaded link's m_7 = 6.50 and h_z,7 = 0.685.
#[test]
fn the_pandas_law_tracks_with_a_payload_it_does_not_know() {
    let loaded = with_payload(1.0, FLANGE);
    let r = run(&mut Panda95::new(), &loaded);
    let adaptive = late_error(&r);
    // With 1 kg, ĥ_z,7 is held at its range's upper end, below the loaded link's h_z,7 — the
    // truth is outside the projection's box — and m̂_7 is not (m_7 = 2.50 is, though).
    let (hz, _, hz_hi) = range_of("hz_7");
    let (m, _, m_hi) = range_of("m_7");
    assert!(loaded[hz] > hz_hi && loaded[m] > m_hi);
    let top = |k: usize| r.estimates[k].iter().copied().fold(f64::MIN, f64::max);
    assert!((top(hz) - hz_hi).abs() < 1e-12, "ĥz7 peaks at {}", top(hz));
    assert!(top(m) < m_hi - 0.1, "m̂7 peaks at {}", top(m));

    let mut exact = Panda95::new();
    let mut est = exact.estimates();
    // a and α (first, in θ's order) at the URDF's values; β̂ (the Stribeck bound) at 0.
    let known = Panda95::ESTIMATES
        .iter()
        .position(|e| e.starts_with("beta"))
        .unwrap();
    assert_eq!(Panda95::ESTIMATES[known - 1], "fv7_hat");
    est[..known].copy_from_slice(&Panda95::TRUTH[..known]);
    est[known..].fill(0.0);
    exact.set_estimates(&est);
    let held = late_error(&run(&mut Held(exact), &loaded));
    let held_unloaded = late_error(&run(&mut Held(exact), &Panda95::TRUTH));
    let heavy = late_error(&run(&mut Panda95::new(), &with_payload(5.0, FLANGE)));
    println!(
        "max |q̃| for t ≥ {AFTER} s: (95) with 1 kg {adaptive:.3e}, with 5 kg {heavy:.3e}; held at \
         the URDF's a, α with 1 kg {held:.3e}, without {held_unloaded:.3e}"
    );
    assert!(adaptive < 0.015, "(95) with 1 kg: max |q̃| = {adaptive:e}");
    // The bound can fail: the fixed model misses the payload, and 5 kg is too much for the
    // ranges.
    assert!(held_unloaded < 0.005, "held, no payload: {held_unloaded:e}");
    assert!(held > 0.02, "held, 1 kg: {held:e}");
    assert!(heavy > 0.03, "(95) with 5 kg: {heavy:e}");
}

/// The same law on the loaded arm with friction its model lacks (per joint 0.5 N·m·s/rad
/// viscous and 1 N·m Coulomb-like, tanh(q̇/0.01)): outside the model's family, so no V is
/// recorded. Measured: max |q̃| for t ≥ 8 s 1.32e-2 (1.20e-2 without the extra friction); the
/// Coulomb estimates do not identify the extra 1 N·m (F̂_c,i − F_c,i ends between −0.45 and
/// 0.38): once s is in its band the law stops adapting, and K_D·s takes the rest.
#[test]
fn the_pandas_law_tracks_with_friction_it_does_not_know() {
    let loaded = with_payload(1.0, FLANGE);
    let plant = ExtraFriction::new(
        Model::<Panda95, 7>::new(loaded),
        [0.5; 7],
        [1.0; 7],
        [0.01; 7],
    )
    .unwrap();
    let mut ctl = Panda95::new();
    let r = simulate_on(
        &mut ctl,
        &plant,
        None,
        desired,
        1e-3,
        T_END,
        4,
        Default::default(),
        1,
    );
    assert!(r.diverged.is_none(), "{}", r.summary(AFTER));
    assert!(r.v.is_empty(), "V is not defined off the model's family");
    let e = late_error(&r);
    let fc: Vec<f64> = (1..=7)
        .map(|i| {
            let k = index(&format!("fc{i}"));
            r.estimates[k].last().copied().unwrap_or(f64::NAN) - Panda95::TRUTH[k]
        })
        .collect();
    println!("max |q̃| for t ≥ {AFTER} s with unmodelled friction: {e:.3e}; F̂c − Fc: {fc:.2?}");
    assert!(e < 0.02, "max |q̃| = {e:e}");
}
