lipschitz_ac::controller! {
    /// UI test: a range end must be a finite number.
    pub controller Shaft {
        signals v;
        error e: rate 1, known e + v;
        params fc in [0, exp(1000)], fv;
        linear fv * (-v);
        lipschitz coulomb: -fc * sgn(v) bounds {fc: 1};
        law smooth(eps = 0.05);
    }
}

fn main() {}
