"""CasADi's generated C of the laws (53) and (95), the peer the emitted code is benchmarked against.

The same laws as `generated/specs/stribeck_53.lac` and `arm2_95.lac` (and the hand-written
reference in `../hand/`): control and update laws written once in CasADi's SX graph, the
estimates integrated over dt by forward Euler inside the function, so each generated function is
one whole sample, as the emitted `step` is. CasADi's C is checked in next to this script, so the
benchmark builds without Python; rerun this to regenerate it:

    pip install casadi==3.8.2
    cd generated/peers/casadi && python3 generate.py

The SX graph is CasADi's fastest form for scalar code like this (no virtual machine, straight-line
C); `if_else` and `sign`, `fmin`/`fmax` are CasADi's own way to write c(s) and sat: SX evaluates
both branches of an `if_else`, as CasADi always does for SX.
"""

import casadi as ca

R3 = 3.0 ** 0.5


def sat(x):
    return ca.fmin(ca.fmax(x, -1.0), 1.0)


def stribeck53():
    """(53) of the motor shaft: gains 1, eps 0.05; estimates (F_v, alpha, theta)."""
    v, e, dt = ca.SX.sym("v"), ca.SX.sym("e"), ca.SX.sym("dt")
    est = ca.SX.sym("est", 3)
    eps = 0.05
    sigma = sat(e / eps)
    e_bar = e - eps * sigma
    u = -v - e + est[0] * v - sigma * (v * v * est[1] + est[2])
    a = ca.fabs(e_bar)
    rates = ca.vertcat(-v * e_bar, a * v * v, a)
    return ca.Function(
        "casadi53_step", [v, e, est, dt], [u, est + dt * rates],
        ["v", "e", "est", "dt"], ["u", "next"],
    )


def c_of_s(s, eps):
    """c(s) of eqs. (78)-(79): the line sqrt(3)*s, the arc, then eps*sgn(s)."""
    k = (R3 - 1.0) / 2.0 * eps
    r = (R3 - 1.0) * eps
    b = (2.0 - R3) * eps
    a = ca.fabs(s)
    arc = ca.sign(s) * (b + ca.sqrt(ca.fmax(r * r - (a - eps) ** 2, 0.0)))
    return ca.if_else(a <= k, R3 * s, ca.if_else(a > eps, eps * ca.sign(s), arc))


def arm95():
    """(95) of the 2-DOF arm: Table 1's gains, Gamma_beta = 50 I, eps 0.05, lambda 5, K_D 10.

    Estimates: a (3), alpha (fc1, fv1, fc2, fv2), beta (beta1_1, beta1_2, beta2_1, beta2_2).
    """
    q, dq = ca.SX.sym("q", 2), ca.SX.sym("dq", 2)
    qd, dqd, ddqd = ca.SX.sym("qd", 2), ca.SX.sym("dqd", 2), ca.SX.sym("ddqd", 2)
    ah, alh, bh = ca.SX.sym("ah", 3), ca.SX.sym("alh", 4), ca.SX.sym("bh", 4)
    dt = ca.SX.sym("dt")
    lam, kd, eps = 5.0, 10.0, 0.05
    k = (R3 - 1.0) / 2.0 * eps
    qt = q - qd
    qtd = dq - dqd
    s = qtd + lam * qt
    c = ca.vertcat(c_of_s(s[0], eps), c_of_s(s[1], eps))
    qrd = dqd - lam * qt + c / R3
    qrdd = ddqd - lam * qtd
    s2, c2 = ca.sin(q[1]), ca.cos(q[1])
    y00 = 2 * c2 * qrdd[0] + c2 * qrdd[1] - s2 * (dq[1] * qrd[0] + (dq[0] + dq[1]) * qrd[1])
    y01 = qrdd[0]
    y02 = qrdd[0] + qrdd[1]
    y10 = c2 * qrdd[0] + s2 * dq[0] * qrd[0]
    y12 = y02
    z = [[ca.sign(dq[0]), dq[0]], [ca.sign(dq[1]), dq[1]]]
    w = [[dq[0] * dq[0], 1.0], [dq[1] * dq[1], 1.0]]
    se = s - c / R3
    sa = [sat(s[0] / k), sat(s[1] / k)]
    tau = ca.vertcat(
        -kd * s[0] + y00 * ah[0] + y01 * ah[1] + y02 * ah[2] + z[0][0] * alh[0]
        + z[0][1] * alh[1] - sa[0] * (w[0][0] * bh[0] + w[0][1] * bh[1]),
        -kd * s[1] + y10 * ah[0] + y12 * ah[2] + z[1][0] * alh[2] + z[1][1] * alh[3]
        - sa[1] * (w[1][0] * bh[2] + w[1][1] * bh[3]),
    )
    dah = ca.vertcat(-5.0 * (y00 * se[0] + y10 * se[1]), -5.0 * (y01 * se[0]),
                     -5.0 * (y02 * se[0] + y12 * se[1]))
    dal = ca.vertcat(-3.0 * z[0][0] * se[0], -3.0 * z[0][1] * se[0],
                     -3.0 * z[1][0] * se[1], -3.0 * z[1][1] * se[1])
    a0, a1 = ca.fabs(se[0]), ca.fabs(se[1])
    dbh = ca.vertcat(50.0 * w[0][0] * a0, 50.0 * w[0][1] * a0,
                     50.0 * w[1][0] * a1, 50.0 * w[1][1] * a1)
    return ca.Function(
        "casadi95_step",
        [q, dq, qd, dqd, ddqd, ah, alh, bh, dt],
        [tau, ah + dt * dah, alh + dt * dal, bh + dt * dbh],
        ["q", "dq", "qd", "dqd", "ddqd", "ah", "alh", "bh", "dt"],
        ["tau", "ah_next", "alh_next", "bh_next"],
    )


def main():
    for name, f in [("casadi_53", stribeck53()), ("casadi_95", arm95())]:
        cg = ca.CodeGenerator(name + ".c", {"with_header": True})
        cg.add(f)
        cg.generate()
        print(f"wrote {name}.c and {name}.h ({f.name()}: {f.n_instructions()} instructions)")


if __name__ == "__main__":
    main()
