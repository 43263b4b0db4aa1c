lipschitz_ac::controller! {
    /// UI test: the regressor's parameters a take no range.
    pub robot Joint {
        joints 1;
        params a1 in [0, 2];
        inertia [[a1]];
        lambda [2];
        kd [3];
        law lp;
    }
}

fn main() {}
