lipschitz_ac::controller! {
    /// UI test: two gains for three dynamic parameters.
    pub robot Arm {
        joints 2;
        params a1, a2, a3;
        inertia [[a2 + a3 + 2 * a1 * cos(q2), a3 + a1 * cos(q2)], [a3 + a1 * cos(q2), a3]];
        gains a [5, 5];
        law lp;
    }
}

fn main() {}
