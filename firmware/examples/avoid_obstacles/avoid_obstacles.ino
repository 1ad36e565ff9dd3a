/* avoid_obstacles: go to a point round what the forward IR sensor sees, by boundary following
 * (thesis 5.3; the job listing A.3 attempted with switching).
 *
 * The law is ddc_boundary_step, the same state machine as diffdrive's boundary_following:
 * go to goal until an obstacle that blocks the goal is nearer than D_FOLLOW, then follow
 * its boundary clockwise (with one forward sensor the obstacle is always dead
 * ahead, so "auto" has no side to prefer and picks by noise), with the distance-keeping term;
 * avoid when nearer than D_AVOID; leave when closer to the goal than on arrival and the way
 * is clear. A single forward sensor always puts the obstacle dead ahead, where the away
 * heading of the avoid law is +-pi and its turn would flip sign from sample to sample; the
 * follow heading is +-pi/2 from it, a turn with a steady sign, and in avoid the held turn
 * (HOLD_BAND) keeps the robot turning left, the way that leaves the wall on its right.
 *
 * The serial link (MAVLink 2 at 115200 Bd, see ddc_link.h) sends the telemetry every tick
 * and takes a goal, start and stop, and the parameters in PARAMS (kept in EEPROM).
 *
 * Safety: nothing moves for START_DELAY_MS after reset (nor, once a command has come over
 * the link, before a start command); the obstacle guard (no approach
 * inside GUARD_DISTANCE, the sensor's 20 cm minimum range, where it can still measure) is
 * applied to the twist the wheels will really make: after the limiter and after the twist
 * is scaled to what the wheels can reach, and after a wheel's backward request is clamped
 * to 0 (this sketch drives forward only, SIGNED_PWM 0: a turn in place becomes a pivot on
 * one wheel, which moves the robot forward, so the guard scales the whole twist down until
 * that forward motion is allowed). With SIGNED_PWM 1 the wheels reverse when asked. Once inside STOP_RADIUS it stays stopped until pushed beyond
 * RELEASE_RADIUS. The supervisor latches a fault and holds both motors off on an encoder
 * glitch, a stalled wheel or lost encoder, and on an implausible range sensor: 0 V (open,
 * which must not read as a clear path), above what it can output (shorted to 5 V), or a
 * reading frozen while the robot moves, and when the guard has held it still for a second
 * (it cannot turn away from what is ahead without moving towards it). The hardware
 * watchdog resets a hung loop, and after a watchdog reset the robot stays stopped.
 *
 * Memory: the beam sees only what is ahead. Turning back towards the goal round a wall's end,
 * the end is out of the beam while the robot's side sweeps towards it (a 0.6 m wall met
 * head-on was touched so). The sketch remembers the points of its last measured readings
 * (ddc_avoid_memory_step, in the odometry frame; only readings of MEMORY_MIN_RANGE or more:
 * nearer than about 15 cm the sensor's output falls again, and a reading of 20-30 cm may be
 * an obstacle at 8-15 cm) and, while the nearest is within TURN_DISTANCE, does not turn
 * towards it (ddc_avoid_guard_turn: it drives on until the point is abeam) nor approach it
 * inside MEMORY_CLEARANCE (ddc_avoid_guard_point); a robot that rule holds still counts as
 * held by the guard for the supervisor's "blocked".
 *
 * Differences from listing A.3, on purpose: the IR count is converted to a distance by the
 * sensor's characteristic, with "too close" and "out of range" told apart (too close is an
 * obstacle at the sensor's minimum range straight ahead, out of range sees nothing); the
 * distances use (y_t - y) where the sketch has (y_t - x); headings are wrapped; the loop
 * runs on a Timer2 tick.
 */
#include <diffdrive.h>

