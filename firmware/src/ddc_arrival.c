#include "ddc_arrival.h"

#include <math.h>

#include "ddc_angles.h"

void ddc_arrival_reset(ddc_arrival_t *state)
{
    state->state = DDC_ARRIVAL_DRIVING;
    state->quiet = 0;
    state->turn = 0;
    state->turns = 0;
    state->rate = 0.0f;
}

static void stop(ddc_twist_t *command)
{
    command->v = 0.0f;
    command->omega = 0.0f;
}

uint8_t ddc_arrival_step(const ddc_arrival_config_t *config, ddc_arrival_t *state,
                         const ddc_pose_t *pose, const ddc_point_t *goal, float goal_theta,
                         uint8_t has_theta, float turn_rate, uint8_t quiet,
                         ddc_twist_t *command)
{
    float dx = goal->x - pose->x;
    float dy = goal->y - pose->y;
    float d = sqrtf(dx * dx + dy * dy);
    float e = ddc_wrap_to_pi(goal_theta - pose->theta);
    state->rate += 0.25f * (turn_rate - state->rate);
    if (!quiet) {
        state->quiet = 0;
    } else if (state->quiet < 255u) {
        ++state->quiet;
    }
    if (state->state == DDC_ARRIVAL_DRIVING) {
        if (d <= config->radius) {
            state->state = has_theta ? DDC_ARRIVAL_SETTLING : DDC_ARRIVAL_ARRIVED;
            state->turns = 0;
        }
    } else if (d > config->release) {
        ddc_arrival_reset(state);
        return state->state; /* pushed away: the law's command again */
    }
    if (state->state == DDC_ARRIVAL_SETTLING) {
        stop(command);
        if (state->quiet < config->rest_samples) {
            return state->state;
        }
        if (fabsf(e) <= config->heading_tol || state->turns >= config->max_turns) {
            state->state = DDC_ARRIVAL_ARRIVED;
        } else {
            state->state = DDC_ARRIVAL_TURNING;
            state->turn = (int8_t)(e > 0.0f ? 1 : -1);
            ++state->turns;
        }
    }
    if (state->state == DDC_ARRIVAL_TURNING) {
        float w = ddc_saturatef(config->k_theta * e, config->omega_max);
        if (fabsf(w) < config->omega_min) {
            w = e > 0.0f ? config->omega_min : -config->omega_min;
        }
        if ((e > 0.0f ? 1 : -1) != state->turn
            || fabsf(e) <= config->heading_tol + fabsf(state->rate) * config->coast) {
            state->state = DDC_ARRIVAL_SETTLING; /* let it coast to rest, then look again */
            state->quiet = 0;
            stop(command);
        } else {
            command->v = 0.0f;
            command->omega = w;
        }
    }
    if (state->state == DDC_ARRIVAL_ARRIVED) {
        stop(command);
    }
    return state->state;
}
