/* go_to_pose: drive the thesis robot to a point with a heading, by the running reference
 * of thesis 4.4 (listing A.2 done right), then turn in place to the goal heading.
 *
 * Every control tick: signed, checked encoder counts (the supervisor), arc odometry, the
 * posture law, arrival latched with hysteresis, the limiter, the twist scaled to what the
 * wheels can reach, signed wheel PI loops. Inside STOP_RADIUS the law stops; the robot then
 * turns in place (wheels in opposite directions) until its heading is within HEADING_TOL of
 * GOAL_THETA (once its wheels are at rest), and stays stopped until pushed beyond RELEASE_RADIUS.
 *
 * The serial link (MAVLink 2 at 115200 Bd, see ddc_link.h) sends the telemetry every tick
 * and takes a goal, start and stop, and the parameters in PARAMS (kept in EEPROM).
 *
 * Safety: nothing moves for START_DELAY_MS after reset (nor, once a command has come over
 * the link, before a start command); a stalled wheel, a lost encoder or
 * an encoder glitch latches a fault and both motors stay off (reset to clear); the hardware
 * watchdog resets a hung loop, and after a watchdog reset the robot stays stopped.
 *
 * Differences from listing A.2, on purpose: the running reference uses sin for its y
 * coordinate (the sketch has cos twice), every heading error is wrapped to (-pi, pi], the
 * stop test uses the distance of this sample, the pose is advanced along the exact arc,
 * the counters are read atomically on a Timer2 tick, and each PI drives its own wheel.
 * The law runs forwards only (allow_reverse off): from in front of the goal it loops round
 * to approach along the goal heading.
 */
#include <diffdrive.h>

/* ---- goal and gains ------------------------------------------------------------------- */
static constexpr float GOAL_X = 1.0f;                /* [m] (thesis: 100 cm) */
static constexpr float GOAL_Y = 1.0f;                /* [m] */
static constexpr float GOAL_THETA = 1.5707963f;      /* [rad] (thesis: pi/2) */
static constexpr float K_S = 0.4f;                   /* [1/s] (A.2: Kpo = 0.4) */
static constexpr float K_THETA = 1.0f;               /* [1/s], > K_S (A.2: 1) */
static constexpr float V_MAX = 0.10f;                /* [m/s] */
static constexpr float OMEGA_MAX = 2.0f;             /* [rad/s] */
static constexpr float ACCEL_MAX = 0.25f;            /* [m/s^2] */
static constexpr float ALPHA_MAX = 5.0f;             /* [rad/s^2] */
static constexpr float STOP_RADIUS = 0.04f;          /* [m] */
static constexpr float RELEASE_RADIUS = 0.08f;       /* [m] drive again only when pushed this far */
static constexpr float HEADING_TOL = 0.05f;         /* [rad] 2.9 deg: one count turns it 3.45 deg */
static constexpr float TURN_GAIN = 1.0f;             /* final turn [1/s] */
static constexpr float TURN_RATE_MAX = 1.0f;         /* [rad/s] */
static constexpr float TURN_RATE_MIN = 0.5f;         /* [rad/s] past the motors' dead band */
static constexpr uint8_t REST_SAMPLES = 10;          /* turn after this long without a count */
static constexpr float COAST_S = 1.0f;               /* [s] coast-down time of the robot */
static constexpr uint8_t TICK_MS = 100;              /* control period [ms], 10..100 */
static constexpr uint16_t START_DELAY_MS = 2000;     /* nothing moves before this [ms] */

/* ---- the robot ------------------------------------------------------------------------ */
static constexpr float WHEEL_RADIUS = 0.019f;     /* [m] */
static constexpr float WHEEL_SEPARATION = 0.099f; /* [m] */
static constexpr uint16_t TICKS_PER_REV = 20;
static constexpr float WHEEL_SPEED_MAX = 4.5f;    /* [rad/s] a wheel reaches under load */
static constexpr uint8_t SIGNED_PWM = 1;          /* counts take the sign of the drive */

