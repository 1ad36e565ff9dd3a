/* The interface version a foreign-function binding (diffdrive's cffi extension, built from
 * these headers) checks before trusting the core. Struct layouts need no table here: the
 * binding is compiled against the headers themselves, and checks each config and state
 * struct field by field against the Python declarations. */
#ifndef DDC_ABI_H
#define DDC_ABI_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Bump whenever a function signature or the meaning of a field changes. (The override
 * exists only so that the binding's mismatch check can be tested.) */
#ifdef DDC_ABI_VERSION_OVERRIDE
#define DDC_ABI_VERSION DDC_ABI_VERSION_OVERRIDE
#else
#define DDC_ABI_VERSION 2
#endif

uint16_t ddc_abi_version(void);

#ifdef __cplusplus
}
#endif

#endif /* DDC_ABI_H */
