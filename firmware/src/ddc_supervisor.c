#include "ddc_supervisor.h"

#include <math.h>

void ddc_supervisor_config_default(ddc_supervisor_config_t *config)
{
    /* one copy of a table: smaller on the AVR than a store per field */
    static const ddc_supervisor_config_t defaults = {
        40.0f,  /* max_tick_rate */
        120.0f, /* stall_pwm */
        3,      /* stall_samples */
        5,      /* rest_samples */
        4,      /* blocked_samples */
        20,     /* ir_adc_min: 0.1 V of 5 V in 1024 counts */
        655,    /* ir_adc_max: 3.2 V */
        0.15f,  /* ir_stuck_travel */
        82,     /* ir_adc_far: 0.4 V, the 1.5 m end of the rated branch */
    };
    *config = defaults;
}

void ddc_supervisor_reset(ddc_supervisor_t *state, uint16_t initial_faults)
{
    state->faults = initial_faults;
    state->blocked = 0;
    state->stall_count[DDC_LEFT] = 0;
    state->stall_count[DDC_RIGHT] = 0;
    state->last_pwm[DDC_LEFT] = 0;
    state->last_pwm[DDC_RIGHT] = 0;
    state->direction[DDC_LEFT] = 1;
    state->direction[DDC_RIGHT] = 1;
    state->drive_dir[DDC_LEFT] = 1;
    state->drive_dir[DDC_RIGHT] = 1;
    state->grace[DDC_LEFT] = 0;
    state->grace[DDC_RIGHT] = 0;
    state->quiet[DDC_LEFT] = 0;
    state->quiet[DDC_RIGHT] = 0;
    state->ir_last_adc = 0;
    state->ir_travel = 0.0f;
}

uint16_t ddc_supervisor_encoders(const ddc_supervisor_config_t *config, ddc_supervisor_t *state,
                                 const uint16_t counts[2], float dt, float ticks[2])
{
    float most = config->max_tick_rate * dt;
    int i;
    for (i = 0; i < 2; ++i) {
        int16_t pwm = state->last_pwm[i];
        float n = (float)counts[i];
        if (n > most) {
            state->faults |= (uint16_t)(DDC_FAULT_ENCODER_LEFT << i);
            n = 0.0f;
        }
        if (state->direction[i] < 0) {
            n = -n;
        }
        ticks[i] = n;
        if (counts[i] != 0) {
            state->quiet[i] = 0;
        } else if (state->quiet[i] < 255u) {
            ++state->quiet[i];
        }
        if (state->drive_dir[i] != state->direction[i]) {
            /* waiting to reverse: unpowered, rolling on the old way until at rest */
            state->stall_count[i] = 0;
            if (state->quiet[i] >= config->rest_samples) {
                state->direction[i] = state->drive_dir[i];
                state->grace[i] = (uint8_t)(2u * config->stall_samples);
            }
            continue;
        }
        if (state->grace[i] > 0) {
            --state->grace[i];
            state->stall_count[i] = 0;
            continue;
        }
        if (counts[i] == 0 && (float)(pwm < 0 ? -pwm : pwm) >= config->stall_pwm) {
            if (state->stall_count[i] < 255u) {
                ++state->stall_count[i];
            }
            if (state->stall_count[i] >= config->stall_samples) {
                state->faults |= (uint16_t)(DDC_FAULT_STALL_LEFT << i);
            }
        } else {
            state->stall_count[i] = 0;
        }
    }
    return state->faults;
}

uint16_t ddc_supervisor_range(const ddc_supervisor_config_t *config, ddc_supervisor_t *state,
                              uint16_t adc, float travel)
{
    if (adc < config->ir_adc_min) {
        state->faults |= DDC_FAULT_RANGE_OPEN;
    } else if (adc > config->ir_adc_max) {
        state->faults |= DDC_FAULT_RANGE_HIGH;
    } else if (adc != state->ir_last_adc || adc < config->ir_adc_far) {
        state->ir_travel = 0.0f; /* changed, or nothing in range (a steady reading is right) */
    } else if (config->ir_stuck_travel > 0.0f) {
        state->ir_travel += fabsf(travel);
        if (state->ir_travel >= config->ir_stuck_travel) {
            state->faults |= DDC_FAULT_RANGE_STUCK;
        }
    }
    state->ir_last_adc = adc;
    return state->faults;
}

uint16_t ddc_supervisor_drive(ddc_supervisor_t *state, const int16_t pwm[2],
                              const float requests[2], int16_t out[2])
{
    int i;
    for (i = 0; i < 2; ++i) {
        int8_t request = (int8_t)(requests[i] < 0.0f ? -1 : (requests[i] > 0.0f ? 1 : 0));
        int16_t duty = pwm[i];
        if (request != 0) {
            state->drive_dir[i] = request;
        }
        if (state->faults != DDC_FAULT_NONE || state->drive_dir[i] != state->direction[i]
            || (duty > 0 && request < 0) || (duty < 0 && request > 0)) {
            duty = 0; /* faulted, waiting to reverse, or braking against the request */
        }
        out[i] = duty;
        state->last_pwm[i] = duty;
    }
    return state->faults;
}

uint16_t ddc_supervisor_guard(const ddc_supervisor_config_t *config, ddc_supervisor_t *state,
                              uint8_t held)
{
    if (!held) {
        state->blocked = 0;
    } else if (state->blocked < 255u) {
        ++state->blocked;
    }
    if (state->blocked >= config->blocked_samples) {
        state->faults |= DDC_FAULT_BLOCKED;
    }
    return state->faults;
}
