lipschitz_ac::controller! {
    /// UI test: empty signal domain.
    pub controller Shaft {
        signals v in [1, -1];
        error e: rate 1, known e + v;
        params fc >= 0, fv;
        linear fv * (-v);
        lipschitz coulomb: -fc * sgn(v) bounds {fc: 1};
        law smooth(eps = 0.05);
    }
}

fn main() {}
