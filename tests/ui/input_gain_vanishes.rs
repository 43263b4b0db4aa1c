lipschitz_ac::controller! {
    /// UI test: an input gain b(x) = v vanishes at v = 0, so u cannot divide by it.
    pub controller Shaft {
        signals v;
        error e: rate 1, known e + v, input v;
        params fv;
        linear fv * (-v);
        law sign;
    }
}

fn main() {}
