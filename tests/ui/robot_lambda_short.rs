lipschitz_ac::controller! {
    /// UI test: a lambda vector with one entry for two joints.
    pub robot Arm {
        joints 2;
        params a1, a2, a3;
        inertia [[a2 + a3 + 2 * a1 * cos(q2), a3 + a1 * cos(q2)], [a3 + a1 * cos(q2), a3]];
        lambda [5];
        law lp;
    }
}

fn main() {}
