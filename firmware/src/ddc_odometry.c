#include "ddc_odometry.h"

#include <math.h>

#include "ddc_angles.h"

/* Below this |h| the series 1 - h^2/6 + h^4/120 is exact to far better than float's epsilon
 * (the first dropped term is h^6/5040 < 2e-16) and avoids 0/0. */
#define DDC_SINC_SERIES_BELOW 1e-2f

void ddc_odometry_config_init(ddc_odometry_config_t *config, float wheel_radius,
                              float wheel_separation, uint16_t ticks_per_rev, uint8_t method)
{
    config->metres_per_tick = DDC_TWO_PI * wheel_radius / (float)ticks_per_rev;
    config->wheel_separation = wheel_separation;
    config->method = method;
}

float ddc_sinc(float h)
{
    if (fabsf(h) < DDC_SINC_SERIES_BELOW) {
        float h2 = h * h;
        return 1.0f - h2 / 6.0f + h2 * h2 / 120.0f;
    }
    return sinf(h) / h;
}

void ddc_arc_increment(float theta, float ds, float dtheta, float *dx, float *dy)
{
    float h = 0.5f * dtheta;
    float f = ds * ddc_sinc(h);
    *dx = f * cosf(theta + h);
    *dy = f * sinf(theta + h);
}

void ddc_odometry_step(const ddc_odometry_config_t *config, ddc_pose_t *pose, float ticks_left,
                       float ticks_right)
{
    float s_l = ticks_left * config->metres_per_tick;
    float s_r = ticks_right * config->metres_per_tick;
    float ds = 0.5f * (s_l + s_r);
    float dtheta = (s_r - s_l) / config->wheel_separation;
    float dx;
    float dy;
    if (config->method == DDC_ODOMETRY_EULER) {
        dx = ds * cosf(pose->theta);
        dy = ds * sinf(pose->theta);
    } else {
        ddc_arc_increment(pose->theta, ds, dtheta, &dx, &dy);
    }
    pose->x += dx;
    pose->y += dy;
    pose->theta = ddc_wrap_to_pi(pose->theta + dtheta);
}