/* ---- goal and gains ------------------------------------------------------------------- */
static constexpr float GOAL_X = 1.0f;         /* [m] */
static constexpr float GOAL_Y = 1.0f;         /* [m] */
static constexpr float K_S = 0.3f;            /* go-to-goal distance gain [1/s] (A.3: 0.3) */
static constexpr float K_THETA = 1.0f;        /* go-to-goal heading gain [1/s] (A.3: 1) */
static constexpr float K_O = 0.5f;            /* follow and avoid speed gain [1/s] */
static constexpr float K_THETA_O = 6.0f;      /* follow and avoid turn gain [1/s] */
static constexpr float D_AVOID = 0.35f;       /* avoid below this obstacle distance [m] */
static constexpr float D_FOLLOW = 0.60f;      /* follow a blocking obstacle below this [m] */
static constexpr float K_D = 20.0f;           /* distance-keeping gain [rad/m] */
static constexpr float PROGRESS = 0.01f;      /* leave when this much closer than on arrival [m] */
static constexpr float HOLD_BAND = 0.35f;     /* avoid keeps its turn within this of head-on [rad] */
static constexpr float GUARD_DISTANCE = 0.20f; /* no approach inside this [m]: the IR minimum */
static constexpr float GUARD_GAIN = 1.0f;     /* approach rate beyond it [1/s] */
static constexpr float V_MAX = 0.10f;         /* [m/s] */
static constexpr float OMEGA_MAX = 2.0f;      /* [rad/s] */
static constexpr float ACCEL_MAX = 0.25f;     /* [m/s^2] */
static constexpr float ALPHA_MAX = 5.0f;      /* [rad/s^2] */
static constexpr float STOP_RADIUS = 0.04f;   /* [m] */
static constexpr float RELEASE_RADIUS = 0.08f; /* [m] drive again only when pushed this far */
static constexpr uint8_t TICK_MS = 100;       /* control period [ms], 10..100 */
static constexpr uint16_t START_DELAY_MS = 2000; /* nothing moves before this [ms] */
static constexpr float IR_MOUNT_X = 0.0f;     /* [m] the sensor ahead of the wheel axle */
static constexpr float MEMORY_REACH = 1.00f;  /* forget remembered points beyond this [m] */
static constexpr uint8_t MEMORY_AGE = 250;    /* and after this many ticks */
static constexpr float MEMORY_MIN_RANGE = 0.30f; /* remember readings from this on [m] */
static constexpr float TURN_DISTANCE = 0.20f; /* no turn towards one this near [m] */
static constexpr float MEMORY_CLEARANCE = 0.12f; /* no approach to one inside this [m] */

/* ---- the robot ------------------------------------------------------------------------ */
static constexpr float WHEEL_RADIUS = 0.019f;
static constexpr float WHEEL_SEPARATION = 0.099f;
static constexpr uint16_t TICKS_PER_REV = 20;
static constexpr float WHEEL_SPEED_MAX = 4.5f;    /* [rad/s] a wheel reaches under load */
static constexpr uint8_t SIGNED_PWM = 0; /* forward only: its pivots carry it round the wall */

