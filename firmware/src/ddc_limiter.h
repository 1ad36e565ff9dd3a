/* Speed and acceleration limiter for one channel (v or omega).
 *
 * Each step moves the output towards the target by at most max_rate * dt, and keeps it
 * inside [-max_value, max_value]. Either limit may be INFINITY (no limit).
 */
#ifndef DDC_LIMITER_H
#define DDC_LIMITER_H

#include "ddc_types.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    float max_value; /* |output| limit [unit], > 0 */
    float max_rate;  /* |d output / dt| limit [unit/s], > 0 */
} ddc_limiter_config_t;

typedef struct {
    float value; /* last output [unit] */
} ddc_limiter_t;

/* Start from value (usually 0). */
void ddc_limiter_reset(ddc_limiter_t *state, float value);

/* One step of dt [s] > 0 towards target; returns the limited output. */
float ddc_limiter_step(const ddc_limiter_config_t *config, ddc_limiter_t *state, float target,
                       float dt);

/* A (v, omega) pair of limiters. */
typedef struct {
    ddc_limiter_config_t v;     /* [m/s], [m/s^2] */
    ddc_limiter_config_t omega; /* [rad/s], [rad/s^2] */
} ddc_twist_limiter_config_t;

typedef struct {
    ddc_limiter_t v;
    ddc_limiter_t omega;
} ddc_twist_limiter_t;

void ddc_twist_limiter_reset(ddc_twist_limiter_t *state);

/* Limit target into out (out may alias target). */
void ddc_twist_limiter_step(const ddc_twist_limiter_config_t *config, ddc_twist_limiter_t *state,
                            const ddc_twist_t *target, float dt, ddc_twist_t *out);

#ifdef __cplusplus
}
#endif

#endif /* DDC_LIMITER_H */
