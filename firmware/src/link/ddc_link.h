/* The MAVLink 2 link: telemetry out, commands and parameters in, parameters kept in EEPROM.
 *
 * One serial channel speaking the project's dialect (firmware/mavlink/diffdrive.xml: the
 * minimal dialect and the common.xml messages below, ids and fields as in common, so any
 * common decoder reads them). The headers are pymavlink's mavgen output in src/mavlink/.
 *
 * Telemetry, once a control step (ddc_link_telemetry):
 *   LOCAL_POSITION_NED   odometry x, y and speeds in the local NED frame: x north = the
 *                        firmware's x, y east = minus its y (z down)
 *   ATTITUDE             yaw = minus the firmware's heading (NED: clockwise), yawspeed
 *   DEBUG_VECT "ticks"   x, y = signed encoder counts since boot (left, right), z = IR [mV]
 *   DEBUG_VECT "pwm"     x, y = signed PWM duty (left, right), z = the sketch's mode
 *   NAMED_VALUE_INT "faults"  the supervisor's fault bits (ddc_supervisor.h)
 *   HEARTBEAT            every 10th step and on every change of state: ground rover,
 *                        custom_mode = mode | state << 8 (DDC_LINK_WAITING ...), base_mode
 *                        armed while driving, system_status
 *                        STANDBY (waiting, arrived), ACTIVE (driving), CRITICAL (fault)
 * Commands (COMMAND_LONG, answered with COMMAND_ACK):
 *   MAV_CMD_COMPONENT_ARM_DISARM  param1 1: start, 0: stop
 *   MAV_CMD_NAV_WAYPOINT          the goal: param5 x north, param6 y east [m] (local NED),
 *                                 param4 heading at the goal [deg, NED], NaN: none
 * Parameters (PARAM_REQUEST_LIST, PARAM_REQUEST_READ, PARAM_SET -> PARAM_VALUE): the
 * sketch's table of REAL32 values, each with a range; a value outside it, not finite, or a
 * name not in the table is refused (PARAM_VALUE with the value held, or nothing).
 *
 * Everything received is checked: a frame with a bad CRC, an unknown message, a message for
 * another system, a command with values out of range is dropped or refused, and never moves
 * the robot. Nothing here allocates; the parser's one message buffer lives in ddc_link.c
 * (one channel, MAVLINK_COMM_NUM_BUFFERS 1).
 *
 * EEPROM image (ddc_link_store_*): 'd', 'd', DDC_LINK_STORE_VERSION, n, n little-endian
 * floats, CRC-16/MCRF4XX (MAVLink's X.25) of those bytes and of the parameter names; a blank,
 * short, foreign (other names) or corrupt image gives the defaults, and so does a value out
 * of its range. The image is written one byte per call of ddc_link_telemetry, and only the
 * bytes that differ (an EEPROM byte takes 3.4 ms to write: never wait for it).
 */
#ifndef DDC_LINK_H
#define DDC_LINK_H

#include <stdint.h>

#if defined(__AVR__)
#include <avr/pgmspace.h>
/* tables the sketch keeps in flash */
#define DDC_FLASH PROGMEM
#else
#define DDC_FLASH
#endif

