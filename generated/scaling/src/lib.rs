//! The scaling benchmark of the robot controllers (issue 13): for the synthetic chains of
//! n = 2, 3, 4, 6, 7, 10, 13, 16 revolute joints and the vendored UR5 and Panda, controller (95) as the
//! generator emits it now — its generation time, the size of its Rust and C, the temporaries of its
//! `step` and the time of one `step` — against Pinocchio's `rnea` and
//! `computeJointTorqueRegressor` (`generated/robots/pinocchio_bench/timings.json`).
//!
//! `benches/step.rs` is the criterion benchmark (the build script generates the controllers);
//! `src/main.rs` the driver that measures everything, fits the exponents and writes
//! `results.json`, `docs/scaling.svg` and the table of docs/performance.md:
//!
//! ```sh
//! cargo run --release --manifest-path generated/scaling/Cargo.toml
//! ```

#[path = "robots.rs"]
mod robots;

pub use robots::{ROBOTS, Robot};

/// The samples per benchmark iteration.
pub const SAMPLES: usize = 256;

/// The sampling period of the benchmark's steps, in s.
pub const DT: f64 = 1e-3;

/// One sample (q, q̇, q_d, q̇_d, q̈_d) of an n-joint arm.
pub type State<const N: usize> = [[f64; N]; 5];

/// [`SAMPLES`] samples along a smooth path (q_d,i = 0.4 sin(t + i)), the tracking error
/// q̃_i = 0.01 sin(1.3t + 0.7i) and its rate such that s = q̃' + 5q̃ sweeps through ±0.1: some
/// samples inside (95)'s transition band (ε = 0.05), some outside, as a running loop's are.
// The five signals of joint i are written together, as the formulas give them.
#[allow(clippy::needless_range_loop)]
pub fn states<const N: usize>() -> Vec<State<N>> {
    (0..SAMPLES)
        .map(|k| {
            let t = k as f64 * 0.05;
            let mut x = [[0.0; N]; 5];
            for i in 0..N {
                let p = i as f64;
                let (qd, dqd, ddqd) = (
                    0.4 * (t + p).sin(),
                    0.4 * (t + p).cos(),
                    -0.4 * (t + p).sin(),
                );
                let (e, de) = (
                    0.01 * (1.3 * t + 0.7 * p).sin(),
                    0.06 * (1.7 * t + 0.3 * p).cos(),
                );
                x[0][i] = qd + e;
                x[1][i] = dqd + de;
                x[2][i] = qd;
                x[3][i] = dqd;
                x[4][i] = ddqd;
            }
            x
        })
        .collect()
}

/// The least-squares slope k and intercept c of ln y = c + k·ln x, or `None` with fewer than
/// two distinct x or a point that is not positive and finite.
pub fn loglog_fit(points: &[(f64, f64)]) -> Option<(f64, f64)> {
    if points
        .iter()
        .any(|&(x, y)| !(x.is_finite() && y.is_finite() && x > 0.0 && y > 0.0))
    {
        return None;
    }
    let m = points.len() as f64;
    let (lx, ly): (Vec<f64>, Vec<f64>) = points.iter().map(|&(x, y)| (x.ln(), y.ln())).unzip();
    let (mx, my) = (lx.iter().sum::<f64>() / m, ly.iter().sum::<f64>() / m);
    let sxx: f64 = lx.iter().map(|x| (x - mx) * (x - mx)).sum();
    if points.len() < 2 || sxx <= 0.0 {
        return None;
    }
    let sxy: f64 = lx.iter().zip(&ly).map(|(x, y)| (x - mx) * (y - my)).sum();
    let k = sxy / sxx;
    Some((k, my - k * mx))
}

/// The cost of each added joint: (y_{k+1} − y_k)/(x_{k+1} − x_k) between consecutive points
/// in x's order. Linear growth with an offset, y = a + b·x, gives b throughout, where a log-log
/// slope over small x reads more than 1 (a < 0: the first joints cost less, their parents'
/// motion being zero or about one axis).
pub fn increments(points: &[(f64, f64)]) -> Vec<f64> {
    let mut p = points.to_vec();
    p.sort_by(|a, b| a.0.total_cmp(&b.0));
    p.windows(2)
        .filter(|w| w[1].0 > w[0].0)
        .map(|w| (w[1].1 - w[0].1) / (w[1].0 - w[0].0))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_increments_of_a_line_are_its_slope() {
        let pts: Vec<(f64, f64)> = [7.0, 2.0, 4.0, 3.0, 6.0]
            .iter()
            .map(|&n| (n, 80.0 * n - 110.0))
            .collect();
        let inc = increments(&pts);
        assert_eq!(inc.len(), 4);
        assert!(inc.iter().all(|d| (d - 80.0).abs() < 1e-12), "{inc:?}");
        // The same line read on log-log axes: a slope well above 1.
        let (k, _) = loglog_fit(&pts).unwrap();
        assert!(k > 1.3, "{k}");
        assert_eq!(increments(&[(2.0, 1.0), (2.0, 3.0)]), Vec::<f64>::new());
    }

    #[test]
    fn the_fit_recovers_a_power_law() {
        let pts: Vec<(f64, f64)> = [2.0, 3.0, 4.0, 6.0, 7.0]
            .iter()
            .map(|&n: &f64| (n, 3.0 * n.powf(1.5)))
            .collect();
        let (k, c) = loglog_fit(&pts).unwrap();
        assert!((k - 1.5).abs() < 1e-12 && (c - 3f64.ln()).abs() < 1e-12);
    }

    #[test]
    fn the_fit_refuses_what_it_cannot_fit() {
        assert_eq!(loglog_fit(&[]), None);
        assert_eq!(loglog_fit(&[(2.0, 1.0)]), None);
        assert_eq!(loglog_fit(&[(2.0, 1.0), (2.0, 3.0)]), None);
        assert_eq!(loglog_fit(&[(2.0, 1.0), (3.0, 0.0)]), None);
        assert_eq!(loglog_fit(&[(2.0, 1.0), (3.0, f64::NAN)]), None);
    }

    #[test]
    fn the_states_are_finite_and_cross_the_band() {
        let xs = states::<3>();
        assert_eq!(xs.len(), SAMPLES);
        let s: Vec<f64> = xs
            .iter()
            .map(|x| (x[1][0] - x[3][0]) + 5.0 * (x[0][0] - x[2][0]))
            .collect();
        assert!(xs.iter().flatten().flatten().all(|v| v.is_finite()));
        assert!(s.iter().any(|v| v.abs() < 0.05) && s.iter().any(|v| v.abs() > 0.05));
    }
}
