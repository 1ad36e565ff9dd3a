#include "ddc_ir.h"

#include "ddc_sharp_table.h"

void ddc_ir_config_sharp(ddc_ir_config_t *config)
{
    /* one copy of a table: smaller on the AVR than a store per field */
    static const ddc_ir_config_t sharp = {ddc_sharp_voltage, ddc_sharp_distance,
                                          DDC_SHARP_TABLE_N, 5.0f, 10};
    *config = sharp;
}

uint8_t ddc_ir_distance(const ddc_ir_config_t *config, uint16_t adc, float *distance)
{
    const float *vs = config->voltage;
    const float *ds = config->distance;
    uint8_t n = config->count;
    uint8_t k = 1;
    float v = ((float)adc + 0.5f) * config->vref / (float)(1UL << config->bits);
    float f;
    if (v > vs[n - 1]) {
        *distance = ds[n - 1];
        return DDC_IR_TOO_CLOSE;
    }
    if (v < vs[0]) {
        *distance = ds[0];
        return DDC_IR_OUT_OF_RANGE;
    }
    while (k < n - 1 && vs[k] < v) {
        ++k;
    }
    f = (v - vs[k - 1]) / (vs[k] - vs[k - 1]);
    *distance = ds[k - 1] + f * (ds[k] - ds[k - 1]);
    return DDC_IR_OK;
}

uint8_t ddc_ir_forward_reading(const ddc_ir_config_t *config, uint16_t adc, float mount_x,
                            ddc_reading_t *reading)
{
    uint8_t flag = ddc_ir_distance(config, adc, &reading->range);
    reading->angle = 0.0f;
    reading->mount_x = mount_x;
    reading->mount_y = 0.0f;
    /* too close: ddc_ir_distance gave the table's nearest distance, the minimum range */
    reading->flag = flag == DDC_IR_OUT_OF_RANGE ? DDC_READING_NONE : DDC_READING_VALID;
    return flag;
}
