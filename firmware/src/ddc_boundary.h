/* Boundary following (thesis section 5.3), and Bug2 with an m-line tolerance: one state
 * machine. This is diffdrive.behaviours.boundary, float for float.
 *
 * With (x_o, y_o) the nearest obstacle point of all readings, d_o its distance, beta_ao =
 * atan2(y - y_o, x - x_o) the avoid heading (eq 5.3) and d_ref = (d_avoid + d_follow) / 2:
 *
 *     go_to_goal (0)  the cartesian law (eqs 5.1-5.2)
 *     follow     (1)  e = wrap(beta_ao + s (pi/2 + delta) - theta), s = +1 counter-clockwise
 *                     (5.11), -1 clockwise (5.12); delta = clip(k_d (d_o - d_ref), -pi/3,
 *                     pi/3) keeps the robot in the middle of the band
 *     avoid      (2)  e = wrap(beta_ao - theta) (5.5), with the held turn: while
 *                     |e| > pi - hold_band, e = turn |e| with turn = -s (s = 0 counts as -1),
 *                     the sense that puts the boundary on the side following keeps it
 *                     (ddc_avoid_hold_turn)
 *
 * and in follow and avoid v = k_o d_o max(0, cos e), omega = k_theta_o e; the shared limits
 * and the guard (ddc_avoid_finish) apply to every mode.
 *
 * "Blocked": the goal lies beyond the obstacle point, cos(goal bearing - obstacle bearing) > 0.
 * Transitions, once per sample, in this order:
 *
 *     go_to_goal -> avoid       d_o < d_avoid                   (records d_tau, chooses s)
 *     go_to_goal -> follow      d_o <= d_follow and blocked     (records d_tau, chooses s)
 *     follow     -> go_to_goal  nothing seen, or d_goal < d_tau - progress and not blocked
 *                               (and, with mline_tolerance > 0, within it of the line
 *                               from the first pose after reset to the goal: Bug2)
 *     follow     -> avoid       d_o < d_avoid
 *     avoid      -> go_to_goal  nothing seen
 *     avoid      -> follow      d_o > d_ref
 *
 * d_tau is the goal distance when the robot leaves go_to_goal; s is chosen then and kept for
 * the whole boundary: DDC_BOUNDARY_AUTO takes the side whose follow heading is nearer the
 * goal's bearing (counter-clockwise on a tie).
 *
 * The config's float order is BoundaryFollowingConfig.pack()'s but for direction, a code
 * kept last.
 */
#ifndef DDC_BOUNDARY_H
#define DDC_BOUNDARY_H

#include "ddc_avoid_common.h"
#include "ddc_cartesian.h"
#include "ddc_types.h"

#ifdef __cplusplus
extern "C" {
#endif

#define DDC_BOUNDARY_GO_TO_GOAL 0
#define DDC_BOUNDARY_FOLLOW 1
#define DDC_BOUNDARY_AVOID 2

/* direction codes (BoundaryFollowingConfig.direction) */
#define DDC_BOUNDARY_AUTO 0
#define DDC_BOUNDARY_CCW 1
#define DDC_BOUNDARY_CW 2

typedef struct {
    ddc_avoid_limits_t limits;       /* v_max, omega_max, stop_radius, guard */
    ddc_cartesian_config_t goal_law; /* go to goal (its own limits open) */
    float k_o;                       /* speed gain [1/s], > 0 */
    float k_theta_o;                 /* turn gain in follow and avoid [1/s], > 0 */
    float d_avoid;                   /* inner guard [m], > 0 */
    float d_follow;                  /* outer guard [m], > d_avoid */
    float k_d;                       /* distance-keeping gain [rad/m], >= 0 */
    float progress;                  /* how much closer than d_tau to leave [m], >= 0 */
    float mline_tolerance;           /* [m]; 0: boundary following, > 0: Bug2 */
    float hold_band;                 /* avoid's held-turn band [rad], [0, pi/2); 0: off */
    uint8_t direction;               /* DDC_BOUNDARY_AUTO, _CCW or _CW */
} ddc_boundary_config_t;

typedef struct {
    uint8_t mode;      /* DDC_BOUNDARY_* (first: read at offset 0) */
    int8_t direction;  /* s: +1, -1, or 0 before the first choice */
    uint8_t has_start; /* Bug2: the start is recorded */
    int8_t turn;       /* avoid's held sense of turn: +1, -1, 0 for none */
    float d_tau;       /* goal distance on leaving go_to_goal [m] */
    ddc_point_t start; /* Bug2: the first pose after reset [m] */
} ddc_boundary_t;

void ddc_boundary_reset(ddc_boundary_t *state);

/* One sample (see ddc_switching_step); returns the new mode. */
uint8_t ddc_boundary_step(const ddc_boundary_config_t *config, ddc_boundary_t *state,
                          const ddc_pose_t *pose, const ddc_point_t *goal,
                          const ddc_reading_t *readings, uint8_t count, ddc_twist_t *command);

#ifdef __cplusplus
}
#endif

#endif /* DDC_BOUNDARY_H */
