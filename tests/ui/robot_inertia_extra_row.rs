lipschitz_ac::controller! {
    /// UI test: an inertia with a third row for two joints.
    pub robot Arm {
        joints 2;
        params a1, a2, a3;
        inertia [[a2 + a3, a1], [a1, a3], [a1, a2]];
        law lp;
    }
}

fn main() {}
