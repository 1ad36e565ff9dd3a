/* diffdrive firmware core: include this one header.
 *
 * Every unit is a config struct (gains, limits, geometry), a state struct (what it
 * remembers between samples) and a step function that takes both explicitly, plus dt
 * where time matters. Nothing here allocates, keeps globals or reads a clock.
 */
#ifndef DDC_H
#define DDC_H

#include "ddc_abi.h"
#include "ddc_angles.h"
#include "ddc_arrival.h"
#include "ddc_avoid_common.h"
#include "ddc_boundary.h"
#include "ddc_cartesian.h"
#include "ddc_drive.h"
#include "ddc_limiter.h"
#include "ddc_ir.h"
#include "ddc_odometry.h"
#include "ddc_path.h"
#include "ddc_posture.h"
#include "ddc_supervisor.h"
#include "ddc_switching.h"
#include "ddc_tracking.h"
#include "ddc_types.h"
#include "ddc_wheel_pi.h"

#endif /* DDC_H */
