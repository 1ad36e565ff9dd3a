/* Switching obstacle avoidance (thesis 5.1): go to the goal with the cartesian law, and
 * switch to "avoid" while an obstacle point is nearer than avoid_distance.
 *
 * Avoid drives away from the obstacle point (x_o, y_o) along beta_ao = atan2(y - y_o, x - x_o)
 * (eq 5.3 writes -atan((y_o - y) / (x_o - x)), which is the pointing angle reflected about
 * the x axis, not its opposite): v = k_do d_o (5.6, saturated at v_max),
 * omega = k_theta_o wrap(beta_ao - theta) (5.5, 5.7, wrapped where the thesis does not).
 * The behaviour returns to the goal once d_o exceeds avoid_distance + hysteresis, so that it
 * does not chatter on the threshold. The last obstacle point seen is remembered (a forward
 * IR sensor loses sight of it as soon as the robot turns away).
 */
#ifndef DDC_SWITCHING_H
#define DDC_SWITCHING_H

#include "ddc_cartesian.h"
#include "ddc_types.h"

#ifdef __cplusplus
extern "C" {
#endif

#define DDC_SWITCHING_GO_TO_GOAL 0
#define DDC_SWITCHING_AVOID 1
#define DDC_SWITCHING_STOPPED 2

typedef struct {
    ddc_cartesian_config_t goal_law; /* go to goal */
    float k_do;                      /* avoid speed gain [1/s], > 0 */
    float k_theta_o;                 /* avoid heading gain [1/s], > 0 */
    float avoid_distance;            /* switch to avoid below this obstacle distance [m] */
    float hysteresis;                /* back to the goal above avoid_distance + this [m] */
} ddc_switching_config_t;

typedef struct {
    uint8_t mode;         /* DDC_SWITCHING_* */
    uint8_t has_obstacle; /* an obstacle point is remembered */
    ddc_point_t obstacle; /* the last one seen [m] */
} ddc_switching_t;

void ddc_switching_reset(ddc_switching_t *state);

/* One step. obstacle: the point seen this sample, or NULL for none. Returns the mode;
 * *switched is set to 1 when the mode changed this step (an event to log), else 0. */
uint8_t ddc_switching_step(const ddc_switching_config_t *config, ddc_switching_t *state,
                           const ddc_pose_t *pose, const ddc_point_t *goal,
                           const ddc_point_t *obstacle, ddc_twist_t *command, uint8_t *switched);

/* The point a forward range sensor at `range` [m] sees, for the robot at pose. */
void ddc_obstacle_ahead(const ddc_pose_t *pose, float range, ddc_point_t *point);

#ifdef __cplusplus
}
#endif

#endif /* DDC_SWITCHING_H */
