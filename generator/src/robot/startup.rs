//! The start-up blend of a manipulator spec (`startup T;`) in C: the same blend as the Rust
//! runtime's `lac_runtime::startup` (its doc has the formulas), so the board starts where the
//! arm is, as the simulation does. The Rust controller gets it through the `Manipulator`
//! trait's `STARTUP` constant and `startup` function.

use std::fmt::Write;

use crate::emit::c::CFn;

/// The blend's C type, `{ty}Startup`, and its duration as the macro `{PREFIX}_STARTUP`, for
/// the header; empty when the spec has no `startup`.
pub(super) fn c_type(ty: &str, prefix: &str, n: usize, duration: Option<f64>) -> String {
    let Some(t) = duration else {
        return String::new();
    };
    let p = prefix.to_uppercase();
    let mut s = String::new();
    let _ = writeln!(
        s,
        "/* The start-up blend (the spec's `startup {t:?};`): q_d, dq_d, ddq_d replaced, for\n * 0 <= t < T, by a reference that starts at the measured q(0), dq(0) and joins the\n * trajectory with no jump in position, speed or acceleration (quintic Hermite basis).\n * `{prefix}_startup_begin` once at t = 0, then `{prefix}_startup_apply` before each `{prefix}_step`. */\n#define {p}_STARTUP {t:?}\ntypedef struct {{\n    double duration; /* T in seconds; 0 blends nothing */\n    double offset[{n}]; /* q(0) - q_d(0) */\n    double rate[{n}]; /* dq(0) - dq_d(0) */\n}} {ty}Startup;\n"
    );
    s
}

/// `{prefix}_startup_begin` and `{prefix}_startup_apply`; none when the spec has no `startup`.
pub(super) fn c_functions(ty: &str, prefix: &str, n: usize, duration: Option<f64>) -> Vec<CFn> {
    if duration.is_none() {
        return Vec::new();
    }
    let p = prefix.to_uppercase();
    let begin = CFn {
        doc: "The start-up blend from the measured q, dq to the desired qd, dqd at t = 0, over the header's STARTUP seconds.",
        sig: format!(
            "void {prefix}_startup_begin({ty}Startup *blend, const double q[{n}], const double dq[{n}], const double qd[{n}], const double dqd[{n}])"
        ),
        body: format!(
            "    blend->duration = {p}_STARTUP;\n    for (int i = 0; i < {n}; i++) {{\n        blend->offset[i] = q[i] - qd[i];\n        blend->rate[i] = dq[i] - dqd[i];\n    }}\n"
        ),
    };
    let apply = CFn {
        doc: "qd, dqd, ddqd at time t replaced by the blended reference (unchanged for t >= T; t < 0 counts as 0).",
        sig: format!(
            "void {prefix}_startup_apply(const {ty}Startup *blend, double t, double qd[{n}], double dqd[{n}], double ddqd[{n}])"
        ),
        body: format!(
            "    const double big_t = blend->duration;
    if (!(big_t > 0.0 && t < big_t)) {{
        return;
    }}
    const double s = t > 0.0 ? t / big_t : 0.0;
    const double s2 = s * s, s3 = s2 * s;
    const double h0 = 1.0 - 10.0 * s3 + 15.0 * s3 * s - 6.0 * s3 * s2;
    const double dh0 = -30.0 * s2 + 60.0 * s3 - 30.0 * s2 * s2;
    const double ddh0 = -60.0 * s + 180.0 * s2 - 120.0 * s3;
    const double h1 = s - 6.0 * s3 + 8.0 * s3 * s - 3.0 * s3 * s2;
    const double dh1 = 1.0 - 18.0 * s2 + 32.0 * s3 - 15.0 * s2 * s2;
    const double ddh1 = -36.0 * s + 96.0 * s2 - 60.0 * s3;
    for (int i = 0; i < {n}; i++) {{
        const double d = blend->offset[i], r = blend->rate[i];
        qd[i] += d * h0 + r * big_t * h1;
        dqd[i] += d * dh0 / big_t + r * dh1;
        ddqd[i] += d * ddh0 / (big_t * big_t) + r * ddh1 / big_t;
    }}
"
        ),
    };
    vec![begin, apply]
}
