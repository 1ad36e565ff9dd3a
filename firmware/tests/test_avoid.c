/* The avoidance behaviours' C units: hand-worked cases, one per code path, and the golden
 * vectors (sequences of closed-loop samples from the Python behaviours). */
#include "ddc.h"
#include "ddc_test.h"
#include "tests.h"
#include "vectors/ddc_vectors.h"

#define TOL 1e-6

static ddc_reading_t reading(float range, float angle, float mx, float my, uint8_t flag)
{
    ddc_reading_t r;
    r.range = range;
    r.angle = angle;
    r.mount_x = mx;
    r.mount_y = my;
    r.flag = flag;
    return r;
}

static ddc_avoid_limits_t open_limits(void)
{
    ddc_avoid_limits_t l;
    l.v_max = INFINITY;
    l.omega_max = INFINITY;
    l.stop_radius = 0.0f;
    l.guard_distance = 0.0f;
    l.guard_gain = 1.0f;
    return l;
}

static ddc_cartesian_config_t goal_block(float k_s, float k_theta)
{
    ddc_cartesian_config_t c;
    c.k_s = k_s;
    c.k_theta = k_theta;
    c.v_max = INFINITY;
    c.omega_max = INFINITY;
    c.stop_radius = 0.0f;
    c.singular_radius = 1e-3f;
    return c;
}

void test_reading_points(void)
{
    /* robot at (1, 2) facing +y; sensor mounted 0.1 m ahead, looking 90 deg left (-x) */
    ddc_pose_t pose = {1.0f, 2.0f, 0.5f * DDC_PI};
    ddc_reading_t r[3];
    ddc_point_t p;
    float d;
    r[0] = reading(0.3f, 0.5f * DDC_PI, 0.1f, 0.0f, DDC_READING_VALID);
    CHECK(ddc_reading_point(&r[0], &pose, &p) == 1);
    CHECK_CLOSE(p.x, 0.7, 1e-6, 0.0); /* 0.3 m to -x */
    CHECK_CLOSE(p.y, 2.1, 1e-6, 0.0); /* from the mount 0.1 m ahead */
    /* too close: the point is the sensor itself */
    r[1] = reading(0.2f, 0.0f, 0.1f, 0.0f, DDC_READING_TOO_CLOSE);
    CHECK(ddc_reading_point(&r[1], &pose, &p) == 1);
    CHECK_CLOSE(p.x, 1.0, 1e-6, 0.0);
    CHECK_CLOSE(p.y, 2.1, 1e-6, 0.0);
    /* nothing seen: by flag or by an infinite range */
    r[2] = reading(0.5f, 0.0f, 0.0f, 0.0f, DDC_READING_NONE);
    CHECK(ddc_reading_point(&r[2], &pose, &p) == 0);
    r[2] = reading(INFINITY, 0.0f, 0.0f, 0.0f, DDC_READING_VALID);
    CHECK(ddc_reading_point(&r[2], &pose, &p) == 0);
    /* the nearest of the three is the too-close one, 0.1 m from the centre */
    CHECK(ddc_avoid_nearest(r, 3, &pose, &p, &d) == 1);
    CHECK_CLOSE(d, 0.1, 1e-6, 0.0);
    CHECK_CLOSE(p.y, 2.1, 1e-6, 0.0);
    CHECK(ddc_avoid_nearest(&r[2], 1, &pose, &p, &d) == 0);
    CHECK(isinf(d) && p.x == 0.0f && p.y == 0.0f);
    CHECK(ddc_avoid_nearest(r, 0, &pose, &p, &d) == 0);
}

