/* The C core against the golden vectors generated from the Python implementations. */
#include "ddc.h"
#include "ddc_test.h"
#include "tests.h"
#include "vectors/ddc_vectors.h"

void test_wrap_vectors(void)
{
    int i;
    for (i = 0; i < DDC_VEC_WRAP_N; ++i) {
        const double *r = ddc_vec_wrap[i];
        float w = ddc_wrap_to_pi((float)r[0]);
        CHECK(w > -DDC_PI && w <= DDC_PI);
        /* the input's own float rounding grows with |angle| */
        CHECK_ANGLE_CLOSE(w, r[1], DDC_VEC_ATOL + DDC_VEC_RTOL * fabs(r[0]));
    }
}

void test_odometry_vectors(void)
{
    int i;
    for (i = 0; i < DDC_VEC_ODOMETRY_N; ++i) {
        const double *r = ddc_vec_odometry[i];
        ddc_odometry_config_t cfg;
        ddc_pose_t pose;
        cfg.metres_per_tick = (float)r[5];
        cfg.wheel_separation = (float)r[6];
        cfg.method = (uint8_t)r[7];
        pose.x = (float)r[0];
        pose.y = (float)r[1];
        pose.theta = (float)r[2];
        ddc_odometry_step(&cfg, &pose, (float)r[3], (float)r[4]);
        CHECK_CLOSE(pose.x, r[8], DDC_VEC_ATOL, DDC_VEC_RTOL);
        CHECK_CLOSE(pose.y, r[9], DDC_VEC_ATOL, DDC_VEC_RTOL);
        CHECK_ANGLE_CLOSE(pose.theta, r[10], DDC_VEC_ATOL);
        CHECK(pose.theta > -DDC_PI && pose.theta <= DDC_PI);
    }
}

void test_cartesian_vectors(void)
{
    int i;
    for (i = 0; i < DDC_VEC_CARTESIAN_N; ++i) {
        const double *r = ddc_vec_cartesian[i];
        ddc_cartesian_config_t cfg;
        ddc_pose_t pose;
        ddc_point_t goal;
        ddc_twist_t cmd;
        /* the config columns are CartesianConfig.pack(), filled by the generated function */
        ddc_vec_cartesian_fill(r, &cfg);
        pose.x = (float)r[6];
        pose.y = (float)r[7];
        pose.theta = (float)r[8];
        goal.x = (float)r[9];
        goal.y = (float)r[10];
        (void)ddc_cartesian_step(&cfg, &pose, &goal, &cmd);
        CHECK_CLOSE(cmd.v, r[11], DDC_VEC_ATOL, DDC_VEC_RTOL);
        CHECK_CLOSE(cmd.omega, r[12], DDC_VEC_ATOL, DDC_VEC_RTOL);
    }
}

void test_wheel_pi_vectors(void)
{
    int i;
    for (i = 0; i < DDC_VEC_WHEEL_PI_N; ++i) {
        const double *r = ddc_vec_wheel_pi[i];
        ddc_wheel_pi_config_t cfg;
        ddc_wheel_pi_t st;
        float u;
        cfg.kp = (float)r[0];
        cfg.ki = (float)r[1];
        cfg.out_max = (float)r[2];
        cfg.out_min = r[3] != 0.0 ? -(float)r[2] : 0.0f;
        st.output = (float)r[4];
        st.last_error = (float)r[5];
        u = ddc_wheel_pi_step(&cfg, &st, (float)r[6], (float)r[7]);
        /* PWM counts: scale the tolerance to the output range */
        CHECK_CLOSE(u, r[8], DDC_VEC_ATOL * r[2], DDC_VEC_RTOL);
        CHECK_CLOSE(st.output, r[8], DDC_VEC_ATOL * r[2], DDC_VEC_RTOL);
        CHECK_CLOSE(st.last_error, r[9], DDC_VEC_ATOL, DDC_VEC_RTOL);
    }
}