/* ---- parameters: defaults above, set over the link, kept in EEPROM ------------------- */
enum {
    P_K_S, P_K_THETA, P_V_MAX, P_OMEGA_MAX, P_ACCEL_MAX, P_ALPHA_MAX, P_STOP_RADIUS,
    P_RELEASE_RADIUS, P_HEADING_TOL, P_WHEEL_RADIUS, P_WHEEL_SEPARATION, P_WHEEL_SPEED_MAX,
    P_COUNT
};
static const ddc_param_def_t PARAMS[P_COUNT] DDC_FLASH = {
    {"K_S", K_S, 0.0f, 5.0f},
    {"K_THETA", K_THETA, 0.0f, 10.0f},
    {"V_MAX", V_MAX, 0.0f, 0.5f},
    {"OMEGA_MAX", OMEGA_MAX, 0.0f, 10.0f},
    {"ACCEL_MAX", ACCEL_MAX, 0.01f, 5.0f},
    {"ALPHA_MAX", ALPHA_MAX, 0.1f, 50.0f},
    {"STOP_RADIUS", STOP_RADIUS, 0.005f, 0.5f},
    {"RELEASE_RADIUS", RELEASE_RADIUS, 0.005f, 1.0f},
    {"HEADING_TOL", HEADING_TOL, 0.005f, 0.5f},
    {"WHEEL_RADIUS", WHEEL_RADIUS, 0.005f, 0.1f},
    {"WHEEL_SEPARATION", WHEEL_SEPARATION, 0.02f, 0.5f},
    {"WHEEL_SPEED_MAX", WHEEL_SPEED_MAX, 0.5f, 50.0f},
};
static float param[P_COUNT];
static ddc_link_t mav;

static ddc_odometry_config_t odometry;
static ddc_posture_config_t law;
static ddc_twist_limiter_config_t limits;
static ddc_drive_config_t drive;
static ddc_arrival_config_t arrive;
static ddc_supervisor_config_t safety;

static ddc_pose_t pose;
static ddc_posture_t posture;
static ddc_twist_limiter_t limiter;
static ddc_drive_t wheels;
static ddc_arrival_t arrival;
static ddc_supervisor_t supervisor;
static ddc_pose_t goal_pose = {GOAL_X, GOAL_Y, GOAL_THETA};
static ddc_point_t goal = {GOAL_X, GOAL_Y};
static float tick_s;
static uint16_t wait_ms; /* left of the start delay [ms] */
static uint8_t started;  /* driving allowed: the delay ran out, or a start command */
static uint8_t held;     /* a command came over the link: only a start command starts */
static int32_t total_ticks[2];
static uint32_t time_ms;

/* The configuration from the parameters (at start-up and after each change). */
static void configure()
{
    ddc_odometry_config_init(&odometry, param[P_WHEEL_RADIUS], param[P_WHEEL_SEPARATION],
                             TICKS_PER_REV, DDC_ODOMETRY_ARC);
    law.k_s = param[P_K_S];
    law.k_theta = param[P_K_THETA];
    law.v_max = param[P_V_MAX];
    law.omega_max = param[P_OMEGA_MAX];
    law.stop_radius = param[P_STOP_RADIUS];
    law.singular_radius = 0.001f;
    law.allow_reverse = 0;
    limits.v.max_value = param[P_V_MAX];
    limits.v.max_rate = param[P_ACCEL_MAX];
    limits.omega.max_value = param[P_OMEGA_MAX];
    limits.omega.max_rate = param[P_ALPHA_MAX];
    drive.wheel_radius = param[P_WHEEL_RADIUS];
    drive.wheel_separation = param[P_WHEEL_SEPARATION];
    drive.ticks_per_rev = TICKS_PER_REV;
    ddc_wheel_pi_config_thesis(&drive.pi, SIGNED_PWM);
    arrive.radius = param[P_STOP_RADIUS];
    arrive.release = fmaxf(param[P_RELEASE_RADIUS], param[P_STOP_RADIUS]);
    arrive.heading_tol = param[P_HEADING_TOL];
    arrive.k_theta = TURN_GAIN;
    arrive.omega_max = TURN_RATE_MAX;
    arrive.omega_min = TURN_RATE_MIN;
    arrive.coast = COAST_S;
    arrive.rest_samples = REST_SAMPLES;
    arrive.max_turns = 10;
    ddc_supervisor_config_default(&safety);
}

