/* The safety units: zero request -> zero PWM, reachable twists, the forward IR reading,
 * arrival with hysteresis and final turn, and the supervisor's faults. Expected values are
 * worked out in the comments. */
#include "ddc.h"
#include "ddc_test.h"
#include "tests.h"

#define TOL 1e-6

static void thesis_drive(ddc_drive_config_t *cfg, uint8_t signed_output)
{
    cfg->wheel_radius = 0.019f;
    cfg->wheel_separation = 0.099f;
    cfg->ticks_per_rev = 20;
    ddc_wheel_pi_config_thesis(&cfg->pi, signed_output);
}

void test_drive_zero_command_no_creep(void)
{
    ddc_drive_config_t cfg;
    ddc_drive_t st;
    ddc_twist_t go = {0.1f, 0.0f};
    ddc_twist_t stop = {0.0f, 0.0f};
    float meas[2] = {1.0f, 1.0f};
    float none[2] = {0.0f, 0.0f};
    float pwm[2];
    int k;
    thesis_drive(&cfg, 1);
    ddc_drive_reset(&st);
    for (k = 0; k < 20; ++k) {
        ddc_drive_step(&cfg, &st, &go, meas, 0.1f, pwm);
    }
    CHECK(pwm[DDC_LEFT] > 0.0f);
    /* the velocity form alone would give u = u_prev + kp (e - e_prev) + ki e_prev: after a
     * stop with the wheels at rest, (kp - ki) * 1.0 = 45 PWM on the second sample */
    ddc_drive_step(&cfg, &st, &stop, meas, 0.1f, pwm);
    CHECK(pwm[DDC_LEFT] == 0.0f && pwm[DDC_RIGHT] == 0.0f);
    for (k = 0; k < 10; ++k) {
        ddc_drive_step(&cfg, &st, &stop, none, 0.1f, pwm);
        CHECK(pwm[DDC_LEFT] == 0.0f && pwm[DDC_RIGHT] == 0.0f);
    }
    CHECK(st.wheel[DDC_LEFT].output == 0.0f && st.wheel[DDC_LEFT].last_error == 0.0f);
}

void test_drive_turn_in_place_reverses(void)
{
    ddc_drive_config_t cfg;
    ddc_drive_t st;
    ddc_twist_t spin = {0.0f, 1.0f};
    float none[2] = {0.0f, 0.0f};
    float pwm[2];
    thesis_drive(&cfg, 1);
    ddc_drive_reset(&st);
    ddc_drive_step(&cfg, &st, &spin, none, 0.1f, pwm);
    /* wheel speeds -+ 0.0495 / 0.019 = 2.605 rad/s -> 0.829 ticks per 100 ms, times kp 50 */
    CHECK_CLOSE(pwm[DDC_LEFT], -50.0 * 2.605263 * 0.1 * 20 / (2 * M_PI_D), 1e-3, 0.0);
    CHECK_CLOSE(pwm[DDC_RIGHT], -pwm[DDC_LEFT], TOL, 0.0);
    /* after driving forward (left output positive), a pivot reverses the left wheel at
     * once: its PI starts from zero, so the first output is kp * target, as from rest */
    {
        ddc_twist_t go = {0.08f, 0.0f};
        float meas[2] = {0.5f, 0.5f};
        float first = pwm[DDC_LEFT];
        int k;
        ddc_drive_reset(&st);
        for (k = 0; k < 10; ++k) {
            ddc_drive_step(&cfg, &st, &go, meas, 0.1f, pwm);
        }
        CHECK(pwm[DDC_LEFT] > 50.0f);
        ddc_drive_step(&cfg, &st, &spin, none, 0.1f, pwm);
        CHECK_CLOSE(pwm[DDC_LEFT], first, 1e-4, 0.0);
    }
}

void test_drive_reachable(void)
{
    ddc_twist_t tw = {0.1f, 2.0f};
    ddc_twist_t slow = {0.01f, 0.1f};
    float k;
    /* right wheel (0.1 + 0.099) / 0.019 = 10.474 rad/s; max 5 -> factor 5 / 10.474 */
    k = ddc_drive_reachable(&tw, 0.019f, 0.099f, 5.0f);
    CHECK_CLOSE(k, 5.0 / (0.199 / 0.019), 1e-6, 1e-5);
    CHECK_CLOSE(tw.v, 0.1 * (double)k, TOL, 1e-6);
    CHECK_CLOSE(tw.omega, 2.0 * (double)k, TOL, 1e-6);
    CHECK(ddc_drive_reachable(&slow, 0.019f, 0.099f, 5.0f) == 1.0f);
    CHECK(slow.v == 0.01f && slow.omega == 0.1f);
}

