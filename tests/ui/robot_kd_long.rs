lipschitz_ac::controller! {
    /// UI test: a kd vector with three entries for two joints.
    pub robot Arm {
        joints 2;
        params a1, a2, a3;
        inertia [[a2 + a3 + 2 * a1 * cos(q2), a3 + a1 * cos(q2)], [a3 + a1 * cos(q2), a3]];
        kd [10, 10, 10];
        law lp;
    }
}

fn main() {}
