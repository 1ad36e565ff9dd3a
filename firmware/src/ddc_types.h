/* Common types and helpers of the diffdrive C core.
 *
 * Units are SI (metres, seconds, radians). Wheel pairs are always ordered
 * (left, right): index DDC_LEFT = 0, DDC_RIGHT = 1.
 */
#ifndef DDC_TYPES_H
#define DDC_TYPES_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define DDC_PI 3.14159265358979323846f
#define DDC_TWO_PI 6.28318530717958647692f

#define DDC_LEFT 0
#define DDC_RIGHT 1

/* Planar pose: x [m], y [m], heading theta [rad]. */
typedef struct {
    float x;
    float y;
    float theta;
} ddc_pose_t;

/* Point in the plane [m]. */
typedef struct {
    float x;
    float y;
} ddc_point_t;

/* Unicycle command: forward speed v [m/s], turn rate omega [rad/s]. */
typedef struct {
    float v;
    float omega;
} ddc_twist_t;

/* Clamp value to [lo, hi]; a NaN value is returned unchanged. */
static inline float ddc_clampf(float value, float lo, float hi)
{
    if (value > hi) {
        return hi;
    }
    if (value < lo) {
        return lo;
    }
    return value;
}

/* Clamp value to [-limit, limit]; limit may be INFINITY. */
static inline float ddc_saturatef(float value, float limit)
{
    return ddc_clampf(value, -limit, limit);
}

/* Round a PWM command to the nearest integer count. */
static inline int16_t ddc_round_pwm(float value)
{
    return (int16_t)(value >= 0.0f ? value + 0.5f : value - 0.5f);
}

#ifdef __cplusplus
}
#endif

#endif /* DDC_TYPES_H */
