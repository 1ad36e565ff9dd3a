/* The safety supervisor of a robot with single-channel encoders: it gives each sample's
 * counts their sign, rejects counts the motors cannot make, detects a stalled (or
 * encoder-less) wheel and an implausible range sensor, and latches what it found as fault
 * bits. The sketch stops both motors while any fault is latched.
 *
 *   sign        a single-channel encoder sees edges, not their direction; the counts of a
 *               sample take the direction the wheel turns in. A wheel asked to reverse is
 *               first left unpowered until it is at rest (rest_samples samples in a row
 *               without a count; its counts meanwhile keep the old sign, as it rolls on),
 *               and only then driven the other way: a wheel with inertia would otherwise
 *               roll on against a reversed duty and its counts take the wrong sign. A wheel
 *               is never driven against its request either: a PI output of the other sign
 *               (braking by reversing) becomes 0.
 *   encoder     more counts in one sample than max_tick_rate * dt: a glitch or a noisy line
 *               (at the thesis robot's top speed a wheel makes about 1.7 counts per 100 ms)
 *   stall       |duty| >= stall_pwm over stall_samples samples in a row without one count:
 *               the wheel is blocked (stall current in the L293D) or its encoder is lost;
 *               not counted while a wheel waits to reverse, nor for 2 stall_samples samples
 *               after it did (it starts from rest)
 *   range       ADC count < ir_adc_min: the sensor's output is open or dead (0 V), which
 *               must not read as "nothing in range"; > ir_adc_max: above anything the sensor
 *               can output, i.e. shorted to its supply; an in-range reading that stays the
 *               same count while the robot travels ir_stuck_travel: stuck
 *
 *   blocked     the obstacle guard has held a moving command at a standstill for
 *               blocked_samples samples in a row: the robot cannot go on (a forward-only
 *               robot facing a wall inside the guard distance cannot turn away), so it
 *               stops and says so rather than wait silently for ever
 *
 * No heap, no globals; dt is passed in.
 */
#ifndef DDC_SUPERVISOR_H
#define DDC_SUPERVISOR_H

#include "ddc_types.h"

#ifdef __cplusplus
extern "C" {
#endif

#define DDC_FAULT_NONE 0x00u
#define DDC_FAULT_ENCODER_LEFT 0x01u  /* implausible count on the left encoder */
#define DDC_FAULT_ENCODER_RIGHT 0x02u /* implausible count on the right encoder */
#define DDC_FAULT_STALL_LEFT 0x04u    /* left wheel driven hard, no count */
#define DDC_FAULT_STALL_RIGHT 0x08u   /* right wheel driven hard, no count */
#define DDC_FAULT_RANGE_OPEN 0x10u    /* range sensor output near 0 V */
#define DDC_FAULT_RANGE_HIGH 0x20u    /* range sensor output above its possible maximum */
#define DDC_FAULT_RANGE_STUCK 0x40u   /* range sensor reading frozen while moving */
#define DDC_FAULT_WATCHDOG 0x80u      /* the last reset was the watchdog's */
#define DDC_FAULT_BLOCKED 0x100u      /* held still by the obstacle guard for blocked_samples */

typedef struct {
    float max_tick_rate;    /* [counts/s] per wheel, above which a sample's count is rejected */
    float stall_pwm;        /* [PWM counts] duty at or above which a free wheel turns */
    uint8_t stall_samples;  /* samples at that duty without a count before a stall, >= 1 */
    uint8_t rest_samples;   /* samples without a count before a wheel counts as at rest */
    uint8_t blocked_samples; /* samples held still by the guard before "blocked", >= 1 */
    uint16_t ir_adc_min;    /* ADC counts below which the range sensor is open */
    uint16_t ir_adc_max;    /* ADC counts above which it is shorted high */
    float ir_stuck_travel;  /* [m] of travel with one unchanged in-range count: stuck; 0 off */
    uint16_t ir_adc_far;    /* in-range means at or above this count (nearer than far end) */
} ddc_supervisor_config_t;

typedef struct {
    uint16_t faults;         /* latched DDC_FAULT_* bits */
    uint8_t blocked;         /* samples in a row held still by the guard */
    uint8_t stall_count[2];  /* samples in a row at stall duty without a count (left, right) */
    int16_t last_pwm[2];     /* duty driven over the current sample (left, right) */
    int8_t direction[2];     /* the way each wheel turns, the sign of its counts */
    int8_t drive_dir[2];     /* the way each is asked to turn (differs: waiting to reverse) */
    uint8_t quiet[2];        /* samples in a row without a count */
    uint8_t grace[2];        /* samples left without stall counting after a reversal */
    uint16_t ir_last_adc;    /* last range count */
    float ir_travel;         /* [m] travelled since that count last changed */
} ddc_supervisor_t;

/* Limits for the thesis robot: 40 counts/s (about 2.4 times its top wheel speed), stall at
 * >= 120 PWM for 3 samples, at rest after 5 quiet samples, blocked after 4 samples (400 ms at 100 ms), range sensor open below 0.1 V and shorted above 3.2 V (the
 * GP2Y0A02 peaks at about 2.8 V) on a 5 V 10-bit ADC, stuck after 0.15 m in range. */
void ddc_supervisor_config_default(ddc_supervisor_config_t *config);

/* Clear the state; initial_faults are latched from the start (e.g. DDC_FAULT_WATCHDOG). */
void ddc_supervisor_reset(ddc_supervisor_t *state, uint16_t initial_faults);

/* This sample's counts (left, right), dt [s]: writes the signed ticks for odometry (zero for
 * a wheel whose count was rejected) and returns the latched faults. */
uint16_t ddc_supervisor_encoders(const ddc_supervisor_config_t *config, ddc_supervisor_t *state,
                                 const uint16_t counts[2], float dt, float ticks[2]);

/* The range sensor's ADC count and the distance travelled over the sample [m]; returns the
 * latched faults. */
uint16_t ddc_supervisor_range(const ddc_supervisor_config_t *config, ddc_supervisor_t *state,
                              uint16_t adc, float travel);

/* What the wheels are driven with from now on: duty (left, right) [-255..255] and the wheel
 * speed requests (left, right) [rad/s]. Writes the duty to apply: zero on both wheels while
 * any fault is latched, zero on a wheel whose duty opposes its request; returns the
 * latched faults. */
uint16_t ddc_supervisor_drive(ddc_supervisor_t *state, const int16_t pwm[2],
                              const float requests[2], int16_t out[2]);

/* Whether the obstacle guard held a moving command at a standstill this sample; returns the
 * latched faults. */
uint16_t ddc_supervisor_guard(const ddc_supervisor_config_t *config, ddc_supervisor_t *state,
                              uint8_t held);

#ifdef __cplusplus
}
#endif

#endif /* DDC_SUPERVISOR_H */