/* ---- parameters: defaults above, set over the link, kept in EEPROM ------------------- */
enum {
    P_K_S, P_K_THETA, P_K_O, P_K_THETA_O, P_D_AVOID, P_D_FOLLOW, P_GUARD_DISTANCE, P_V_MAX,
    P_OMEGA_MAX, P_ACCEL_MAX, P_ALPHA_MAX, P_STOP_RADIUS, P_RELEASE_RADIUS, P_WHEEL_RADIUS,
    P_WHEEL_SEPARATION, P_WHEEL_SPEED_MAX, P_COUNT
};
static const ddc_param_def_t PARAMS[P_COUNT] DDC_FLASH = {
    {"K_S", K_S, 0.0f, 5.0f},
    {"K_THETA", K_THETA, 0.0f, 10.0f},
    {"K_O", K_O, 0.0f, 5.0f},
    {"K_THETA_O", K_THETA_O, 0.0f, 50.0f},
    {"D_AVOID", D_AVOID, 0.05f, 1.5f},
    {"D_FOLLOW", D_FOLLOW, 0.05f, 1.5f},
    {"GUARD_DISTANCE", GUARD_DISTANCE, 0.0f, 1.0f},
    {"V_MAX", V_MAX, 0.0f, 0.5f},
    {"OMEGA_MAX", OMEGA_MAX, 0.0f, 10.0f},
    {"ACCEL_MAX", ACCEL_MAX, 0.01f, 5.0f},
    {"ALPHA_MAX", ALPHA_MAX, 0.1f, 50.0f},
    {"STOP_RADIUS", STOP_RADIUS, 0.005f, 0.5f},
    {"RELEASE_RADIUS", RELEASE_RADIUS, 0.005f, 1.0f},
    {"WHEEL_RADIUS", WHEEL_RADIUS, 0.005f, 0.1f},
    {"WHEEL_SEPARATION", WHEEL_SEPARATION, 0.02f, 0.5f},
    {"WHEEL_SPEED_MAX", WHEEL_SPEED_MAX, 0.5f, 50.0f},
};
static float param[P_COUNT];
static ddc_link_t mav;

static ddc_odometry_config_t odometry;
/* the fields no parameter sets are filled here, once; configure() sets the others */
static ddc_boundary_config_t behaviour = {
    {0.0f, 0.0f, 0.0f, 0.0f, GUARD_GAIN},              /* limits: v_max ... from PARAMS */
    {0.0f, 0.0f, INFINITY, INFINITY, 0.0f, 0.001f},     /* go to goal: the behaviour's limits */
    0.0f, 0.0f, 0.0f, 0.0f, K_D, PROGRESS, 0.0f, HOLD_BAND, /* mline_tolerance 0: no Bug2 */
    DDC_BOUNDARY_CW};
static ddc_ir_config_t ir;
static ddc_twist_limiter_config_t limits;
static ddc_drive_config_t drive;
static ddc_arrival_config_t arrive = {0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 1, 1}; /* no
                                                           goal heading: no final turn */
static ddc_supervisor_config_t safety;
static const ddc_avoid_memory_config_t recall = {MEMORY_REACH, MEMORY_AGE};

static ddc_pose_t pose;
static ddc_boundary_t boundary;
static ddc_twist_limiter_t limiter;
static ddc_drive_t wheels;
static ddc_arrival_t arrival;
static ddc_supervisor_t supervisor;
static ddc_avoid_memory_t memory;
static ddc_point_t goal = {GOAL_X, GOAL_Y};
static uint8_t tick_ms; /* the control period the port runs [ms] */
static float tick_s;
static uint16_t wait_ms; /* left of the start delay [ms] */
static uint8_t started;  /* driving allowed: the delay ran out, or a start command */
static uint8_t held;     /* a command came over the link: only a start command starts */
static int32_t total_ticks[2];
static uint32_t time_ms;

/* Where each parameter goes: one table, copied by one loop (in flash; a line of code per
 * field would take some 30 bytes of flash each). */
struct param_use {
    float *field;
    uint8_t from; /* P_* */
};
static const param_use USES[] DDC_FLASH = {
    {&behaviour.limits.v_max, P_V_MAX},
    {&behaviour.limits.omega_max, P_OMEGA_MAX},
    {&behaviour.limits.stop_radius, P_STOP_RADIUS},
    {&behaviour.limits.guard_distance, P_GUARD_DISTANCE},
    {&behaviour.goal_law.k_s, P_K_S},
    {&behaviour.goal_law.k_theta, P_K_THETA},
    {&behaviour.k_o, P_K_O},
    {&behaviour.k_theta_o, P_K_THETA_O},
    {&behaviour.d_avoid, P_D_AVOID},
    {&behaviour.d_follow, P_D_FOLLOW},
    {&limits.v.max_value, P_V_MAX},
    {&limits.v.max_rate, P_ACCEL_MAX},
    {&limits.omega.max_value, P_OMEGA_MAX},
    {&limits.omega.max_rate, P_ALPHA_MAX},
    {&drive.wheel_radius, P_WHEEL_RADIUS},
    {&drive.wheel_separation, P_WHEEL_SEPARATION},
    {&arrive.radius, P_STOP_RADIUS},
};

