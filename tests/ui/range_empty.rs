lipschitz_ac::controller! {
    /// UI test: an open range with equal ends holds no value.
    pub controller Shaft {
        signals v;
        error e: rate 1, known e + v;
        params 2 < fc < 2, fv;
        linear fv * (-v);
        lipschitz coulomb: -fc * sgn(v) bounds {fc: 1};
        law smooth(eps = 0.05);
    }
}

fn main() {}
