/* The C implementations alone, timed by the clock: each runs 20 x 256 samples in turn, 200 times
 * a round, five rounds; each round prints the fastest time of each, ns per step, and the ratios
 * to CasADi. For builds the crate cannot make (link-time optimisation), from generated/peers:
 *
 *     gcc -std=c99 -O3 -flto -I../c -Icasadi drive.c src/loops.c ../c/arm2_95.c \
 *         ../c/stribeck_53.c casadi/casadi_95.c casadi/casadi_53.c -lm -o drive && ./drive
 *
 * The samples are those of src/lib.rs (shaft_states, arm_states). */
#define _POSIX_C_SOURCE 199309L
#include <math.h>
#include <stdio.h>
#include <time.h>

typedef struct Peers Peers;
Peers *peers_new(void);
double peers_c53_run(Peers *p, const double *xs, int n, double dt);
double peers_casadi53_run(Peers *p, const double *xs, int n, double dt);
void peers_c95_run(Peers *p, const double *xs, int n, double dt, double *acc);
void peers_casadi95_run(Peers *p, const double *xs, int n, double dt, double *acc);

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

int main(void)
{
    static double arm[2560], shaft[512];
    for (int k = 0; k < 256; k++) {
        double t = k * 0.05, s = sin(t), c = cos(1.3 * t);
        double x[10] = {0.5 * s, 0.7 * c, 0.3 * s, -0.2 * c, 0.51 * s,
                        0.69 * c, 0.31 * s, -0.21 * c, 0.2 * s, 0.1 * c};
        for (int i = 0; i < 10; i++) {
            arm[10 * k + i] = x[i];
        }
        shaft[2 * k] = 1.5 * s;
        shaft[2 * k + 1] = 0.2 * cos(0.7 * t);
    }
    Peers *p = peers_new();
    if (!p) {
        return 1;
    }
    double acc[2] = {0, 0}, sum = 0;
    for (int round = 0; round < 5; round++) {
        double best[4] = {1e9, 1e9, 1e9, 1e9};
        for (int rep = 0; rep < 200; rep++) {
            for (int w = 0; w < 4; w++) {
                double t0 = now();
                for (int r = 0; r < 20; r++) {
                    switch (w) {
                    case 0: peers_c95_run(p, arm, 256, 1e-5, acc); break;
                    case 1: peers_casadi95_run(p, arm, 256, 1e-5, acc); break;
                    case 2: sum += peers_c53_run(p, shaft, 256, 1e-5); break;
                    default: sum += peers_casadi53_run(p, shaft, 256, 1e-5); break;
                    }
                }
                double ns = (now() - t0) / (20 * 256) * 1e9;
                if (ns < best[w]) {
                    best[w] = ns;
                }
            }
        }
        printf("(95) emitted C %.2f, CasADi %.2f (%.2fx)   (53) emitted C %.2f, CasADi %.2f (%.2fx)\n",
               best[0], best[1], best[0] / best[1], best[2], best[3], best[2] / best[3]);
    }
    /* The sums, so the work is not optimised away. */
    printf("checksum %g %g %g\n", acc[0], acc[1], sum);
    return 0;
}
