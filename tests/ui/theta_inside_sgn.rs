lipschitz_ac::controller! {
    /// UI test: theta inside sgn.
    pub controller Shaft {
        signals v;
        error e: rate 1, known e + v;
        params fc >= 0, fv;
        linear fv * (-v);
        lipschitz coulomb: -sgn(fc * v) bounds {fc: 1};
        law smooth(eps = 0.05);
    }
}

fn main() {}
