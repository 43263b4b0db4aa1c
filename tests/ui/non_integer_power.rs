lipschitz_ac::controller! {
    /// UI test: non integer power.
    pub controller Shaft {
        signals v;
        error e: rate 1, known e + v;
        params fc >= 0, fv;
        linear fv * (-v^0.5);
        lipschitz coulomb: -fc * sgn(v) bounds {fc: 1};
        law smooth(eps = 0.05);
    }
}

fn main() {}
