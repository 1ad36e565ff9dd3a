/*
 * Reference loop for bench/bench_sim.py: the kinematic go-to-point (cartesian) law on Euler
 * unicycles, nothing recorded. It is the practical ceiling the simulator is measured against.
 *
 *   e     = wrap(atan2(gy - y, gx - x) - theta)      wrapped to (-pi, pi]
 *   v     = k_s d cos(e),  omega = k_theta e         (eqs 4.23, 4.27)
 *   d <= singular_radius:  v = omega = 0              at rest, as the package's law (eqs
 *                                                    4.28-4.29 would drive on at v = k_s d)
 *   x += v dt cos(theta), y += v dt sin(theta), theta += omega dt
 *
 * Usage: c_loop N_ROBOTS N_STEPS REPEATS K_S K_THETA GX GY DT SINGULAR_RADIUS X0 Y0 TH0
 * Robot i starts at (X0 + 0.001 i, Y0 - 0.0005 i, TH0 + 0.0001 i) (matched by the benchmark).
 * Prints key=value lines: the best wall time (CLOCK_MONOTONIC) and the best CPU time
 * (CLOCK_PROCESS_CPUTIME_ID) of REPEATS runs, steps per second by each (robot-steps for
 * N_ROBOTS > 1), and robot 0's final pose with 17 significant digits.
 */
#define _POSIX_C_SOURCE 199309L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

static const double PI = 3.141592653589793;
static const double TWO_PI = 6.283185307179586; /* 2 * PI, as angles._TWO_PI */

static double wrap_angle(double a) {
    double w = a - TWO_PI * floor((a + PI) / TWO_PI);
    if (w <= -PI) {
        w += TWO_PI;
    }
    return w;
}

static double clock_s(clockid_t clock) {
    struct timespec ts;
    clock_gettime(clock, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int main(int argc, char **argv) {
    if (argc != 13) {
        fprintf(stderr, "usage: %s N_ROBOTS N_STEPS REPEATS K_S K_THETA GX GY DT SINGULAR_RADIUS "
                        "X0 Y0 TH0\n", argv[0]);
        return 2;
    }
    long n_robots = atol(argv[1]);
    long n_steps = atol(argv[2]);
    int repeats = atoi(argv[3]);
    double k_s = atof(argv[4]), k_theta = atof(argv[5]);
    double gx = atof(argv[6]), gy = atof(argv[7]);
    double dt = atof(argv[8]), r_sing = atof(argv[9]);
    double x0 = atof(argv[10]), y0 = atof(argv[11]), th0 = atof(argv[12]);
    if (n_robots < 1 || n_steps < 1 || repeats < 1) {
        fprintf(stderr, "N_ROBOTS, N_STEPS and REPEATS must be >= 1\n");
        return 2;
    }
    double *pose = malloc(sizeof(double) * 3 * (size_t)n_robots);
    if (pose == NULL) {
        return 1;
    }
    double best = INFINITY, best_cpu = INFINITY;
    for (int rep = 0; rep < repeats; ++rep) {
        for (long i = 0; i < n_robots; ++i) {
            pose[3 * i] = x0 + 0.001 * (double)i;
            pose[3 * i + 1] = y0 - 0.0005 * (double)i;
            pose[3 * i + 2] = th0 + 0.0001 * (double)i;
        }
        double t0 = clock_s(CLOCK_MONOTONIC), c0 = clock_s(CLOCK_PROCESS_CPUTIME_ID);
        for (long i = 0; i < n_robots; ++i) {
            double x = pose[3 * i], y = pose[3 * i + 1], th = pose[3 * i + 2];
            for (long k = 0; k < n_steps; ++k) {
                double ex = gx - x, ey = gy - y;
                double d = sqrt(ex * ex + ey * ey);
                double v, om;
                if (d <= r_sing) {
                    v = 0.0;
                    om = 0.0;
                } else {
                    double e = wrap_angle(atan2(ey, ex) - th);
                    v = k_s * d * cos(e);
                    om = k_theta * e;
                }
                x = x + v * dt * cos(th);
                y = y + v * dt * sin(th);
                th = th + om * dt;
            }
            pose[3 * i] = x;
            pose[3 * i + 1] = y;
            pose[3 * i + 2] = th;
        }
        double elapsed = clock_s(CLOCK_MONOTONIC) - t0;
        double cpu = clock_s(CLOCK_PROCESS_CPUTIME_ID) - c0;
        if (elapsed < best) {
            best = elapsed;
        }
        if (cpu < best_cpu) {
            best_cpu = cpu;
        }
    }
    double steps = (double)n_robots * (double)n_steps;
    printf("seconds=%.9g\n", best);
    printf("steps_per_s=%.9g\n", steps / best);
    printf("cpu_seconds=%.9g\n", best_cpu);
    printf("cpu_steps_per_s=%.9g\n", steps / best_cpu);
    printf("x=%.17g\ny=%.17g\ntheta=%.17g\n", pose[0], pose[1], pose[2]);
    free(pose);
    return 0;
}