void test_ir_forward_reading(void)
{
    ddc_ir_config_t cfg;
    ddc_reading_t r;
    ddc_pose_t pose = {1.0f, 2.0f, 0.5f};
    ddc_point_t p;
    ddc_ir_config_sharp(&cfg);
    /* 5 V: nearer than the rated range -> an obstacle at its 0.2 m minimum, straight ahead */
    ddc_ir_forward_reading(&cfg, 1023, 0.03f, &r);
    CHECK(r.flag == DDC_READING_VALID);
    CHECK_CLOSE(r.range, 0.2, TOL, 0.0);
    CHECK(ddc_reading_point(&r, &pose, &p));
    CHECK_CLOSE(p.x, 1.0 + 0.23 * cos(0.5), 1e-5, 0.0);
    CHECK_CLOSE(p.y, 2.0 + 0.23 * sin(0.5), 1e-5, 0.0);
    /* below 0.4 V: nothing seen */
    ddc_ir_forward_reading(&cfg, 40, 0.03f, &r);
    CHECK(r.flag == DDC_READING_NONE);
    CHECK(!ddc_reading_point(&r, &pose, &p));
}

static void arrival_config(ddc_arrival_config_t *cfg)
{
    cfg->radius = 0.04f;
    cfg->release = 0.08f;
    cfg->heading_tol = 0.035f;
    cfg->k_theta = 1.0f;
    cfg->omega_max = 2.0f;
    cfg->omega_min = 0.3f;
    cfg->rest_samples = 2;
    cfg->coast = 0.5f;
    cfg->max_turns = 5;
}

void test_arrival_latch_and_release(void)
{
    ddc_arrival_config_t cfg;
    ddc_arrival_t st;
    ddc_point_t goal = {1.0f, 1.0f};
    ddc_pose_t pose = {0.5f, 1.0f, 0.0f};
    ddc_twist_t cmd = {0.1f, 0.2f};
    arrival_config(&cfg);
    ddc_arrival_reset(&st);
    CHECK(ddc_arrival_step(&cfg, &st, &pose, &goal, 0.0f, 0, 0.0f, 0, &cmd) == DDC_ARRIVAL_DRIVING);
    CHECK(cmd.v == 0.1f && cmd.omega == 0.2f); /* passes through */
    pose.x = 0.97f;                             /* 3 cm: arrived */
    CHECK(ddc_arrival_step(&cfg, &st, &pose, &goal, 0.0f, 0, 0.0f, 0, &cmd) == DDC_ARRIVAL_ARRIVED);
    CHECK(cmd.v == 0.0f && cmd.omega == 0.0f);
    pose.x = 0.94f; /* coasted to 6 cm: inside the release radius, still arrived */
    cmd.v = 0.1f;
    CHECK(ddc_arrival_step(&cfg, &st, &pose, &goal, 0.0f, 0, 0.0f, 0, &cmd) == DDC_ARRIVAL_ARRIVED);
    CHECK(cmd.v == 0.0f);
    pose.x = 0.9f; /* pushed to 10 cm: drive again */
    cmd.v = 0.1f;
    CHECK(ddc_arrival_step(&cfg, &st, &pose, &goal, 0.0f, 0, 0.0f, 0, &cmd) == DDC_ARRIVAL_DRIVING);
    CHECK(cmd.v == 0.1f);
}

