/* Switching control (thesis section 5.1): go to the goal, or avoid while an obstacle is near.
 * This is diffdrive.behaviours.switching, float for float.
 *
 * With (x_o, y_o) the nearest obstacle point of all readings this sample and d_o its distance
 * (ddc_avoid_common.h), the modes are
 *
 *     go_to_goal (0)  the cartesian law towards the goal (eqs 5.1-5.2)
 *     avoid      (1)  e = wrap(atan2(y - y_o, x - x_o) - theta)      (5.3, 5.5)
 *                     v = k_o d_o max(0, cos e), omega = k_theta_o e (5.6, 5.7)
 *
 * and the transitions, checked once per sample:
 *
 *     go_to_goal -> avoid       d_o < d_avoid
 *     avoid      -> go_to_goal  d_o > d_clear (nothing seen counts as infinitely far)
 *
 * The band d_avoid <= d_o <= d_clear is the hysteresis. The shared limits and the approach
 * guard (ddc_avoid_finish) are applied to either mode's command.
 *
 * Held turn: while |e| > pi - hold_band in avoid, omega = k_theta_o turn |e| with the sense
 * `turn` taken when e entered that band: towards the goal's side, +1 (counter-clockwise) if
 * wrap(goal bearing - theta) >= 0, else -1 (ddc_avoid_hold_turn). The state remembers the
 * mode and that sense (0 outside the band and outside avoid).
 *
 * The config's float order is SwitchingConfig.pack()'s: limits, cartesian block, k_o,
 * k_theta_o, d_avoid, d_clear, hold_band.
 */
#ifndef DDC_SWITCHING_H
#define DDC_SWITCHING_H

#include "ddc_avoid_common.h"
#include "ddc_cartesian.h"
#include "ddc_types.h"

#ifdef __cplusplus
extern "C" {
#endif

#define DDC_SWITCHING_GO_TO_GOAL 0
#define DDC_SWITCHING_AVOID 1

typedef struct {
    ddc_avoid_limits_t limits;       /* v_max, omega_max, stop_radius, guard */
    ddc_cartesian_config_t goal_law; /* go to goal (its own limits open: INFINITY, 0) */
    float k_o;                       /* avoid speed gain [1/s], >= 0 */
    float k_theta_o;                 /* avoid turn gain [1/s], > 0 */
    float d_avoid;                   /* switch to avoid below this distance [m], > 0 */
    float d_clear;                   /* back to the goal above this distance [m], >= d_avoid */
    float hold_band;                 /* held-turn band [rad], [0, pi/2); 0 turns it off */
} ddc_switching_config_t;

typedef struct {
    uint8_t mode; /* DDC_SWITCHING_* (first: a debugger or emulator reads it at offset 0) */
    int8_t turn;  /* held sense of the avoid turn: +1, -1, 0 for none */
} ddc_switching_t;

void ddc_switching_reset(ddc_switching_t *state);

/* One sample: readings[0..count) of this sample (count may be 0), the pose estimate and the
 * goal; writes *command and returns the new mode. */
uint8_t ddc_switching_step(const ddc_switching_config_t *config, ddc_switching_t *state,
                           const ddc_pose_t *pose, const ddc_point_t *goal,
                           const ddc_reading_t *readings, uint8_t count, ddc_twist_t *command);

#ifdef __cplusplus
}
#endif

#endif /* DDC_SWITCHING_H */
