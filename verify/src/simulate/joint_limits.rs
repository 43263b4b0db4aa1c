//! Where a manipulator's desired trajectory or start leaves its joint limits: each joint's
//! position range (`limit q`, or a URDF joint's `lower`/`upper`) and largest speed (a URDF
//! joint's `velocity`). A trajectory that asks for what the arm cannot do is worth a warning
//! before any simulation: the first time each joint leaves, and by how much at most.

use lac_generator::robot::CompiledRobot;

use crate::simulate::arm::Arm;

/// One joint leaving one of its limits.
#[derive(Clone, Debug, PartialEq)]
pub struct Excursion {
    /// The joint, from 0.
    pub joint: usize,
    /// `"position"` or `"speed"`.
    pub what: &'static str,
    /// The first sample time outside, in seconds.
    pub first: f64,
    /// The farthest value outside (q_d,i or |q̇_d,i|).
    pub worst: f64,
    /// The limit it passes: [lo, hi] for a position, [−v, v] for a speed.
    pub limit: (f64, f64),
}

impl std::fmt::Display for Excursion {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let (lo, hi) = self.limit;
        match self.what {
            "position" => write!(
                f,
                "q_d{} leaves its range [{lo}, {hi}] at t = {:.3} s (reaching {:.4})",
                self.joint + 1,
                self.first,
                self.worst
            ),
            _ => write!(
                f,
                "|q̇_d{}| exceeds its speed limit {hi} at t = {:.3} s (reaching {:.4})",
                self.joint + 1,
                self.first,
                self.worst
            ),
        }
    }
}

/// Every joint whose q_d(t) or q̇_d(t) leaves its limits for t in [0, t_end], sampled every
/// `dt` (the end included), in joint order, positions before speeds.
pub fn trajectory(c: &CompiledRobot, t_end: f64, dt: f64) -> Vec<Excursion> {
    let robot = &c.robot;
    let arm = Arm::new(c);
    let mut scratch = Vec::new();
    let mut found: Vec<Option<Excursion>> = vec![None; 2 * robot.n];
    let steps = (t_end / dt).ceil().max(0.0) as usize;
    for k in 0..=steps {
        let t = (k as f64 * dt).min(t_end);
        let [q, dq, _] = arm.desired(t, &mut scratch);
        for i in 0..robot.n {
            if let Some((lo, hi)) = robot.ranges[i] {
                let x = q[i];
                if !(lo..=hi).contains(&x) {
                    note(&mut found[i], i, "position", t, x, (lo, hi));
                }
            }
            if let Some(v) = robot.speeds[i] {
                let x = dq[i].abs();
                if x > v {
                    note(&mut found[robot.n + i], i, "speed", t, x, (-v, v));
                }
            }
        }
    }
    found.into_iter().flatten().collect()
}

/// Records a sample x outside `limit`: the first one starts the excursion, a later one farther
/// outside becomes its worst.
fn note(
    slot: &mut Option<Excursion>,
    joint: usize,
    what: &'static str,
    t: f64,
    x: f64,
    limit: (f64, f64),
) {
    let beyond = |v: f64| (limit.0 - v).max(v - limit.1);
    match slot {
        Some(e) if beyond(x) > beyond(e.worst) => e.worst = x,
        Some(_) => {}
        None => {
            *slot = Some(Excursion {
                joint,
                what,
                first: t,
                worst: x,
                limit,
            })
        }
    }
}

/// The joints (from 0) whose start q0 lies outside their position range, with the range.
pub fn outside(c: &CompiledRobot, q0: &[f64]) -> Vec<(usize, (f64, f64))> {
    c.robot
        .ranges
        .iter()
        .zip(q0)
        .enumerate()
        .filter_map(|(i, (r, &q))| {
            r.filter(|(lo, hi)| !(*lo..=*hi).contains(&q))
                .map(|r| (i, r))
        })
        .collect()
}
