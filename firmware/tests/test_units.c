/* Unit tests with expected values worked out by hand. */
#include <math.h>

#include "ddc.h"
#include "ddc_test.h"
#include "tests.h"

#define TOL 1e-6

void test_wrap_edges(void)
{
    CHECK_CLOSE(ddc_wrap_to_pi(DDC_PI), DDC_PI, 0.0, 0.0);
    CHECK_CLOSE(ddc_wrap_to_pi(-DDC_PI), DDC_PI, 0.0, 0.0);
    CHECK_CLOSE(ddc_wrap_to_pi(0.0f), 0.0, 0.0, 0.0);
    /* 3 pi / 2 -> -pi / 2 */
    CHECK_CLOSE(ddc_wrap_to_pi(1.5f * DDC_PI), -0.5 * M_PI_D, TOL, 0.0);
    /* 0.1 - (2 pi - 0.1) wraps to 0.2 */
    CHECK_CLOSE(ddc_angle_diff(0.1f, DDC_TWO_PI - 0.1f), 0.2, TOL, 0.0);
}

void test_sinc(void)
{
    CHECK_CLOSE(ddc_sinc(0.0f), 1.0, 0.0, 0.0);
    CHECK_CLOSE(ddc_sinc(1e-3f), 1.0 - 1e-6 / 6.0, 1e-7, 0.0);
    CHECK_CLOSE(ddc_sinc(1.0f), sin(1.0), 1e-7, 0.0);
    /* both sides of the series threshold agree */
    CHECK_CLOSE(ddc_sinc(0.00999f), ddc_sinc(0.01001f), 1e-6, 0.0);
}

void test_odometry_straight_and_rotation(void)
{
    ddc_odometry_config_t cfg;
    ddc_pose_t pose = {0.0f, 0.0f, 0.0f};
    ddc_odometry_config_init(&cfg, 0.019f, 0.099f, 20, DDC_ODOMETRY_ARC);
    /* one revolution of both wheels: 2 pi R straight ahead */
    ddc_odometry_step(&cfg, &pose, 20.0f, 20.0f);
    CHECK_CLOSE(pose.x, 2.0 * M_PI_D * 0.019, TOL, 0.0);
    CHECK_CLOSE(pose.y, 0.0, TOL, 0.0);
    CHECK_CLOSE(pose.theta, 0.0, TOL, 0.0);
    /* opposite ticks: turn in place by 2 s / L */
    pose.x = 0.0f;
    ddc_odometry_step(&cfg, &pose, -5.0f, 5.0f);
    CHECK_CLOSE(pose.x, 0.0, TOL, 0.0);
    CHECK_CLOSE(pose.y, 0.0, TOL, 0.0);
    CHECK_CLOSE(pose.theta, 2.0 * 5.0 * (double)cfg.metres_per_tick / 0.099, TOL, 0.0);
}

void test_odometry_quarter_circle(void)
{
    /* right wheel only, sep L: arc of radius L / 2 about the point (0, L/2); after a
     * quarter turn the robot is at (L/2, L/2) facing +y */
    ddc_odometry_config_t cfg;
    ddc_pose_t pose = {0.0f, 0.0f, 0.0f};
    float sep = 0.1f;
    float ticks;
    cfg.metres_per_tick = 0.001f;
    cfg.wheel_separation = sep;
    cfg.method = DDC_ODOMETRY_ARC;
    ticks = (float)(0.5 * M_PI_D * (double)sep / 0.001); /* s_r = L * pi / 2 */
    ddc_odometry_step(&cfg, &pose, 0.0f, ticks);
    CHECK_CLOSE(pose.x, 0.05, TOL, 0.0);
    CHECK_CLOSE(pose.y, 0.05, TOL, 0.0);
    CHECK_CLOSE(pose.theta, 0.5 * M_PI_D, TOL, 0.0);
    /* Euler moves along the old heading instead */
    pose.x = pose.y = pose.theta = 0.0f;
    cfg.method = DDC_ODOMETRY_EULER;
    ddc_odometry_step(&cfg, &pose, 0.0f, ticks);
    CHECK_CLOSE(pose.x, 0.5 * (double)ticks * 0.001, TOL, 0.0);
    CHECK_CLOSE(pose.y, 0.0, TOL, 0.0);
}

