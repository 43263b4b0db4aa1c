lipschitz_ac::controller! {
    /// UI test: exp(θ·x) has no bound uniform over θ ≥ 0; a range gives one.
    pub controller Growth {
        signals x in [-1, 1];
        error e: rate 1;
        params t >= 0;
        lipschitz growth: exp(t * x) bounds auto;
        law sign;
    }
}

fn main() {}
