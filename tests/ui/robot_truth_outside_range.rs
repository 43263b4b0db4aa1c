lipschitz_ac::controller! {
    /// UI test: a true value outside its parameter's declared range (the projection would keep
    /// the estimate from ever reaching it).
    pub robot Joint {
        joints 1;
        params a1 in [0, 2];
        inertia [[a1]];
        lambda [2];
        kd [3];
        law lp;
        truth a1 = 3;
    }
}

fn main() {}
