/* Odometry: the pose estimate from wheel-encoder ticks (thesis eqs 3.16-3.21).
 *
 * Each control sample turns the ticks counted since the previous sample into wheel
 * arc lengths s = ticks * metres_per_tick, then into the advance ds = (s_l + s_r) / 2 and
 * the turn dtheta = (s_r - s_l) / wheel_separation, and integrates them either by Euler
 * (3.16-3.18) or along the exact arc (3.19-3.21) written in the continuous form
 *
 *     dx = ds * sinc(h) * cos(theta + h),  dy = ds * sinc(h) * sin(theta + h),  h = dtheta / 2
 *
 * which equals the thesis's arc for dtheta != 0 and needs no separate straight-line branch
 * (a Taylor series replaces sin(h)/h for tiny h). The heading is kept wrapped to (-pi, pi].
 *
 * Single-channel encoders count without sign: the caller gives each count the sign of the
 * wheel's commanded direction.
 */
#ifndef DDC_ODOMETRY_H
#define DDC_ODOMETRY_H

#include "ddc_types.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Integration methods; the values match diffdrive.kinematics.INTEGRATORS. */
#define DDC_ODOMETRY_EULER 0
#define DDC_ODOMETRY_ARC 1

typedef struct {
    float metres_per_tick;  /* wheel arc per tick [m] = 2 pi R / ticks_per_rev, > 0 */
    float wheel_separation; /* L [m], > 0 */
    uint8_t method;         /* DDC_ODOMETRY_EULER or DDC_ODOMETRY_ARC */
} ddc_odometry_config_t;

/* Fill a config from the robot's geometry. */
void ddc_odometry_config_init(ddc_odometry_config_t *config, float wheel_radius,
                              float wheel_separation, uint16_t ticks_per_rev, uint8_t method);

/* sin(h) / h, continuous through h = 0. */
float ddc_sinc(float h);

/* Displacement (dx, dy) [m] of an arc of length ds [m] turning by dtheta [rad] from heading
 * theta [rad]. */
void ddc_arc_increment(float theta, float ds, float dtheta, float *dx, float *dy);

/* Advance pose by one sample's signed tick counts (left, right). */
void ddc_odometry_step(const ddc_odometry_config_t *config, ddc_pose_t *pose, float ticks_left,
                       float ticks_right);

#ifdef __cplusplus
}
#endif

#endif /* DDC_ODOMETRY_H */