void setup()
{
    ddc_link_init(&mav, &ddc_port_link_io, PARAMS, P_COUNT, param);
    configure();

    pose.x = 0.0f;
    pose.y = 0.0f;
    pose.theta = 0.0f;
    ddc_posture_reset(&posture);
    ddc_twist_limiter_reset(&limiter);
    ddc_drive_reset(&wheels);
    ddc_arrival_reset(&arrival);
    tick_s = 0.001f * (float)ddc_port_init(TICK_MS);
    ddc_supervisor_reset(&supervisor, ddc_port_watchdog_reset() ? DDC_FAULT_WATCHDOG : 0);
    wait_ms = START_DELAY_MS;
    ddc_port_serial_init(DDC_PORT_SERIAL_BAUD);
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
    uint8_t rx[16];
    uint16_t n;
    uint8_t ev;
    ddc_link_telemetry_t tm;

    ddc_port_read_encoders(counts);
    ddc_supervisor_encoders(&safety, &supervisor, counts, dt, ticks);
    heading = pose.theta;
    ddc_odometry_step(&odometry, &pose, ticks[DDC_LEFT], ticks[DDC_RIGHT]);

    ddc_posture_step(&law, &posture, &pose, &goal_pose, 1, &cmd);
    ddc_arrival_step(&arrive, &arrival, &pose, &goal, goal_pose.theta, 1,
                     ddc_wrap_to_pi(pose.theta - heading) / dt,
                     counts[DDC_LEFT] == 0 && counts[DDC_RIGHT] == 0, &cmd);
    if (arrival.state == DDC_ARRIVAL_TURNING) {
        ddc_limiter_reset(&limiter.v, 0.0f); /* turn in place, no roll */
    }
    if (wait_ms > 0) {
        uint16_t step = (uint16_t)(elapsed * (uint16_t)(tick_s * 1000.0f + 0.5f));
        wait_ms = step >= wait_ms ? 0 : (uint16_t)(wait_ms - step);
        started = (uint8_t)(wait_ms == 0 && !held); /* from the next step on */
        cmd.v = 0.0f;
        cmd.omega = 0.0f;
    } else if (!started) {
        cmd.v = 0.0f;
        cmd.omega = 0.0f;
    }
    if (cmd.v == 0.0f && cmd.omega == 0.0f) {
        /* waiting, arrived: stop at once, and keep the loops from winding up */
        ddc_twist_limiter_reset(&limiter);
    } else {
        ddc_twist_limiter_step(&limits, &limiter, &cmd, dt, &cmd);
        ddc_drive_reachable(&cmd, param[P_WHEEL_RADIUS], param[P_WHEEL_SEPARATION],
                            param[P_WHEEL_SPEED_MAX]);
    }
    ddc_drive_step(&drive, &wheels, &cmd, ticks, dt, pwm);
    ddc_twist_to_wheels(&cmd, param[P_WHEEL_RADIUS], param[P_WHEEL_SEPARATION], speeds);
    duty[DDC_LEFT] = ddc_round_pwm(pwm[DDC_LEFT]);
    duty[DDC_RIGHT] = ddc_round_pwm(pwm[DDC_RIGHT]);
    if (ddc_supervisor_drive(&supervisor, duty, speeds, duty) != DDC_FAULT_NONE) {
        ddc_twist_limiter_reset(&limiter);
        ddc_drive_reset(&wheels);
    }
    ddc_port_set_pwm(duty[DDC_LEFT], duty[DDC_RIGHT]);

    time_ms += (uint32_t)elapsed * TICK_MS;
    total_ticks[DDC_LEFT] += (int32_t)ticks[DDC_LEFT];
    total_ticks[DDC_RIGHT] += (int32_t)ticks[DDC_RIGHT];
    tm.time_ms = time_ms;
    tm.x = pose.x;
    tm.y = pose.y;
    tm.theta = pose.theta;
    tm.v = cmd.v;
    tm.omega = cmd.omega;
    tm.ticks[DDC_LEFT] = total_ticks[DDC_LEFT];
    tm.ticks[DDC_RIGHT] = total_ticks[DDC_RIGHT];
    tm.pwm[DDC_LEFT] = duty[DDC_LEFT];
    tm.pwm[DDC_RIGHT] = duty[DDC_RIGHT];
    tm.ir_mv = 0; /* no range sensor read by this sketch */
    tm.faults = supervisor.faults;
    tm.mode = posture.mode;
    tm.state = supervisor.faults ? DDC_LINK_FAULT
               : !started        ? DDC_LINK_WAITING
               : arrival.state == DDC_ARRIVAL_DRIVING ? DDC_LINK_DRIVING : DDC_LINK_ARRIVED;
    ddc_link_telemetry(&mav, &tm);

    /* what came over the link: acted on from the next step (the control path above keeps
     * its timing) */
    while ((n = ddc_port_serial_read(rx, sizeof rx)) > 0) {
        ddc_link_input(&mav, rx, n);
    }
    ev = ddc_link_take_events(&mav);
    if (ev & DDC_LINK_EV_PARAMS) {
        configure();
    }
    if (ev & DDC_LINK_EV_GOAL) {
        goal.x = mav.goal[0];
        goal.y = mav.goal[1];
        goal_pose.x = goal.x;
        goal_pose.y = goal.y;
        if (!isnan(mav.goal[2])) {
            goal_pose.theta = mav.goal[2];
        }
        ddc_posture_reset(&posture);
        ddc_arrival_reset(&arrival);
    }
    held |= (uint8_t)((ev & DDC_LINK_EV_COMMAND) != 0);
    if (ev & DDC_LINK_EV_STOP) { /* at once */
        started = 0;
        ddc_port_set_pwm(0, 0);
        ddc_twist_limiter_reset(&limiter);
        ddc_drive_reset(&wheels);
    }
    if (ev & DDC_LINK_EV_START) {
        started = 1;
        wait_ms = 0;
    }
}
