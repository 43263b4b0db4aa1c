lipschitz_ac::controller! {
    /// UI test: g(q) with q̇ in it.
    pub robot Arm {
        joints 2;
        params a1, a2, a3;
        inertia [[a2 + a3 + 2 * a1 * cos(q2), a3 + a1 * cos(q2)], [a3 + a1 * cos(q2), a3]];
        gravity [a2 * cos(q1) * dq1, 0];
        law lp;
    }
}

fn main() {}