void test_avoid_guard_and_limits(void)
{
    ddc_avoid_limits_t l = open_limits();
    ddc_pose_t pose = {0.0f, 0.0f, 0.0f};
    ddc_reading_t r[2];
    ddc_twist_t cmd;
    r[0] = reading(0.2f, 0.0f, 0.0f, 0.0f, DDC_READING_VALID);          /* dead ahead */
    r[1] = reading(0.1f, DDC_PI / 3.0f, 0.0f, 0.0f, DDC_READING_VALID); /* 60 deg left */
    /* guard off: unchanged */
    CHECK_CLOSE(ddc_avoid_guard_speed(&l, r, 2, &pose, 0.3f), 0.3, TOL, 0.0);
    /* guard 0.075 m, gain 2: ahead allows 2 (0.2 - 0.075) = 0.25; at 60 deg the approach
     * 0.5 v may be 2 (0.1 - 0.075) = 0.05, so v <= 0.1 */
    l.guard_distance = 0.075f;
    l.guard_gain = 2.0f;
    CHECK_CLOSE(ddc_avoid_guard_speed(&l, r, 1, &pose, 0.3f), 0.25, 1e-6, 0.0);
    CHECK_CLOSE(ddc_avoid_guard_speed(&l, r, 2, &pose, 0.3f), 0.1, 1e-6, 0.0);
    /* reversing away from points ahead is not limited */
    CHECK_CLOSE(ddc_avoid_guard_speed(&l, r, 2, &pose, -0.3f), -0.3, TOL, 0.0);
    /* inside the guard distance: no approach at all */
    r[0].range = 0.05f;
    CHECK_CLOSE(ddc_avoid_guard_speed(&l, r, 1, &pose, 0.3f), 0.0, TOL, 0.0);
    /* a point on the centre has no bearing: skipped */
    r[0] = reading(0.3f, 0.0f, 0.0f, 0.0f, DDC_READING_TOO_CLOSE);
    CHECK_CLOSE(ddc_avoid_guard_speed(&l, r, 1, &pose, 0.3f), 0.3, TOL, 0.0);
    /* limits: clamp, and zero inside the stop radius */
    l = open_limits();
    l.v_max = 0.1f;
    l.omega_max = 1.0f;
    l.stop_radius = 0.04f;
    ddc_avoid_finish(&l, r, 0, &pose, 0.5f, -3.0f, 0.5f, &cmd);
    CHECK_CLOSE(cmd.v, 0.1, TOL, 0.0);
    CHECK_CLOSE(cmd.omega, -1.0, TOL, 0.0);
    ddc_avoid_finish(&l, r, 0, &pose, 0.5f, -3.0f, 0.04f, &cmd);
    CHECK(cmd.v == 0.0f && cmd.omega == 0.0f);
}

void test_avoid_hold_turn(void)
{
    int8_t turn = 0;
    /* band 0.35: |e| > pi - 0.35 = 2.79 is inside; entering takes the given sense */
    CHECK_CLOSE(ddc_avoid_hold_turn(3.0f, 0.35f, -1, &turn), -3.0, TOL, 0.0);
    CHECK(turn == -1);
    /* kept while inside, whatever the sign of e */
    CHECK_CLOSE(ddc_avoid_hold_turn(3.1f, 0.35f, 1, &turn), -3.1, TOL, 0.0);
    CHECK_CLOSE(ddc_avoid_hold_turn(-3.1f, 0.35f, 1, &turn), -3.1, TOL, 0.0);
    CHECK(turn == -1);
    /* outside: e itself, and the sense is forgotten */
    CHECK_CLOSE(ddc_avoid_hold_turn(2.5f, 0.35f, 1, &turn), 2.5, TOL, 0.0);
    CHECK(turn == 0);
    CHECK_CLOSE(ddc_avoid_hold_turn(-3.0f, 0.35f, 1, &turn), 3.0, TOL, 0.0);
    CHECK(turn == 1);
    /* band 0: off, even head-on */
    turn = 0;
    CHECK(ddc_avoid_hold_turn(DDC_PI, 0.0f, -1, &turn) == DDC_PI);
    CHECK(ddc_avoid_hold_turn(-DDC_PI, 0.0f, 1, &turn) == -DDC_PI);
    CHECK(turn == 0);
}

static ddc_switching_config_t switching_config(void)
{
    ddc_switching_config_t cfg;
    cfg.limits = open_limits();
    cfg.limits.v_max = 0.1f;
    cfg.goal_law = goal_block(0.3f, 1.0f);
    cfg.k_o = 0.5f;
    cfg.k_theta_o = 1.0f;
    cfg.d_avoid = 0.12f;
    cfg.d_clear = 0.15f;
    cfg.hold_band = 0.0f;
    return cfg;
}

