#include "ddc_posture.h"

#include <math.h>

#include "ddc_angles.h"

#define DDC_HALF_PI (0.5f * DDC_PI)
#define DDC_POSTURE_HYSTERESIS (DDC_PI / 6.0f)

void ddc_posture_reset(ddc_posture_t *state)
{
    state->direction = 0;
    state->mode = DDC_POSTURE_FORWARD;
}

uint8_t ddc_posture_step(const ddc_posture_config_t *config, ddc_posture_t *state,
                         const ddc_pose_t *pose, const ddc_pose_t *goal, uint8_t has_theta,
                         ddc_twist_t *command)
{
    float ex = goal->x - pose->x;
    float ey = goal->y - pose->y;
    float d = sqrtf(ex * ex + ey * ey);
    float beta;
    float theta_ref;
    float alpha_d;
    float e_theta;
    int8_t direction;

    if (d <= config->stop_radius) {
        command->v = 0.0f;
        command->omega = 0.0f;
        state->mode = DDC_POSTURE_STOPPED;
        return state->mode;
    }
    beta = atan2f(ey, ex);
    if (d <= config->singular_radius) {
        float omega = has_theta ? config->k_theta * ddc_wrap_to_pi(goal->theta - pose->theta)
                                : 0.0f;
        command->v = ddc_saturatef(config->k_s * d * cosf(beta - pose->theta), config->v_max);
        command->omega = ddc_saturatef(omega, config->omega_max);
        state->mode = DDC_POSTURE_FINAL_TURN;
        return state->mode;
    }
    theta_ref = has_theta ? goal->theta : beta;
    alpha_d = ddc_wrap_to_pi(beta - theta_ref);
    direction = state->direction;
    if (!config->allow_reverse) {
        direction = 1;
    } else if (direction == 0) {
        direction = fabsf(alpha_d) <= DDC_HALF_PI ? 1 : -1;
    } else if (direction > 0 && fabsf(alpha_d) > DDC_HALF_PI + DDC_POSTURE_HYSTERESIS) {
        direction = -1;
    } else if (direction < 0 && fabsf(alpha_d) < DDC_HALF_PI - DDC_POSTURE_HYSTERESIS) {
        direction = 1;
    }
    state->direction = direction;
    state->mode = direction > 0 ? DDC_POSTURE_FORWARD : DDC_POSTURE_REVERSE;
    /* turning the robot and the goal heading by pi leaves this angle unchanged */
    e_theta = ddc_wrap_to_pi(2.0f * beta - theta_ref - pose->theta);
    command->v = ddc_saturatef((float)direction * config->k_s * d * cosf(e_theta), config->v_max);
    command->omega = ddc_saturatef(config->k_theta * e_theta, config->omega_max);
    return state->mode;
}
