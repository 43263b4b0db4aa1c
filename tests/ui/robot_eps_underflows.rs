lipschitz_ac::controller! {
    /// UI test: an ε whose derived constant ((√3−1)ε)² underflows.
    pub robot Arm {
        joints 2;
        params a1, a2, a3;
        inertia [[a2 + a3 + 2 * a1 * cos(q2), a3 + a1 * cos(q2)], [a3 + a1 * cos(q2), a3]];
        law smooth(eps = [1e-200, 0.05]);
    }
}

fn main() {}
