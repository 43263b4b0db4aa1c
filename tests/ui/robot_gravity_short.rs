lipschitz_ac::controller! {
    /// UI test: a gravity vector with one entry for two joints.
    pub robot Arm {
        joints 2;
        params a1, a2, a3;
        inertia [[a2 + a3 + 2 * a1 * cos(q2), a3 + a1 * cos(q2)], [a3 + a1 * cos(q2), a3]];
        coriolis [[-a1 * sin(q2) * dq2, -a1 * sin(q2) * (dq1 + dq2)], [a1 * sin(q2) * dq1, 0]];
        gravity [a1 * cos(q1)];
        law lp;
    }
}

fn main() {}