void test_switching_modes(void)
{
    ddc_switching_config_t cfg = switching_config();
    ddc_switching_t st;
    ddc_pose_t pose = {0.0f, 0.0f, 0.0f};
    ddc_point_t goal = {1.0f, 0.0f};
    ddc_reading_t r = reading(0.5f, 0.5f * DDC_PI, 0.0f, 0.0f, DDC_READING_VALID);
    ddc_twist_t cmd;
    ddc_switching_reset(&st);
    /* an obstacle 0.5 m to the left: go to goal, v = k_s d = 0.3, capped at 0.1 */
    CHECK(ddc_switching_step(&cfg, &st, &pose, &goal, &r, 1, &cmd) == DDC_SWITCHING_GO_TO_GOAL);
    CHECK_CLOSE(cmd.v, 0.1, TOL, 0.0);
    CHECK_CLOSE(cmd.omega, 0.0, TOL, 0.0);
    /* 0.1 m to the left: avoid. Away heading -pi/2, e = -pi/2: v = 0.5 * 0.1 * cos e = 0,
     * omega = -pi/2 */
    r.range = 0.1f;
    CHECK(ddc_switching_step(&cfg, &st, &pose, &goal, &r, 1, &cmd) == DDC_SWITCHING_AVOID);
    CHECK_CLOSE(cmd.v, 0.0, 1e-6, 0.0);
    CHECK_CLOSE(cmd.omega, -0.5 * M_PI_D, 1e-6, 0.0);
    /* 0.13 m, behind-left at 135 deg: in the band, still avoiding; e = -pi/4,
     * v = 0.5 * 0.13 * cos(pi/4) */
    r.range = 0.13f;
    r.angle = 0.75f * DDC_PI;
    CHECK(ddc_switching_step(&cfg, &st, &pose, &goal, &r, 1, &cmd) == DDC_SWITCHING_AVOID);
    CHECK_CLOSE(cmd.v, 0.5 * 0.13 * cos(0.25 * M_PI_D), 1e-6, 0.0);
    CHECK_CLOSE(cmd.omega, -0.25 * M_PI_D, 1e-6, 0.0);
    /* 0.16 m: beyond d_clear, back to the goal */
    r.range = 0.16f;
    CHECK(ddc_switching_step(&cfg, &st, &pose, &goal, &r, 1, &cmd) == DDC_SWITCHING_GO_TO_GOAL);
    /* 0.13 m in go to goal: the band does not switch */
    r.range = 0.13f;
    CHECK(ddc_switching_step(&cfg, &st, &pose, &goal, &r, 1, &cmd) == DDC_SWITCHING_GO_TO_GOAL);
    /* at the goal: zero command, the mode is still tracked */
    pose.x = 1.0f;
    r.range = 0.05f;
    cfg.limits.stop_radius = 0.04f;
    CHECK(ddc_switching_step(&cfg, &st, &pose, &goal, &r, 1, &cmd) == DDC_SWITCHING_AVOID);
    CHECK(cmd.v == 0.0f && cmd.omega == 0.0f);
    ddc_switching_reset(&st);
    CHECK(st.mode == DDC_SWITCHING_GO_TO_GOAL);
}

void test_switching_too_close_and_none(void)
{
    ddc_switching_config_t cfg = switching_config();
    ddc_switching_t st;
    ddc_pose_t pose = {0.0f, 0.0f, 0.0f};
    ddc_point_t goal = {1.0f, 0.0f};
    /* too close, the sensor mounted 0.05 m ahead: the point is the sensor, d_o = 0.05 */
    ddc_reading_t r = reading(0.2f, 0.0f, 0.05f, 0.0f, DDC_READING_TOO_CLOSE);
    ddc_twist_t cmd;
    ddc_switching_reset(&st);
    CHECK(ddc_switching_step(&cfg, &st, &pose, &goal, &r, 1, &cmd) == DDC_SWITCHING_AVOID);
    CHECK_CLOSE(cmd.v, 0.0, TOL, 0.0); /* pointing at it: cos(pi) < 0 */
    CHECK_CLOSE(fabs((double)cmd.omega), M_PI_D, 1e-6, 0.0);
    /* nothing in range: infinitely far, so back to the goal at once */
    r.flag = DDC_READING_NONE;
    CHECK(ddc_switching_step(&cfg, &st, &pose, &goal, &r, 1, &cmd) == DDC_SWITCHING_GO_TO_GOAL);
    CHECK_CLOSE(cmd.v, 0.1, TOL, 0.0);
}

void test_switching_held_turn(void)
{
    ddc_switching_config_t cfg = switching_config();
    ddc_switching_t st;
    ddc_pose_t pose = {0.0f, 0.0f, 0.0f};
    ddc_point_t goal = {1.0f, 0.5f}; /* to the left of the heading */
    ddc_reading_t r = reading(0.1f, 0.0f, 0.0f, 0.0f, DDC_READING_VALID); /* dead ahead */
    ddc_twist_t cmd;
    cfg.hold_band = 0.35f;
    ddc_switching_reset(&st);
    /* head-on, |e| = pi: the turn goes to the goal's side, counter-clockwise; v = 0 */
    CHECK(ddc_switching_step(&cfg, &st, &pose, &goal, &r, 1, &cmd) == DDC_SWITCHING_AVOID);
    CHECK(st.turn == 1);
    CHECK_CLOSE(cmd.omega, M_PI_D, 1e-6, 0.0);
    CHECK_CLOSE(cmd.v, 0.0, TOL, 0.0);
    /* the point 0.05 rad to the left: e = -pi + 0.05 would turn clockwise; held */
    r.angle = 0.05f;
    CHECK(ddc_switching_step(&cfg, &st, &pose, &goal, &r, 1, &cmd) == DDC_SWITCHING_AVOID);
    CHECK_CLOSE(cmd.omega, M_PI_D - 0.05, 1e-6, 0.0);
    /* the goal moves to the right: the sense taken on entry is kept */
    goal.y = -0.5f;
    CHECK(ddc_switching_step(&cfg, &st, &pose, &goal, &r, 1, &cmd) == DDC_SWITCHING_AVOID);
    CHECK(st.turn == 1);
    /* 0.5 rad to the left: out of the band, the plain law, and the sense is forgotten */
    r.angle = 0.5f;
    CHECK(ddc_switching_step(&cfg, &st, &pose, &goal, &r, 1, &cmd) == DDC_SWITCHING_AVOID);
    CHECK(st.turn == 0);
    CHECK_CLOSE(cmd.omega, -(M_PI_D - 0.5), 1e-6, 0.0);
    /* head-on again, the goal now on the right: clockwise */
    r.angle = 0.0f;
    CHECK(ddc_switching_step(&cfg, &st, &pose, &goal, &r, 1, &cmd) == DDC_SWITCHING_AVOID);
    CHECK(st.turn == -1);
    CHECK_CLOSE(cmd.omega, -M_PI_D, 1e-6, 0.0);
    /* back to the goal: forgotten */
    r.range = 0.2f;
    CHECK(ddc_switching_step(&cfg, &st, &pose, &goal, &r, 1, &cmd) == DDC_SWITCHING_GO_TO_GOAL);
    CHECK(st.turn == 0);
    /* band 0 (the thesis law): nothing is held */
    cfg.hold_band = 0.0f;
    r.range = 0.1f;
    CHECK(ddc_switching_step(&cfg, &st, &pose, &goal, &r, 1, &cmd) == DDC_SWITCHING_AVOID);
    CHECK(st.turn == 0);
    CHECK_CLOSE(fabs((double)cmd.omega), M_PI_D, 1e-6, 0.0);
}

