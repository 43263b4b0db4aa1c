lipschitz_ac::controller! {
    /// UI test: missing law.
    pub controller Shaft {
        signals v;
        error e: rate 1, known e + v;
        params fc >= 0, fv;
        linear fv * (-v);
        lipschitz coulomb: -fc * sgn(v) bounds {fc: 1};
    }
}

fn main() {}
