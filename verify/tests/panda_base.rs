//! The Panda's (95) with its 43 base parameters (`generated/specs/panda_base_95.lac`,
//! docs/urdf.md §6) against the same law with the 70 standard ones (`panda_95.lac`): the
//! same torques and update directions at β̂ = β(π̂), the same V at the truth, and its own
//! pointwise Lyapunov check and closed-loop run.

use lac_generated::{panda_95::Panda95, panda_base_95::PandaBase95};
use lac_generator::robot::base::BaseSet;
use lac_runtime::Manipulator;
use lac_verify::rng::Rng;
use lac_verify::simulate::robot::{Hardware, pointwise, simulate};

/// The base set the generator reduced the spec with.
fn base_set() -> BaseSet {
    let file = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../generated/specs/panda_base_95.lac"
    );
    let source = std::fs::read_to_string(file).expect("the spec");
    let c = lac_generator::robot::compile_str(file, &source).unwrap_or_else(|e| panic!("{e}"));
    c.robot.base.expect("`params base`")
}

fn close(what: &str, got: &[f64], want: &[f64]) {
    let scale = want.iter().fold(1.0f64, |m, x| m.max(x.abs()));
    for (k, (a, b)) in got.iter().zip(want).enumerate() {
        assert!(
            (a - b).abs() <= 1e-9 * scale,
            "{what}[{k}]: {a:e} against {b:e} (scale {scale:e})"
        );
    }
}

#[test]
fn the_base_law_is_the_standard_law_at_beta_of_pi() {
    let base = base_set();
    let (na, nb) = (70, base.kept.len());
    assert_eq!(nb, 43);
    assert_eq!(
        PandaBase95::ESTIMATES.len(),
        Panda95::ESTIMATES.len() - (na - nb)
    );
    let mut rng = Rng::new(0x00BA_5E95);
    let (mut std, mut red) = (Panda95::new(), PandaBase95::new());
    for k in 0..300 {
        let mut draw = |lo: f64, hi: f64| rng.uniform(lo, hi);
        let x: [[f64; 7]; 5] = std::array::from_fn(|_| std::array::from_fn(|_| draw(-1.5, 1.5)));
        // π̂ about the truth, the friction estimates anywhere.
        let mut e_std = std.estimates();
        for (e, t) in e_std.iter_mut().zip(Panda95::TRUTH.iter()).take(na) {
            *e = t * draw(0.0, 2.0) + draw(-0.05, 0.05);
        }
        for e in e_std.iter_mut().skip(na) {
            *e = draw(0.0, 1.0);
        }
        let mut e_red = red.estimates();
        e_red[..nb].copy_from_slice(&base.beta(&e_std[..na]));
        e_red[nb..].copy_from_slice(&e_std[na..]);
        std.set_estimates(&e_std);
        red.set_estimates(&e_red);
        let [q, dq, qd, dqd, ddqd] = x;
        let at = format!("state {k}");
        close(
            &format!("{at}: τ"),
            &Manipulator::<7>::torque(&red, &q, &dq, &qd, &dqd, &ddqd),
            &Manipulator::<7>::torque(&std, &q, &dq, &qd, &dqd, &ddqd),
        );
        // Y_bᵀs̄ is Yᵀs̄ at the leading parameters; the gains are the same.
        let (r_std, r_red) = (
            Manipulator::<7>::rates(&std, &q, &dq, &qd, &dqd, &ddqd),
            Manipulator::<7>::rates(&red, &q, &dq, &qd, &dqd, &ddqd),
        );
        let picked: Vec<f64> = base
            .kept
            .iter()
            .map(|&c| r_std[c])
            .chain(r_std[na..].iter().copied())
            .collect();
        close(&format!("{at}: rates"), &r_red, &picked);
        // At the truth, V is ½ s̄ᵀH s̄ plus the friction estimates' parts: the same.
        let mut t_std = std.estimates();
        t_std.copy_from_slice(&Panda95::TRUTH[..Panda95::ESTIMATES.len()]);
        std.set_estimates(&t_std);
        let mut t_red = red.estimates();
        t_red.copy_from_slice(&PandaBase95::TRUTH[..PandaBase95::ESTIMATES.len()]);
        red.set_estimates(&t_red);
        close(
            &format!("{at}: V at the truth"),
            &[Manipulator::<7>::lyapunov(
                &red,
                &q,
                &dq,
                &qd,
                &dqd,
                &ddqd,
                &PandaBase95::TRUTH,
            )],
            &[Manipulator::<7>::lyapunov(
                &std,
                &q,
                &dq,
                &qd,
                &dqd,
                &ddqd,
                &Panda95::TRUTH,
            )],
        );
    }
}

#[test]
fn the_base_law_decreases_v_outside_the_transition_band() {
    let r = pointwise(&PandaBase95::new(), &PandaBase95::TRUTH, 600, 2.0, 13);
    assert!(r.violation.is_none(), "{:?}", r.violation);
    assert!(r.worst <= 0.0, "worst V' + s̄ᵀK_D s̄ = {:e}", r.worst);
    assert!(r.band_points > 20, "the samples reach the transition band");
}

/// The run of `verify/tests/panda.rs` with the base parameters: q_d,i = A_i (1 − cos t).
#[test]
fn the_base_law_tracks_from_zero_estimates() {
    const A: [f64; 7] = [0.4, 0.3, 0.3, 0.4, 0.3, 0.3, 0.4];
    let desired = |t: f64| {
        let (s, c) = t.sin_cos();
        [A.map(|a| a * (1.0 - c)), A.map(|a| a * s), A.map(|a| a * c)]
    };
    let mut ctl = PandaBase95::new();
    let r = simulate(
        &mut ctl,
        &PandaBase95::TRUTH,
        desired,
        1e-3,
        12.0,
        4,
        Hardware::default(),
        1,
    );
    assert!(r.diverged.is_none(), "{:?}", r.diverged);
    let late = (0..7)
        .map(|i| r.max_error(i, 8.0).expect("a finished run"))
        .fold(0.0, f64::max);
    println!("Panda (95), base parameters: max |q̃| for t ≥ 8 s = {late:.3e}");
    assert!(late < 0.02, "max |q̃| for t ≥ 8 s = {late:e}");
}
