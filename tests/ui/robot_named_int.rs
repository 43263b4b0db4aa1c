lipschitz_ac::controller! {
    /// UI test: a robot named `int`, which the emitted code cannot name its type.
    pub robot int {
        joints 1;
        params a1 in [1, 2], a2 in [0, 0.5];
        inertia [[a1 + a2 * cos(q1)]];
        law lp;
    }
}

fn main() {}
