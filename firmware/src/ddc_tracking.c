#include "ddc_tracking.h"

#include <math.h>

#include "ddc_angles.h"

void ddc_tracking_reference(const ddc_tracking_config_t *config, float t, ddc_pose_t *pose,
                            float *speed, float *turn_rate)
{
    float v = config->speed;
    float a = config->size;
    float w;
    float dx;
    float dy;
    float ddx;
    float ddy;
    float s;
    if (config->reference < 0.5f) { /* line along +x from the centre */
        pose->x = config->center_x + v * t;
        pose->y = config->center_y;
        pose->theta = 0.0f;
        *speed = v;
        *turn_rate = 0.0f;
        return;
    }
    if (config->reference < 1.5f) { /* circle from (cx, cy - R), counter-clockwise */
        w = v / a;
        pose->x = config->center_x + a * sinf(w * t);
        pose->y = config->center_y - a * cosf(w * t);
        pose->theta = w * t;
        *speed = v;
        *turn_rate = w;
        return;
    }
    /* Gerono's lemniscate x = A sin(w t), y = (A/2) sin(2 w t), speed v at its centre */
    w = v / (1.41421356f * a);
    dx = a * w * cosf(w * t);
    dy = a * w * cosf(2.0f * w * t);
    ddx = -a * w * w * sinf(w * t);
    ddy = -2.0f * a * w * w * sinf(2.0f * w * t);
    s = sqrtf(dx * dx + dy * dy);
    pose->x = config->center_x + a * sinf(w * t);
    pose->y = config->center_y + 0.5f * a * sinf(2.0f * w * t);
    pose->theta = atan2f(dy, dx);
    *speed = s;
    *turn_rate = (dx * ddy - dy * ddx) / (s * s);
}

void ddc_tracking_step(const ddc_tracking_config_t *config, float t, const ddc_pose_t *pose,
                       ddc_twist_t *command)
{
    ddc_pose_t ref;
    float vr;
    float wr;
    float c = cosf(pose->theta);
    float s = sinf(pose->theta);
    float ex;
    float ey;
    float eth;
    ddc_tracking_reference(config, t, &ref, &vr, &wr);
    ex = c * (ref.x - pose->x) + s * (ref.y - pose->y);
    ey = -s * (ref.x - pose->x) + c * (ref.y - pose->y);
    eth = ddc_wrap_to_pi(ref.theta - pose->theta);
    command->v = ddc_saturatef(vr * cosf(eth) + config->k_x * ex, config->v_max);
    command->omega =
        ddc_saturatef(wr + vr * (config->k_y * ey + config->k_theta * sinf(eth)), config->omega_max);
}