void test_wheel_pi_velocity_form(void)
{
    ddc_wheel_pi_config_t cfg;
    ddc_wheel_pi_t pi;
    float u;
    ddc_wheel_pi_config_thesis(&cfg, 1);
    ddc_wheel_pi_reset(&pi);
    /* e0 = 2: u = 0 + 50 * (2 - 0) + 5 * 0 = 100 */
    u = ddc_wheel_pi_step(&cfg, &pi, 2.0f, 0.0f);
    CHECK_CLOSE(u, 100.0, TOL, 0.0);
    /* e1 = 1: u = 100 + 50 * (1 - 2) + 5 * 2 = 60 */
    u = ddc_wheel_pi_step(&cfg, &pi, 2.0f, 1.0f);
    CHECK_CLOSE(u, 60.0, TOL, 0.0);
    /* e2 = 1: u = 60 + 0 + 5 = 65 */
    u = ddc_wheel_pi_step(&cfg, &pi, 2.0f, 1.0f);
    CHECK_CLOSE(u, 65.0, TOL, 0.0);
    /* e = -1 signed: 65 + 50 * (-2) + 5 = -30 */
    u = ddc_wheel_pi_step(&cfg, &pi, 0.0f, 1.0f);
    CHECK_CLOSE(u, -30.0, TOL, 0.0);
}

void test_wheel_pi_antiwindup(void)
{
    ddc_wheel_pi_config_t cfg;
    ddc_wheel_pi_t pi;
    float u = 0.0f;
    int k;
    ddc_wheel_pi_config_thesis(&cfg, 1);
    ddc_wheel_pi_reset(&pi);
    /* a stalled wheel with a large request: the output pins at 255 and stays there */
    for (k = 0; k < 200; ++k) {
        u = ddc_wheel_pi_step(&cfg, &pi, 10.0f, 0.0f);
        CHECK(u <= 255.0f);
    }
    CHECK_CLOSE(u, 255.0, 0.0, 0.0);
    CHECK_CLOSE(pi.output, 255.0, 0.0, 0.0);
    /* request dropped to zero, wheel still: the output leaves the limit at once
     * u = 255 + 50 * (0 - 10) + 5 * 10 = -195 */
    u = ddc_wheel_pi_step(&cfg, &pi, 0.0f, 0.0f);
    CHECK_CLOSE(u, -195.0, TOL, 0.0);
}

void test_wheel_pi_unsigned(void)
{
    ddc_wheel_pi_config_t cfg;
    ddc_wheel_pi_t pi;
    float u;
    int k;
    ddc_wheel_pi_config_thesis(&cfg, 0);
    CHECK_CLOSE(cfg.out_min, 0.0, 0.0, 0.0);
    ddc_wheel_pi_reset(&pi);
    for (k = 0; k < 50; ++k) {
        u = ddc_wheel_pi_step(&cfg, &pi, 0.0f, 3.0f);
        CHECK_CLOSE(u, 0.0, 0.0, 0.0);
    }
    /* no negative integral stored: a positive error acts at once.
     * e_prev = -3, e = 1: u = 0 + 50 * 4 + 5 * (-3) = 185 */
    u = ddc_wheel_pi_step(&cfg, &pi, 1.0f, 0.0f);
    CHECK_CLOSE(u, 185.0, TOL, 0.0);
}

void test_wheel_ticks_per_sample(void)
{
    /* one revolution per second, 20 ticks, 100 ms: 2 ticks per sample */
    CHECK_CLOSE(ddc_wheel_ticks_per_sample(DDC_TWO_PI, 20, 0.1f), 2.0, TOL, 0.0);
}

