/* What a foreign-function loader (the Python ctypes wrapper) checks before trusting the
 * library: the interface version and the size of each struct it mirrors. */
#ifndef DDC_ABI_H
#define DDC_ABI_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Bump whenever a struct layout or a function signature changes. (The override exists
 * only so that the loader's mismatch check can be tested.) */
#ifdef DDC_ABI_VERSION_OVERRIDE
#define DDC_ABI_VERSION DDC_ABI_VERSION_OVERRIDE
#else
#define DDC_ABI_VERSION 1
#endif

/* Struct ids for ddc_abi_struct_size(). */
#define DDC_ABI_POSE 0
#define DDC_ABI_TWIST 1
#define DDC_ABI_POINT 2
#define DDC_ABI_ODOMETRY_CONFIG 3
#define DDC_ABI_WHEEL_PI_CONFIG 4
#define DDC_ABI_WHEEL_PI 5
#define DDC_ABI_LIMITER_CONFIG 6
#define DDC_ABI_LIMITER 7
#define DDC_ABI_CARTESIAN_CONFIG 8
#define DDC_ABI_DRIVE_CONFIG 9
#define DDC_ABI_DRIVE 10
#define DDC_ABI_POSTURE_CONFIG 11
#define DDC_ABI_POSTURE 12
#define DDC_ABI_PATH_CONFIG 13
#define DDC_ABI_PATH 14
#define DDC_ABI_STRUCT_COUNT 15

uint16_t ddc_abi_version(void);

/* sizeof the struct with that id, 0 for an unknown id. */
uint16_t ddc_abi_struct_size(uint8_t id);

#ifdef __cplusplus
}
#endif

#endif /* DDC_ABI_H */
