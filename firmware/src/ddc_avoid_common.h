/* What the obstacle-avoidance behaviours share: range readings, the obstacle estimate, the
 * approach guard and the command limits (diffdrive.behaviours.common).
 *
 * A reading is one range sensor's sample: range [m], the beam's angle [rad] and the sensor's
 * mount (x, y) [m] in the robot's frame, and a flag (DDC_READING_*, the same codes as
 * ddc_ir_distance() returns). Its obstacle point in the world is computed from the pose the
 * behaviour is fed: x_o = x + mx cos(theta) - my sin(theta) + range cos(theta + angle), and
 * likewise for y_o. A "too close" reading is put at the sensor itself (the worst case: the
 * sensor only knows that something is nearer than its minimum range); a reading flagged
 * "none", or with an infinite range, is skipped. d_o is the distance from the robot's centre
 * to the nearest such point (eq 5.4).
 *
 * Guard (beyond the thesis): with guard_distance > 0 the forward speed is limited, for every
 * obstacle point seen at bearing a from the heading, so that the robot approaches it no
 * faster than guard_gain (d - guard_distance), and not at all inside guard_distance.
 *
 * Period guard (beyond the thesis; ddc_avoid_guard_period, after the step): nothing is
 * nearer than d_o and a command held for one control period T moves the centre at most
 * |v| T, so |v| T <= d_o - (guard_distance - v_max T) keeps the centre that far from every
 * obstacle, seen or not. It binds only inside guard_distance; there, while driving, omega is
 * also kept from turning the direction of travel towards the nearest point within T.
 *
 * Limits: inside stop_radius of the goal the command is zero; otherwise v and omega are
 * clamped at v_max and omega_max (INFINITY = none) and the guard is applied to v.
 *
 * Held turn (beyond the thesis): facing the obstacle point head-on, the away-heading error
 * e (eq 5.5) is +-pi and its sign flips with the least noise; with one forward sensor the
 * point is always dead ahead and the avoid turn chatters. While |e| > pi - hold_band the
 * turn keeps the sense taken when e entered that band (ddc_avoid_hold_turn; each behaviour
 * says which sense it takes). hold_band < pi/2 confines the rule to headings where the avoid
 * speed k_o d_o cos(e)^+ is zero; hold_band = 0 turns the rule off.
 *
 * Memory (beyond the thesis; ddc_avoid_memory_step): a forward beam sees only what lies
 * ahead; a wall's end it has turned past is out of its sight while the robot turns back
 * towards the goal and its side sweeps towards that end. The memory keeps the points of the
 * last DDC_AVOID_MEMORY_SIZE valid readings (flag DDC_READING_VALID; a "too close" one has
 * no point where the obstacle is), in the frame of the pose it is fed (the odometry's), each
 * new one in the slot after the last one stored (a ring: over the oldest stored), and hands
 * back the nearest. A point is handed back in
 * the sample that stored it and in the max_age - 1 samples after it, and forgotten in the
 * next, or as soon as it is farther than reach from the centre. The caller applies the two
 * point guards below to the nearest while it is near: the period guard's turn rule
 * (ddc_avoid_guard_turn) and the approach rule with a distance of its own
 * (ddc_avoid_guard_point).
 */
#ifndef DDC_AVOID_COMMON_H
#define DDC_AVOID_COMMON_H

#include "ddc_types.h"