static ddc_boundary_config_t boundary_config(void)
{
    ddc_boundary_config_t cfg;
    cfg.limits = open_limits();
    cfg.goal_law = goal_block(0.3f, 1.0f);
    cfg.k_o = 0.5f;
    cfg.k_theta_o = 3.0f;
    cfg.d_avoid = 0.09f;
    cfg.d_follow = 0.15f;
    cfg.k_d = 10.0f;
    cfg.progress = 0.01f;
    cfg.mline_tolerance = 0.0f;
    cfg.hold_band = 0.0f;
    cfg.direction = DDC_BOUNDARY_AUTO;
    return cfg;
}

void test_boundary_follow_and_leave(void)
{
    ddc_boundary_config_t cfg = boundary_config();
    ddc_boundary_t st;
    /* goal 1 m along +x; a point 0.12 m ahead and slightly right blocks it */
    ddc_pose_t pose = {0.0f, 0.0f, 0.0f};
    ddc_point_t goal = {1.0f, 0.0f};
    ddc_reading_t r = reading(0.12f, -0.1f, 0.0f, 0.0f, DDC_READING_VALID);
    ddc_twist_t cmd;
    double bao = -0.1 + M_PI_D;
    double e;
    ddc_boundary_reset(&st);
    CHECK(ddc_boundary_step(&cfg, &st, &pose, &goal, &r, 1, &cmd) == DDC_BOUNDARY_FOLLOW);
    CHECK_CLOSE(st.d_tau, 1.0, 1e-6, 0.0);
    /* follow headings: ccw bao + pi/2 is pi/2 + 0.1 from the goal's bearing, cw bao - pi/2
     * is pi/2 - 0.1 from it: cw wins */
    CHECK(st.direction == -1);
    /* d_ref = 0.12, so delta = 0: e = wrap(bao - pi/2) = pi/2 - 0.1 */
    e = remainder(bao - 0.5 * M_PI_D, 2.0 * M_PI_D);
    CHECK_CLOSE(cmd.omega, 3.0 * e, 1e-5, 0.0);
    CHECK_CLOSE(cmd.v, 0.5 * 0.12 * (cos(e) > 0.0 ? cos(e) : 0.0), 1e-6, 0.0);
    /* closer than d_avoid: avoid (e = wrap(bao - theta)) */
    r.range = 0.08f;
    CHECK(ddc_boundary_step(&cfg, &st, &pose, &goal, &r, 1, &cmd) == DDC_BOUNDARY_AVOID);
    CHECK_CLOSE(cmd.omega, 3.0 * remainder(bao, 2.0 * M_PI_D), 1e-5, 0.0);
    CHECK(st.direction == -1); /* kept */
    /* beyond d_ref: back to follow */
    r.range = 0.125f;
    CHECK(ddc_boundary_step(&cfg, &st, &pose, &goal, &r, 1, &cmd) == DDC_BOUNDARY_FOLLOW);
    /* not closer than d_tau - progress: stays, though the way is clear (point behind) */
    r.angle = DDC_PI;
    pose.x = 0.005f;
    CHECK(ddc_boundary_step(&cfg, &st, &pose, &goal, &r, 1, &cmd) == DDC_BOUNDARY_FOLLOW);
    /* 2 cm closer and clear: leave */
    pose.x = 0.02f;
    CHECK(ddc_boundary_step(&cfg, &st, &pose, &goal, &r, 1, &cmd) == DDC_BOUNDARY_GO_TO_GOAL);
    /* closer but still blocked: stays in follow */
    pose.x = 0.0f;
    r.angle = 0.0f;
    CHECK(ddc_boundary_step(&cfg, &st, &pose, &goal, &r, 1, &cmd) == DDC_BOUNDARY_FOLLOW);
    pose.x = 0.5f;
    CHECK(ddc_boundary_step(&cfg, &st, &pose, &goal, &r, 1, &cmd) == DDC_BOUNDARY_FOLLOW);
    /* nothing seen: leave at once, from follow and from avoid */
    CHECK(ddc_boundary_step(&cfg, &st, &pose, &goal, &r, 0, &cmd) == DDC_BOUNDARY_GO_TO_GOAL);
    st.mode = DDC_BOUNDARY_AVOID;
    CHECK(ddc_boundary_step(&cfg, &st, &pose, &goal, &r, 0, &cmd) == DDC_BOUNDARY_GO_TO_GOAL);
    /* an obstacle behind does not block: go to goal keeps going */
    r.angle = DDC_PI;
    CHECK(ddc_boundary_step(&cfg, &st, &pose, &goal, &r, 1, &cmd) == DDC_BOUNDARY_GO_TO_GOAL);
}