void test_limiter(void)
{
    ddc_limiter_config_t cfg = {0.1f, 0.5f};
    ddc_limiter_t st;
    float y;
    int k;
    ddc_limiter_reset(&st, 0.0f);
    /* rate 0.5 per s, dt 0.1: +0.05 per step */
    y = ddc_limiter_step(&cfg, &st, 1.0f, 0.1f);
    CHECK_CLOSE(y, 0.05, TOL, 0.0);
    y = ddc_limiter_step(&cfg, &st, 1.0f, 0.1f);
    CHECK_CLOSE(y, 0.1, TOL, 0.0);
    /* capped at max_value */
    for (k = 0; k < 10; ++k) {
        y = ddc_limiter_step(&cfg, &st, 1.0f, 0.1f);
    }
    CHECK_CLOSE(y, 0.1, TOL, 0.0);
    /* down to -0.1 takes four steps of 0.05 */
    for (k = 0; k < 3; ++k) {
        y = ddc_limiter_step(&cfg, &st, -1.0f, 0.1f);
    }
    CHECK_CLOSE(y, -0.05, TOL, 0.0);
    y = ddc_limiter_step(&cfg, &st, -1.0f, 0.1f);
    CHECK_CLOSE(y, -0.1, TOL, 0.0);
    /* a target inside the rate band is reached exactly */
    y = ddc_limiter_step(&cfg, &st, -0.08f, 0.1f);
    CHECK_CLOSE(y, -0.08, TOL, 0.0);
}

void test_limiter_unlimited(void)
{
    ddc_limiter_config_t cfg = {INFINITY, INFINITY};
    ddc_twist_limiter_config_t tcfg;
    ddc_twist_limiter_t tst;
    ddc_limiter_t st;
    ddc_twist_t in = {3.0f, -7.0f};
    ddc_twist_t out;
    ddc_limiter_reset(&st, 0.0f);
    CHECK_CLOSE(ddc_limiter_step(&cfg, &st, 123.0f, 0.01f), 123.0, 0.0, 0.0);
    tcfg.v = cfg;
    tcfg.omega.max_value = 2.0f;
    tcfg.omega.max_rate = INFINITY;
    ddc_twist_limiter_reset(&tst);
    ddc_twist_limiter_step(&tcfg, &tst, &in, 0.1f, &out);
    CHECK_CLOSE(out.v, 3.0, 0.0, 0.0);
    CHECK_CLOSE(out.omega, -2.0, 0.0, 0.0);
}

static const ddc_cartesian_config_t thesis_cartesian = {0.4f, 0.7f, 0.1f, INFINITY, 0.04f, 0.001f};

void test_cartesian_branches(void)
{
    ddc_pose_t pose = {0.0f, 0.0f, 0.0f};
    ddc_point_t goal = {1.0f, 0.0f};
    ddc_twist_t cmd;
    ddc_cartesian_config_t cfg = thesis_cartesian;
    /* straight ahead: v = 0.4 * 1 saturated at 0.1, no turn */
    CHECK(ddc_cartesian_step(&cfg, &pose, &goal, &cmd) == DDC_CARTESIAN_DRIVING);
    CHECK_CLOSE(cmd.v, 0.1, TOL, 0.0);
    CHECK_CLOSE(cmd.omega, 0.0, TOL, 0.0);
    /* goal to the left at 90 deg: v = 0, omega = 0.7 * pi / 2 */
    goal.x = 0.0f;
    goal.y = 0.5f;
    CHECK(ddc_cartesian_step(&cfg, &pose, &goal, &cmd) == DDC_CARTESIAN_DRIVING);
    CHECK_CLOSE(cmd.v, 0.0, TOL, 0.0);
    CHECK_CLOSE(cmd.omega, 0.7 * 0.5 * M_PI_D, TOL, 0.0);
    /* goal behind: e wraps to +pi, v negative (reverse) */
    goal.x = -0.2f;
    goal.y = 1e-3f;
    (void)ddc_cartesian_step(&cfg, &pose, &goal, &cmd);
    CHECK(cmd.v < 0.0f);
    CHECK(cmd.omega > 0.0f);
    /* inside the stop radius */
    goal.x = 0.03f;
    goal.y = 0.0f;
    CHECK(ddc_cartesian_step(&cfg, &pose, &goal, &cmd) == DDC_CARTESIAN_STOPPED);
    CHECK_CLOSE(cmd.v, 0.0, 0.0, 0.0);
    CHECK_CLOSE(cmd.omega, 0.0, 0.0, 0.0);
    /* inside the singular radius: the pointing angle is meaningless, the robot stops */
    cfg.stop_radius = 0.0f;
    cfg.singular_radius = 0.05f;
    goal.x = 0.0f;
    goal.y = 0.03f;
    CHECK(ddc_cartesian_step(&cfg, &pose, &goal, &cmd) == DDC_CARTESIAN_SINGULAR);
    CHECK_CLOSE(cmd.v, 0.0, 0.0, 0.0);
    CHECK_CLOSE(cmd.omega, 0.0, 0.0, 0.0);
}

