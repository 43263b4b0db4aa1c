lipschitz_ac::controller! {
    /// UI test: a desired trajectory whose q̈_d is beyond f64.
    pub robot Arm {
        joints 2;
        params a1, a2, a3;
        inertia [[a2 + a3 + 2 * a1 * cos(q2), a3 + a1 * cos(q2)], [a3 + a1 * cos(q2), a3]];
        law lp;
        desired q1 = 1 - cos(t), q2 = sin(1e300 * t);
    }
}

fn main() {}