void test_boundary_direction_fixed_and_bug2(void)
{
    ddc_boundary_config_t cfg = boundary_config();
    ddc_boundary_t st;
    ddc_pose_t pose = {0.0f, 0.0f, 0.0f};
    ddc_point_t goal = {1.0f, 0.0f};
    ddc_reading_t r = reading(0.12f, -0.1f, 0.0f, 0.0f, DDC_READING_VALID);
    ddc_twist_t cmd;
    /* auto would go clockwise here (test_boundary_follow_and_leave); a fixed one is kept */
    cfg.direction = DDC_BOUNDARY_CCW;
    ddc_boundary_reset(&st);
    CHECK(ddc_boundary_step(&cfg, &st, &pose, &goal, &r, 1, &cmd) == DDC_BOUNDARY_FOLLOW);
    CHECK(st.direction == 1);
    cfg.direction = DDC_BOUNDARY_CW;
    ddc_boundary_reset(&st);
    CHECK(ddc_boundary_step(&cfg, &st, &pose, &goal, &r, 1, &cmd) == DDC_BOUNDARY_FOLLOW);
    CHECK(st.direction == -1);
    /* Bug2: the start is the first pose; leaving needs the m-line (y = 0) within 2 cm */
    cfg.direction = DDC_BOUNDARY_AUTO;
    cfg.mline_tolerance = 0.02f;
    ddc_boundary_reset(&st);
    CHECK(ddc_boundary_step(&cfg, &st, &pose, &goal, &r, 1, &cmd) == DDC_BOUNDARY_FOLLOW);
    CHECK(st.has_start == 1 && st.start.x == 0.0f && st.start.y == 0.0f);
    r.angle = DDC_PI; /* clear */
    pose.x = 0.3f;
    pose.y = 0.1f; /* closer, clear, but 10 cm off the line */
    CHECK(ddc_boundary_step(&cfg, &st, &pose, &goal, &r, 1, &cmd) == DDC_BOUNDARY_FOLLOW);
    pose.y = 0.015f;
    CHECK(ddc_boundary_step(&cfg, &st, &pose, &goal, &r, 1, &cmd) == DDC_BOUNDARY_GO_TO_GOAL);
    CHECK(st.start.x == 0.0f); /* recorded once */
}

void test_boundary_held_turn(void)
{
    ddc_boundary_config_t cfg = boundary_config();
    ddc_boundary_t st;
    ddc_pose_t pose = {0.0f, 0.0f, 0.0f};
    ddc_point_t goal = {1.0f, 0.0f};
    ddc_reading_t r = reading(0.08f, 0.0f, 0.0f, 0.0f, DDC_READING_VALID); /* dead ahead */
    ddc_twist_t cmd;
    cfg.hold_band = 0.35f;
    cfg.direction = DDC_BOUNDARY_CW;
    ddc_boundary_reset(&st);
    /* closer than d_avoid, head-on: clockwise round the boundary (s = -1) turns left */
    CHECK(ddc_boundary_step(&cfg, &st, &pose, &goal, &r, 1, &cmd) == DDC_BOUNDARY_AVOID);
    CHECK(st.direction == -1 && st.turn == 1);
    CHECK_CLOSE(cmd.omega, 3.0 * M_PI_D, 1e-5, 0.0);
    CHECK_CLOSE(cmd.v, 0.0, TOL, 0.0);
    /* 0.05 rad to the left (e = -pi + 0.05): still left */
    r.angle = 0.05f;
    CHECK(ddc_boundary_step(&cfg, &st, &pose, &goal, &r, 1, &cmd) == DDC_BOUNDARY_AVOID);
    CHECK_CLOSE(cmd.omega, 3.0 * (M_PI_D - 0.05), 1e-5, 0.0);
    /* beyond d_ref: follow, and the held turn is forgotten */
    r.range = 0.125f;
    CHECK(ddc_boundary_step(&cfg, &st, &pose, &goal, &r, 1, &cmd) == DDC_BOUNDARY_FOLLOW);
    CHECK(st.turn == 0);
    /* counter-clockwise (s = +1): turns right */
    cfg.direction = DDC_BOUNDARY_CCW;
    ddc_boundary_reset(&st);
    r.range = 0.08f;
    r.angle = 0.0f;
    CHECK(ddc_boundary_step(&cfg, &st, &pose, &goal, &r, 1, &cmd) == DDC_BOUNDARY_AVOID);
    CHECK(st.direction == 1 && st.turn == -1);
    CHECK_CLOSE(cmd.omega, -3.0 * M_PI_D, 1e-5, 0.0);
    ddc_boundary_reset(&st);
    CHECK(st.turn == 0);
}

