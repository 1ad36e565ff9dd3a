#include "ddc_wheel_pi.h"

void ddc_wheel_pi_config_thesis(ddc_wheel_pi_config_t *config, uint8_t signed_output)
{
    /* one copy of a table: smaller on the AVR than a store per field */
    static const ddc_wheel_pi_config_t thesis = {DDC_WHEEL_PI_THESIS_KP, DDC_WHEEL_PI_THESIS_KI,
                                                 0.0f, DDC_PWM_MAX};
    *config = thesis;
    if (signed_output) {
        config->out_min = -DDC_PWM_MAX;
    }
}

void ddc_wheel_pi_reset(ddc_wheel_pi_t *state)
{
    state->output = 0.0f;
    state->last_error = 0.0f;
}

float ddc_wheel_pi_step(const ddc_wheel_pi_config_t *config, ddc_wheel_pi_t *state,
                        float target_ticks, float measured_ticks)
{
    float error;
    float u;
    if (config->out_min >= 0.0f && target_ticks < 0.0f) {
        target_ticks = 0.0f; /* unsigned: the wheel cannot be asked to reverse */
    }
    error = target_ticks - measured_ticks;
    u = state->output + config->kp * (error - state->last_error)
              + config->ki * state->last_error;
    u = ddc_clampf(u, config->out_min, config->out_max);
    state->output = u;
    state->last_error = error;
    return u;
}

float ddc_wheel_ticks_per_sample(float wheel_speed, uint16_t ticks_per_rev, float dt)
{
    return wheel_speed * dt * (float)ticks_per_rev / DDC_TWO_PI;
}
