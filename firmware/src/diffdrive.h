/* diffdrive for Arduino: the portable controllers (ddc.h) and the port to the thesis robot
 * (ddc_port.h: ATmega328P, L293D, single-channel encoders on D2/D3, Sharp IR on A3).
 *
 * A sketch includes this one header. The library builds as the Arduino IDE builds it:
 * only src/ on the include path, every .c under src/ compiled (the port in src/port/).
 */
#ifndef DIFFDRIVE_H
#define DIFFDRIVE_H

#include "ddc.h"
#include "ddc_port.h"

#endif /* DIFFDRIVE_H */
