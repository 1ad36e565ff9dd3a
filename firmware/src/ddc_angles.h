/* Angle wrapping to the half-open interval (-pi, pi]. */
#ifndef DDC_ANGLES_H
#define DDC_ANGLES_H

#include "ddc_types.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Wrap an angle [rad] to (-pi, pi]: wrap(pi) == pi, wrap(-pi) == pi. */
float ddc_wrap_to_pi(float angle);

/* Wrapped difference a - b [rad], in (-pi, pi]. */
float ddc_angle_diff(float a, float b);

#ifdef __cplusplus
}
#endif

#endif /* DDC_ANGLES_H */