void test_switching_vectors(void)
{
    int i;
    ddc_switching_config_t cfg[DDC_VEC_SWITCHING_CONFIG_N];
    for (i = 0; i < DDC_VEC_SWITCHING_CONFIG_N; ++i) {
        /* field <- column lines generated from the layout the Python binding checks */
        ddc_vec_switching_config_fill(ddc_vec_switching_config[i], &cfg[i]);
    }
    for (i = 0; i < DDC_VEC_SWITCHING_N; ++i) {
        const double *r = ddc_vec_switching[i];
        ddc_reading_t readings[DDC_VEC_READINGS_MAX];
        ddc_pose_t pose;
        ddc_point_t goal;
        ddc_twist_t cmd;
        ddc_switching_t st;
        /* the row's inputs and state, read by column name (generated from the declarations) */
        uint8_t n = ddc_vec_switching_sample(r, &pose, &goal, readings);
        uint8_t mode;
        ddc_vec_switching_state_in(r, &st);
        mode = ddc_switching_step(&cfg[(int)r[DDC_VEC_SWITCHING_CONFIG_ROW]], &st, &pose, &goal,
                                  readings, n, &cmd);
        if (mode != (uint8_t)r[DDC_VEC_SWITCHING_MODE_OUT]
            || st.turn != (int8_t)r[DDC_VEC_SWITCHING_TURN_OUT]) {
            DDC_FAIL_AT("switching row %d: mode %u turn %d, expected %u %d", i, mode, st.turn,
                        (unsigned)r[DDC_VEC_SWITCHING_MODE_OUT],
                        (int)r[DDC_VEC_SWITCHING_TURN_OUT]);
        }
        CHECK(st.mode == mode);
        CHECK_CLOSE(cmd.v, r[DDC_VEC_SWITCHING_V], DDC_VEC_BEHAVIOUR_ATOL, DDC_VEC_BEHAVIOUR_RTOL);
        CHECK_CLOSE(cmd.omega, r[DDC_VEC_SWITCHING_OMEGA], DDC_VEC_BEHAVIOUR_ATOL,
                    DDC_VEC_BEHAVIOUR_RTOL);
    }
}

void test_boundary_vectors(void)
{
    int i;
    ddc_boundary_config_t cfg[DDC_VEC_BOUNDARY_CONFIG_N];
    for (i = 0; i < DDC_VEC_BOUNDARY_CONFIG_N; ++i) {
        ddc_vec_boundary_config_fill(ddc_vec_boundary_config[i], &cfg[i]);
    }
    for (i = 0; i < DDC_VEC_BOUNDARY_N; ++i) {
        const double *r = ddc_vec_boundary[i];
        ddc_reading_t readings[DDC_VEC_READINGS_MAX];
        ddc_pose_t pose;
        ddc_point_t goal;
        ddc_twist_t cmd;
        ddc_boundary_t st;
        uint8_t n = ddc_vec_boundary_sample(r, &pose, &goal, readings);
        uint8_t mode;
        ddc_vec_boundary_state_in(r, &st);
        mode = ddc_boundary_step(&cfg[(int)r[DDC_VEC_BOUNDARY_CONFIG_ROW]], &st, &pose, &goal,
                                 readings, n, &cmd);
        if (mode != (uint8_t)r[DDC_VEC_BOUNDARY_MODE_OUT]
            || st.direction != (int8_t)r[DDC_VEC_BOUNDARY_DIRECTION_OUT]
            || st.turn != (int8_t)r[DDC_VEC_BOUNDARY_TURN_OUT]) {
            DDC_FAIL_AT("boundary row %d: mode %u direction %d turn %d, expected %u %d %d", i,
                        mode, st.direction, st.turn, (unsigned)r[DDC_VEC_BOUNDARY_MODE_OUT],
                        (int)r[DDC_VEC_BOUNDARY_DIRECTION_OUT],
                        (int)r[DDC_VEC_BOUNDARY_TURN_OUT]);
        }
        CHECK(st.mode == mode);
        CHECK_CLOSE(st.d_tau, r[DDC_VEC_BOUNDARY_D_TAU_OUT], DDC_VEC_ATOL, DDC_VEC_RTOL);
        CHECK(st.has_start == (uint8_t)r[DDC_VEC_BOUNDARY_HAS_START_OUT]);
        CHECK_CLOSE(st.start.x, r[DDC_VEC_BOUNDARY_START_X_OUT], DDC_VEC_ATOL, DDC_VEC_RTOL);
        CHECK_CLOSE(st.start.y, r[DDC_VEC_BOUNDARY_START_Y_OUT], DDC_VEC_ATOL, DDC_VEC_RTOL);
        CHECK_CLOSE(cmd.v, r[DDC_VEC_BOUNDARY_V], DDC_VEC_BEHAVIOUR_ATOL, DDC_VEC_BEHAVIOUR_RTOL);
        CHECK_CLOSE(cmd.omega, r[DDC_VEC_BOUNDARY_OMEGA], DDC_VEC_BEHAVIOUR_ATOL,
                    DDC_VEC_BEHAVIOUR_RTOL);
    }
}

