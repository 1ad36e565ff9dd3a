/* Wheel-speed PI in velocity form, on encoder ticks per sample (thesis firmware, ch. 4.1).
 *
 * With e_k = target_k - measured_k [ticks per sample]:
 *
 *     u_k = clamp(u_{k-1} + kp * (e_k - e_{k-1}) + ki * e_{k-1}, out_min, out_max)
 *
 * The state is the clamped output itself, so while the output sits at a limit the
 * integral part cannot grow past it (anti-windup): the first sample with an error of the
 * other sign moves the output off the limit at once. The integral term uses the previous
 * error, as the thesis firmware does (forward-Euler integration).
 *
 * out_min = -out_max gives a signed PWM command for encoders that sense direction;
 * out_min = 0 gives the unsigned command that single-channel encoders need (the
 * thesis robot: the wheel can only be driven forward); with out_min >= 0 a negative
 * target is treated as zero. This is diffdrive.controllers.wheel_pi's firmware form.
 */
#ifndef DDC_WHEEL_PI_H
#define DDC_WHEEL_PI_H

#include "ddc_types.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Thesis firmware gains and the 8-bit PWM range. */
#define DDC_WHEEL_PI_THESIS_KP 50.0f
#define DDC_WHEEL_PI_THESIS_KI 5.0f
#define DDC_PWM_MAX 255.0f

typedef struct {
    float kp;      /* proportional gain [PWM counts per tick per sample] */
    float ki;      /* integral gain [PWM counts per tick per sample, per sample] */
    float out_min; /* lower output limit [PWM counts]: 0 (unsigned) or -out_max (signed) */
    float out_max; /* upper output limit [PWM counts], > out_min */
} ddc_wheel_pi_config_t;

typedef struct {
    float output;     /* last (clamped) output u_{k-1} */
    float last_error; /* e_{k-1} [ticks per sample] */
} ddc_wheel_pi_t;

/* Thesis gains, PWM range 255, signed (signed_output != 0) or unsigned output. */
void ddc_wheel_pi_config_thesis(ddc_wheel_pi_config_t *config, uint8_t signed_output);

/* Zero the state (output and error memory); gains are untouched. */
void ddc_wheel_pi_reset(ddc_wheel_pi_t *state);

/* One sample: returns the new output u_k [PWM counts]. */
float ddc_wheel_pi_step(const ddc_wheel_pi_config_t *config, ddc_wheel_pi_t *state,
                        float target_ticks, float measured_ticks);

/* Wheel speed [rad/s] to the ticks one sample of dt [s] should count. */
float ddc_wheel_ticks_per_sample(float wheel_speed, uint16_t ticks_per_rev, float dt);

#ifdef __cplusplus
}
#endif

#endif /* DDC_WHEEL_PI_H */
