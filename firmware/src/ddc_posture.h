/* Posture stabilisation by a running reference: reach a point with a heading (thesis 4.4).
 *
 * With d the distance to the goal, beta the pointing angle, theta_ref the goal heading and
 * alpha_d = wrap(beta - theta_ref), the running reference is the goal rotated about the
 * robot by alpha_d, x_t = x + d cos(2 beta - theta_ref), y_t = y + d sin(2 beta - theta_ref)
 * (eqs 4.38-4.39; the thesis sketch writes cos for the sine), and the cartesian law is
 * applied to it (4.40-4.44):
 *
 *     e = wrap(2 beta - theta_ref - theta),  v = k_s d cos(e),  omega = k_theta e
 *
 * Stable near the goal for k_theta > k_s > 0 (4.53). With allow_reverse the robot drives
 * backwards while it is in front of the goal (|alpha_d| > pi/2, with a hysteresis of pi/6):
 * the same law for the robot turned by pi, which flips the sign of v only. Inside
 * singular_radius the law turns onto the goal heading (4.45-4.46) with the speed projected on
 * the heading: v = k_s d cos(beta - theta), omega = k_theta wrap(theta_ref - theta). Inside
 * stop_radius the command is zero. A goal without heading makes it the cartesian law.
 *
 * This is diffdrive.controllers.posture.posture_command; the config's field order is that of
 * PostureConfig.pack().
 */
#ifndef DDC_POSTURE_H
#define DDC_POSTURE_H

#include "ddc_types.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Modes, as diffdrive.controllers.posture.POSTURE_MODES. */
#define DDC_POSTURE_FORWARD 0
#define DDC_POSTURE_REVERSE 1
#define DDC_POSTURE_FINAL_TURN 2
#define DDC_POSTURE_STOPPED 3

typedef struct {
    float k_s;             /* [1/s], > 0 */
    float k_theta;         /* [1/s], > k_s for stability */
    float v_max;           /* [m/s], may be INFINITY */
    float omega_max;       /* [rad/s], may be INFINITY */
    float stop_radius;     /* [m], >= 0 */
    float singular_radius; /* [m], >= 0 */
    uint8_t allow_reverse; /* nonzero: drive backwards when in front of the goal */
} ddc_posture_config_t;

typedef struct {
    int8_t direction; /* 0 before the first decision, +1 forwards, -1 backwards */
    uint8_t mode;     /* DDC_POSTURE_* of the last step */
} ddc_posture_t;

void ddc_posture_reset(ddc_posture_t *state);

/* Command towards goal (x, y, theta); has_theta = 0 ignores goal->theta. Returns the mode. */
uint8_t ddc_posture_step(const ddc_posture_config_t *config, ddc_posture_t *state,
                         const ddc_pose_t *pose, const ddc_pose_t *goal, uint8_t has_theta,
                         ddc_twist_t *command);

#ifdef __cplusplus
}
#endif

#endif /* DDC_POSTURE_H */
