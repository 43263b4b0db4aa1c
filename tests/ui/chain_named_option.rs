lipschitz_ac::controller! {
    /// UI test: a chain named `Option`, which would shadow the prelude's in the emitted code.
    pub chain Option {
        states x1, x2;
        params th1 in [0, 2], th2 in [0.5, 2];
        der x1 = x2 + th1 * (1 - exp(-th2 * x1^2))
            bounds {th1: 1, th2: 2 * x1^2};
        der x2 = u;
        track sin(t);
        rates 2, 2;
        law smooth(eps = 0.5);
        leakage 0.1;
    }
}

fn main() {}
