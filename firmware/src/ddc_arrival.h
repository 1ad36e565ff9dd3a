/* Arrival at a goal, latched with hysteresis, and the final turn to a goal heading.
 *
 * A position-only stop test lets a robot that coasts out of the stop circle start again
 * and loop; a law whose singular branch is inside its stop radius never turns to the goal
 * heading. This unit owns the end of a run instead:
 *
 *   DRIVING   the law's command passes through; at distance <= radius: TURNING when the
 *             goal has a heading, else ARRIVED
 *   TURNING   v = 0, omega = k_theta * e_theta (saturated at omega_max, at least
 *             omega_min in magnitude so that the wheels' dead band cannot hold it short),
 *             e_theta = wrap(goal heading - heading); ARRIVED once |e_theta| <= heading_tol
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
#define DDC_ARRIVAL_TURNING 1
#define DDC_ARRIVAL_ARRIVED 2

typedef struct {
    float radius;      /* [m] arrived inside this distance to the goal point, > 0 */
    float release;     /* [m] driving again beyond this, > radius */
    float heading_tol; /* [rad] final heading tolerance, > 0 */
    float k_theta;     /* [1/s] final-turn gain, > 0 */
    float omega_max;   /* [rad/s] final-turn rate limit, > 0 */
    float omega_min;   /* [rad/s] least final-turn rate, 0..omega_max */
} ddc_arrival_config_t;

typedef struct {
    uint8_t state; /* DDC_ARRIVAL_* */
} ddc_arrival_t;

void ddc_arrival_reset(ddc_arrival_t *state);

/* One sample: the pose, the goal (its theta used when has_theta) and the law's command,
 * rewritten in place; returns the state. */
uint8_t ddc_arrival_step(const ddc_arrival_config_t *config, ddc_arrival_t *state,
                         const ddc_pose_t *pose, const ddc_pose_t *goal, uint8_t has_theta,
                         ddc_twist_t *command);

#ifdef __cplusplus
}
#endif

#endif /* DDC_ARRIVAL_H */
