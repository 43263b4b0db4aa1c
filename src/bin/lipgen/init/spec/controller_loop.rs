//! The closed loop of `specs/your_spec.lac` on the plant of its own `plant { … }` block, as the
//! generator emitted it beside the controller: the plant's rates (`YourType::plant_rate`), its
//! start and true parameters, and the controller's signals and error made from the plant's
//! states (`YourType::signals`, `YourType::error`) — nothing typed again by hand. The controller
//! runs every `dt` seconds with u held; the plant is integrated by RK4 in 10 sub-steps.

use lipschitz_ac::runtime::Controller;

use crate::YourType;

/// How a run went.
#[derive(Clone, Debug)]
pub struct Report {
    /// e at t = 0.
    pub e0: f64,
    /// The largest |e| over the last quarter of the run.
    pub tail: f64,
    /// The first time |e| ≤ ε (smooth law), if it came.
    pub entered: Option<f64>,
    /// ε of the smooth law; `None` for the sign law.
    pub eps: Option<f64>,
    /// The estimates at the end, in the order of `YourType::ESTIMATE_NAMES`.
    pub estimates: Vec<f64>,
    /// When the loop left the reals, if it did.
    pub diverged: Option<f64>,
}

/// The plant's states.
type State = [f64; YOUR_STATES];

/// One RK4 step of length `h` from `x` at time `t` with `u` held.
fn rk4(x: State, u: f64, t: f64, h: f64) -> State {
    let theta = YourType::PLANT_THETA;
    let f = |x: &State, t: f64| YourType::plant_rate(x, u, t, &theta);
    let at = |x: &State, k: &State, c: f64| -> State { core::array::from_fn(|i| x[i] + c * k[i]) };
    let k1 = f(&x, t);
    let k2 = f(&at(&x, &k1, h / 2.0), t + h / 2.0);
    let k3 = f(&at(&x, &k2, h / 2.0), t + h / 2.0);
    let k4 = f(&at(&x, &k3, h), t + h);
    core::array::from_fn(|i| x[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
}

/// Runs the loop for `t_end` seconds with controller period `dt`, from the plant's start.
pub fn run(t_end: f64, dt: f64) -> Report {
    let mut c = YourType::new();
    let eps = Controller::eps(&c);
    let steps = (t_end / dt).round() as usize;
    let mut x = YourType::PLANT_START;
    let e0 = YourType::error(&x, 0.0);
    let (mut tail, mut entered, mut diverged) = (0.0f64, None, None);
    for k in 0..steps {
        let t = k as f64 * dt;
        let (signals, e) = (YourType::signals(&x, t), YourType::error(&x, t));
        if 4 * k >= 3 * steps {
            tail = tail.max(e.abs());
        }
        if entered.is_none() && eps.is_some_and(|eps| e.abs() <= eps) {
            entered = Some(t);
        }
        let u = Controller::step(&mut c, &signals, e, dt);
        for i in 0..10 {
            x = rk4(x, u, t + i as f64 * dt / 10.0, dt / 10.0);
        }
        if x.iter().any(|v| !v.is_finite()) {
            diverged = Some(t + dt);
            break;
        }
    }
    Report {
        e0,
        tail,
        entered,
        eps,
        estimates: c.estimates().to_vec(),
        diverged,
    }
}