void test_posture_vectors(void)
{
    int i;
    for (i = 0; i < DDC_VEC_POSTURE_N; ++i) {
        const double *r = ddc_vec_posture[i];
        ddc_posture_config_t cfg;
        ddc_posture_t st;
        ddc_pose_t pose;
        ddc_pose_t goal;
        ddc_twist_t cmd;
        uint8_t mode;
        ddc_vec_posture_fill(r, &cfg);
        st.direction = (int8_t)r[7];
        st.mode = 0;
        pose.x = (float)r[8];
        pose.y = (float)r[9];
        pose.theta = (float)r[10];
        goal.x = (float)r[11];
        goal.y = (float)r[12];
        goal.theta = (float)r[13];
        mode = ddc_posture_step(&cfg, &st, &pose, &goal, (uint8_t)(r[14] != 0.0), &cmd);
        /* the direction is only decided (and stored) outside the final turn and the stop */
        CHECK(mode == (uint8_t)r[16]);
        CHECK(mode == st.mode);
        CHECK((double)st.direction == r[15]);
        CHECK_CLOSE(cmd.v, r[17], DDC_VEC_ATOL, DDC_VEC_RTOL);
        {
            /* the pointing angle comes from a difference of coordinates: with float inputs
             * its error grows like eps * |coordinates| / distance near the goal (twice, as
             * the law uses 2 beta) */
            double d = hypot(r[11] - r[8], r[12] - r[9]);
            double mag = fabs(r[8]) + fabs(r[9]) + fabs(r[11]) + fabs(r[12]);
            double angle_tol = DDC_VEC_ATOL + 2.0 * 1.2e-7 * mag / d;
            CHECK_CLOSE(cmd.omega, r[18], r[1] * angle_tol, DDC_VEC_RTOL);
        }
    }
}

void test_path_vectors(void)
{
    ddc_point_t square[DDC_VEC_SQUARE_N];
    ddc_path_config_t cfg;
    int i;
    for (i = 0; i < DDC_VEC_SQUARE_N; ++i) {
        square[i].x = (float)ddc_vec_square[i][0];
        square[i].y = (float)ddc_vec_square[i][1];
    }
    cfg.law.k_s = 0.2f;
    cfg.law.k_theta = 1.0f;
    cfg.law.v_max = INFINITY;
    cfg.law.omega_max = INFINITY;
    cfg.law.stop_radius = 0.04f;
    cfg.law.singular_radius = 1e-3f;
    cfg.lookahead = 0.1f;
    cfg.waypoints = square;
    cfg.count = DDC_VEC_SQUARE_N;
    for (i = 0; i < DDC_VEC_PATH_N; ++i) {
        const double *r = ddc_vec_path[i];
        ddc_path_t st;
        ddc_pose_t pose;
        ddc_twist_t cmd;
        uint8_t index;
        st.index = (uint8_t)r[0];
        pose.x = (float)r[1];
        pose.y = (float)r[2];
        pose.theta = (float)r[3];
        index = ddc_path_step(&cfg, &st, &pose, &cmd);
        CHECK((double)index == r[4]);
        CHECK(st.index == index);
        CHECK_CLOSE(cmd.v, r[5], DDC_VEC_ATOL, DDC_VEC_RTOL);
        CHECK_CLOSE(cmd.omega, r[6], DDC_VEC_ATOL, DDC_VEC_RTOL);
    }
}

void test_ir_vectors(void)
{
    ddc_ir_config_t cfg;
    int i;
    ddc_ir_config_sharp(&cfg);
    for (i = 0; i < DDC_VEC_IR_N; ++i) {
        const double *r = ddc_vec_ir[i];
        float d = -1.0f;
        uint8_t flag = ddc_ir_distance(&cfg, (uint16_t)r[0], &d);
        CHECK((double)flag == r[2]);
        CHECK_CLOSE(d, r[1], DDC_VEC_ATOL, DDC_VEC_RTOL);
    }
}
