lipschitz_ac::controller! {
    /// UI test: an actuator range must contain u = 0.
    pub controller Shaft {
        signals v;
        error e: rate 1, known e + v;
        params fv;
        linear fv * (-v);
        law sign;
        limit u in [1, 5];
    }
}

fn main() {}
