/* The C core against the golden vectors generated from the Python implementations.
 * Every column is read by its name (DDC_VEC_<TABLE>_<COLUMN>, defined by the generator from
 * the declarations), the config structs by the generated fill functions. */
#include "ddc.h"
#include "ddc_test.h"
#include "tests.h"
#include "vectors/ddc_vectors.h"

void test_wrap_vectors(void)
{
    int i;
    for (i = 0; i < DDC_VEC_WRAP_N; ++i) {
        const double *r = ddc_vec_wrap[i];
        const double angle = r[DDC_VEC_WRAP_ANGLE];
        float w = ddc_wrap_to_pi((float)angle);
        CHECK(w > -DDC_PI && w <= DDC_PI);
        /* the input's own float rounding grows with |angle| */
        CHECK_ANGLE_CLOSE(w, r[DDC_VEC_WRAP_WRAPPED], DDC_VEC_ATOL + DDC_VEC_RTOL * fabs(angle));
    }
}

void test_odometry_vectors(void)
{
    int i;
    for (i = 0; i < DDC_VEC_ODOMETRY_N; ++i) {
        const double *r = ddc_vec_odometry[i];
        ddc_odometry_config_t cfg;
        ddc_pose_t pose;
        cfg.metres_per_tick = (float)r[DDC_VEC_ODOMETRY_M_PER_TICK];
        cfg.wheel_separation = (float)r[DDC_VEC_ODOMETRY_SEP];
        cfg.method = (uint8_t)r[DDC_VEC_ODOMETRY_METHOD];
        pose.x = (float)r[DDC_VEC_ODOMETRY_X];
        pose.y = (float)r[DDC_VEC_ODOMETRY_Y];
        pose.theta = (float)r[DDC_VEC_ODOMETRY_THETA];
        ddc_odometry_step(&cfg, &pose, (float)r[DDC_VEC_ODOMETRY_TICKS_L],
                          (float)r[DDC_VEC_ODOMETRY_TICKS_R]);
        CHECK_CLOSE(pose.x, r[DDC_VEC_ODOMETRY_X_OUT], DDC_VEC_ATOL, DDC_VEC_RTOL);
        CHECK_CLOSE(pose.y, r[DDC_VEC_ODOMETRY_Y_OUT], DDC_VEC_ATOL, DDC_VEC_RTOL);
        CHECK_ANGLE_CLOSE(pose.theta, r[DDC_VEC_ODOMETRY_THETA_OUT], DDC_VEC_ATOL);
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
        pose.x = (float)r[DDC_VEC_CARTESIAN_X];
        pose.y = (float)r[DDC_VEC_CARTESIAN_Y];
        pose.theta = (float)r[DDC_VEC_CARTESIAN_THETA];
        goal.x = (float)r[DDC_VEC_CARTESIAN_GX];
        goal.y = (float)r[DDC_VEC_CARTESIAN_GY];
        (void)ddc_cartesian_step(&cfg, &pose, &goal, &cmd);
        CHECK_CLOSE(cmd.v, r[DDC_VEC_CARTESIAN_V], DDC_VEC_ATOL, DDC_VEC_RTOL);
        CHECK_CLOSE(cmd.omega, r[DDC_VEC_CARTESIAN_OMEGA], DDC_VEC_ATOL, DDC_VEC_RTOL);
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
        const double pwm_max = r[DDC_VEC_WHEEL_PI_PWM_MAX];
        cfg.kp = (float)r[DDC_VEC_WHEEL_PI_KP];
        cfg.ki = (float)r[DDC_VEC_WHEEL_PI_KI];
        cfg.out_max = (float)pwm_max;
        cfg.out_min = r[DDC_VEC_WHEEL_PI_SIGNED] != 0.0 ? -(float)pwm_max : 0.0f;
        st.output = (float)r[DDC_VEC_WHEEL_PI_U_IN];
        st.last_error = (float)r[DDC_VEC_WHEEL_PI_E_IN];
        u = ddc_wheel_pi_step(&cfg, &st, (float)r[DDC_VEC_WHEEL_PI_REFERENCE],
                              (float)r[DDC_VEC_WHEEL_PI_MEASURED]);
        /* PWM counts: scale the tolerance to the output range */
        CHECK_CLOSE(u, r[DDC_VEC_WHEEL_PI_U_OUT], DDC_VEC_ATOL * pwm_max, DDC_VEC_RTOL);
        CHECK_CLOSE(st.output, r[DDC_VEC_WHEEL_PI_U_OUT], DDC_VEC_ATOL * pwm_max, DDC_VEC_RTOL);
        CHECK_CLOSE(st.last_error, r[DDC_VEC_WHEEL_PI_E_OUT], DDC_VEC_ATOL, DDC_VEC_RTOL);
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
        uint8_t has_theta = (uint8_t)(r[DDC_VEC_POSTURE_HAS_THETA] != 0.0);
        ddc_vec_posture_fill(r, &cfg);
        st.direction = (int8_t)r[DDC_VEC_POSTURE_DIRECTION_IN];
        st.mode = 0;
        pose.x = (float)r[DDC_VEC_POSTURE_X];
        pose.y = (float)r[DDC_VEC_POSTURE_Y];
        pose.theta = (float)r[DDC_VEC_POSTURE_THETA];
        goal.x = (float)r[DDC_VEC_POSTURE_GX];
        goal.y = (float)r[DDC_VEC_POSTURE_GY];
        goal.theta = (float)r[DDC_VEC_POSTURE_GTHETA];
        mode = ddc_posture_step(&cfg, &st, &pose, &goal, has_theta, &cmd);
        /* the direction is only decided (and stored) outside the final turn and the stop */
        CHECK(mode == (uint8_t)r[DDC_VEC_POSTURE_MODE]);
        CHECK(mode == st.mode);
        CHECK((double)st.direction == r[DDC_VEC_POSTURE_DIRECTION_OUT]);
        CHECK_CLOSE(cmd.v, r[DDC_VEC_POSTURE_V], DDC_VEC_ATOL, DDC_VEC_RTOL);
        {
            /* the pointing angle comes from a difference of coordinates: with float inputs
             * its error grows like eps * |coordinates| / distance near the goal (twice, as
             * the law uses 2 beta) */
            double ex = r[DDC_VEC_POSTURE_GX] - r[DDC_VEC_POSTURE_X];
            double ey = r[DDC_VEC_POSTURE_GY] - r[DDC_VEC_POSTURE_Y];
            double d = hypot(ex, ey);
            double mag = fabs(r[DDC_VEC_POSTURE_X]) + fabs(r[DDC_VEC_POSTURE_Y])
                         + fabs(r[DDC_VEC_POSTURE_GX]) + fabs(r[DDC_VEC_POSTURE_GY]);
            double angle_tol = DDC_VEC_ATOL + 2.0 * 1.2e-7 * mag / d;
            CHECK_CLOSE(cmd.omega, r[DDC_VEC_POSTURE_OMEGA], r[DDC_VEC_POSTURE_K_THETA] * angle_tol,
                        DDC_VEC_RTOL);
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
        st.index = (uint8_t)r[DDC_VEC_PATH_INDEX_IN];
        pose.x = (float)r[DDC_VEC_PATH_X];
        pose.y = (float)r[DDC_VEC_PATH_Y];
        pose.theta = (float)r[DDC_VEC_PATH_THETA];
        index = ddc_path_step(&cfg, &st, &pose, &cmd);
        CHECK((double)index == r[DDC_VEC_PATH_INDEX_OUT]);
        CHECK(st.index == index);
        CHECK_CLOSE(cmd.v, r[DDC_VEC_PATH_V], DDC_VEC_ATOL, DDC_VEC_RTOL);
        CHECK_CLOSE(cmd.omega, r[DDC_VEC_PATH_OMEGA], DDC_VEC_ATOL, DDC_VEC_RTOL);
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
        uint8_t flag = ddc_ir_distance(&cfg, (uint16_t)r[DDC_VEC_IR_ADC], &d);
        CHECK((double)flag == r[DDC_VEC_IR_FLAG]);
        CHECK_CLOSE(d, r[DDC_VEC_IR_DISTANCE], DDC_VEC_ATOL, DDC_VEC_RTOL);
    }
}
