/* go_to_pose: drive the thesis robot to a point with a heading, by the running reference
 * of thesis 4.4 (listing A.2 done right).
 *
 * Differences from listing A.2, on purpose: the running reference uses sin for its y
 * coordinate (the sketch has cos twice), every heading error is wrapped to (-pi, pi], the
 * stop test uses the distance of this sample, the pose is advanced along the exact arc,
 * the counters are read atomically on a Timer2 tick, and each PI drives its own wheel.
 * This robot's encoders cannot sense direction, so it only rolls forwards (allow_reverse
 * off): from in front of the goal it loops round to approach along the goal heading.
 */
#include <diffdrive.h>

/* ---- goal and gains ------------------------------------------------------------------- */
static const float GOAL_X = 1.0f;                /* [m] (thesis: 100 cm) */
static const float GOAL_Y = 1.0f;                /* [m] */
static const float GOAL_THETA = 1.5707963f;      /* [rad] (thesis: pi/2) */
static const float K_S = 0.4f;                   /* [1/s] (A.2: Kpo = 0.4) */
static const float K_THETA = 1.0f;               /* [1/s], > K_S (A.2: 1) */
static const float V_MAX = 0.10f;                /* [m/s] */
static const float OMEGA_MAX = 2.0f;             /* [rad/s] */
static const float ACCEL_MAX = 0.25f;            /* [m/s^2] */
static const float ALPHA_MAX = 5.0f;             /* [rad/s^2] */
static const float STOP_RADIUS = 0.04f;          /* [m] */
static const uint8_t TICK_MS = 100;              /* control period [ms], 10..100 */

/* ---- the robot ------------------------------------------------------------------------ */
static const float WHEEL_RADIUS = 0.019f;
static const float WHEEL_SEPARATION = 0.099f;
static const uint16_t TICKS_PER_REV = 20;

static ddc_odometry_config_t odometry;
static ddc_posture_config_t law;
static ddc_twist_limiter_config_t limits;
static ddc_drive_config_t drive;

static ddc_pose_t pose;
static ddc_posture_t posture;
static ddc_twist_limiter_t limiter;
static ddc_drive_t wheels;
static const ddc_pose_t goal = {GOAL_X, GOAL_Y, GOAL_THETA};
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
    law.allow_reverse = 0;
    limits.v.max_value = V_MAX;
    limits.v.max_rate = ACCEL_MAX;
    limits.omega.max_value = OMEGA_MAX;
    limits.omega.max_rate = ALPHA_MAX;
    drive.wheel_radius = WHEEL_RADIUS;
    drive.wheel_separation = WHEEL_SEPARATION;
    drive.ticks_per_rev = TICKS_PER_REV;
    ddc_wheel_pi_config_thesis(&drive.pi, 0);

    pose.x = 0.0f;
    pose.y = 0.0f;
    pose.theta = 0.0f;
    ddc_posture_reset(&posture);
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
    float dt = tick_s * (float)ddc_port_tick_wait();

    ddc_port_read_encoders(counts);
    ticks[DDC_LEFT] = (float)counts[DDC_LEFT];
    ticks[DDC_RIGHT] = (float)counts[DDC_RIGHT];
    ddc_odometry_step(&odometry, &pose, ticks[DDC_LEFT], ticks[DDC_RIGHT]);

    if (ddc_posture_step(&law, &posture, &pose, &goal, 1, &cmd) == DDC_POSTURE_STOPPED) {
        ddc_twist_limiter_reset(&limiter);
        ddc_drive_reset(&wheels);
        ddc_port_set_pwm(0, 0);
        return;
    }
    ddc_twist_limiter_step(&limits, &limiter, &cmd, dt, &cmd);
    ddc_drive_step(&drive, &wheels, &cmd, ticks, dt, pwm);
    ddc_port_set_pwm(ddc_round_pwm(pwm[DDC_LEFT]), ddc_round_pwm(pwm[DDC_RIGHT]));
}