/* The obstacle memory: store (valid readings only), the ring, ages, reach, the nearest. */
void test_avoid_memory(void)
{
    ddc_avoid_memory_config_t cfg;
    ddc_avoid_memory_t m;
    ddc_pose_t pose = {0.0f, 0.0f, 0.0f};
    ddc_point_t p = {-9.0f, -9.0f};
    ddc_reading_t r[2];
    uint8_t k;
    cfg.reach = 1.0f;
    cfg.max_age = 3;
    ddc_avoid_memory_reset(&m);
    /* empty: INFINITY, the point untouched */
    CHECK(isinf(ddc_avoid_memory_step(&cfg, &m, r, 0, &pose, &p)));
    CHECK(p.x == -9.0f && p.y == -9.0f);
    /* sample A: a beam along +x sees 0.5 m: (0.5, 0), squared distance 0.25; a "too close"
     * and a "none" reading beside it are not stored */
    r[0] = reading(0.5f, 0.0f, 0.0f, 0.0f, DDC_READING_VALID);
    r[1] = reading(0.2f, 0.0f, 0.0f, 0.0f, DDC_READING_TOO_CLOSE);
    CHECK_CLOSE(ddc_avoid_memory_step(&cfg, &m, r, 2, &pose, &p), 0.25, 1e-6, 0.0);
    CHECK_CLOSE(p.x, 0.5, 1e-6, 0.0);
    CHECK_CLOSE(p.y, 0.0, 1e-6, 0.0);
    /* A+1: driven to (0.2, 0), facing +y, nothing seen: the point is 0.3 m away, 0.09 */
    pose.x = 0.2f;
    pose.theta = 0.5f * DDC_PI;
    r[0] = reading(INFINITY, 0.0f, 0.0f, 0.0f, DDC_READING_NONE);
    CHECK_CLOSE(ddc_avoid_memory_step(&cfg, &m, r, 2, &pose, &p), 0.09, 1e-6, 0.0);
    CHECK_CLOSE(p.x, 0.5, 1e-6, 0.0);
    /* A+2: the last sample it is kept in (max_age 3: A, A+1, A+2) */
    CHECK_CLOSE(ddc_avoid_memory_step(&cfg, &m, r, 0, &pose, &p), 0.09, 1e-6, 0.0);
    /* A+3: forgotten */
    CHECK(isinf(ddc_avoid_memory_step(&cfg, &m, r, 0, &pose, &p)));

    /* the ring: seven readings, one a sample, from (0, 0) facing +x, at 0.1, 0.2, ... 0.7 m:
     * the seventh goes over the first (six slots), so the nearest is the second, 0.2 m */
    cfg.max_age = 100;
    ddc_avoid_memory_reset(&m);
    pose.x = 0.0f;
    pose.theta = 0.0f;
    for (k = 1; k <= 7; ++k) {
        float d2;
        r[0] = reading(0.1f * (float)k, 0.0f, 0.0f, 0.0f, DDC_READING_VALID);
        d2 = ddc_avoid_memory_step(&cfg, &m, r, 1, &pose, &p);
        CHECK_CLOSE(d2, k < 7 ? 0.01 : 0.04, 1e-6, 0.0);
    }
    CHECK_CLOSE(p.x, 0.2, 1e-6, 0.0);
    /* a sensor 0.1 m ahead of the centre and looking left (+y): from (0, 0) facing +x its
     * 0.05 m reading is the point (0.1, 0.05), squared distance 0.0125, now the nearest */
    r[0] = reading(0.05f, 0.5f * DDC_PI, 0.1f, 0.0f, DDC_READING_VALID);
    CHECK_CLOSE(ddc_avoid_memory_step(&cfg, &m, r, 1, &pose, &p), 0.0125, 1e-6, 0.0);
    CHECK_CLOSE(p.x, 0.1, 1e-6, 0.0);
    CHECK_CLOSE(p.y, 0.05, 1e-6, 0.0);
    /* reach: at (1.75, 0) the points at x = 0.1 .. 0.7 are 1.05 .. 1.65 m away, beyond
     * reach 1 m, and forgotten; back at (0, 0) they do not come back */
    pose.x = 1.75f;
    CHECK(isinf(ddc_avoid_memory_step(&cfg, &m, r, 0, &pose, &p)));
    pose.x = 0.0f;
    CHECK(isinf(ddc_avoid_memory_step(&cfg, &m, r, 0, &pose, &p)));
}

