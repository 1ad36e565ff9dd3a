#include "ddc_avoid_common.h"

#include <math.h>

#include "ddc_angles.h"
#include "ddc_boundary.h"
#include "ddc_switching.h"

uint8_t ddc_reading_point(const ddc_reading_t *reading, const ddc_pose_t *pose,
                          ddc_point_t *point)
{
    /* read once into locals: point may alias reading or pose, which would force reloads */
    float theta = pose->theta;
    float range = reading->range;
    float mx = reading->mount_x;
    float my = reading->mount_y;
    float c;
    float s;
    float x;
    float y;
    if (reading->flag == DDC_READING_NONE || !(range < INFINITY)) {
        return 0;
    }
    c = cosf(theta);
    s = sinf(theta);
    x = pose->x + c * mx - s * my;
    y = pose->y + s * mx + c * my;
    if (reading->flag != DDC_READING_TOO_CLOSE) {
        float a = theta + reading->angle;
        x += range * cosf(a);
        y += range * sinf(a);
    }
    point->x = x;
    point->y = y;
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

/* The approach rule for one obstacle point p: v limited so that the centre approaches p no
 * faster than gain (d - distance), and not at all inside distance. */
static float approach(const ddc_point_t *p, const ddc_pose_t *pose, float distance, float gain,
                      float v)
{
    float c;
    float allowed;
    float d = distance_to(pose, p);
    if (d < 1e-12f) {
        return v;
    }
    c = cosf(ddc_wrap_to_pi(atan2f(p->y - pose->y, p->x - pose->x) - pose->theta));
    allowed = gain * (d - distance);
    if (allowed < 0.0f) {
        allowed = 0.0f;
    }
    if (v * c > allowed) { /* approaching faster than allowed (ahead when v > 0) */
        v = allowed / c;
    }
    return v;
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
        if (ddc_reading_point(&readings[i], pose, &p)) {
            v = approach(&p, pose, limits->guard_distance, limits->guard_gain, v);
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

/* The period guard's turn rule: omega kept from turning the direction of travel (the
 * heading, reversed when v < 0) towards point within period. */
static void keep_turn(const ddc_pose_t *pose, const ddc_point_t *p, float period,
                      ddc_twist_t *command)
{
    /* bearing of the point from the direction of travel; |b| >= pi/2 (the approach rule) */
    float b = ddc_wrap_to_pi(atan2f(p->y - pose->y, p->x - pose->x) - pose->theta +
                             (command->v < 0.0f ? DDC_PI : 0.0f));
    float spare = fabsf(b) - 0.5f * DDC_PI;
    if (spare < 0.0f) {
        spare = 0.0f;
    }
    if (b > 0.0f && command->omega * period > spare) {
        command->omega = spare / period;
    } else if (b < 0.0f && -command->omega * period > spare) {
        command->omega = -spare / period;
    }
}

void ddc_avoid_guard_period(const ddc_avoid_limits_t *limits, const ddc_reading_t *readings,
                            uint8_t count, const ddc_pose_t *pose, float period,
                            ddc_twist_t *command)
{
    ddc_point_t p;
    float d_o;
    float reach;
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
    keep_turn(pose, &p, period, command);
}

float ddc_avoid_goal_distance(const ddc_pose_t *pose, const ddc_point_t *goal)
{
    return distance_to(pose, goal);
}

void ddc_avoid_memory_reset(ddc_avoid_memory_t *memory)
{
    uint8_t i;
    for (i = 0; i < DDC_AVOID_MEMORY_SIZE; ++i) {
        memory->age[i] = 0;
    }
    memory->newest = 0;
}

/* Squared distance [m^2] of point from (x, y). */
static float squared_from(float x, float y, const ddc_point_t *point)
{
    float dx = point->x - x;
    float dy = point->y - y;
    return dx * dx + dy * dy;
}

float ddc_avoid_memory_step(const ddc_avoid_memory_config_t *config, ddc_avoid_memory_t *memory,
                            const ddc_reading_t *readings, uint8_t count, const ddc_pose_t *pose,
                            ddc_point_t *nearest)
{
    uint8_t i;
    const ddc_point_t *found = 0;
    float best = INFINITY; /* squared distance [m^2] */
    float reach2 = config->reach * config->reach;
    ddc_point_t p;
    for (i = 0; i < count; ++i) { /* store, over the oldest */
        uint8_t slot;
        if (readings[i].flag != DDC_READING_VALID || !ddc_reading_point(&readings[i], pose, &p)) {
            continue;
        }
        slot = (uint8_t)(memory->newest + 1);
        if (slot == DDC_AVOID_MEMORY_SIZE) {
            slot = 0;
        }
        memory->newest = slot;
        memory->points[slot] = p;
        memory->age[slot] = 1;
    }
    for (i = 0; i < DDC_AVOID_MEMORY_SIZE; ++i) { /* forget the old and the far; the nearest */
        uint8_t *age = &memory->age[i];
        const ddc_point_t *q = &memory->points[i];
        float d2;
        if (*age == 0) {
            continue;
        }
        d2 = squared_from(pose->x, pose->y, q);
        if (*age > config->max_age || d2 > reach2) {
            *age = 0;
            continue;
        }
        ++*age;
        if (d2 < best) {
            best = d2;
            found = q;
        }
    }
    if (found) {
        *nearest = *found;
    }
    return best;
}

float ddc_avoid_guard_point(const ddc_point_t *point, const ddc_pose_t *pose, float distance,
                            float gain, float v)
{
    return approach(point, pose, distance, gain, v);
}

void ddc_avoid_guard_turn(const ddc_point_t *point, const ddc_pose_t *pose, float period,
                          ddc_twist_t *command)
{
    keep_turn(pose, point, period, command);
}
