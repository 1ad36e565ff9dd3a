#include "ddc_angles.h"

#include <math.h>

float ddc_wrap_to_pi(float angle)
{
    float w = angle - DDC_TWO_PI * floorf((angle + DDC_PI) / DDC_TWO_PI);
    /* Rounding can leave w a hair outside the interval; fold it back. */
    if (w <= -DDC_PI) {
        w += DDC_TWO_PI;
    } else if (w > DDC_PI) {
        w -= DDC_TWO_PI;
    }
    return w;
}

float ddc_angle_diff(float a, float b)
{
    return ddc_wrap_to_pi(a - b);
}
