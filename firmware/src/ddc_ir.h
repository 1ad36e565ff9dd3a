/* Range from an analogue IR sensor's ADC count, by a lookup table with linear interpolation.
 *
 * The count's voltage is taken at the middle of its step, v = (count + 0.5) vref / 2^bits,
 * and interpolated in a table of (voltage, distance) pairs ordered by increasing voltage
 * (decreasing distance), which covers the sensor's rated branch. Above the table's top
 * voltage the object is nearer than the rated range: DDC_IR_TOO_CLOSE, distance = the
 * table's nearest. Below its bottom voltage nothing is in range: DDC_IR_OUT_OF_RANGE,
 * distance = the table's farthest. (Closer than about 15 cm a Sharp sensor's voltage falls
 * again, so such an object reads as a farther one: no table can undo that.)
 *
 * This is diffdrive.sensors.sharp.sharp_adc_to_distance_kernel; ddc_ir_config_sharp() uses
 * the characteristic tabulated there (ddc_sharp_table.h is generated from it).
 */
#ifndef DDC_IR_H
#define DDC_IR_H

#include "ddc_avoid_common.h"
#include "ddc_types.h"

#ifdef __cplusplus
extern "C" {
#endif

#define DDC_IR_OK 0
#define DDC_IR_TOO_CLOSE 1
#define DDC_IR_OUT_OF_RANGE 2

typedef struct {
    const float *voltage;  /* [V], strictly increasing, count entries, caller-owned */
    const float *distance; /* [m], the matching distances (decreasing) */
    uint8_t count;         /* entries, >= 2 */
    float vref;            /* ADC reference [V] (5 V on the thesis robot) */
    uint8_t bits;          /* ADC resolution (10) */
} ddc_ir_config_t;

/* The Sharp GP2Y0A02YK0F's typical characteristic, 10-bit ADC, 5 V reference. */
void ddc_ir_config_sharp(ddc_ir_config_t *config);

/* Distance [m] for an ADC count; returns DDC_IR_OK, DDC_IR_TOO_CLOSE or DDC_IR_OUT_OF_RANGE. */
uint8_t ddc_ir_distance(const ddc_ir_config_t *config, uint16_t adc, float *distance);

/* The reading of a forward-looking sensor at (mount_x, 0) in the robot's frame, beam along
 * the heading, for the avoidance behaviours (ddc_avoid_common.h): in range, the distance;
 * too close, an obstacle at the sensor's minimum range straight ahead (never a point at the
 * sensor or the robot's centre, where no heading away from it exists); out of range,
 * nothing seen. Returns ddc_ir_distance's code, so the caller can tell "too close" (a point
 * placed at the minimum range, not where the obstacle is) from a measured one. */
uint8_t ddc_ir_forward_reading(const ddc_ir_config_t *config, uint16_t adc, float mount_x,
                               ddc_reading_t *reading);

#ifdef __cplusplus
}
#endif

#endif /* DDC_IR_H */
