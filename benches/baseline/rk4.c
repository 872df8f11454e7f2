/* benches/baseline/rk4.c: a plain C RK4 loop of the exact Lagrange equations (the 2x2
 * mass-matrix form of docs/model.md, divided by m), state only, for the baseline script.
 * Usage: rk4 g l h m J a b w y0 y1 y2 y3 steps dt repeats
 * Prints the best time per step in ns and the final state, to compare with solidpend's RK4. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

static double g, l, h, m, J, a, b, w;

static void rhs(double t, const double y[4], double out[4]) {
    double st = sin(y[0]), ct = cos(y[0]), sp = sin(y[1]), cp = cos(y[1]);
    double s = sin(y[0] - y[1]), c = cos(y[0] - y[1]);
    double swt = sin(w * t), cwt = cos(w * t), w2 = w * w, lh = l * h;
    double f1 = -s * y[3] * y[3] * lh + (ct * a * swt - st * b * cwt) * l * w2 - st * g * l;
    double f2 = s * y[2] * y[2] * lh + (cp * a * swt - sp * b * cwt) * h * w2 - sp * g * h;
    double m11 = l * l, m22 = h * h + J / m, m12 = c * lh;
    double det = m11 * m22 - m12 * m12;
    out[0] = y[2];
    out[1] = y[3];
    out[2] = (f1 * m22 - m12 * f2) / det;
    out[3] = (f2 * m11 - m12 * f1) / det;
}

static void step(double t, double y[4], double dt) {
    double k1[4], k2[4], k3[4], k4[4], tmp[4];
    int i;
    rhs(t, y, k1);
    for (i = 0; i < 4; i++) tmp[i] = y[i] + 0.5 * dt * k1[i];
    rhs(t + 0.5 * dt, tmp, k2);
    for (i = 0; i < 4; i++) tmp[i] = y[i] + 0.5 * dt * k2[i];
    rhs(t + 0.5 * dt, tmp, k3);
    for (i = 0; i < 4; i++) tmp[i] = y[i] + dt * k3[i];
    rhs(t + dt, tmp, k4);
    for (i = 0; i < 4; i++) y[i] += dt / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
}

int main(int argc, char **argv) {
    if (argc != 16) {
        fprintf(stderr, "usage: rk4 g l h m J a b w y0 y1 y2 y3 steps dt repeats\n");
        return 2;
    }
    g = atof(argv[1]); l = atof(argv[2]); h = atof(argv[3]); m = atof(argv[4]);
    J = atof(argv[5]); a = atof(argv[6]); b = atof(argv[7]); w = atof(argv[8]);
    long steps = atol(argv[13]);
    double dt = atof(argv[14]);
    int repeats = atoi(argv[15]);
    double best = 1e300, y[4];
    for (int r = 0; r < repeats; r++) {
        for (int i = 0; i < 4; i++) y[i] = atof(argv[9 + i]);
        struct timespec t0, t1;
        clock_gettime(CLOCK_MONOTONIC, &t0);
        double t = 0.0;
        for (long k = 0; k < steps; k++) {
            step(t, y, dt);
            t += dt;
        }
        clock_gettime(CLOCK_MONOTONIC, &t1);
        double s = (t1.tv_sec - t0.tv_sec) + 1e-9 * (t1.tv_nsec - t0.tv_nsec);
        if (s < best) best = s;
    }
    printf("{\"ns_per_step\": %.6g, \"y_end\": [%.17g, %.17g, %.17g, %.17g]}\n",
           best / steps * 1e9, y[0], y[1], y[2], y[3]);
    return 0;
}
