//! `limit tau in [[lo, hi], …]` on a manipulator: the emitted `step` clips each τ_i to its
//! joint's range and holds every estimate on a sample where it clips (anti-windup); the IR
//! simulation does the same; and compared with a torque clipped outside the law, whose
//! estimates go on adapting against a torque that is not applied, the held ones stay put.

use lac_runtime::Manipulator;
use lac_verify::simulate::arm::{self, ArmSetup};
use lac_verify::simulate::robot::{self, Hardware};

lac_macros::controller! {
    /// The paper's 2-DOF arm with (95), as `generated/specs/arm2_95.lac`, and torque limits of
    /// 3.7 N·m: above static friction (3.5), below the 3.9 N·m joint 1 asks for from rest.
    pub robot Arm2Limited {
        joints 2;
        params a1, a2, a3;
        inertia [[a2 + a3 + 2 * a1 * cos(q2), a3 + a1 * cos(q2)], [a3 + a1 * cos(q2), a3]];
        coriolis [[-a1 * sin(q2) * dq2, -a1 * sin(q2) * (dq1 + dq2)], [a1 * sin(q2) * dq1, 0]];
        alpha fc1, fv1, fc2, fv2;
        friction [fc1 * sgn(dq1) + fv1 * dq1, fc2 * sgn(dq2) + fv2 * dq2];
        theta d1 >= 0, w1 >= 0, d2 >= 0, w2 >= 0;
        nonlinear 1: [d1] * [sgn(dq1) * exp(-dq1^2 * w1)] bounds g: [{d1: 1}], h: [{w1: dq1^2}], hbar: 1;
        nonlinear 2: [d2] * [sgn(dq2) * exp(-dq2^2 * w2)] bounds g: [{d2: 1}], h: [{w2: dq2^2}], hbar: 1;
        lambda [5, 5];
        kd [10, 10];
        gains a [5, 5, 5], alpha [3, 3, 3, 3], beta [50, 50, 50, 50];
        law smooth(eps = [0.05, 0.05]);
        limit tau in [[-3.7, 3.7], [-3.7, 3.7]];
        truth a1 = 0.0043, a2 = 0.2602, a3 = 0.0188, fc1 = 0.49, fv1 = 0.15, fc2 = 0.49, fv2 = 0.15,
            d1 = 3.5 - 0.49, w1 = 1 / 0.189^2, d2 = 3.5 - 0.49, w2 = 1 / 0.189^2;
        desired q1 = pi / 6 * (1 - cos(t)), q2 = pi / 4 * (1 - cos(t));
    }
}

/// The macro takes its spec inline; it is `generated/specs/arm2_95.lac` item for item, but for
/// the name, the doc comment and the `limit` line.
#[test]
fn the_limited_arm_is_the_papers() {
    // The tokens from `pub robot` on: the doc comments differ.
    let norm = |s: &str| {
        let t = s
            .parse::<proc_macro2::TokenStream>()
            .expect("tokens")
            .to_string();
        t[t.find("pub robot").unwrap_or(0)..].to_string()
    };
    let paper =
        include_str!("../../generated/specs/arm2_95.lac").replace("Arm2Smooth", "Arm2Limited");
    let limit = norm("limit tau in [[-3.7, 3.7], [-3.7, 3.7]];");
    let ours = norm(Arm2Limited::SPEC);
    assert!(ours.contains(&limit), "{ours}");
    assert_eq!(ours.replace(&format!("{limit} "), ""), norm(&paper));
}

fn compiled() -> lac_generator::robot::CompiledRobot {
    lac_generator::robot::compile_str("SPEC", Arm2Limited::SPEC).unwrap_or_else(|d| panic!("{d}"))
}

fn desired(t: f64) -> [[f64; 2]; 3] {
    let [q, dq, ddq] = Arm2Limited::desired(t);
    [q.data.0[0], dq.data.0[0], ddq.data.0[0]]
}

