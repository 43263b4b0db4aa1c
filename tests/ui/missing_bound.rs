lipschitz_ac::controller! {
    /// UI test: missing bound.
    pub controller Shaft {
        signals v;
        error e: rate 1, known e + v;
        params fc >= 0, fv, w >= 0;
        linear fv * (-v);
        lipschitz stribeck: -fc * sgn(v) * exp(-w * v^2) bounds {fc: 1};
        law smooth(eps = 0.05);
    }
}

fn main() {}
