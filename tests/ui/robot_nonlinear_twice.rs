lipschitz_ac::controller! {
    /// UI test: two friction products for one joint.
    pub robot Arm {
        joints 2;
        params a1, a2, a3;
        inertia [[a2 + a3 + 2 * a1 * cos(q2), a3 + a1 * cos(q2)], [a3 + a1 * cos(q2), a3]];
        theta d1 >= 0;
        nonlinear 1: [d1] * [sgn(dq1)] bounds g: [{d1: 1}], h: [{d1: 0}];
        nonlinear 1: [d1] * [sgn(dq1)] bounds g: [{d1: 1}], h: [{d1: 0}];
        law sign;
    }
}

fn main() {}