#[test]
fn step_clips_each_torque_and_holds_the_estimates_where_it_clips() {
    let mut c = Arm2Limited::new();
    // Far from the trajectory: the law asks for more than either joint may give.
    let (q, dq, z) = ([1.0, -1.0], [2.0, -2.0], [0.0; 2]);
    let wanted = c.torque(&q.into(), &dq.into(), &z.into(), &z.into(), &z.into());
    assert!(wanted[0].abs() > 3.7 && wanted[1].abs() > 3.7, "{wanted:?}");
    let before = Manipulator::estimates(&c);
    let tau = c.step(&q.into(), &dq.into(), &z.into(), &z.into(), &z.into(), 1e-3);
    assert_eq!(
        [tau[0], tau[1]],
        [3.7f64.copysign(wanted[0]), 3.7f64.copysign(wanted[1])]
    );
    assert_eq!(Manipulator::estimates(&c), before, "held while clipped");
    // On the trajectory at rest the law asks for little: nothing is clipped, the estimates move.
    let small = [0.01, 0.01];
    let tau = c.step(
        &small.into(),
        &z.into(),
        &z.into(),
        &z.into(),
        &z.into(),
        1e-3,
    );
    assert!(tau[0].abs() < 3.7 && tau[1].abs() < 3.7, "{tau:?}");
    assert_ne!(
        Manipulator::estimates(&c),
        before,
        "adapting when not clipped"
    );
}

#[test]
fn the_ir_simulation_clips_as_the_emitted_step_does() {
    let c = compiled();
    let (dt, t_end) = (1e-4, 2.0);
    let ir = arm::simulate(&c, &ArmSetup::of_spec(&c, dt, t_end)).unwrap();
    let mut ctl = Arm2Limited::new();
    let run = robot::simulate(
        &mut ctl,
        &Arm2Limited::TRUTH,
        desired,
        dt,
        t_end,
        4,
        Hardware::default(),
        1,
    );
    assert!(ir.diverged.is_none() && run.diverged.is_none());
    assert_eq!(ir.t.len(), run.t.len());
    let mut clipped = 0;
    for k in 0..ir.t.len() {
        for i in 0..2 {
            let (a, b) = (ir.torque[k][i], run.torque[k][i]);
            assert!(
                (a - b).abs() <= 1e-9 * (1.0 + b.abs()),
                "τ{} at {}: {a} vs {b}",
                i + 1,
                ir.t[k]
            );
            clipped += usize::from(b.abs() == 3.7);
        }
    }
    assert!(clipped > 100, "the limits bind ({clipped} samples)");
}

#[test]
fn estimates_held_while_clipped_do_not_wind_up() {
    // The same arm and limits, once with the law's own `limit` (estimates held while clipped)
    // and once clipped outside the law (a spec without `limit`, the actuator saturating).
    let held = compiled();
    let spec = Arm2Limited::SPEC.replace("limit tau in [[-3.7, 3.7], [-3.7, 3.7]];", "");
    assert_ne!(spec, Arm2Limited::SPEC);
    let free = lac_generator::robot::compile_str("SPEC", &spec).unwrap();
    let (dt, t_end) = (1e-4, 4.0);
    let outside = |c: &lac_generator::robot::CompiledRobot, limit: f64| {
        let setup = ArmSetup {
            hardware: Hardware {
                torque_limit: limit,
                ..Hardware::default()
            },
            // Start 0.5 rad off the trajectory, so the limits bind for a while.
            q0: vec![0.5, -0.5],
            ..ArmSetup::of_spec(c, dt, t_end)
        };
        arm::simulate(c, &setup).unwrap()
    };
    let (a, b) = (outside(&held, 0.0), outside(&free, 3.7));
    let peak = |r: &robot::Run| {
        r.estimates
            .iter()
            .map(|tr| tr.iter().fold(0.0f64, |m, v| m.max(v.abs())))
            .fold(0.0, f64::max)
    };
    let clipped = |r: &robot::Run| {
        r.torque
            .iter()
            .filter(|t| t.iter().any(|x| x.abs() == 3.7))
            .count()
    };
    let last = |r: &robot::Run| r.error.last().cloned().unwrap_or_default();
    println!(
        "largest |estimate|: held while clipped {:.3}, adapting through the clipping {:.3}; q̃ at the end {:?} and {:?}; clipped samples {} and {}",
        peak(&a),
        peak(&b),
        last(&a),
        last(&b),
        clipped(&a),
        clipped(&b),
    );
    assert!(a.diverged.is_none() && b.diverged.is_none());
    // Measured: 2.6 held against 10.7 adapting through the clipping, 3165 clipped samples
    // against 9486; both back within ε/Λ = 0.01 rad of the trajectory by t = 4 s.
    assert!(2.0 * peak(&a) < peak(&b), "{} vs {}", peak(&a), peak(&b));
    assert!(
        clipped(&a) < clipped(&b),
        "{} vs {}",
        clipped(&a),
        clipped(&b)
    );
    for r in [&a, &b] {
        assert!(last(r).iter().all(|e| e.abs() < 0.01), "{:?}", last(r));
    }
}
