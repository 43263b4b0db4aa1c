lipschitz_ac::controller! {
    /// UI test: a regressor given with a parameter in it.
    pub robot Arm {
        joints 2;
        params a1, a2, a3;
        inertia [[a1, 0], [0, a2 + a3]];
        regressor [[ddqr1, 0, 0], [0, ddqr2, a3 * ddqr2]];
        law lp;
    }
}

fn main() {}
