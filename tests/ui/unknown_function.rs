lipschitz_ac::controller! {
    /// UI test: unknown function.
    pub controller Shaft {
        signals v;
        error e: rate 1, known e + v;
        params fc >= 0, fv;
        linear fv * (-v);
        lipschitz coulomb: -fc * sign(v) bounds {fc: 1};
        law smooth(eps = 0.05);
    }
}

fn main() {}
