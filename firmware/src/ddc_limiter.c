#include "ddc_limiter.h"

void ddc_limiter_reset(ddc_limiter_t *state, float value)
{
    state->value = value;
}

float ddc_limiter_step(const ddc_limiter_config_t *config, ddc_limiter_t *state, float target,
                       float dt)
{
    float step = config->max_rate * dt;
    float wanted = ddc_saturatef(target, config->max_value);
    float next = ddc_clampf(wanted, state->value - step, state->value + step);
    state->value = next;
    return next;
}

void ddc_twist_limiter_reset(ddc_twist_limiter_t *state)
{
    ddc_limiter_reset(&state->v, 0.0f);
    ddc_limiter_reset(&state->omega, 0.0f);
}

void ddc_twist_limiter_step(const ddc_twist_limiter_config_t *config, ddc_twist_limiter_t *state,
                            const ddc_twist_t *target, float dt, ddc_twist_t *out)
{
    float v = ddc_limiter_step(&config->v, &state->v, target->v, dt);
    float omega = ddc_limiter_step(&config->omega, &state->omega, target->omega, dt);
    out->v = v;
    out->omega = omega;
}
