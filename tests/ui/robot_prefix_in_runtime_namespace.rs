lipschitz_ac::controller! {
    /// UI test: a robot whose C prefix, `lac_arm`, is the runtime's namespace.
    pub robot LacArm {
        joints 1;
        params a1 in [1, 2], a2 in [0, 0.5];
        inertia [[a1 + a2 * cos(q1)]];
        law lp;
    }
}

fn main() {}