#ifdef __cplusplus
extern "C" {
#endif

#define DDC_LINK_STORE_VERSION 1u
#define DDC_LINK_PARAMS_MAX 24u
#define DDC_LINK_NAME_LEN 16u
#define DDC_LINK_SYSTEM_ID 1u
#define DDC_LINK_COMPONENT_ID 1u /* MAV_COMP_ID_AUTOPILOT1 */
#define DDC_LINK_HEARTBEAT_EVERY 10u

/* One parameter: its MAVLink name (up to 16 characters), default and range (inclusive). */
typedef struct ddc_param_def {
    char name[DDC_LINK_NAME_LEN + 1]; /* NUL-terminated here, not on the wire */
    float def;
    float min;
    float max;
} ddc_param_def_t;

/* What the host can reach: the UART and the EEPROM. */
typedef struct ddc_link_io {
    void (*write)(const uint8_t *buf, uint16_t n); /* queue bytes for sending */
    uint16_t (*room)(void);                        /* bytes that can be queued now */
    uint8_t (*eeprom_read)(uint16_t addr);
    uint8_t (*eeprom_write)(uint16_t addr, uint8_t value); /* 0: busy, try later */
} ddc_link_io_t;

/* Events of ddc_link_input (bits). */
#define DDC_LINK_EV_START 0x01u
#define DDC_LINK_EV_STOP 0x02u
#define DDC_LINK_EV_GOAL 0x04u
#define DDC_LINK_EV_PARAMS 0x08u
#define DDC_LINK_EV_COMMAND 0x10u /* any valid command or parameter set addressed to us */

/* Where the store came from at ddc_link_init. */
#define DDC_LINK_STORE_LOADED 0u
#define DDC_LINK_STORE_BLANK 1u   /* erased EEPROM: defaults */
#define DDC_LINK_STORE_INVALID 2u /* wrong version, other parameters, bad CRC or range */

/* The robot's state as telemetry reports it. */
#define DDC_LINK_WAITING 0u
#define DDC_LINK_DRIVING 1u
#define DDC_LINK_ARRIVED 2u
#define DDC_LINK_FAULT 3u

typedef struct ddc_link_telemetry {
    uint32_t time_ms;
    float x, y, theta;  /* odometry [m, m, rad], the firmware's frame */
    float v, omega;     /* [m/s, rad/s] */
    int32_t ticks[2];   /* signed counts since boot (left, right) */
    int16_t pwm[2];     /* signed duty (left, right) */
    uint16_t ir_mv;     /* range sensor output [mV] */
    uint16_t faults;    /* DDC_FAULT_* bits */
    uint8_t mode;       /* the sketch's mode */
    uint8_t state;      /* DDC_LINK_WAITING ... */
} ddc_link_telemetry_t;

typedef struct ddc_link {
    const ddc_link_io_t *io;
    const ddc_param_def_t *defs; /* in flash on the AVR (DDC_FLASH) */
    float *values;
    uint8_t n;
    uint8_t store;         /* DDC_LINK_STORE_* at init */
    uint8_t events;        /* DDC_LINK_EV_* since the last ddc_link_take_events */
    uint8_t last_state;
    uint8_t beat;          /* steps since the last heartbeat */
    uint8_t list_next;     /* next parameter of a PARAM_REQUEST_LIST, n: none */
    uint8_t param_one;     /* a parameter to send once (read/set answer), 0xFF: none */
    uint8_t ack_result;    /* pending COMMAND_ACK: result, 0xFF: none */
    uint16_t ack_command;
    uint16_t store_crc;    /* CRC of the image the values make */
    uint16_t store_next;   /* next image byte to compare with the EEPROM */
    float goal[3];         /* x, y [m], heading [rad] (NaN: none), the firmware's frame */
    uint16_t rx_frames;    /* good frames */
    uint16_t rx_dropped;   /* bad CRC, overlong or ignored */
} ddc_link_t;

/* Set up the link with the sketch's parameter table and its values array (n entries), and
 * load the values from the EEPROM (or the defaults); returns link->store. */
uint8_t ddc_link_init(ddc_link_t *link, const ddc_link_io_t *io, const ddc_param_def_t *defs,
                      uint8_t n, float *values);

/* Feed received bytes; completed messages are acted on at once. */
void ddc_link_input(ddc_link_t *link, const uint8_t *bytes, uint16_t n);

/* The events since the last call, cleared (DDC_LINK_EV_* bits). */
uint8_t ddc_link_take_events(ddc_link_t *link);

/* Send one control step's telemetry, the pending answers and parameter values as far as
 * the transmit queue has room (a message that does not fit waits or is skipped, never cut),
 * and write at most one changed EEPROM byte. */
void ddc_link_telemetry(ddc_link_t *link, const ddc_link_telemetry_t *t);

/* Index of a parameter by name (NUL-terminated or 16 characters), or -1. */
int16_t ddc_link_param_index(const ddc_link_t *link, const char *name);

/* Size of the EEPROM image of n parameters [bytes]. */
uint16_t ddc_link_store_size(uint8_t n);

/* Whether the EEPROM holds the current values (every byte written). */
uint8_t ddc_link_store_synced(const ddc_link_t *link);

/* Byte i of the image the current values make. */
uint8_t ddc_link_store_byte(const ddc_link_t *link, uint16_t i);

#ifdef __cplusplus
}
#endif

#endif /* DDC_LINK_H */
