lipschitz_ac::controller! {
    /// UI test: parameter in known part.
    pub controller Shaft {
        signals v;
        error e: rate 1, known e + v + fv;
        params fc >= 0, fv;
        linear fv * (-v);
        lipschitz coulomb: -fc * sgn(v) bounds {fc: 1};
        law smooth(eps = 0.05);
    }
}

fn main() {}
