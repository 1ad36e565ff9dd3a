#include "ddc_path.h"

void ddc_path_reset(ddc_path_t *state)
{
    state->index = 0;
}

uint8_t ddc_path_step(const ddc_path_config_t *config, ddc_path_t *state, const ddc_pose_t *pose,
                      ddc_twist_t *command)
{
    uint8_t last = (uint8_t)(config->count - 1u);
    uint8_t i = state->index;
    float r2 = config->lookahead * config->lookahead;
    if (i > last) {
        i = last;
    }
    while (i < last) {
        float dx = config->waypoints[i].x - pose->x;
        float dy = config->waypoints[i].y - pose->y;
        if (dx * dx + dy * dy < r2) {
            ++i;
        } else {
            break;
        }
    }
    state->index = i;
    (void)ddc_cartesian_step(&config->law, pose, &config->waypoints[i], command);
    return i;
}
