#include "ddc_arrival.h"

#include <math.h>

#include "ddc_angles.h"

void ddc_arrival_reset(ddc_arrival_t *state)
{
    state->state = DDC_ARRIVAL_DRIVING;
}

uint8_t ddc_arrival_step(const ddc_arrival_config_t *config, ddc_arrival_t *state,
                         const ddc_pose_t *pose, const ddc_pose_t *goal, uint8_t has_theta,
                         ddc_twist_t *command)
{
    float dx = goal->x - pose->x;
    float dy = goal->y - pose->y;
    float d = sqrtf(dx * dx + dy * dy);
    if (state->state == DDC_ARRIVAL_DRIVING) {
        if (d <= config->radius) {
            state->state = has_theta ? DDC_ARRIVAL_TURNING : DDC_ARRIVAL_ARRIVED;
        }
    } else if (d > config->release) {
        state->state = DDC_ARRIVAL_DRIVING;
    }
    if (state->state == DDC_ARRIVAL_TURNING) {
        float e = ddc_wrap_to_pi(goal->theta - pose->theta);
        if (fabsf(e) <= config->heading_tol) {
            state->state = DDC_ARRIVAL_ARRIVED;
        } else {
            float w = ddc_saturatef(config->k_theta * e, config->omega_max);
            if (fabsf(w) < config->omega_min) {
                w = e > 0.0f ? config->omega_min : -config->omega_min;
            }
            command->v = 0.0f;
            command->omega = w;
        }
    }
    if (state->state == DDC_ARRIVAL_ARRIVED) {
        command->v = 0.0f;
        command->omega = 0.0f;
    }
    return state->state;
}
