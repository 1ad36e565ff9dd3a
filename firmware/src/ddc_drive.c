#include "ddc_drive.h"

#include <math.h>

void ddc_twist_to_wheels(const ddc_twist_t *twist, float wheel_radius, float wheel_separation,
                         float wheel_speeds[2])
{
    float half = 0.5f * wheel_separation * twist->omega;
    wheel_speeds[DDC_LEFT] = (twist->v - half) / wheel_radius;
    wheel_speeds[DDC_RIGHT] = (twist->v + half) / wheel_radius;
}

void ddc_wheels_to_twist(const float wheel_speeds[2], float wheel_radius, float wheel_separation,
                         ddc_twist_t *twist)
{
    twist->v = 0.5f * wheel_radius * (wheel_speeds[DDC_LEFT] + wheel_speeds[DDC_RIGHT]);
    twist->omega =
        wheel_radius / wheel_separation * (wheel_speeds[DDC_RIGHT] - wheel_speeds[DDC_LEFT]);
}

void ddc_drive_reset(ddc_drive_t *state)
{
    ddc_wheel_pi_reset(&state->wheel[DDC_LEFT]);
    ddc_wheel_pi_reset(&state->wheel[DDC_RIGHT]);
}

float ddc_drive_reachable(ddc_twist_t *twist, float wheel_radius, float wheel_separation,
                          float wheel_speed_max)
{
    float speeds[2];
    float most;
    float k;
    ddc_twist_to_wheels(twist, wheel_radius, wheel_separation, speeds);
    most = fmaxf(fabsf(speeds[DDC_LEFT]), fabsf(speeds[DDC_RIGHT]));
    if (!(most > wheel_speed_max)) {
        return 1.0f;
    }
    k = wheel_speed_max / most;
    twist->v *= k;
    twist->omega *= k;
    return k;
}

void ddc_drive_step(const ddc_drive_config_t *config, ddc_drive_t *state,
                    const ddc_twist_t *command, const float measured_ticks[2], float dt,
                    float pwm[2])
{
    float speeds[2];
    int i;
    ddc_twist_to_wheels(command, config->wheel_radius, config->wheel_separation, speeds);
    for (i = 0; i < 2; ++i) {
        float target;
        if (config->pi.out_min >= 0.0f && speeds[i] < 0.0f) {
            speeds[i] = 0.0f;
        }
        if (speeds[i] == 0.0f) {
            ddc_wheel_pi_reset(&state->wheel[i]);
            pwm[i] = 0.0f;
            continue;
        }
        if ((speeds[i] > 0.0f && state->wheel[i].output < 0.0f)
            || (speeds[i] < 0.0f && state->wheel[i].output > 0.0f)) {
            ddc_wheel_pi_reset(&state->wheel[i]);
        }
        target = ddc_wheel_ticks_per_sample(speeds[i], config->ticks_per_rev, dt);
        pwm[i] = ddc_wheel_pi_step(&config->pi, &state->wheel[i], target, measured_ticks[i]);
    }
}
