/* The body of the loops the benchmark and the agreement test drive the C through, included by
 * `loops.c` (each controller a call into its own translation unit, as firmware built from
 * separate files calls it) and by `loops_inline.c` (everything in one translation unit, so the
 * compiler may inline each step into its loop). The includer defines PEERS(name), the names'
 * prefix, and includes the controllers first. Each loop runs n samples of one implementation;
 * a state holds one controller of each. */
#include <stdlib.h>
#include <string.h>

typedef struct {
    StribeckShaft shaft;
    Arm2Smooth arm;
    double casadi53_est[3];
    double casadi95_est[11];
} PEERS(state);

/* Back to the initial estimates (the specs': zero). */
void PEERS(reset)(PEERS(state) *p)
{
    stribeck_shaft_init(&p->shaft);
    arm2_smooth_init(&p->arm);
    memset(p->casadi53_est, 0, sizeof p->casadi53_est);
    memset(p->casadi95_est, 0, sizeof p->casadi95_est);
}

/* A new set of states at their initial estimates; NULL when out of memory. */
PEERS(state) *PEERS(new)(void)
{
    PEERS(state) *p = malloc(sizeof *p);
    if (p) {
        PEERS(reset)(p);
    }
    return p;
}

void PEERS(free)(PEERS(state) *p) { free(p); }

/* xs: n samples of (v, e). Returns the sum of u. */
double PEERS(c53_run)(PEERS(state) *p, const double *xs, int n, double dt)
{
    double acc = 0.0;
    for (int k = 0; k < n; k++) {
        acc += stribeck_shaft_step(&p->shaft, xs[2 * k], xs[2 * k + 1], dt);
    }
    return acc;
}

double PEERS(casadi53_run)(PEERS(state) *p, const double *xs, int n, double dt)
{
    double acc = 0.0, u, next[3];
    for (int k = 0; k < n; k++) {
        const casadi_real *arg[4] = {&xs[2 * k], &xs[2 * k + 1], p->casadi53_est, &dt};
        casadi_real *res[2] = {&u, next};
        casadi53_step(arg, res, 0, 0, 0);
        memcpy(p->casadi53_est, next, sizeof next);
        acc += u;
    }
    return acc;
}

/* xs: n samples of (q, dq, qd, dqd, ddqd), 10 numbers each. Adds each tau to acc[0 .. 2). */
void PEERS(c95_run)(PEERS(state) *p, const double *xs, int n, double dt, double *acc)
{
    double tau[2];
    for (int k = 0; k < n; k++) {
        const double *x = &xs[10 * k];
        arm2_smooth_step(&p->arm, x, x + 2, x + 4, x + 6, x + 8, dt, tau);
        acc[0] += tau[0];
        acc[1] += tau[1];
    }
}

void PEERS(casadi95_run)(PEERS(state) *p, const double *xs, int n, double dt, double *acc)
{
    double tau[2], next[11];
    for (int k = 0; k < n; k++) {
        const double *x = &xs[10 * k];
        const casadi_real *arg[9] = {
            x, x + 2, x + 4, x + 6, x + 8, p->casadi95_est, p->casadi95_est + 3, p->casadi95_est + 7, &dt,
        };
        casadi_real *res[4] = {tau, next, next + 3, next + 7};
        casadi95_step(arg, res, 0, 0, 0);
        memcpy(p->casadi95_est, next, sizeof next);
        acc[0] += tau[0];
        acc[1] += tau[1];
    }
}

/* The estimates of each, in the specs' order (as the hand-written reference's). */
void PEERS(estimates)(const PEERS(state) *p, double *c53, double *casadi53, double *c95, double *casadi95)
{
    c53[0] = p->shaft.fv_hat;
    c53[1] = p->shaft.stribeck_alpha_hat;
    c53[2] = p->shaft.stribeck_theta_hat;
    memcpy(casadi53, p->casadi53_est, sizeof p->casadi53_est);
    const double arm_est[11] = {
        p->arm.a1_hat, p->arm.a2_hat, p->arm.a3_hat, p->arm.fc1_hat, p->arm.fv1_hat, p->arm.fc2_hat,
        p->arm.fv2_hat, p->arm.beta1_1_hat, p->arm.beta1_2_hat, p->arm.beta2_1_hat, p->arm.beta2_2_hat,
    };
    memcpy(c95, arm_est, sizeof arm_est);
    memcpy(casadi95, p->casadi95_est, sizeof p->casadi95_est);
}
