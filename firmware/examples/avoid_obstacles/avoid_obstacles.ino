/* avoid_obstacles: go to a point and steer away from what the forward IR sensor sees, by
 * switching between the cartesian law and an avoid behaviour (thesis 5.1, listing A.3 done
 * right).
 *
 * Differences from listing A.3, on purpose: the IR count is converted to a distance by the
 * sensor's characteristic (a count above 400 is about 29 cm, not 20 cm), with "too close"
 * and "out of range" told apart; the obstacle point is placed at the measured range; the
 * distance to it uses (y_t - y) where the sketch has (y_t - x); the away heading is
 * atan2(y - y_o, x - x_o), not a negated arctangent; headings are wrapped; the avoid mode
 * has a hysteresis so it does not chatter; the loop runs on a Timer2 tick.
 */
#include <ddc.h>
#include <ddc_port.h>

/* ---- goal and gains ------------------------------------------------------------------- */
static const float GOAL_X = 1.0f;          /* [m] */
static const float GOAL_Y = 1.0f;          /* [m] */
static const float K_S = 0.3f;             /* go-to-goal distance gain [1/s] (A.3: 0.3) */
static const float K_THETA = 1.0f;         /* go-to-goal heading gain [1/s] (A.3: 1) */
static const float K_DO = 0.3f;            /* avoid speed gain [1/s] */
static const float K_THETA_O = 1.5f;       /* avoid heading gain [1/s] */
static const float AVOID_DISTANCE = 0.30f; /* avoid below this obstacle distance [m] */
static const float HYSTERESIS = 0.10f;     /* back to the goal above 0.40 m [m] */
static const float V_MAX = 0.10f;          /* [m/s] */
static const float OMEGA_MAX = 2.0f;       /* [rad/s] */
static const float ACCEL_MAX = 0.25f;      /* [m/s^2] */
static const float ALPHA_MAX = 5.0f;       /* [rad/s^2] */
static const float STOP_RADIUS = 0.04f;    /* [m] */
static const uint8_t TICK_MS = 100;        /* control period [ms], 10..100 */

/* ---- the robot ------------------------------------------------------------------------ */
static const float WHEEL_RADIUS = 0.019f;
static const float WHEEL_SEPARATION = 0.099f;
static const uint16_t TICKS_PER_REV = 20;

static ddc_odometry_config_t odometry;
static ddc_switching_config_t behaviour;
static ddc_ir_config_t ir;
static ddc_twist_limiter_config_t limits;
static ddc_drive_config_t drive;

static ddc_pose_t pose;
static ddc_switching_t switching;
static ddc_twist_limiter_t limiter;
static ddc_drive_t wheels;
static const ddc_point_t goal = {GOAL_X, GOAL_Y};
static float tick_s;

void setup()
{
    ddc_odometry_config_init(&odometry, WHEEL_RADIUS, WHEEL_SEPARATION, TICKS_PER_REV,
                             DDC_ODOMETRY_ARC);
    behaviour.goal_law.k_s = K_S;
    behaviour.goal_law.k_theta = K_THETA;
    behaviour.goal_law.v_max = V_MAX;
    behaviour.goal_law.omega_max = OMEGA_MAX;
    behaviour.goal_law.stop_radius = STOP_RADIUS;
    behaviour.goal_law.singular_radius = 0.001f;
    behaviour.k_do = K_DO;
    behaviour.k_theta_o = K_THETA_O;
    behaviour.avoid_distance = AVOID_DISTANCE;
    behaviour.hysteresis = HYSTERESIS;
    ddc_ir_config_sharp(&ir);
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
    ddc_switching_reset(&switching);
    ddc_twist_limiter_reset(&limiter);
    ddc_drive_reset(&wheels);
    tick_s = 0.001f * (float)ddc_port_init(TICK_MS);
}

void loop()
{
    uint16_t counts[2];
    float ticks[2];
    float pwm[2];
    float range;
    uint8_t switched;
    ddc_point_t seen;
    const ddc_point_t *obstacle = 0;
    ddc_twist_t cmd;
    float dt = tick_s * (float)ddc_port_tick_wait();

    ddc_port_read_encoders(counts);
    ticks[DDC_LEFT] = (float)counts[DDC_LEFT];
    ticks[DDC_RIGHT] = (float)counts[DDC_RIGHT];
    ddc_odometry_step(&odometry, &pose, ticks[DDC_LEFT], ticks[DDC_RIGHT]);

    /* too close reads as the nearest rated range: still an obstacle right ahead */
    if (ddc_ir_distance(&ir, ddc_port_read_range_adc(), &range) != DDC_IR_OUT_OF_RANGE) {
        ddc_obstacle_ahead(&pose, range, &seen);
        obstacle = &seen;
    }
    if (ddc_switching_step(&behaviour, &switching, &pose, &goal, obstacle, &cmd, &switched)
        == DDC_SWITCHING_STOPPED) {
        ddc_twist_limiter_reset(&limiter);
        ddc_drive_reset(&wheels);
        ddc_port_set_pwm(0, 0);
        return;
    }
    ddc_twist_limiter_step(&limits, &limiter, &cmd, dt, &cmd);
    ddc_drive_step(&drive, &wheels, &cmd, ticks, dt, pwm);
    ddc_port_set_pwm(ddc_round_pwm(pwm[DDC_LEFT]), ddc_round_pwm(pwm[DDC_RIGHT]));
}
