#include "ddc_abi.h"

#include "ddc.h"

uint16_t ddc_abi_version(void)
{
    return DDC_ABI_VERSION;
}

uint16_t ddc_abi_struct_size(uint8_t id)
{
    switch (id) {
    case DDC_ABI_POSE:
        return (uint16_t)sizeof(ddc_pose_t);
    case DDC_ABI_TWIST:
        return (uint16_t)sizeof(ddc_twist_t);
    case DDC_ABI_POINT:
        return (uint16_t)sizeof(ddc_point_t);
    case DDC_ABI_ODOMETRY_CONFIG:
        return (uint16_t)sizeof(ddc_odometry_config_t);
    case DDC_ABI_WHEEL_PI_CONFIG:
        return (uint16_t)sizeof(ddc_wheel_pi_config_t);
    case DDC_ABI_WHEEL_PI:
        return (uint16_t)sizeof(ddc_wheel_pi_t);
    case DDC_ABI_LIMITER_CONFIG:
        return (uint16_t)sizeof(ddc_limiter_config_t);
    case DDC_ABI_LIMITER:
        return (uint16_t)sizeof(ddc_limiter_t);
    case DDC_ABI_CARTESIAN_CONFIG:
        return (uint16_t)sizeof(ddc_cartesian_config_t);
    case DDC_ABI_DRIVE_CONFIG:
        return (uint16_t)sizeof(ddc_drive_config_t);
    case DDC_ABI_DRIVE:
        return (uint16_t)sizeof(ddc_drive_t);
    case DDC_ABI_POSTURE_CONFIG:
        return (uint16_t)sizeof(ddc_posture_config_t);
    case DDC_ABI_POSTURE:
        return (uint16_t)sizeof(ddc_posture_t);
    case DDC_ABI_PATH_CONFIG:
        return (uint16_t)sizeof(ddc_path_config_t);
    case DDC_ABI_PATH:
        return (uint16_t)sizeof(ddc_path_t);
    default:
        return 0;
    }
}