void test_arrival_final_turn(void)
{
    ddc_arrival_config_t cfg;
    ddc_arrival_t st;
    ddc_point_t goal = {1.0f, 1.0f};
    const float goal_theta = 1.5707963f;
    ddc_pose_t pose = {0.98f, 1.0f, 0.9f};
    ddc_twist_t cmd = {0.05f, 0.0f};
    int k;
    arrival_config(&cfg);
    ddc_arrival_reset(&st);
    /* 2 cm away, the wheels still turning: stop and wait */
    CHECK(ddc_arrival_step(&cfg, &st, &pose, &goal, goal_theta, 1, 0.0f, 0, &cmd)
          == DDC_ARRIVAL_SETTLING);
    CHECK(cmd.v == 0.0f && cmd.omega == 0.0f);
    /* one quiet sample is not rest yet (rest_samples 2) */
    CHECK(ddc_arrival_step(&cfg, &st, &pose, &goal, goal_theta, 1, 0.0f, 1, &cmd)
          == DDC_ARRIVAL_SETTLING);
    /* at rest, heading 0.67 rad short: turn in place at k_theta * e = 0.671 rad/s */
    cmd.v = 0.05f;
    CHECK(ddc_arrival_step(&cfg, &st, &pose, &goal, goal_theta, 1, 0.0f, 1, &cmd)
          == DDC_ARRIVAL_TURNING);
    CHECK(cmd.v == 0.0f);
    CHECK_CLOSE(cmd.omega, 1.5707963 - 0.9, 1e-6, 0.0);
    /* 0.3 rad short, turning at a measured 0.4 rad/s for a while: the averaged rate is
     * 0.4 (1 - 0.75^k); ends once |e| <= tol + rate coast = 0.035 + 0.5 rate */
    pose.theta = 1.2707963f;
    CHECK(ddc_arrival_step(&cfg, &st, &pose, &goal, goal_theta, 1, 0.4f, 0, &cmd)
          == DDC_ARRIVAL_TURNING);
    CHECK_CLOSE(cmd.omega, 0.3, 1e-6, 0.0);
    CHECK_CLOSE(st.rate, 0.1, 1e-6, 0.0);
    for (k = 0; k < 20; ++k) {
        ddc_arrival_step(&cfg, &st, &pose, &goal, goal_theta, 1, 0.4f, 0, &cmd);
    }
    CHECK(st.state == DDC_ARRIVAL_TURNING); /* 0.3 > 0.035 + 0.2 */
    /* 0.23 rad short: 0.23 <= 0.035 + 0.5 * 0.4 = 0.235: stop and coast */
    pose.theta = 1.3407963f;
    CHECK(ddc_arrival_step(&cfg, &st, &pose, &goal, goal_theta, 1, 0.4f, 0, &cmd)
          == DDC_ARRIVAL_SETTLING);
    CHECK(cmd.v == 0.0f && cmd.omega == 0.0f);
    /* coasted past: 0.05 rad over; at rest, turn back at the least rate */
    pose.theta = 1.6207963f;
    for (k = 0; k < 40; ++k) { /* the averaged rate decays while it comes to rest */
        ddc_arrival_step(&cfg, &st, &pose, &goal, goal_theta, 1, 0.0f, 0, &cmd);
    }
    CHECK(st.rate < 1e-4f);
    ddc_arrival_step(&cfg, &st, &pose, &goal, goal_theta, 1, 0.0f, 1, &cmd);
    CHECK(ddc_arrival_step(&cfg, &st, &pose, &goal, goal_theta, 1, 0.0f, 1, &cmd)
          == DDC_ARRIVAL_TURNING);
    CHECK_CLOSE(cmd.omega, -0.3, 1e-6, 0.0);
    /* an overshoot during a turn (e changes sign) stops it too */
    pose.theta = 1.5007963f;
    CHECK(ddc_arrival_step(&cfg, &st, &pose, &goal, goal_theta, 1, 0.0f, 0, &cmd)
          == DDC_ARRIVAL_SETTLING);
    /* at rest within 2 degrees: arrived, zero command, and it stays so */
    pose.theta = 1.5907963f;
    ddc_arrival_step(&cfg, &st, &pose, &goal, goal_theta, 1, 0.0f, 1, &cmd);
    cmd.omega = 1.0f;
    CHECK(ddc_arrival_step(&cfg, &st, &pose, &goal, goal_theta, 1, 0.0f, 1, &cmd)
          == DDC_ARRIVAL_ARRIVED);
    CHECK(cmd.v == 0.0f && cmd.omega == 0.0f);
    pose.theta = 1.0f;
    CHECK(ddc_arrival_step(&cfg, &st, &pose, &goal, goal_theta, 1, 0.0f, 1, &cmd)
          == DDC_ARRIVAL_ARRIVED);
}

void test_arrival_gives_up_after_max_turns(void)
{
    ddc_arrival_config_t cfg;
    ddc_arrival_t st;
    ddc_point_t goal = {1.0f, 1.0f};
    ddc_pose_t pose = {1.0f, 1.0f, 0.0f};
    ddc_twist_t cmd = {0.0f, 0.0f};
    int k;
    arrival_config(&cfg);
    cfg.max_turns = 2;
    ddc_arrival_reset(&st);
    /* the heading never moves (a stuck wheel): two turns, then it stops trying */
    for (k = 0; k < 3; ++k) {
        ddc_arrival_step(&cfg, &st, &pose, &goal, 1.0f, 1, 0.0f, 1, &cmd); /* settle */
        ddc_arrival_step(&cfg, &st, &pose, &goal, 1.0f, 1, 0.0f, 1, &cmd);
        if (st.state == DDC_ARRIVAL_TURNING) {
            pose.theta = 2.0f; /* overshoot ends the turn */
            ddc_arrival_step(&cfg, &st, &pose, &goal, 1.0f, 1, 0.0f, 0, &cmd);
            pose.theta = 0.0f;
        }
    }
    CHECK(st.turns == 2);
    CHECK(st.state == DDC_ARRIVAL_ARRIVED);
}

