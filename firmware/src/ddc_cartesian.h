/* Cartesian stabilisation: drive to a point, heading free (thesis section 4.3).
 *
 * With d the distance to the goal (eq 4.20), beta the pointing angle (4.21) and
 * e = wrap(beta - theta) (4.22, wrapped where the thesis listings do not wrap):
 *
 *     v = k_s d cos(e)   (4.23, 4.26)      omega = k_theta e   (4.27)
 *
 * Inside singular_radius beta is ignored: v = k_s d, omega = 0 (4.28, 4.29). Inside
 * stop_radius the command is zero. v and omega are then saturated at v_max, omega_max
 * (INFINITY = no limit). The linearised error dynamics (4.32) are stable for
 * k_theta > k_s > 0 (4.33).
 *
 * The config's field order is that of diffdrive.controllers.cartesian.CartesianConfig.pack().
 */
#ifndef DDC_CARTESIAN_H
#define DDC_CARTESIAN_H

#include "ddc_types.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    float k_s;             /* distance gain [1/s], > 0 */
    float k_theta;         /* heading gain [1/s], > k_s for stability */
    float v_max;           /* [m/s], > 0, may be INFINITY */
    float omega_max;       /* [rad/s], > 0, may be INFINITY */
    float stop_radius;     /* [m], >= 0 (thesis firmware: 0.04) */
    float singular_radius; /* [m], >= 0 */
} ddc_cartesian_config_t;

/* What the law did this step. */
#define DDC_CARTESIAN_DRIVING 0  /* the full law */
#define DDC_CARTESIAN_SINGULAR 1 /* inside singular_radius: heading ignored */
#define DDC_CARTESIAN_STOPPED 2  /* inside stop_radius: zero command */

/* Command for pose towards goal; returns one of DDC_CARTESIAN_*. */
uint8_t ddc_cartesian_step(const ddc_cartesian_config_t *config, const ddc_pose_t *pose,
                           const ddc_point_t *goal, ddc_twist_t *command);

#ifdef __cplusplus
}
#endif

#endif /* DDC_CARTESIAN_H */
