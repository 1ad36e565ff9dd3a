#include "ddc_boundary.h"

#include <math.h>

#include "ddc_angles.h"

#define DDC_BOUNDARY_DELTA_MAX (DDC_PI / 3.0f)

void ddc_boundary_reset(ddc_boundary_t *state)
{
    state->mode = DDC_BOUNDARY_GO_TO_GOAL;
    state->direction = 0;
    state->has_start = 0;
    state->turn = 0;
    state->d_tau = 0.0f;
    state->start.x = 0.0f;
    state->start.y = 0.0f;
}

/* Whether the goal lies beyond the obstacle point seen from the pose. */
static uint8_t blocked(const ddc_pose_t *pose, const ddc_point_t *goal, const ddc_point_t *obs)
{
    float to_goal = atan2f(goal->y - pose->y, goal->x - pose->x);
    float to_obs = atan2f(obs->y - pose->y, obs->x - pose->x);
    return (uint8_t)(cosf(to_goal - to_obs) > 0.0f);
}

static int8_t choose_direction(const ddc_boundary_config_t *config, const ddc_pose_t *pose,
                               const ddc_point_t *goal, const ddc_point_t *obs)
{
    float bearing;
    float bao;
    float ccw;
    float cw;
    if (config->direction == DDC_BOUNDARY_CCW) {
        return 1;
    }
    if (config->direction == DDC_BOUNDARY_CW) {
        return -1;
    }
    bearing = atan2f(goal->y - pose->y, goal->x - pose->x);
    bao = atan2f(pose->y - obs->y, pose->x - obs->x);
    ccw = fabsf(ddc_wrap_to_pi(bao + 0.5f * DDC_PI - bearing));
    cw = fabsf(ddc_wrap_to_pi(bao - 0.5f * DDC_PI - bearing));
    return (int8_t)(ccw <= cw ? 1 : -1);
}

static uint8_t on_mline(const ddc_boundary_config_t *config, const ddc_boundary_t *state,
                        const ddc_pose_t *pose, const ddc_point_t *goal)
{
    float lx;
    float ly;
    float length;
    if (!(config->mline_tolerance > 0.0f)) {
        return 1;
    }
    lx = goal->x - state->start.x;
    ly = goal->y - state->start.y;
    length = sqrtf(lx * lx + ly * ly);
    if (!(length > 0.0f)) {
        return 1;
    }
    return (uint8_t)(fabsf(lx * (pose->y - state->start.y) - ly * (pose->x - state->start.x))
                         / length
                     <= config->mline_tolerance);
}

uint8_t ddc_boundary_step(const ddc_boundary_config_t *config, ddc_boundary_t *state,
                          const ddc_pose_t *pose, const ddc_point_t *goal,
                          const ddc_reading_t *readings, uint8_t count, ddc_twist_t *command)
{
    ddc_point_t obs;
    ddc_twist_t law;
    float d_o;
    float d_goal;
    float d_ref = 0.5f * (config->d_avoid + config->d_follow);
    uint8_t seen;
    uint8_t mode = state->mode;
    uint8_t next = mode;
    if (config->mline_tolerance > 0.0f && !state->has_start) {
        state->has_start = 1;
        state->start.x = pose->x;
        state->start.y = pose->y;
    }
    d_goal = ddc_avoid_goal_distance(pose, goal);
    seen = ddc_avoid_nearest(readings, count, pose, &obs, &d_o);
    if (mode == DDC_BOUNDARY_GO_TO_GOAL) {
        if (seen && d_o < config->d_avoid) {
            next = DDC_BOUNDARY_AVOID;
        } else if (seen && d_o <= config->d_follow && blocked(pose, goal, &obs)) {
            next = DDC_BOUNDARY_FOLLOW;
        }
        if (next != DDC_BOUNDARY_GO_TO_GOAL) { /* a boundary starts: d_tau and the direction */
            state->d_tau = d_goal;
            state->direction = choose_direction(config, pose, goal, &obs);
        }
    } else if (mode == DDC_BOUNDARY_FOLLOW) {
        if (!seen) {
            next = DDC_BOUNDARY_GO_TO_GOAL;
        } else if (d_goal < state->d_tau - config->progress && !blocked(pose, goal, &obs)
                   && on_mline(config, state, pose, goal)) {
            next = DDC_BOUNDARY_GO_TO_GOAL;
        }
        if (next == DDC_BOUNDARY_FOLLOW && d_o < config->d_avoid) {
            next = DDC_BOUNDARY_AVOID;
        }
    } else {
        if (!seen) {
            next = DDC_BOUNDARY_GO_TO_GOAL;
        } else if (d_o > d_ref) {
            next = DDC_BOUNDARY_FOLLOW;
        }
    }
    state->mode = next;
    if (next != DDC_BOUNDARY_AVOID) {
        state->turn = 0;
    }
    if (next == DDC_BOUNDARY_GO_TO_GOAL) {
        ddc_cartesian_step(&config->goal_law, pose, goal, &law);
    } else {
        float e;
        float c;
        if (next == DDC_BOUNDARY_AVOID) {
            e = ddc_avoid_hold_turn(ddc_avoid_away_error(pose, &obs), config->hold_band,
                                    (int8_t)(state->direction > 0 ? -1 : 1), &state->turn);
        } else {
            float bao = atan2f(pose->y - obs.y, pose->x - obs.x);
            float delta = ddc_clampf(config->k_d * (d_o - d_ref), -DDC_BOUNDARY_DELTA_MAX,
                                     DDC_BOUNDARY_DELTA_MAX);
            e = ddc_wrap_to_pi(bao + (float)state->direction * (0.5f * DDC_PI + delta)
                               - pose->theta);
        }
        c = cosf(e);
        law.v = config->k_o * d_o * (c > 0.0f ? c : 0.0f);
        law.omega = config->k_theta_o * e;
    }
    ddc_avoid_finish(&config->limits, readings, count, pose, law.v, law.omega, d_goal, command);
    return next;
}
