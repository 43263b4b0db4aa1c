lipschitz_ac::controller! {
    /// UI test: bound map count.
    pub controller Shaft {
        signals v;
        error e: rate 1, known e + v;
        params fc >= 0, fs >= 0, w >= 0;
        product -[fc, fs] * [sgn(v) * (1 - exp(-v^2 * w)), sgn(v) * exp(-v^2 * w)]
            bounds g: [{fc: 1}, {fs: 1}], h: [{w: v^2}];
        law smooth(eps = 0.05);
    }
}

fn main() {}
