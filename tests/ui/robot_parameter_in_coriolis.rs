lipschitz_ac::controller! {
    /// UI test: a friction parameter θ in C(q, q̇).
    pub robot Arm {
        joints 2;
        params a1, a2, a3;
        inertia [[a2 + a3 + 2 * a1 * cos(q2), a3 + a1 * cos(q2)], [a3 + a1 * cos(q2), a3]];
        coriolis [[-a1 * sin(q2) * d1, -a1 * sin(q2) * (dq1 + dq2)], [a1 * sin(q2) * dq1, 0]];
        theta d1 >= 0, w1 >= 0;
        nonlinear 1: [d1] * [sgn(dq1) * exp(-dq1^2 * w1)] bounds g: [{d1: 1}], h: [{w1: dq1^2}], hbar: 1;
        law sign;
    }
}

fn main() {}
