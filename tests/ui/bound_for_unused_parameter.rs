lipschitz_ac::controller! {
    /// UI test: bound for unused parameter.
    pub controller Shaft {
        signals v;
        error e: rate 1, known e + v;
        params fc >= 0, fv, fs >= 0;
        linear fv * (-v) + fs * v^2;
        lipschitz coulomb: -fc * sgn(v) bounds {fc: 1, fs: 1};
        law smooth(eps = 0.05);
    }
}

fn main() {}
