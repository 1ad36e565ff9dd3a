/*
 * Reference sensing for bench/bench_sensing.py: the ultrasonic-type range beams of
 * diffdrive's compiled sensing (sim/sensing.py, sensor type 2), written as plain C on the
 * same world layout (world/world.py: segments, solid circles, polygons, bounds and the
 * uniform grid) and the same steps:
 *
 *   for each sensor row: mount -> beam origin; "inside an obstacle or out of bounds?" once;
 *   each of its rays walks the grid cells it crosses, in order, testing the items listed
 *   there, and stops at the first cell whose far edge lies beyond the best hit;
 *   noise = noise_std * Box-Muller(SplitMix64(key, c_i), SplitMix64(key, c_i + 1)), dropout
 *   drawn at c_i + 2, with c_i = counter + 4 i for i < 32 and (counter << 20) + 4 (i - 32)
 *   after; range and flag as the Python docs give them.
 *
 * Built by the benchmark as a shared library (gcc -O2 -shared -fPIC) and called through
 * ctypes; each entry point times its own loop with clock_gettime, so the call costs nothing.
 */
#define _POSIX_C_SOURCE 199309L
#include <math.h>
#include <stdint.h>
#include <time.h>

static const double PI = 3.141592653589793;
static const double PARALLEL_TOL = 1e-12;

typedef struct {
    const double *segments;     /* (S, 4) */
    int64_t n_segments;
    const double *circles;      /* (C, 3) */
    int64_t n_circles;
    const double *poly_vertices; /* (V, 2) */
    const int64_t *poly_offsets; /* (P + 1) */
    const double *poly_bboxes;  /* (P, 4) */
    int64_t n_polygons;
    const double *bounds;       /* (4) */
    const double *grid;         /* x0, y0, cell */
    const int64_t *grid_shape;  /* nx, ny */
    const int64_t *cell_start;  /* (nx ny + 1) */
    const int64_t *cell_items;  /* (M) */
    int64_t n_cell_items;
} world_t;