#ifdef __cplusplus
extern "C" {
#endif

#define DDC_READING_VALID 0
#define DDC_READING_TOO_CLOSE 1
#define DDC_READING_NONE 2

/* One range reading (see above). */
typedef struct {
    float range;   /* [m], INFINITY when nothing is seen */
    float angle;   /* beam direction in the robot's frame [rad] */
    float mount_x; /* sensor position in the robot's frame [m] */
    float mount_y;
    uint8_t flag; /* DDC_READING_* */
} ddc_reading_t;

/* The five parameters every behaviour starts with, in diffdrive's pack() order. */
typedef struct {
    float v_max;          /* [m/s], > 0, may be INFINITY */
    float omega_max;      /* [rad/s], > 0, may be INFINITY */
    float stop_radius;    /* distance to the goal [m] inside which the command is zero */
    float guard_distance; /* [m], >= 0; 0 turns the guard off */
    float guard_gain;     /* [1/s], > 0 */
} ddc_avoid_limits_t;

/* World point of one reading; returns 0 (point untouched) when the reading sees nothing. */
uint8_t ddc_reading_point(const ddc_reading_t *reading, const ddc_pose_t *pose,
                          ddc_point_t *point);

/* The nearest obstacle point of all readings and its distance from the centre *d_o.
 * Returns 1 if any reading sees something; else 0, *d_o = INFINITY, point = (0, 0). */
uint8_t ddc_avoid_nearest(const ddc_reading_t *readings, uint8_t count, const ddc_pose_t *pose,
                          ddc_point_t *point, float *d_o);

/* Heading error [rad] to the direction pointing away from obstacle (eqs 5.3, 5.5), wrapped. */
float ddc_avoid_away_error(const ddc_pose_t *pose, const ddc_point_t *obstacle);

/* The held-turn rule (above) on the away-heading error e [rad]: outside the band it returns e
 * and clears *turn; inside it returns (*turn) |e|, taking *turn = entry (+1 counter-clockwise,
 * -1 clockwise) if *turn was 0. */
float ddc_avoid_hold_turn(float e, float hold_band, int8_t entry, int8_t *turn);

/* v [m/s] limited by the guard for every obstacle point the readings see. */
float ddc_avoid_guard_speed(const ddc_avoid_limits_t *limits, const ddc_reading_t *readings,
                            uint8_t count, const ddc_pose_t *pose, float v);

/* Apply stop_radius (d_goal [m] is the distance to the goal), v_max, omega_max and then the
 * guard to (v, omega); writes *command. */
void ddc_avoid_finish(const ddc_avoid_limits_t *limits, const ddc_reading_t *readings,
                      uint8_t count, const ddc_pose_t *pose, float v, float omega, float d_goal,
                      ddc_twist_t *command);

/* The period guard (above) on *command, a command held for period [s] (> 0; 0 turns it off);
 * call it after the behaviour's step with the same readings and pose. */
void ddc_avoid_guard_period(const ddc_avoid_limits_t *limits, const ddc_reading_t *readings,
                            uint8_t count, const ddc_pose_t *pose, float period,
                            ddc_twist_t *command);

/* How many obstacle points the memory keeps. */
#define DDC_AVOID_MEMORY_SIZE 6

/* The memory's parameters (see above). */
typedef struct {
    float reach;     /* points farther than this from the centre are forgotten [m], > 0 */
    uint8_t max_age; /* samples a point is kept, 1..254 */
} ddc_avoid_memory_config_t;

/* What the memory holds: the points, in the order stored (a ring), and their ages in
 * samples (0: the slot is free). */
typedef struct {
    ddc_point_t points[DDC_AVOID_MEMORY_SIZE];
    uint8_t age[DDC_AVOID_MEMORY_SIZE];
    uint8_t newest; /* the slot stored last */
} ddc_avoid_memory_t;

/* Forget every point. */
void ddc_avoid_memory_reset(ddc_avoid_memory_t *memory);

/* One sample (above) with this sample's readings[0..count) and pose: writes the nearest
 * remembered point to *nearest and returns its squared distance [m^2] from the centre;
 * returns INFINITY, *nearest untouched, when the memory is empty. */
float ddc_avoid_memory_step(const ddc_avoid_memory_config_t *config, ddc_avoid_memory_t *memory,
                            const ddc_reading_t *readings, uint8_t count, const ddc_pose_t *pose,
                            ddc_point_t *nearest);

/* v [m/s] limited by the guard's approach rule (above) for one point, with its own distance
 * [m] (>= 0) and gain [1/s] (> 0): no approach faster than gain (d - distance), none inside
 * distance (for a remembered point, ddc_avoid_memory_step). */
float ddc_avoid_guard_point(const ddc_point_t *point, const ddc_pose_t *pose, float distance,
                            float gain, float v);

/* The period guard's turn rule alone, for a point the caller found near (a remembered one,
 * ddc_avoid_memory_step): omega is kept from turning the direction of travel (the heading,
 * reversed when v < 0; the heading when v = 0 too, where a forward-only robot pivots
 * forward) towards point within period [s] (> 0); v is left alone. */
void ddc_avoid_guard_turn(const ddc_point_t *point, const ddc_pose_t *pose, float period,
                          ddc_twist_t *command);

/* Distance [m] from pose to goal. */
float ddc_avoid_goal_distance(const ddc_pose_t *pose, const ddc_point_t *goal);

#ifdef __cplusplus
}
#endif

#endif /* DDC_AVOID_COMMON_H */
