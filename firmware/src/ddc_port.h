/* The port to the thesis robot: ATmega328P at 16 MHz (Arduino Uno pin numbers), two L293D
 * channels, single-channel optical encoders, a Sharp IR sensor on A3.
 *
 *   right motor  phase D5 (OC0B), enable D6 (OC0A)     encoder D2 (INT0)
 *   left motor   phase D9 (OC1A), enable D10 (OC1B)    encoder D3 (INT1)
 *   range sensor A3 (ADC3)
 *
 * Each motor's two pins are the two inputs of its L293D half-bridge pair: forward holds
 * the enable pin low and puts the PWM on the phase pin, reverse holds the phase pin low
 * and puts the PWM on the enable pin, zero holds both low.
 *
 * The serial link runs on the USART (D0 RX, D1 TX, the USB serial of the Uno and Nano) at
 * DDC_PORT_SERIAL_BAUD, interrupt-driven both ways (a 256-byte transmit queue, a 128-byte
 * receive queue): sending never waits for the line. The port owns the USART's interrupts,
 * so a sketch using the link must not use the core's Serial as well.
 *
 * The control tick comes from Timer2 (compare-match interrupt every 1 ms, divided down to
 * the period asked for). Timer0 stays with the Arduino core (millis(), PWM on D5/D6) and
 * Timer1 drives the PWM on D9/D10. The interrupt handlers only count, in integers.
 */
#ifndef DDC_PORT_H
#define DDC_PORT_H

/* The port is written for the ATmega328P's timers, pins and interrupt vectors (Uno, Nano,
 * Pro Mini 328); say so at compile time on anything else rather than fail at link time. */
#if defined(ARDUINO) && !defined(__AVR_ATmega328P__)
#error "diffdrive: the port supports only ATmega328P boards (Arduino Uno, Nano with ATmega328P, Pro Mini 328); select one in Tools > Board"
#endif

#include <stdint.h>

#include "link/ddc_link.h"

#ifdef __cplusplus
extern "C" {
#endif

#define DDC_PORT_TICK_MS_MIN 10
#define DDC_PORT_TICK_MS_MAX 100
#define DDC_PORT_PWM_MAX 255

#define DDC_PORT_WATCHDOG_MS 500

/* Set up pins, encoder interrupts, PWM, the ADC and the control tick of tick_ms
 * milliseconds (clamped to 10..100); returns the period actually used [ms]. Enables
 * interrupts and the hardware watchdog (DDC_PORT_WATCHDOG_MS): a loop that stops calling
 * ddc_port_tick_wait() for that long resets the board, which starts with the motors off. */
uint8_t ddc_port_init(uint8_t tick_ms);

/* Whether the last reset was the watchdog's (read once at ddc_port_init, from MCUSR; a
 * bootloader that clears MCUSR first hides it). */
uint8_t ddc_port_watchdog_reset(void);

/* Sleep until the next control tick; returns the ticks elapsed since the last call
 * (more than 1 means the loop overran its period). Feeds the watchdog. */
uint8_t ddc_port_tick_wait(void);

/* Encoder edges (left, right) counted since the previous call; the counters are read and
 * cleared atomically. The encoders cannot tell direction: counts are never negative. */
void ddc_port_read_encoders(uint16_t counts[2]);

/* Drive the motors (left, right) with a signed duty in -255..255 (values outside are
 * clamped); positive is forward. */
void ddc_port_set_pwm(int16_t left, int16_t right);

#define DDC_PORT_SERIAL_BAUD 115200UL
#define DDC_PORT_TX_QUEUE 256u
#define DDC_PORT_RX_QUEUE 128u

/* Start the USART at baud (8N1; 16 MHz, double speed: 115200 Bd is 117647, 2.1 % fast, as
 * the Arduino core and its bootloader run it). */
void ddc_port_serial_init(uint32_t baud);

/* Move up to max received bytes into buf; returns how many (0: none waiting). Bytes that
 * arrive while the receive queue is full are lost. */
uint16_t ddc_port_serial_read(uint8_t *buf, uint16_t max);

/* Queue n bytes for sending (as many as fit, see ddc_port_serial_room). */
void ddc_port_serial_write(const uint8_t *buf, uint16_t n);

/* Bytes that can be queued now. */
uint16_t ddc_port_serial_room(void);

/* One EEPROM byte; and start writing one without waiting (0: the EEPROM is still busy with
 * the last write, about 3.4 ms, try later). */
uint8_t ddc_port_eeprom_read(uint16_t addr);
uint8_t ddc_port_eeprom_write(uint16_t addr, uint8_t value);

/* The link's access to this board: the USART and the EEPROM above. */
extern const ddc_link_io_t ddc_port_link_io;

/* One 10-bit conversion of the range sensor on A3 (AVcc reference), 0..1023. */
uint16_t ddc_port_read_range_adc(void);

#ifdef __cplusplus
}
#endif

#endif /* DDC_PORT_H */