void test_supervisor_signs_counts(void)
{
    ddc_supervisor_config_t cfg;
    ddc_supervisor_t st;
    uint16_t counts[2] = {2, 3};
    uint16_t quiet[2] = {0, 0};
    float ticks[2];
    int16_t pwm[2] = {100, 100};
    int16_t out[2];
    float req[2] = {3.0f, 3.0f};
    int k;
    ddc_supervisor_config_default(&cfg);
    ddc_supervisor_reset(&st, 0);
    CHECK(ddc_supervisor_drive(&st, pwm, req, out) == 0);
    CHECK(out[0] == 100 && out[1] == 100);
    CHECK(ddc_supervisor_encoders(&cfg, &st, counts, 0.1f, ticks) == 0);
    CHECK(ticks[DDC_LEFT] == 2.0f && ticks[DDC_RIGHT] == 3.0f);
    /* the left wheel asked to reverse: unpowered while it rolls on forwards (counts still
     * positive), until 5 quiet samples; then driven backwards, its counts negative */
    pwm[0] = -100;
    req[0] = -3.0f;
    ddc_supervisor_drive(&st, pwm, req, out);
    CHECK(out[0] == 0 && out[1] == 100);
    ddc_supervisor_encoders(&cfg, &st, counts, 0.1f, ticks);
    CHECK(ticks[DDC_LEFT] == 2.0f && ticks[DDC_RIGHT] == 3.0f);
    for (k = 1; k <= 5; ++k) {
        ddc_supervisor_drive(&st, pwm, req, out);
        CHECK(out[0] == 0);
        ddc_supervisor_encoders(&cfg, &st, quiet, 0.1f, ticks);
    }
    ddc_supervisor_drive(&st, pwm, req, out);
    CHECK(out[0] == -100);
    ddc_supervisor_encoders(&cfg, &st, counts, 0.1f, ticks);
    CHECK(ticks[DDC_LEFT] == -2.0f && ticks[DDC_RIGHT] == 3.0f);
    /* zero duty: the request's way; neither: the wheel coasts the way it went */
    pwm[0] = 0;
    pwm[1] = 0;
    req[0] = 0.0f;
    req[1] = 0.0f;
    ddc_supervisor_drive(&st, pwm, req, out);
    ddc_supervisor_encoders(&cfg, &st, counts, 0.1f, ticks);
    CHECK(ticks[DDC_LEFT] == -2.0f && ticks[DDC_RIGHT] == 3.0f);
    /* a duty against the request (braking by reversing) coasts instead */
    pwm[0] = 80;
    pwm[1] = -60;
    req[0] = -1.0f;
    req[1] = 2.0f;
    ddc_supervisor_drive(&st, pwm, req, out);
    CHECK(out[0] == 0 && out[1] == 0);
}

void test_supervisor_no_stall_while_reversing(void)
{
    ddc_supervisor_config_t cfg;
    ddc_supervisor_t st;
    uint16_t counts[2] = {0, 2};
    float ticks[2];
    int16_t pwm[2] = {-200, 200};
    int16_t out[2];
    float req[2] = {-3.0f, 3.0f};
    int k;
    ddc_supervisor_config_default(&cfg);
    ddc_supervisor_reset(&st, 0); /* both taken to turn forwards */
    /* the left wheel, asked to reverse, never counts: 5 quiet samples unpowered make it at
     * rest, then 2 stall_samples (6) of grace at -200, then 3 more make a stall: 14 */
    for (k = 1; k <= 14; ++k) {
        ddc_supervisor_drive(&st, pwm, req, out);
        CHECK(out[0] == (k <= 5 ? 0 : -200));
        ddc_supervisor_encoders(&cfg, &st, counts, 0.1f, ticks);
        CHECK((st.faults == DDC_FAULT_STALL_LEFT) == (k >= 14));
        CHECK(st.faults == 0 || k >= 14);
    }
}

