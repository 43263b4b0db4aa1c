lipschitz_ac::controller! {
    /// UI test: duplicate name.
    pub controller Shaft {
        signals v;
        error e: rate 1, known e + v;
        params fc >= 0, fv, fc;
        linear fv * (-v);
        lipschitz coulomb: -fc * sgn(v) bounds {fc: 1};
        law smooth(eps = 0.05);
    }
}

fn main() {}
