/* Arrival at a goal, latched with hysteresis, and the final turn to a goal heading.
 *
 * A position-only stop test lets a robot that coasts out of the stop circle start again
 * and loop; a law whose singular branch is inside its stop radius never turns to the goal
 * heading. This unit owns the end of a run instead:
 *
 *   DRIVING   the law's command passes through; at distance <= radius: SETTLING when the
 *             goal has a heading, else ARRIVED
 *   SETTLING  zero command until the wheels are at rest, rest_samples samples in a row
 *             without a count (a single-channel encoder cannot tell a wheel still rolling
 *             forward from one already driven backwards, so the turn starts from rest),
 *             then TURNING, or ARRIVED when |e_theta| <= heading_tol already (e_theta =
 *             wrap(goal heading - heading)) or after max_turns turns
 *   TURNING   v = 0, omega = k_theta * e_theta (saturated at omega_max, at least
 *             omega_min in magnitude so that the wheels' dead band cannot hold it short),
 *             until |e_theta| <= heading_tol + |rate| * coast, rate the measured turn rate
 *             averaged over the last samples (the robot turns on by about rate * coast
 *             once its motors stop) or e_theta changes sign (overshoot): back
 *             to SETTLING. A wheel never reverses while it still rolls, and each turn is
 *             shorter than the last.
 *   ARRIVED   zero command
 *
 * and back to DRIVING only when the distance grows past release (> radius): pushed away.
 */
#ifndef DDC_ARRIVAL_H
#define DDC_ARRIVAL_H

#include "ddc_types.h"

#ifdef __cplusplus
extern "C" {
#endif

#define DDC_ARRIVAL_DRIVING 0
#define DDC_ARRIVAL_SETTLING 1
#define DDC_ARRIVAL_TURNING 2
#define DDC_ARRIVAL_ARRIVED 3

typedef struct {
    float radius;      /* [m] arrived inside this distance to the goal point, > 0 */
    float release;     /* [m] driving again beyond this, > radius */
    float heading_tol; /* [rad] final heading tolerance, > 0 */
    float k_theta;     /* [1/s] final-turn gain, > 0 */
    float omega_max;   /* [rad/s] final-turn rate limit, > 0 */
    float omega_min;   /* [rad/s] least final-turn rate, 0..omega_max */
    float coast;          /* [s] the robot's coast-down time constant (0: stops dead) */
    uint8_t rest_samples; /* samples without a count that make "at rest", >= 1 */
    uint8_t max_turns;    /* final turns at most, >= 1 */
} ddc_arrival_config_t;

typedef struct {
    uint8_t state; /* DDC_ARRIVAL_* */
    uint8_t quiet; /* samples in a row without a count */
    int8_t turn;   /* sign of the final turn under way, 0 before it starts */
    float rate;    /* [rad/s] measured turn rate, averaged (weight 1/4 per sample) */
    uint8_t turns; /* final turns started */
} ddc_arrival_t;

void ddc_arrival_reset(ddc_arrival_t *state);

/* One sample: the pose, the goal point, its heading goal_theta [rad] (used when has_theta),
 * the turn rate measured over the last sample [rad/s] (heading change / dt), whether both
 * wheels counted nothing over it (quiet), and the law's command, rewritten in place;
 * returns the state. */
uint8_t ddc_arrival_step(const ddc_arrival_config_t *config, ddc_arrival_t *state,
                         const ddc_pose_t *pose, const ddc_point_t *goal, float goal_theta,
                         uint8_t has_theta, float turn_rate, uint8_t quiet,
                         ddc_twist_t *command);

#ifdef __cplusplus
}
#endif

#endif /* DDC_ARRIVAL_H */
