/* From a (v, omega) command to the two wheels' PWM: the inverse wheel map (thesis eq 4.5)
 * followed by one velocity-form PI per wheel on ticks per sample.
 *
 * A wheel asked for exactly zero speed gets zero PWM and its PI starts afresh: the velocity
 * form would otherwise bounce back to (kp - ki) times the last count and creep for ever.
 * With a signed output, a wheel asked to turn the other way than its PI's last output
 * also starts afresh (from zero duty), so it reverses at once instead of unwinding its
 * old output over many samples (and is never driven against its request meanwhile).
 *
 * If the PI's out_min is >= 0 (single-channel encoders, which cannot sense direction),
 * negative wheel-speed requests are clamped to zero before the PI, as the thesis firmware
 * does: that robot can neither reverse nor spin in place.
 */
#ifndef DDC_DRIVE_H
#define DDC_DRIVE_H

#include "ddc_types.h"
#include "ddc_wheel_pi.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    float wheel_radius;     /* R [m], > 0 */
    float wheel_separation; /* L [m], > 0 */
    uint16_t ticks_per_rev; /* encoder ticks per wheel revolution, > 0 */
    ddc_wheel_pi_config_t pi;
} ddc_drive_config_t;

typedef struct {
    ddc_wheel_pi_t wheel[2]; /* (left, right) */
} ddc_drive_t;

/* Wheel speeds (left, right) [rad/s] for a twist (eq 4.5). */
void ddc_twist_to_wheels(const ddc_twist_t *twist, float wheel_radius, float wheel_separation,
                         float wheel_speeds[2]);

/* Twist for wheel speeds (left, right) [rad/s] (eq 3.1). */
void ddc_wheels_to_twist(const float wheel_speeds[2], float wheel_radius, float wheel_separation,
                         ddc_twist_t *twist);

void ddc_drive_reset(ddc_drive_t *state);

/* Scale a twist down (v and omega by one factor, so the path's curvature is kept) until
 * neither wheel is asked for more than wheel_speed_max [rad/s] (> 0): what the wheels can
 * really do, before the obstacle guard looks at it. Returns the factor (<= 1). */
float ddc_drive_reachable(ddc_twist_t *twist, float wheel_radius, float wheel_separation,
                          float wheel_speed_max);

/* One sample of dt [s]: measured_ticks are this sample's counts (left, right); writes the
 * PWM commands (left, right) [counts, within the PI's output range]. */
void ddc_drive_step(const ddc_drive_config_t *config, ddc_drive_t *state,
                    const ddc_twist_t *command, const float measured_ticks[2], float dt,
                    float pwm[2]);

#ifdef __cplusplus
}
#endif

#endif /* DDC_DRIVE_H */