static double now_s(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int point_in_polygon(double x, double y, const double *v, int64_t start, int64_t stop) {
    int inside = 0;
    int64_t j = stop - 1;
    for (int64_t i = start; i < stop; i++) {
        double xi = v[2 * i], yi = v[2 * i + 1], xj = v[2 * j], yj = v[2 * j + 1];
        if ((yi > y) != (yj > y)) {
            double xc = xi + (y - yi) * (xj - xi) / (yj - yi);
            if (x < xc) {
                inside = !inside;
            }
        }
        j = i;
    }
    return inside;
}

static int inside(const world_t *w, double x, double y) {
    const double *b = w->bounds;
    if (x < b[0] || x > b[2] || y < b[1] || y > b[3]) {
        return 1;
    }
    for (int64_t k = 0; k < w->n_polygons; k++) {
        const double *bb = w->poly_bboxes + 4 * k;
        if (bb[0] <= x && x <= bb[2] && bb[1] <= y && y <= bb[3] &&
            point_in_polygon(x, y, w->poly_vertices, w->poly_offsets[k], w->poly_offsets[k + 1])) {
            return 1;
        }
    }
    return 0;
}

static double ray_segment(double ox, double oy, double dx, double dy, const double *s) {
    double ex = s[2] - s[0], ey = s[3] - s[1];
    double wx = s[0] - ox, wy = s[1] - oy;
    double denom = dx * ey - dy * ex;
    double elen = hypot(ex, ey);
    if (fabs(denom) > PARALLEL_TOL * elen) {
        double t = (wx * ey - wy * ex) / denom;
        double u = (wx * dy - wy * dx) / denom;
        return (t >= 0.0 && u >= 0.0 && u <= 1.0) ? t : INFINITY;
    }
    if (fabs(wx * dy - wy * dx) > PARALLEL_TOL * fmax(elen, hypot(wx, wy))) {
        return INFINITY;
    }
    double ta = wx * dx + wy * dy;
    double tb = (s[2] - ox) * dx + (s[3] - oy) * dy;
    double lo = fmin(ta, tb), hi = fmax(ta, tb);
    if (hi < 0.0) {
        return INFINITY;
    }
    return lo <= 0.0 ? 0.0 : lo;
}

static double ray_circle(double ox, double oy, double dx, double dy, const double *c) {
    double qx = ox - c[0], qy = oy - c[1];
    double cc = qx * qx + qy * qy - c[2] * c[2];
    if (cc <= 0.0) {
        return 0.0;
    }
    double b = qx * dx + qy * dy;
    if (b >= 0.0) {
        return INFINITY;
    }
    double disc = b * b - cc;
    return disc < 0.0 ? INFINITY : -b - sqrt(disc);
}

/* First hit along the ray from a point already known to be in free space. */
static double ray_walk(const world_t *w, double x, double y, double angle, double max_range) {
    if (w->n_cell_items == 0) {
        return INFINITY;
    }
    double dx = cos(angle), dy = sin(angle);
    double x0 = w->grid[0], y0 = w->grid[1], cell = w->grid[2];
    int64_t nx = w->grid_shape[0], ny = w->grid_shape[1];
    double x1 = x0 + nx * cell, y1 = y0 + ny * cell;
    double t_in = 0.0, t_out = max_range;
    if (dx == 0.0) {
        if (x < x0 || x > x1) {
            return INFINITY;
        }
    } else {
        double ta = (x0 - x) / dx, tb = (x1 - x) / dx;
        t_in = fmax(t_in, fmin(ta, tb));
        t_out = fmin(t_out, fmax(ta, tb));
    }
    if (dy == 0.0) {
        if (y < y0 || y > y1) {
            return INFINITY;
        }
    } else {
        double ta = (y0 - y) / dy, tb = (y1 - y) / dy;
        t_in = fmax(t_in, fmin(ta, tb));
        t_out = fmin(t_out, fmax(ta, tb));
    }
    if (t_in > t_out) {
        return INFINITY;
    }
    double sx = x + t_in * dx, sy = y + t_in * dy;
    int64_t i = (int64_t)floor((sx - x0) / cell), j = (int64_t)floor((sy - y0) / cell);
    i = i < 0 ? 0 : (i > nx - 1 ? nx - 1 : i);
    j = j < 0 ? 0 : (j > ny - 1 ? ny - 1 : j);
    int64_t step_i = dx > 0.0 ? 1 : -1, step_j = dy > 0.0 ? 1 : -1;
    double t_x = dx > 0.0 ? (x0 + (i + 1) * cell - x) / dx
                 : dx < 0.0 ? (x0 + i * cell - x) / dx : INFINITY;
    double t_y = dy > 0.0 ? (y0 + (j + 1) * cell - y) / dy
                 : dy < 0.0 ? (y0 + j * cell - y) / dy : INFINITY;
    double dt_x = dx != 0.0 ? cell / fabs(dx) : INFINITY;
    double dt_y = dy != 0.0 ? cell / fabs(dy) : INFINITY;
    double best = INFINITY;
    for (;;) {
        int64_t c = j * nx + i;
        for (int64_t m = w->cell_start[c]; m < w->cell_start[c + 1]; m++) {
            int64_t k = w->cell_items[m];
            double t = k < w->n_segments
                           ? ray_segment(x, y, dx, dy, w->segments + 4 * k)
                           : ray_circle(x, y, dx, dy, w->circles + 3 * (k - w->n_segments));
            if (t < best) {
                best = t;
            }
        }
        double t_exit = fmin(t_x, t_y);
        if (best <= t_exit || t_exit > t_out) {
            break;
        }
        if (t_x < t_y) {
            i += step_i;
            t_x += dt_x;
            if (i < 0 || i >= nx) {
                break;
            }
        } else {
            j += step_j;
            t_y += dt_y;
            if (j < 0 || j >= ny) {
                break;
            }
        }
    }
    return best <= max_range ? best : INFINITY;
}

static double uniform(uint64_t key, int64_t counter) {
    uint64_t z = key + (uint64_t)counter * 0x9E3779B97F4A7C15ULL;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    z = z ^ (z >> 31);
    return (double)(z >> 11) * (1.0 / 9007199254740992.0);
}

/* Readings of every (ultrasonic-type) row into obs[1 + 5 i ...], obs[0] = n. */
static void sense(const world_t *w, const double *sensors, int64_t n, double x, double y,
                  double theta, uint64_t key, int64_t counter, double *obs) {
    obs[0] = (double)n;
    double c = cos(theta), s = sin(theta);
    for (int64_t i = 0; i < n; i++) {
        const double *row = sensors + 12 * i;
        double mx = row[1], my = row[2], mth = row[3];
        double ox = x + c * mx - s * my, oy = y + s * mx + c * my;
        double half = row[7], far = 2.0 * row[5] + 1.0;
        int64_t rays = (int64_t)row[8];
        double d = 0.0;
        if (!inside(w, ox, oy)) {
            d = INFINITY;
            for (int64_t j = 0; j < rays; j++) {
                double off = rays == 1 ? 0.0 : -half + 2.0 * half * j / (rays - 1);
                double t = ray_walk(w, ox, oy, theta + mth + off, far);
                if (t < d) {
                    d = t;
                }
            }
        }
        /* readings from 32 on draw above every other counter of the run (sim/sensing.py) */
        int64_t nc = i < 32 ? counter + 4 * i : (int64_t)((uint64_t)counter << 20) + 4 * (i - 32);
        double u1 = uniform(key, nc), u2 = uniform(key, nc + 1);
        double noise = row[6] * (sqrt(-2.0 * log(1.0 - u1)) * cos(2.0 * PI * u2));
        double r = INFINITY, flag = 2.0;
        int dropped = row[9] > 0.0 && uniform(key, nc + 2) < row[9];
        if (!dropped && d <= row[5]) {
            if (d < row[4]) {
                r = row[4];
                flag = 1.0;
            } else {
                r = fmax(row[4], d + noise);
                flag = 0.0;
            }
        }
        double *o = obs + 1 + 5 * i;
        o[0] = r;
        o[1] = mth;
        o[2] = mx;
        o[3] = my;
        o[4] = flag;
    }
}

/* Sense at each of n_poses poses (x, y, theta rows), `repeats` times; obs holds the last
 * pose's readings. Returns the best wall time [s] of one pass over the poses. */
double c_sense_poses(const world_t *w, const double *sensors, int64_t n_sensors,
                     const double *poses, int64_t n_poses, uint64_t key, int64_t counter,
                     double *obs, int64_t repeats, double *checksum) {
    double best = INFINITY, acc = 0.0;
    for (int64_t r = 0; r < repeats; r++) {
        double t0 = now_s();
        for (int64_t k = 0; k < n_poses; k++) {
            const double *p = poses + 3 * k;
            sense(w, sensors, n_sensors, p[0], p[1], p[2], key, counter + 128 * k, obs);
            acc += obs[1];
        }
        double t = now_s() - t0;
        best = t < best ? t : best;
    }
    *checksum = acc;
    return best;
}

/* The bare world query: a ray cast per (x, y, angle) row, the inside test included, into
 * out[]. Returns the best wall time [s] of one pass. */
double c_raycast_many(const world_t *w, const double *rays, int64_t n, double max_range,
                      double *out, int64_t repeats) {
    double best = INFINITY;
    for (int64_t r = 0; r < repeats; r++) {
        double t0 = now_s();
        for (int64_t k = 0; k < n; k++) {
            const double *q = rays + 3 * k;
            out[k] = inside(w, q[0], q[1]) ? 0.0 : ray_walk(w, q[0], q[1], q[2], max_range);
        }
        double t = now_s() - t0;
        best = t < best ? t : best;
    }
    return best;
}