/* The two point guards for a remembered point: approach and turn. */
void test_avoid_point_guards(void)
{
    ddc_pose_t pose = {0.0f, 0.0f, 0.0f};
    ddc_point_t p;
    ddc_twist_t cmd;
    /* approach rule, distance 0.1 m, gain 1/s: dead ahead at 0.15 m, v 0.2 may approach at
     * 1 (0.15 - 0.1) = 0.05 m/s */
    p.x = 0.15f;
    p.y = 0.0f;
    CHECK_CLOSE(ddc_avoid_guard_point(&p, &pose, 0.1f, 1.0f, 0.2f), 0.05, 1e-6, 0.0);
    /* inside the distance: no approach at all */
    p.x = 0.05f;
    CHECK(ddc_avoid_guard_point(&p, &pose, 0.1f, 1.0f, 0.2f) == 0.0f);
    /* behind: driving away is free; backing towards it is not */
    p.x = -0.05f;
    CHECK(ddc_avoid_guard_point(&p, &pose, 0.1f, 1.0f, 0.2f) == 0.2f);
    CHECK(ddc_avoid_guard_point(&p, &pose, 0.1f, 1.0f, -0.2f) == 0.0f);
    /* at 45 degrees, 0.1 sqrt(2) m: allowed 0.1 sqrt(2) - 0.1 = 0.041421 along the line to
     * it, cos 45 = 0.707107 of v, so v = 0.041421 / 0.707107 = 0.058579 */
    p.x = 0.1f;
    p.y = 0.1f;
    CHECK_CLOSE(ddc_avoid_guard_point(&p, &pose, 0.1f, 1.0f, 0.2f), 0.058579, 1e-5, 0.0);

    /* turn rule, period 0.1 s: a point ahead on the right (bearing -pi/4) leaves no turn to
     * the right (spare = max(0, pi/4 - pi/2) = 0); the turn to the left is free */
    p.x = 0.1f;
    p.y = -0.1f;
    cmd.v = 0.1f;
    cmd.omega = -1.0f;
    ddc_avoid_guard_turn(&p, &pose, 0.1f, &cmd);
    CHECK(cmd.omega == 0.0f && cmd.v == 0.1f);
    cmd.omega = 1.0f;
    ddc_avoid_guard_turn(&p, &pose, 0.1f, &cmd);
    CHECK(cmd.omega == 1.0f);
    /* behind on the right (bearing -3 pi/4): the direction of travel may turn pi/4 towards
     * it in the period, omega >= -(pi/4) / 0.1 = -7.853982 */
    p.x = -0.1f;
    cmd.omega = -10.0f;
    ddc_avoid_guard_turn(&p, &pose, 0.1f, &cmd);
    CHECK_CLOSE(cmd.omega, -7.853982, 1e-5, 0.0);
    cmd.omega = -5.0f;
    ddc_avoid_guard_turn(&p, &pose, 0.1f, &cmd);
    CHECK(cmd.omega == -5.0f);
    /* standing (v = 0) the heading counts as the direction of travel (a forward-only robot
     * turns by a pivot, which moves it forward): no turn towards the point ahead either */
    p.x = 0.1f;
    cmd.v = 0.0f;
    cmd.omega = -1.0f;
    ddc_avoid_guard_turn(&p, &pose, 0.1f, &cmd);
    CHECK(cmd.omega == 0.0f && cmd.v == 0.0f);
    /* backing up (v < 0) the direction of travel is -x: the point at (0.1, -0.1) is then at
     * bearing 3 pi/4 from it, and omega may be at most (pi/4) / 0.1 = 7.853982 */
    cmd.v = -0.1f;
    cmd.omega = 10.0f;
    ddc_avoid_guard_turn(&p, &pose, 0.1f, &cmd);
    CHECK_CLOSE(cmd.omega, 7.853982, 1e-5, 0.0);
}
