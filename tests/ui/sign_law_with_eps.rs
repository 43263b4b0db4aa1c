lipschitz_ac::controller! {
    /// UI test: sign law with eps.
    pub controller Shaft {
        signals v;
        error e: rate 1, known e + v;
        params fc >= 0, fv;
        linear fv * (-v);
        lipschitz coulomb: -fc * sgn(v) bounds {fc: 1};
        law sign(eps = 0.1);
    }
}

fn main() {}
