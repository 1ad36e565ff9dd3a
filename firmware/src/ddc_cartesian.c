#include "ddc_cartesian.h"

#include <math.h>

#include "ddc_angles.h"

uint8_t ddc_cartesian_step(const ddc_cartesian_config_t *config, const ddc_pose_t *pose,
                           const ddc_point_t *goal, ddc_twist_t *command)
{
    float ex = goal->x - pose->x;
    float ey = goal->y - pose->y;
    float d = sqrtf(ex * ex + ey * ey);
    float e_theta;
    if (d <= config->stop_radius) {
        command->v = 0.0f;
        command->omega = 0.0f;
        return DDC_CARTESIAN_STOPPED;
    }
    if (d <= config->singular_radius) {
        /* the pointing angle is meaningless here: stop rather than drive on (which circles) */
        command->v = 0.0f;
        command->omega = 0.0f;
        return DDC_CARTESIAN_SINGULAR;
    }
    e_theta = ddc_wrap_to_pi(atan2f(ey, ex) - pose->theta);
    command->v = ddc_saturatef(config->k_s * d * cosf(e_theta), config->v_max);
    command->omega = ddc_saturatef(config->k_theta * e_theta, config->omega_max);
    return DDC_CARTESIAN_DRIVING;
}