/* The configuration from the parameters (at start-up and after each change). */
static void configure()
{
    uint8_t i;
    for (i = 0; i < sizeof USES / sizeof USES[0]; ++i) {
        param_use use;
        memcpy_P(&use, &USES[i], sizeof use);
        *use.field = param[use.from];
    }
    ddc_odometry_config_init(&odometry, param[P_WHEEL_RADIUS], param[P_WHEEL_SEPARATION],
                             TICKS_PER_REV, DDC_ODOMETRY_ARC);
    ddc_ir_config_sharp(&ir);
    drive.ticks_per_rev = TICKS_PER_REV;
    ddc_wheel_pi_config_thesis(&drive.pi, SIGNED_PWM);
    arrive.release = fmaxf(param[P_RELEASE_RADIUS], param[P_STOP_RADIUS]);
    ddc_supervisor_config_default(&safety);
}

void setup()
{
    ddc_link_init(&mav, &ddc_port_link_io, PARAMS, P_COUNT, param);
    configure();

    pose.x = 0.0f;
    pose.y = 0.0f;
    pose.theta = 0.0f;
    ddc_boundary_reset(&boundary);
    ddc_avoid_memory_reset(&memory);
    ddc_twist_limiter_reset(&limiter);
    ddc_drive_reset(&wheels);
    ddc_arrival_reset(&arrival);
    tick_ms = ddc_port_init(TICK_MS);
    tick_s = 0.001f * (float)tick_ms;
    ddc_supervisor_reset(&supervisor, ddc_port_watchdog_reset() ? DDC_FAULT_WATCHDOG : 0);
    wait_ms = START_DELAY_MS;
    ddc_port_serial_init(DDC_PORT_SERIAL_BAUD);
}

