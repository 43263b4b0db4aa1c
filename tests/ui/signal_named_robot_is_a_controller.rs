lipschitz_ac::controller! {
    /// UI test: a signal named `robot` leaves this a controller (the item keyword decides);
    /// the only error is the controller's own, a missing law.
    pub controller Arm {
        signals robot;
        error e: rate 1, known 0;
        params a;
        linear a * robot;
    }
}

fn main() {}
