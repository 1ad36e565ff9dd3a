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
        cfg.k_s = (float)r[0];
        cfg.k_theta = (float)r[1];
        cfg.v_max = (float)r[2];
        cfg.omega_max = (float)r[3];
        cfg.stop_radius = (float)r[4];
        cfg.singular_radius = (float)r[5];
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