void test_wheel_map_roundtrip(void)
{
    ddc_twist_t tw = {0.1f, 0.5f};
    ddc_twist_t back;
    float w[2];
    ddc_twist_to_wheels(&tw, 0.02f, 0.1f, w);
    /* (0.1 -+ 0.025) / 0.02 */
    CHECK_CLOSE(w[DDC_LEFT], 3.75, TOL, 0.0);
    CHECK_CLOSE(w[DDC_RIGHT], 6.25, TOL, 0.0);
    ddc_wheels_to_twist(w, 0.02f, 0.1f, &back);
    CHECK_CLOSE(back.v, 0.1, TOL, 0.0);
    CHECK_CLOSE(back.omega, 0.5, TOL, 0.0);
}

void test_drive_unsigned_clamps_reverse(void)
{
    ddc_drive_config_t cfg;
    ddc_drive_t st;
    ddc_twist_t spin = {0.0f, 2.0f};
    float meas[2] = {0.0f, 0.0f};
    float pwm[2];
    cfg.wheel_radius = 0.019f;
    cfg.wheel_separation = 0.099f;
    cfg.ticks_per_rev = 20;
    ddc_wheel_pi_config_thesis(&cfg.pi, 0);
    ddc_drive_reset(&st);
    /* spin in place: left wheel request negative -> clamped to 0, right forward */
    ddc_drive_step(&cfg, &st, &spin, meas, 0.1f, pwm);
    CHECK_CLOSE(pwm[DDC_LEFT], 0.0, 0.0, 0.0);
    CHECK(pwm[DDC_RIGHT] > 0.0f);
    /* the same with signed output drives the left wheel backwards */
    ddc_wheel_pi_config_thesis(&cfg.pi, 1);
    ddc_drive_reset(&st);
    ddc_drive_step(&cfg, &st, &spin, meas, 0.1f, pwm);
    CHECK(pwm[DDC_LEFT] < 0.0f);
    CHECK_CLOSE(pwm[DDC_LEFT], -pwm[DDC_RIGHT], TOL, 0.0);
}

void test_ir_flags(void)
{
    ddc_ir_config_t cfg;
    float d;
    ddc_ir_config_sharp(&cfg);
    /* 1023 counts ~ 5 V: above the 20 cm voltage */
    CHECK(ddc_ir_distance(&cfg, 1023, &d) == DDC_IR_TOO_CLOSE);
    CHECK_CLOSE(d, 0.2, TOL, 0.0);
    CHECK(ddc_ir_distance(&cfg, 0, &d) == DDC_IR_OUT_OF_RANGE);
    CHECK_CLOSE(d, 1.5, TOL, 0.0);
    /* the thesis's threshold of 400 counts (1.96 V) lies between 25 and 30 cm */
    CHECK(ddc_ir_distance(&cfg, 400, &d) == DDC_IR_OK);
    CHECK(d > 0.25f && d < 0.30f);
}
