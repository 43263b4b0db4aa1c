//! The Franka Panda's controller (95), H, C, g and Y derived from its URDF (issue 13), checked
//! as the 2-DOF arm's is: pointwise V' ≤ −s̄ᵀK_D s̄ with the true H and C at random states and
//! estimates, and a closed-loop tracking run from zero estimates on the URDF's own dynamics.

use lac_generated::panda_95::Panda95;
use lac_verify::simulate::robot::{Hardware, Run, pointwise, simulate};

#[test]
fn the_pandas_law_decreases_v_outside_the_transition_band() {
    let r = pointwise(&Panda95::new(), &Panda95::TRUTH, 600, 2.0, 13);
    assert!(
        r.violation.is_none(),
        "(95) on the Panda: {:?}",
        r.violation
    );
    assert!(r.worst <= 0.0, "worst V' + s̄ᵀK_D s̄ = {:e}", r.worst);
    assert!(r.band_points > 20, "the samples reach the transition band");
}

/// q_d,i(t) = A_i (1 − cos t) about the zero configuration, so the arm starts on the trajectory
/// at rest.
fn desired(t: f64) -> [[f64; 7]; 3] {
    const A: [f64; 7] = [0.4, 0.3, 0.3, 0.4, 0.3, 0.3, 0.4];
    let (s, c) = t.sin_cos();
    [A.map(|a| a * (1.0 - c)), A.map(|a| a * s), A.map(|a| a * c)]
}

fn run(ctl: &mut Panda95, t_end: f64) -> Run {
    simulate(
        ctl,
        &Panda95::TRUTH,
        desired,
        1e-3,
        t_end,
        4,
        Hardware::default(),
        1,
    )
}

/// The largest |q̃_i| over joints and samples with t ≥ `from`.
fn max_error(r: &Run, from: f64) -> f64 {
    r.t.iter()
        .zip(&r.error)
        .filter(|(t, _)| **t >= from)
        .flat_map(|(_, e)| e.iter().map(|x| x.abs()))
        .fold(0.0, f64::max)
}

#[test]
fn the_panda_tracks_from_zero_estimates() {
    let mut ctl = Panda95::new();
    let r = run(&mut ctl, 12.0);
    assert!(r.diverged.is_none(), "{:?}", r.diverged);
    assert_eq!(r.t.len(), 12000);
    let (early, late) = (max_error(&r, 0.0), max_error(&r, 8.0));
    println!("Panda (95): max |q̃| = {early:.3e} overall, {late:.3e} for t ≥ 8 s");
    // s is held near the band |s_i| ≤ ε = 0.05, so |q̃_i| settles to about ε/λ = 0.01.
    assert!(late < 0.02, "max |q̃| for t ≥ 8 s = {late:e}");
    // The estimates moved: adaptation is at work, not the PD part alone.
    let moved = r
        .estimates
        .iter()
        .filter(|e| (e.last().unwrap() - e[0]).abs() > 1e-3)
        .count();
    assert!(moved > 20, "{moved} estimates moved");
}
