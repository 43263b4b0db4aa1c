lipschitz_ac::controller! {
    /// UI test: an inertia of one entry for two joints.
    pub robot Arm {
        joints 2;
        params a1, a2, a3;
        inertia [[a1 + a2 + a3]];
        law lp;
    }
}

fn main() {}
