lipschitz_ac::controller! {
    /// UI test: a friction term with no α in it.
    pub robot Arm {
        joints 2;
        params a1, a2, a3;
        inertia [[a2 + a3 + 2 * a1 * cos(q2), a3 + a1 * cos(q2)], [a3 + a1 * cos(q2), a3]];
        alpha fc1, fv1;
        friction [fc1 * sgn(dq1) + fv1 * dq1, 0.1 * dq2];
        law lp;
    }
}

fn main() {}
