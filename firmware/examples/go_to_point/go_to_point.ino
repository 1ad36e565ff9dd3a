/* go_to_point: drive the thesis robot to a point, heading free (thesis 4.3, listing A.1).
 *
 * Every control tick (Timer2, not millis() polling): read the encoder counts atomically and
 * give them the sign of the drive (the supervisor rejects counts no motor can make), update
 * the odometry along the exact arc, run the cartesian law with the heading error wrapped to
 * (-pi, pi], latch arrival, limit speed and acceleration, scale the twist to what the wheels
 * can reach, map to wheel speeds and close the wheel PI loops (signed: a wheel may reverse).
 *
 * Safety: nothing moves for START_DELAY_MS after reset (put the robot down); once inside
 * STOP_RADIUS it stays stopped until pushed beyond RELEASE_RADIUS; a stalled wheel, a lost
 * encoder or an encoder glitch latches a fault and both motors stay off (reset to clear); the
 * hardware watchdog resets a hung loop, and after a watchdog reset the robot stays stopped.
 *
 * Differences from listing A.1, on purpose: the heading target is the true pointing angle
 * atan2(dy, dx) (not the sign hack on atan2(yt, xt)), pi is pi, the pose is advanced along
 * the arc with the heading before the step, the counters are read and cleared atomically,
 * each PI output only drives its own wheel, and units are SI.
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
static const float RELEASE_RADIUS = 0.08f; /* [m] drive again only when pushed this far */
static const uint8_t TICK_MS = 100;      /* control period [ms], 10..100 */
static const uint16_t START_DELAY_MS = 2000; /* nothing moves before this [ms] */

/* ---- the robot ------------------------------------------------------------------------ */
static const float WHEEL_RADIUS = 0.019f;     /* [m] */
static const float WHEEL_SEPARATION = 0.099f; /* [m] */
static const uint16_t TICKS_PER_REV = 20;
static const float WHEEL_SPEED_MAX = 4.5f;    /* [rad/s] a wheel reaches under load */
static const uint8_t SIGNED_PWM = 1;          /* counts take the sign of the drive */

static ddc_odometry_config_t odometry;
static ddc_cartesian_config_t law;
static ddc_twist_limiter_config_t limits;
static ddc_drive_config_t drive;
static ddc_arrival_config_t arrive;
static ddc_supervisor_config_t safety;

static ddc_pose_t pose;
static ddc_twist_limiter_t limiter;
static ddc_drive_t wheels;
static ddc_arrival_t arrival;
static ddc_supervisor_t supervisor;
static const ddc_point_t goal = {GOAL_X, GOAL_Y};
static float tick_s;
static uint16_t wait_ms; /* left of the start delay [ms] */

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
    arrive.radius = STOP_RADIUS;
    arrive.release = RELEASE_RADIUS;
    arrive.heading_tol = 0.0f; /* no goal heading */
    arrive.k_theta = 0.0f;
    arrive.omega_max = 0.0f;
    arrive.omega_min = 0.0f;
    arrive.coast = 0.0f;
    arrive.rest_samples = 1;
    arrive.max_turns = 1;
    ddc_supervisor_config_default(&safety);

    pose.x = 0.0f;
    pose.y = 0.0f;
    pose.theta = 0.0f;
    ddc_twist_limiter_reset(&limiter);
    ddc_drive_reset(&wheels);
    ddc_arrival_reset(&arrival);
    tick_s = 0.001f * (float)ddc_port_init(TICK_MS);
    ddc_supervisor_reset(&supervisor, ddc_port_watchdog_reset() ? DDC_FAULT_WATCHDOG : 0);
    wait_ms = START_DELAY_MS;
}

void loop()
{
    uint16_t counts[2];
    float ticks[2];
    float pwm[2];
    float speeds[2];
    int16_t duty[2];
    ddc_twist_t cmd;
    float heading;
    uint8_t elapsed = ddc_port_tick_wait(); /* > 1 only after an overrun */
    float dt = tick_s * (float)elapsed;

    ddc_port_read_encoders(counts);
    ddc_supervisor_encoders(&safety, &supervisor, counts, dt, ticks);
    heading = pose.theta;
    ddc_odometry_step(&odometry, &pose, ticks[DDC_LEFT], ticks[DDC_RIGHT]);

    ddc_cartesian_step(&law, &pose, &goal, &cmd);
    ddc_arrival_step(&arrive, &arrival, &pose, &goal, 0.0f, 0,
                     ddc_wrap_to_pi(pose.theta - heading) / dt, 0, &cmd);
    if (wait_ms > 0) {
        uint16_t step = (uint16_t)(elapsed * (uint16_t)(tick_s * 1000.0f + 0.5f));
        wait_ms = step >= wait_ms ? 0 : (uint16_t)(wait_ms - step);
        cmd.v = 0.0f;
        cmd.omega = 0.0f;
    }
    if (cmd.v == 0.0f && cmd.omega == 0.0f) {
        /* waiting, arrived: stop at once, and keep the loops from winding up */
        ddc_twist_limiter_reset(&limiter);
    } else {
        ddc_twist_limiter_step(&limits, &limiter, &cmd, dt, &cmd);
        ddc_drive_reachable(&cmd, WHEEL_RADIUS, WHEEL_SEPARATION, WHEEL_SPEED_MAX);
    }
    ddc_drive_step(&drive, &wheels, &cmd, ticks, dt, pwm);
    ddc_twist_to_wheels(&cmd, WHEEL_RADIUS, WHEEL_SEPARATION, speeds);
    duty[DDC_LEFT] = ddc_round_pwm(pwm[DDC_LEFT]);
    duty[DDC_RIGHT] = ddc_round_pwm(pwm[DDC_RIGHT]);
    if (ddc_supervisor_drive(&supervisor, duty, speeds, duty) != DDC_FAULT_NONE) {
        ddc_twist_limiter_reset(&limiter);
        ddc_drive_reset(&wheels);
    }
    ddc_port_set_pwm(duty[DDC_LEFT], duty[DDC_RIGHT]);
}
