lipschitz_ac::controller! {
    /// UI test: Remark 2's h̄ depending on θ.
    pub robot Arm {
        joints 2;
        params a1, a2, a3;
        inertia [[a2 + a3 + 2 * a1 * cos(q2), a3 + a1 * cos(q2)], [a3 + a1 * cos(q2), a3]];
        theta d1 >= 0, w1 >= 0;
        nonlinear 1: [d1] * [sgn(dq1) * exp(-dq1^2 * w1)] bounds g: [{d1: 1}], h: [{w1: dq1^2}], hbar: w1;
        law sign;
    }
}

fn main() {}