void loop()
{
    uint16_t counts[2];
    uint16_t adc;
    float ticks[2];
    float pwm[2];
    float speeds[2];
    int16_t duty[2];
    ddc_point_t was = {pose.x, pose.y}; /* where the step starts */
    float heading;
    ddc_reading_t ahead;  /* the forward sensor */
    ddc_point_t recalled; /* the nearest point remembered */
    uint8_t near;         /* and it is nearer than TURN_DISTANCE */
    uint8_t measured;     /* the sensor measured a distance */
    uint8_t stopped = 0;  /* the memory's guards stopped a moving command */
    ddc_twist_t cmd;
    uint8_t elapsed = ddc_port_tick_wait();
    float dt = tick_s * (float)elapsed;
    uint8_t rx[16];
    uint16_t n;
    uint8_t ev;
    ddc_link_telemetry_t tm;

    ddc_port_read_encoders(counts);
    ddc_supervisor_encoders(&safety, &supervisor, counts, dt, ticks);
    heading = pose.theta;
    ddc_odometry_step(&odometry, &pose, ticks[DDC_LEFT], ticks[DDC_RIGHT]);

    adc = ddc_port_read_range_adc();
    ddc_supervisor_range(&safety, &supervisor, adc,
                         ddc_avoid_goal_distance(&pose, &was)); /* the travel */
    /* the memory takes measured points only ("too close" is placed at the minimum range) */
    measured = (uint8_t)(ddc_ir_forward_reading(&ir, adc, IR_MOUNT_X, &ahead) == DDC_IR_OK &&
                         ahead.range >= MEMORY_MIN_RANGE);
    ddc_boundary_step(&behaviour, &boundary, &pose, &goal, &ahead, 1, &cmd);
    ddc_avoid_guard_period(&behaviour.limits, &ahead, 1, &pose, tick_s, &cmd);
    ddc_arrival_step(&arrive, &arrival, &pose, &goal, 0.0f, 0,
                     ddc_wrap_to_pi(pose.theta - heading) / dt, 0, &cmd);
    if (wait_ms > 0) {
        uint16_t step = (uint16_t)(elapsed * tick_ms);
        wait_ms = step >= wait_ms ? 0 : (uint16_t)(wait_ms - step);
        started = (uint8_t)(wait_ms == 0 && !held); /* from the next step on */
        cmd.v = 0.0f;
        cmd.omega = 0.0f;
    } else if (!started) {
        cmd.v = 0.0f;
        cmd.omega = 0.0f;
    }
    /* a point the beam has turned past (the memory): while it is near, no turn towards it
     * and no approach inside MEMORY_CLEARANCE */
    near = ddc_avoid_memory_step(&recall, &memory, &ahead, measured, &pose, &recalled) <
           TURN_DISTANCE * TURN_DISTANCE;
    if (near && (cmd.v != 0.0f || cmd.omega != 0.0f)) {
        ddc_avoid_guard_turn(&recalled, &pose, tick_s, &cmd);
        cmd.v = ddc_avoid_guard_point(&recalled, &pose, MEMORY_CLEARANCE, GUARD_GAIN, cmd.v);
        stopped = (uint8_t)(cmd.v == 0.0f && cmd.omega == 0.0f);
    }
    if (cmd.v == 0.0f && cmd.omega == 0.0f) {
        if (stopped) { /* the memory's guards hold it still */
            ddc_supervisor_guard(&safety, &supervisor, 1);
        }
        ddc_twist_limiter_reset(&limiter);
        speeds[DDC_LEFT] = 0.0f;
        speeds[DDC_RIGHT] = 0.0f;
    } else {
        ddc_twist_limiter_step(&limits, &limiter, &cmd, dt, &cmd);
        ddc_drive_reachable(&cmd, param[P_WHEEL_RADIUS], param[P_WHEEL_SEPARATION],
                            param[P_WHEEL_SPEED_MAX]);
        /* the guard on what the wheels will do (a backward request clamped to 0 when
         * unsigned); the limiter carries on from there */
        ddc_twist_t actual;
        float allowed;
        ddc_twist_to_wheels(&cmd, param[P_WHEEL_RADIUS], param[P_WHEEL_SEPARATION], speeds);
        if (!SIGNED_PWM) {
            speeds[DDC_LEFT] = fmaxf(speeds[DDC_LEFT], 0.0f);
            speeds[DDC_RIGHT] = fmaxf(speeds[DDC_RIGHT], 0.0f);
        }
        ddc_wheels_to_twist(speeds, param[P_WHEEL_RADIUS], param[P_WHEEL_SEPARATION], &actual);
        allowed = ddc_avoid_guard_speed(&behaviour.limits, &ahead, 1, &pose, actual.v);
        ddc_supervisor_guard(&safety, &supervisor, (uint8_t)(allowed <= 0.0f && actual.v > 0.0f));
        if (actual.v > 0.0f && allowed < actual.v) {
            float k = allowed / actual.v;
            cmd.v *= k;
            cmd.omega *= k;
            speeds[DDC_LEFT] *= k; /* what the wheels are asked for, after the clamp */
            speeds[DDC_RIGHT] *= k;
            limiter.v.value = cmd.v;
            limiter.omega.value = cmd.omega;
        }
    }
    ddc_drive_step(&drive, &wheels, &cmd, ticks, dt, pwm);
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
    tm.ir_mv = (uint16_t)(((uint32_t)adc * 5000u + 511u) / 1023u);
    tm.faults = supervisor.faults;
    tm.mode = boundary.mode;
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
