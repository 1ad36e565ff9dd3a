#include "ddc_avoid_common.h"

#include <math.h>

#include "ddc_angles.h"
#include "ddc_boundary.h"
#include "ddc_switching.h"

uint8_t ddc_reading_point(const ddc_reading_t *reading, const ddc_pose_t *pose,
                          ddc_point_t *point)
{
    float c;
    float s;
    float a;
    if (reading->flag == DDC_READING_NONE || !(reading->range < INFINITY)) {
        return 0;
    }
    c = cosf(pose->theta);
    s = sinf(pose->theta);
    point->x = pose->x + c * reading->mount_x - s * reading->mount_y;
    point->y = pose->y + s * reading->mount_x + c * reading->mount_y;
    if (reading->flag != DDC_READING_TOO_CLOSE) {
        a = pose->theta + reading->angle;
        point->x += reading->range * cosf(a);
        point->y += reading->range * sinf(a);
    }
    return 1;
}

static float distance_to(const ddc_pose_t *pose, const ddc_point_t *point)
{
    float dx = point->x - pose->x;
    float dy = point->y - pose->y;
    return sqrtf(dx * dx + dy * dy);
}

uint8_t ddc_avoid_nearest(const ddc_reading_t *readings, uint8_t count, const ddc_pose_t *pose,
                          ddc_point_t *point, float *d_o)
{
    uint8_t i;
    uint8_t seen = 0;
    float best = INFINITY;
    ddc_point_t p;
    point->x = 0.0f;
    point->y = 0.0f;
    for (i = 0; i < count; ++i) {
        if (ddc_reading_point(&readings[i], pose, &p)) {
            float d = distance_to(pose, &p);
            if (d < best) {
                best = d;
                *point = p;
                seen = 1;
            }
        }
    }
    *d_o = best;
    return seen;
}

float ddc_avoid_away_error(const ddc_pose_t *pose, const ddc_point_t *obstacle)
{
    return ddc_wrap_to_pi(atan2f(pose->y - obstacle->y, pose->x - obstacle->x) - pose->theta);
}

float ddc_avoid_hold_turn(float e, float hold_band, int8_t entry, int8_t *turn)
{
    float magnitude = fabsf(e);
    if (!(magnitude > DDC_PI - hold_band)) {
        *turn = 0;
        return e;
    }
    if (*turn == 0) {
        *turn = entry;
    }
    return (float)*turn * magnitude;
}

float ddc_avoid_guard_speed(const ddc_avoid_limits_t *limits, const ddc_reading_t *readings,
                            uint8_t count, const ddc_pose_t *pose, float v)
{
    uint8_t i;
    ddc_point_t p;
    if (limits->guard_distance <= 0.0f) {
        return v;
    }
    for (i = 0; i < count; ++i) {
        float d;
        float c;
        float allowed;
        if (!ddc_reading_point(&readings[i], pose, &p)) {
            continue;
        }
        d = distance_to(pose, &p);
        if (d < 1e-12f) {
            continue;
        }
        c = cosf(ddc_wrap_to_pi(atan2f(p.y - pose->y, p.x - pose->x) - pose->theta));
        allowed = limits->guard_gain * (d - limits->guard_distance);
        if (allowed < 0.0f) {
            allowed = 0.0f;
        }
        if (v * c > allowed) { /* approaching faster than allowed (ahead when v > 0) */
            v = allowed / c;
        }
    }
    return v;
}

void ddc_avoid_finish(const ddc_avoid_limits_t *limits, const ddc_reading_t *readings,
                      uint8_t count, const ddc_pose_t *pose, float v, float omega, float d_goal,
                      ddc_twist_t *command)
{
    if (d_goal <= limits->stop_radius) {
        command->v = 0.0f;
        command->omega = 0.0f;
        return;
    }
    v = ddc_saturatef(v, limits->v_max);
    command->omega = ddc_saturatef(omega, limits->omega_max);
    command->v = ddc_avoid_guard_speed(limits, readings, count, pose, v);
}

void ddc_avoid_guard_period(const ddc_avoid_limits_t *limits, const ddc_reading_t *readings,
                            uint8_t count, const ddc_pose_t *pose, float period,
                            ddc_twist_t *command)
{
    ddc_point_t p;
    float d_o;
    float reach;
    float b;
    float spare;
    float v = command->v;
    if (limits->guard_distance <= 0.0f || !(period > 0.0f)) {
        return;
    }
    if (!ddc_avoid_nearest(readings, count, pose, &p, &d_o) || !(d_o < limits->guard_distance)) {
        return;
    }
    reach = d_o - (limits->guard_distance - limits->v_max * period);
    if (reach < fabsf(v) * period) {
        v = copysignf((reach > 0.0f ? reach : 0.0f) / period, v);
    }
    command->v = v;
    if (v == 0.0f || d_o < 1e-12f) {
        return;
    }
    /* bearing of the point from the direction of travel; |b| >= pi/2 (the approach rule) */
    b = ddc_wrap_to_pi(atan2f(p.y - pose->y, p.x - pose->x) - pose->theta +
                       (v < 0.0f ? DDC_PI : 0.0f));
    spare = fabsf(b) - 0.5f * DDC_PI;
    if (spare < 0.0f) {
        spare = 0.0f;
    }
    if (b > 0.0f && command->omega * period > spare) {
        command->omega = spare / period;
    } else if (b < 0.0f && -command->omega * period > spare) {
        command->omega = -spare / period;
    }
}

float ddc_avoid_goal_distance(const ddc_pose_t *pose, const ddc_point_t *goal)
{
    return distance_to(pose, goal);
}
