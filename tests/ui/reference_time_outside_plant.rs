lipschitz_ac::controller! {
    /// UI test: the time t used outside the plant block; a reference enters as a signal.
    pub controller Tracking {
        signals v, rdd;
        error e: rate 2, known 2 * e + 5 * (v - cos(2 * t)) - rdd, input 20;
        params fv;
        linear fv * (-20 * v);
        law smooth(eps = 0.05);
    }
}

fn main() {}
