/* Tracking a time-parameterised reference: the Kanayama law (line, circle, figure eight).
 *
 * The reference robot's pose (x_r, y_r, theta_r), speed v_r and turn rate omega_r come from
 * its closed form at time t. With the tracking error in the robot's frame
 *
 *     e_x =  cos(theta) (x_r - x) + sin(theta) (y_r - y)
 *     e_y = -sin(theta) (x_r - x) + cos(theta) (y_r - y)
 *     e_theta = wrap(theta_r - theta)
 *
 * the command is v = v_r cos(e_theta) + k_x e_x, omega = omega_r + v_r (k_y e_y +
 * k_theta sin(e_theta)), saturated at v_max and omega_max (INFINITY = no limit).
 * The twin of diffdrive.controllers.tracking; the config's fields are those of
 * TrackingConfig in its packing order (the reference as its index).
 */
#ifndef DDC_TRACKING_H
#define DDC_TRACKING_H

#include "ddc_types.h"

#ifdef __cplusplus
extern "C" {
#endif

#define DDC_TRACKING_LINE 0
#define DDC_TRACKING_CIRCLE 1
#define DDC_TRACKING_EIGHT 2

typedef struct {
    float reference; /* DDC_TRACKING_LINE, _CIRCLE or _EIGHT (as a float, as packed) */
    float speed;     /* the reference's speed v_r [m/s], > 0 */
    float size;      /* circle radius, half-width of the eight [m], > 0 */
    float center_x;  /* [m] */
    float center_y;  /* [m] */
    float k_x;       /* along-track gain [1/s], > 0 */
    float k_y;       /* cross-track gain [1/m^2], > 0 */
    float k_theta;   /* heading gain [1/m], > 0 */
    float v_max;     /* [m/s], > 0, may be INFINITY */
    float omega_max; /* [rad/s], > 0, may be INFINITY */
} ddc_tracking_config_t;

/* The reference at time t [s]: its pose, speed [m/s] and turn rate [rad/s]. */
void ddc_tracking_reference(const ddc_tracking_config_t *config, float t, ddc_pose_t *pose,
                            float *speed, float *turn_rate);

/* Command at time t [s] for the robot at pose. */
void ddc_tracking_step(const ddc_tracking_config_t *config, float t, const ddc_pose_t *pose,
                       ddc_twist_t *command);

#ifdef __cplusplus
}
#endif

#endif /* DDC_TRACKING_H */
