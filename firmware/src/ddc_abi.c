#include "ddc_abi.h"

uint16_t ddc_abi_version(void)
{
    return DDC_ABI_VERSION;
}
