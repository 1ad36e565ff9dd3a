#include "ddc_switching.h"

#include <math.h>

#include "ddc_angles.h"

void ddc_switching_reset(ddc_switching_t *state)
{
    state->mode = DDC_SWITCHING_GO_TO_GOAL;
    state->has_obstacle = 0;
    state->obstacle.x = 0.0f;
    state->obstacle.y = 0.0f;
}

void ddc_obstacle_ahead(const ddc_pose_t *pose, float range, ddc_point_t *point)
{
    point->x = pose->x + range * cosf(pose->theta);
    point->y = pose->y + range * sinf(pose->theta);
}

uint8_t ddc_switching_step(const ddc_switching_config_t *config, ddc_switching_t *state,
                           const ddc_pose_t *pose, const ddc_point_t *goal,
                           const ddc_point_t *obstacle, ddc_twist_t *command, uint8_t *switched)
{
    uint8_t before = state->mode;
    uint8_t mode = before;
    float d_o = INFINITY;
    float ox = 0.0f;
    float oy = 0.0f;
    if (obstacle != 0) {
        state->obstacle = *obstacle;
        state->has_obstacle = 1;
    }
    if (state->has_obstacle) {
        ox = pose->x - state->obstacle.x;
        oy = pose->y - state->obstacle.y;
        d_o = sqrtf(ox * ox + oy * oy);
    }
    if (mode == DDC_SWITCHING_AVOID) {
        if (d_o > config->avoid_distance + config->hysteresis) {
            mode = DDC_SWITCHING_GO_TO_GOAL;
        }
    } else if (d_o < config->avoid_distance) {
        mode = DDC_SWITCHING_AVOID;
    }
    if (mode == DDC_SWITCHING_AVOID) {
        float e = ddc_wrap_to_pi(atan2f(oy, ox) - pose->theta);
        command->v = ddc_saturatef(config->k_do * d_o, config->goal_law.v_max);
        command->omega = ddc_saturatef(config->k_theta_o * e, config->goal_law.omega_max);
    } else if (ddc_cartesian_step(&config->goal_law, pose, goal, command)
               == DDC_CARTESIAN_STOPPED) {
        mode = DDC_SWITCHING_STOPPED;
    } else {
        mode = DDC_SWITCHING_GO_TO_GOAL;
    }
    state->mode = mode;
    *switched = (uint8_t)(mode != before);
    return mode;
}