void test_supervisor_encoder_glitch(void)
{
    ddc_supervisor_config_t cfg;
    ddc_supervisor_t st;
    uint16_t counts[2] = {4, 41};
    float ticks[2];
    ddc_supervisor_config_default(&cfg);
    ddc_supervisor_reset(&st, 0);
    /* 40 counts/s * 0.1 s = 4 counts at most: 4 passes, 41 is rejected and latched */
    CHECK(ddc_supervisor_encoders(&cfg, &st, counts, 0.1f, ticks) == DDC_FAULT_ENCODER_RIGHT);
    CHECK(ticks[DDC_LEFT] == 4.0f && ticks[DDC_RIGHT] == 0.0f);
    counts[1] = 1;
    CHECK(ddc_supervisor_encoders(&cfg, &st, counts, 0.1f, ticks) == DDC_FAULT_ENCODER_RIGHT);
}

void test_supervisor_stall_stops_motors(void)
{
    ddc_supervisor_config_t cfg;
    ddc_supervisor_t st;
    uint16_t counts[2] = {2, 0};
    float ticks[2];
    int16_t pwm[2] = {120, 200};
    int16_t out[2];
    float req[2] = {3.0f, 3.0f};
    int k;
    ddc_supervisor_config_default(&cfg);
    ddc_supervisor_reset(&st, 0);
    /* right wheel at 200 PWM with no count: samples 1, 2 fine, 3 is a stall */
    for (k = 1; k <= 3; ++k) {
        ddc_supervisor_drive(&st, pwm, req, out);
        CHECK(out[1] == 200);
        ddc_supervisor_encoders(&cfg, &st, counts, 0.1f, ticks);
        CHECK((st.faults == DDC_FAULT_STALL_RIGHT) == (k == 3));
    }
    ddc_supervisor_drive(&st, pwm, req, out);
    CHECK(out[0] == 0 && out[1] == 0);
    /* below the stall duty, no count is no stall (slow wheel) */
    ddc_supervisor_reset(&st, 0);
    pwm[1] = 119;
    for (k = 0; k < 10; ++k) {
        ddc_supervisor_drive(&st, pwm, req, out);
        ddc_supervisor_encoders(&cfg, &st, counts, 0.1f, ticks);
    }
    CHECK(st.faults == 0);
}

void test_supervisor_range_faults(void)
{
    ddc_supervisor_config_t cfg;
    ddc_supervisor_t st;
    int k;
    ddc_supervisor_config_default(&cfg);
    ddc_supervisor_reset(&st, 0);
    CHECK(ddc_supervisor_range(&cfg, &st, 300, 0.01f) == 0); /* 1.47 V, in range */
    CHECK(ddc_supervisor_range(&cfg, &st, 19, 0.01f) == DDC_FAULT_RANGE_OPEN);
    ddc_supervisor_reset(&st, 0);
    CHECK(ddc_supervisor_range(&cfg, &st, 1023, 0.01f) == DDC_FAULT_RANGE_HIGH);
    /* nothing in range (0.2 V) while moving: a steady reading is right */
    ddc_supervisor_reset(&st, 0);
    for (k = 0; k < 100; ++k) {
        ddc_supervisor_range(&cfg, &st, 41, 0.01f);
    }
    CHECK(st.faults == 0);
    /* the same in-range count over 0.15 m of travel: stuck. The first sample of a new count
     * starts the travel at 0; 14 more of 1 cm make 0.14 m, two more pass 0.15 m. */
    for (k = 0; k < 15; ++k) {
        ddc_supervisor_range(&cfg, &st, 300, 0.01f);
        CHECK(st.faults == 0);
    }
    ddc_supervisor_range(&cfg, &st, 300, 0.01f);
    CHECK(ddc_supervisor_range(&cfg, &st, 300, 0.01f) == DDC_FAULT_RANGE_STUCK);
    /* standing still, no travel: never stuck */
    ddc_supervisor_reset(&st, 0);
    for (k = 0; k < 100; ++k) {
        ddc_supervisor_range(&cfg, &st, 300, 0.0f);
    }
    CHECK(st.faults == 0);
}

void test_supervisor_blocked(void)
{
    ddc_supervisor_config_t cfg;
    ddc_supervisor_t st;
    int k;
    ddc_supervisor_config_default(&cfg);
    ddc_supervisor_reset(&st, 0);
    /* 3 samples held, one free: the count starts again; then 4 in a row (400 ms at the
       100 ms period, inside the 500 ms a fault must be reported in) is blocked */
    for (k = 0; k < 3; ++k) {
        CHECK(ddc_supervisor_guard(&cfg, &st, 1) == 0);
    }
    CHECK(ddc_supervisor_guard(&cfg, &st, 0) == 0);
    for (k = 1; k <= 4; ++k) {
        CHECK((ddc_supervisor_guard(&cfg, &st, 1) == DDC_FAULT_BLOCKED) == (k == 4));
    }
}
