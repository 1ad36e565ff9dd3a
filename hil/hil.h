/* Hardware in the loop: one of the firmware's AVR programs on an emulated ATmega328P
 * (simavr), advanced one millisecond at a time by a plant model outside.
 *
 * Each call to hil_step() emulates the next millisecond: it sets the range sensor's voltage
 * on ADC3, puts the encoder edges the plant produced in that millisecond on PD2 (INT0,
 * right) and PD3 (INT1, left), spread evenly across it, and runs the CPU to the end of the
 * millisecond. hil_duty() reads each motor's signed PWM duty back from the timer and pin
 * registers, as the L293D would see it. The harness also accounts for every emulated cycle
 * (asleep, in the main program, in each interrupt vector) and records the main-program
 * cycles of each awake burst, so a control step's cost is counted exactly.
 *
 * The USART (UART0) is connected to two byte queues: what the firmware transmits is kept
 * for hil_uart_read(), and what hil_uart_write() queues is fed to its receiver as simavr's
 * flow control allows (at the line rate the firmware set). simavr's own console echo of the
 * UART is switched off.
 *
 * Encoder lines idle high (an open-collector sensor on the port's pull-up) from reset on,
 * before the firmware configures INT0/INT1: a line held low while the sense control is still
 * at its reset value (low level) would make simavr fire the interrupt continuously. A count
 * is a low pulse; the firmware counts its rising edge. Strict level triggering is switched
 * off as well, and the pins' external state tracks the driven level so that the firmware's
 * writes to PORTD (pull-ups) never override it.
 */
#ifndef HIL_H
#define HIL_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define HIL_ABI_VERSION 2
#define HIL_VECTORS 32
/* Every SRAM byte (0x100..RAMEND) holds this at load: a stack high-water mark is the lowest
 * address above the static data that no longer does (hil_read_data). */
#define HIL_PAINT 0xA5u

#define HIL_UART_QUEUE 65536u

typedef struct hil hil_t;

/* Cycle accounting since reset. */
typedef struct hil_stats {
    uint64_t cycle;                      /* emulated cycles since reset */
    uint64_t sleep_cycles;               /* asleep */
    uint64_t main_cycles;                /* running outside any interrupt handler */
    uint64_t isr_cycles[HIL_VECTORS];    /* in each vector's handler (entry to RETI) */
    uint64_t isr_entries[HIL_VECTORS];   /* handler entries per vector */
    uint64_t edges_left;                 /* rising edges driven on PD3 (INT1) */
    uint64_t edges_right;                /* rising edges driven on PD2 (INT0) */
    uint64_t bursts;                     /* awake bursts recorded (see hil_take_bursts) */
    uint64_t bursts_dropped;             /* recorded bursts lost to a full buffer */
} hil_stats_t;

/* One awake burst: from a wake-up to the next sleep. */
typedef struct hil_burst {
    uint64_t start;       /* cycle of the wake-up */
    uint64_t end;         /* cycle of the sleep */
    uint64_t main_cycles; /* of which in the main program */
} hil_burst_t;

int hil_abi_version(void);

/* Load an ELF onto a fresh atmega328p at freq_hz with AVcc = AREF = vcc_mv. Bursts with at
 * least burst_min main-program cycles are recorded. NULL on failure (see hil_last_error). */
hil_t *hil_open(const char *elf_path, uint32_t freq_hz, uint32_t vcc_mv, uint32_t burst_min);
const char *hil_last_error(void);
void hil_close(hil_t *h);

/* Emulate the next millisecond with the given encoder counts (left, right) and the range
 * sensor at adc3_mv millivolts. Returns 0, or -1 if the CPU stopped or crashed. */
int hil_step(hil_t *h, uint32_t counts_left, uint32_t counts_right, uint32_t adc3_mv);

/* Signed duty (left, right), -255..255, from the timer and port registers: the PWM compare
 * value of a pin whose compare output is connected, 255 or 0 for a pin held high or low;
 * forward (phase) minus reverse (enable). */
void hil_duty(const hil_t *h, int16_t duty[2]);

void hil_stats(const hil_t *h, hil_stats_t *out);

/* Copy up to max recorded bursts (oldest first) and forget them; returns how many. */
uint32_t hil_take_bursts(hil_t *h, hil_burst_t *out, uint32_t max);

/* Read n bytes of data space (SRAM addresses from 0x100) into buf; -1 if out of range. */
int hil_read_data(const hil_t *h, uint16_t addr, uint8_t *buf, uint16_t n);

/* Queue n bytes for the firmware's receiver; returns how many were taken (the queue holds
 * HIL_UART_QUEUE bytes). */
uint32_t hil_uart_write(hil_t *h, const uint8_t *buf, uint32_t n);

/* Move up to max bytes the firmware transmitted into buf; returns how many. */
uint32_t hil_uart_read(hil_t *h, uint8_t *buf, uint32_t max);

/* Bytes the firmware transmitted that were lost because nobody read them in time. */
uint64_t hil_uart_dropped(const hil_t *h);

/* Current CPU state (simavr's cpu_* enumeration). */
int hil_cpu_state(const hil_t *h);

#ifdef __cplusplus
}
#endif

#endif /* HIL_H */
