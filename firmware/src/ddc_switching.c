#include "ddc_switching.h"

#include <math.h>

#include "ddc_angles.h"

void ddc_switching_reset(ddc_switching_t *state)
{
    state->mode = DDC_SWITCHING_GO_TO_GOAL;
    state->turn = 0;
}

uint8_t ddc_switching_step(const ddc_switching_config_t *config, ddc_switching_t *state,
                           const ddc_pose_t *pose, const ddc_point_t *goal,
                           const ddc_reading_t *readings, uint8_t count, ddc_twist_t *command)
{
    ddc_point_t obstacle;
    ddc_twist_t law;
    float d_o;
    float d_goal;
    uint8_t mode = state->mode;
    ddc_avoid_nearest(readings, count, pose, &obstacle, &d_o);
    if (mode == DDC_SWITCHING_GO_TO_GOAL && d_o < config->d_avoid) {
        mode = DDC_SWITCHING_AVOID;
    } else if (mode == DDC_SWITCHING_AVOID && d_o > config->d_clear) {
        mode = DDC_SWITCHING_GO_TO_GOAL;
    }
    state->mode = mode;
    d_goal = ddc_avoid_goal_distance(pose, goal);
    if (mode == DDC_SWITCHING_AVOID) {
        float side = ddc_wrap_to_pi(atan2f(goal->y - pose->y, goal->x - pose->x) - pose->theta);
        float e = ddc_avoid_hold_turn(ddc_avoid_away_error(pose, &obstacle), config->hold_band,
                                      (int8_t)(side >= 0.0f ? 1 : -1), &state->turn);
        float c = cosf(e);
        law.v = config->k_o * d_o * (c > 0.0f ? c : 0.0f);
        law.omega = config->k_theta_o * e;
    } else {
        state->turn = 0;
        ddc_cartesian_step(&config->goal_law, pose, goal, &law);
    }
    ddc_avoid_finish(&config->limits, readings, count, pose, law.v, law.omega, d_goal, command);
    return mode;
}
