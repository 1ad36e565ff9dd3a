/* go_to_point: drive the thesis robot to a point, heading free (thesis 4.3, listing A.1).
 *
 * Every control tick (Timer2, not millis() polling): read the encoder counts atomically,
 * update the odometry along the exact arc, run the cartesian law with the heading error
 * wrapped to (-pi, pi], limit speed and acceleration, map to wheel speeds and close the
 * wheel PI loops. Differences from listing A.1, on purpose: the heading target is the
 * true pointing angle atan2(dy, dx) (not the sign hack on atan2(yt, xt)), pi is pi, the
 * pose is advanced along the arc with the heading before the step, the counters are read
 * and cleared atomically, each PI output only drives its own wheel, and units are SI.
 */
#include <diffdrive.h>

/* ---- goal and gains ------------------------------------------------------------------- */
static const float GOAL_X = 1.0f;        /* [m] (thesis: 100 cm) */
static const float GOAL_Y = 1.0f;        /* [m] */
static const float K_S = 0.4f;           /* distance gain [1/s] (listing A.1: Kpo = 0.4) */
static const float K_THETA = 0.7f;       /* heading gain [1/s], > K_S (A.1: 0.7) */
static const float V_MAX = 0.10f;        /* [m/s] (firmware limit 10 cm/s) */
static const float OMEGA_MAX = 2.0f;     /* [rad/s] */
static const float ACCEL_MAX = 0.25f;    /* [m/s^2] */
static const float ALPHA_MAX = 5.0f;     /* [rad/s^2] */
static const float STOP_RADIUS = 0.04f;  /* [m] (firmware: 4 cm) */
static const uint8_t TICK_MS = 100;      /* control period [ms], 10..100 */

/* ---- the robot ------------------------------------------------------------------------ */
static const float WHEEL_RADIUS = 0.019f;     /* [m] */
static const float WHEEL_SEPARATION = 0.099f; /* [m] */
static const uint16_t TICKS_PER_REV = 20;
static const uint8_t SIGNED_PWM = 0; /* single-channel encoders: forward only */

static ddc_odometry_config_t odometry;
static ddc_cartesian_config_t law;
static ddc_twist_limiter_config_t limits;
static ddc_drive_config_t drive;

static ddc_pose_t pose;
static ddc_twist_limiter_t limiter;
static ddc_drive_t wheels;
static const ddc_point_t goal = {GOAL_X, GOAL_Y};
static float tick_s;

void setup()
{
    ddc_odometry_config_init(&odometry, WHEEL_RADIUS, WHEEL_SEPARATION, TICKS_PER_REV,
                             DDC_ODOMETRY_ARC);
    law.k_s = K_S;
    law.k_theta = K_THETA;
    law.v_max = V_MAX;
    law.omega_max = OMEGA_MAX;
    law.stop_radius = STOP_RADIUS;
    law.singular_radius = 0.001f;
    limits.v.max_value = V_MAX;
    limits.v.max_rate = ACCEL_MAX;
    limits.omega.max_value = OMEGA_MAX;
    limits.omega.max_rate = ALPHA_MAX;
    drive.wheel_radius = WHEEL_RADIUS;
    drive.wheel_separation = WHEEL_SEPARATION;
    drive.ticks_per_rev = TICKS_PER_REV;
    ddc_wheel_pi_config_thesis(&drive.pi, SIGNED_PWM);

    pose.x = 0.0f;
    pose.y = 0.0f;
    pose.theta = 0.0f;
    ddc_twist_limiter_reset(&limiter);
    ddc_drive_reset(&wheels);
    tick_s = 0.001f * (float)ddc_port_init(TICK_MS);
}

void loop()
{
    uint16_t counts[2];
    float ticks[2];
    float pwm[2];
    ddc_twist_t cmd;
    float dt = tick_s * (float)ddc_port_tick_wait(); /* > tick_s only after an overrun */

    ddc_port_read_encoders(counts);
    ticks[DDC_LEFT] = (float)counts[DDC_LEFT];
    ticks[DDC_RIGHT] = (float)counts[DDC_RIGHT];
    ddc_odometry_step(&odometry, &pose, ticks[DDC_LEFT], ticks[DDC_RIGHT]);

    if (ddc_cartesian_step(&law, &pose, &goal, &cmd) == DDC_CARTESIAN_STOPPED) {
        /* at the goal: stop at once, and keep the loops from winding up */
        ddc_twist_limiter_reset(&limiter);
        ddc_drive_reset(&wheels);
        ddc_port_set_pwm(0, 0);
        return;
    }
    ddc_twist_limiter_step(&limits, &limiter, &cmd, dt, &cmd);
    ddc_drive_step(&drive, &wheels, &cmd, ticks, dt, pwm);
    ddc_port_set_pwm(ddc_round_pwm(pwm[DDC_LEFT]), ddc_round_pwm(pwm[DDC_RIGHT]));
}
