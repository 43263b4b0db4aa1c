lipschitz_ac::controller! {
    /// UI test: a parameter range whose ends are reversed.
    pub controller Shaft {
        signals v;
        error e: rate 1, known e + v;
        params fc in [5, 1], fv;
        linear fv * (-v);
        lipschitz coulomb: -fc * sgn(v) bounds {fc: 1};
        law smooth(eps = 0.05);
    }
}

fn main() {}
