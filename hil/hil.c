/* simavr harness for the diffdrive firmware; see hil.h. */
#include "hil.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <avr_adc.h>
#include <avr_extint.h>
#include <avr_ioport.h>
#include <avr_uart.h>
#include <sim_avr.h>
#include <sim_elf.h>
#include <sim_interrupts.h>

/* ATmega328P data-space addresses (datasheet, register summary) */
#define R_DDRB 0x24u
#define R_PORTB 0x25u
#define R_DDRD 0x2Au
#define R_PORTD 0x2Bu
#define R_TCCR0A 0x44u
#define R_OCR0A 0x47u
#define R_OCR0B 0x48u
#define R_TCCR1A 0x80u
#define R_OCR1AL 0x88u
#define R_OCR1BL 0x8Au
#define DATA_END 0x900u /* RAMEND + 1 */

#define PIN_RIGHT 2u /* PD2, INT0 */
#define PIN_LEFT 3u  /* PD3, INT1 */
#define MAX_COUNTS_PER_MS 64u
#define MAX_EVENTS (4u * MAX_COUNTS_PER_MS)
#define BURST_CAP 8192u

enum { CTX_SLEEP = -1, CTX_MAIN = 0 };

typedef struct hil_event {
    uint64_t cycle;
    uint8_t pin;
    uint8_t level;
} hil_event_t;

struct hil;

typedef struct hil_vec_ctx {
    struct hil *h;
    uint8_t vector;
} hil_vec_ctx_t;

struct hil {
    avr_t *avr;
    elf_firmware_t fw;
    uint64_t cycles_per_ms;
    uint64_t ms;
    uint32_t burst_min;
    avr_irq_t *pin_irq[8];
    avr_irq_t *adc3_irq;
    uint8_t pin_level; /* driven levels of PD2/PD3 (bit per pin) */
    uint32_t adc3_mv;
    hil_event_t events[MAX_EVENTS];
    uint32_t n_events, next_event;
    hil_vec_ctx_t vec_ctx[HIL_VECTORS];
    /* set by the entry hook during one avr_run() */
    int entered;
    uint8_t entered_vector;
    uint64_t entered_cycle;
    /* accounting */
    hil_stats_t st;
    int burst_open;
    hil_burst_t burst;
    hil_burst_t bursts[BURST_CAP];
    uint32_t burst_head, burst_count;
    /* UART0: what the firmware sent, and what waits for its receiver */
    avr_irq_t *uart_in;
    uint8_t uart_out[HIL_UART_QUEUE];
    uint32_t out_head, out_count;
    uint64_t out_dropped;
    uint8_t uart_pending[HIL_UART_QUEUE];
    uint32_t in_head, in_count;
    int uart_xoff;
    int feeding;
};

static char last_error[512];

static void set_error(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(last_error, sizeof last_error, fmt, ap);
    va_end(ap);
}

int hil_abi_version(void) { return HIL_ABI_VERSION; }

const char *hil_last_error(void) { return last_error; }

/* simavr's messages: keep the last error for hil_last_error(), drop the chatter. */
static void quiet_logger(avr_t *avr, const int level, const char *fmt, va_list ap)
{
    (void)avr;
    if (level <= LOG_ERROR) {
        vsnprintf(last_error, sizeof last_error, fmt, ap);
    }
}

/* Emulated time runs as fast as the host allows. */
static void sleep_none(avr_t *avr, avr_cycle_count_t how_long)
{
    (void)avr;
    (void)how_long;
}

static void on_vector_running(avr_irq_t *irq, uint32_t value, void *param)
{
    hil_vec_ctx_t *c = (hil_vec_ctx_t *)param;
    (void)irq;
    if (value) {
        c->h->entered = 1;
        c->h->entered_vector = c->vector;
        c->h->entered_cycle = c->h->avr->cycle;
        ++c->h->st.isr_entries[c->vector];
    }
}

static void drive_pin(struct hil *h, uint8_t pin, uint8_t level)
{
    avr_ioport_external_t ext;
    uint8_t mask = (uint8_t)(1u << pin);
    uint8_t was = (uint8_t)((h->pin_level & mask) != 0);
    if (level) {
        h->pin_level |= mask;
    } else {
        h->pin_level &= (uint8_t)~mask;
    }
    /* the external state wins over the port's pull-up whenever the firmware writes PORTD */
    memset(&ext, 0, sizeof ext);
    ext.name = 'D';
    ext.mask = (1u << PIN_RIGHT) | (1u << PIN_LEFT);
    ext.value = h->pin_level;
    avr_ioctl(h->avr, AVR_IOCTL_IOPORT_SET_EXTERNAL('D'), &ext);
    avr_raise_irq(h->pin_irq[pin], level);
    if (level && !was) {
        if (pin == PIN_LEFT) {
            ++h->st.edges_left;
        } else {
            ++h->st.edges_right;
        }
    }
}

static void uart_feed(struct hil *h)
{
    if (h->feeding) {
        return; /* raising a byte can signal XON/XOFF back at once */
    }
    h->feeding = 1;
    while (!h->uart_xoff && h->in_count > 0) {
        uint8_t c = h->uart_pending[h->in_head];
        h->in_head = (h->in_head + 1u) % HIL_UART_QUEUE;
        --h->in_count;
        avr_raise_irq(h->uart_in, c);
    }
    h->feeding = 0;
}

static void on_uart_out(avr_irq_t *irq, uint32_t value, void *param)
{
    struct hil *h = (struct hil *)param;
    (void)irq;
    if (h->out_count == HIL_UART_QUEUE) {
        ++h->out_dropped;
        return;
    }
    h->uart_out[(h->out_head + h->out_count) % HIL_UART_QUEUE] = (uint8_t)value;
    ++h->out_count;
}

static void on_uart_xon(avr_irq_t *irq, uint32_t value, void *param)
{
    struct hil *h = (struct hil *)param;
    (void)irq;
    (void)value;
    h->uart_xoff = 0;
    uart_feed(h);
}

static void on_uart_xoff(avr_irq_t *irq, uint32_t value, void *param)
{
    struct hil *h = (struct hil *)param;
    (void)irq;
    (void)value;
    h->uart_xoff = 1;
}

uint32_t hil_uart_write(hil_t *h, const uint8_t *buf, uint32_t n)
{
    uint32_t i;
    for (i = 0; i < n && h->in_count < HIL_UART_QUEUE; ++i) {
        h->uart_pending[(h->in_head + h->in_count) % HIL_UART_QUEUE] = buf[i];
        ++h->in_count;
    }
    return i;
}

uint32_t hil_uart_read(hil_t *h, uint8_t *buf, uint32_t max)
{
    uint32_t n = h->out_count < max ? h->out_count : max;
    for (uint32_t i = 0; i < n; ++i) {
        buf[i] = h->uart_out[(h->out_head + i) % HIL_UART_QUEUE];
    }
    h->out_head = (h->out_head + n) % HIL_UART_QUEUE;
    h->out_count -= n;
    return n;
}

uint64_t hil_uart_dropped(const hil_t *h) { return h->out_dropped; }

static avr_cycle_count_t edge_timer(avr_t *avr, avr_cycle_count_t when, void *param)
{
    struct hil *h = (struct hil *)param;
    (void)when;
    while (h->next_event < h->n_events && h->events[h->next_event].cycle <= avr->cycle) {
        const hil_event_t *e = &h->events[h->next_event++];
        drive_pin(h, e->pin, e->level);
    }
    return h->next_event < h->n_events ? h->events[h->next_event].cycle : 0;
}

static avr_cycle_count_t ms_boundary(avr_t *avr, avr_cycle_count_t when, void *param)
{
    (void)avr;
    (void)when;
    (void)param;
    return 0;
}

static int event_cmp(const void *a, const void *b)
{
    const hil_event_t *x = (const hil_event_t *)a;
    const hil_event_t *y = (const hil_event_t *)b;
    if (x->cycle != y->cycle) {
        return x->cycle < y->cycle ? -1 : 1;
    }
    return (int)x->pin - (int)y->pin;
}

/* n low pulses evenly spread over [t0, t0 + span): low at (i + 1/4) span / n, back high
 * (the counted rising edge) at (i + 3/4) span / n. */
static void add_pulses(struct hil *h, uint8_t pin, uint32_t n, uint64_t t0, uint64_t span)
{
    if (n > MAX_COUNTS_PER_MS) {
        n = MAX_COUNTS_PER_MS;
    }
    for (uint32_t i = 0; i < n; ++i) {
        hil_event_t *lo = &h->events[h->n_events++];
        hil_event_t *hi = &h->events[h->n_events++];
        lo->cycle = t0 + ((4u * i + 1u) * span) / (4u * n);
        lo->pin = pin;
        lo->level = 0;
        hi->cycle = t0 + ((4u * i + 3u) * span) / (4u * n);
        hi->pin = pin;
        hi->level = 1;
    }
}

static void burst_push(struct hil *h, const hil_burst_t *b)
{
    uint32_t idx;
    if (h->burst_count == BURST_CAP) {
        h->burst_head = (h->burst_head + 1u) % BURST_CAP;
        --h->burst_count;
        ++h->st.bursts_dropped;
    }
    idx = (h->burst_head + h->burst_count) % BURST_CAP;
    h->bursts[idx] = *b;
    ++h->burst_count;
    ++h->st.bursts;
}

static void account(struct hil *h, int ctx, uint64_t from, uint64_t to)
{
    uint64_t n = to - from;
    if (ctx == CTX_SLEEP) {
        h->st.sleep_cycles += n;
    } else if (ctx == CTX_MAIN) {
        h->st.main_cycles += n;
        if (h->burst_open) {
            h->burst.main_cycles += n;
        }
    } else {
        h->st.isr_cycles[ctx] += n;
    }
}

static int current_ctx(const avr_t *avr)
{
    const avr_int_table_t *t = &avr->interrupts;
    if (avr->state == cpu_Sleeping) {
        return CTX_SLEEP;
    }
    if (t->running_ptr > 0 && t->running[t->running_ptr - 1] != NULL) {
        uint8_t v = t->running[t->running_ptr - 1]->vector;
        return v < HIL_VECTORS ? (int)v : CTX_MAIN;
    }
    return CTX_MAIN;
}

/* One avr_run(): attribute its cycles to the context it started in, or, if a handler was
 * entered during it, the cycles up to the entry to that context and the rest to the
 * handler. */
static int run_one(struct hil *h)
{
    avr_t *avr = h->avr;
    int ctx = current_ctx(avr);
    int was_sleeping = avr->state == cpu_Sleeping;
    uint64_t c0 = avr->cycle;
    int state;

    h->entered = 0;
    state = avr_run(avr);
    if (h->entered) {
        uint64_t e = h->entered_cycle < c0 ? c0 : h->entered_cycle;
        account(h, ctx, c0, e);
        account(h, h->entered_vector, e, avr->cycle);
        if (was_sleeping && state != cpu_Sleeping && !h->burst_open) {
            h->burst_open = 1;
            h->burst.start = e;
            h->burst.main_cycles = 0;
        }
    } else {
        account(h, ctx, c0, avr->cycle);
    }
    if (state == cpu_Sleeping && !was_sleeping && h->burst_open) {
        h->burst.end = avr->cycle;
        h->burst_open = 0;
        if (h->burst.main_cycles >= h->burst_min) {
            burst_push(h, &h->burst);
        }
    }
    return state;
}

hil_t *hil_open(const char *elf_path, uint32_t freq_hz, uint32_t vcc_mv, uint32_t burst_min)
{
    struct hil *h;
    avr_global_logger_set(quiet_logger);
    h = calloc(1, sizeof *h);
    if (h == NULL) {
        set_error("out of memory");
        return NULL;
    }
    if (elf_read_firmware(elf_path, &h->fw) != 0) {
        set_error("cannot read ELF %s", elf_path);
        free(h);
        return NULL;
    }
    h->avr = avr_make_mcu_by_name("atmega328p");
    if (h->avr == NULL) {
        set_error("simavr has no atmega328p core");
        free(h);
        return NULL;
    }
    avr_init(h->avr);
    h->fw.frequency = freq_hz;
    h->fw.vcc = h->fw.avcc = h->fw.aref = vcc_mv;
    avr_load_firmware(h->avr, &h->fw);
    /* paint the SRAM: the start-up code initialises .data and .bss, so what still holds the
     * pattern above them afterwards is stack the program never reached */
    memset(h->avr->data + 0x100u, HIL_PAINT, DATA_END - 0x100u);
    h->avr->frequency = freq_hz;
    h->avr->vcc = h->avr->avcc = h->avr->aref = vcc_mv;
    h->avr->sleep = sleep_none;
    h->avr->log = 0;
    h->cycles_per_ms = freq_hz / 1000u;
    h->burst_min = burst_min;

    for (uint8_t i = 0; i < 8; ++i) {
        h->pin_irq[i] = avr_io_getirq(h->avr, AVR_IOCTL_IOPORT_GETIRQ('D'), i);
    }
    h->adc3_irq = avr_io_getirq(h->avr, AVR_IOCTL_ADC_GETIRQ, ADC_IRQ_ADC3);
    if (h->pin_irq[PIN_RIGHT] == NULL || h->pin_irq[PIN_LEFT] == NULL || h->adc3_irq == NULL) {
        set_error("simavr core lacks port D or the ADC");
        hil_close(h);
        return NULL;
    }
    for (uint8_t v = 1; v < HIL_VECTORS; ++v) {
        avr_irq_t *irq = avr_get_interrupt_irq(h->avr, v);
        h->vec_ctx[v].h = h;
        h->vec_ctx[v].vector = v;
        if (irq != NULL) {
            avr_irq_register_notify(irq + AVR_INT_IRQ_RUNNING, on_vector_running, &h->vec_ctx[v]);
        }
    }
    {
        uint32_t flags = 0;
        avr_irq_t *out = avr_io_getirq(h->avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUTPUT);
        h->uart_in = avr_io_getirq(h->avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_INPUT);
        if (out == NULL || h->uart_in == NULL) {
            set_error("simavr core lacks UART0");
            hil_close(h);
            return NULL;
        }
        /* no console echo, no host sleep while the firmware polls an empty receiver */
        avr_ioctl(h->avr, AVR_IOCTL_UART_GET_FLAGS('0'), &flags);
        flags &= ~(uint32_t)(AVR_UART_FLAG_STDIO | AVR_UART_FLAG_POLL_SLEEP);
        avr_ioctl(h->avr, AVR_IOCTL_UART_SET_FLAGS('0'), &flags);
        avr_irq_register_notify(out, on_uart_out, h);
        avr_irq_register_notify(
            avr_io_getirq(h->avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUT_XON), on_uart_xon, h);
        avr_irq_register_notify(
            avr_io_getirq(h->avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUT_XOFF), on_uart_xoff, h);
    }
    /* no repeated firing while a line is low in level mode; the lines idle high from reset */
    avr_extint_set_strict_lvl_trig(h->avr, 0, 0);
    avr_extint_set_strict_lvl_trig(h->avr, 1, 0);
    drive_pin(h, PIN_RIGHT, 1);
    drive_pin(h, PIN_LEFT, 1);
    h->st.edges_left = h->st.edges_right = 0; /* the idle level is not an edge */
    h->adc3_mv = 0;
    avr_raise_irq(h->adc3_irq, 0);
    h->burst_open = 1; /* reset to the first sleep: start-up */
    h->burst.start = 0;
    return h;
}

void hil_close(hil_t *h)
{
    if (h == NULL) {
        return;
    }
    if (h->avr != NULL) {
        avr_terminate(h->avr);
        free(h->avr);
    }
    free(h->fw.flash);
    free(h->fw.eeprom);
    free(h->fw.fuse);
    free(h->fw.lockbits);
#if ELF_SYMBOLS
    if (h->fw.symbol != NULL) {
        for (uint32_t i = 0; i < h->fw.symbolcount; ++i) {
            free(h->fw.symbol[i]);
        }
        free(h->fw.symbol);
    }
#endif
    free(h);
}

int hil_step(hil_t *h, uint32_t counts_left, uint32_t counts_right, uint32_t adc3_mv)
{
    avr_t *avr = h->avr;
    uint64_t t0 = h->ms * h->cycles_per_ms;
    uint64_t end = t0 + h->cycles_per_ms;

    if (adc3_mv != h->adc3_mv) {
        h->adc3_mv = adc3_mv;
        avr_raise_irq(h->adc3_irq, adc3_mv);
    }
    uart_feed(h);
    h->n_events = 0;
    h->next_event = 0;
    add_pulses(h, PIN_LEFT, counts_left, t0, h->cycles_per_ms);
    add_pulses(h, PIN_RIGHT, counts_right, t0, h->cycles_per_ms);
    if (h->n_events > 0) {
        qsort(h->events, h->n_events, sizeof h->events[0], event_cmp);
        avr_cycle_timer_register(avr, h->events[0].cycle > avr->cycle ? h->events[0].cycle - avr->cycle : 0,
                                 edge_timer, h);
    }
    if (end > avr->cycle) {
        avr_cycle_timer_register(avr, end - avr->cycle, ms_boundary, h);
    }
    while (avr->cycle < end) {
        int state = run_one(h);
        if (state == cpu_Done || state == cpu_Crashed || state == cpu_Stopped) {
            set_error("the CPU stopped (state %d) at cycle %llu", state,
                      (unsigned long long)avr->cycle);
            return -1;
        }
    }
    /* pulses scheduled past the end by rounding still belong to this millisecond */
    while (h->next_event < h->n_events) {
        const hil_event_t *e = &h->events[h->next_event++];
        drive_pin(h, e->pin, e->level);
    }
    ++h->ms;
    return 0;
}

static int pin_duty(const uint8_t *data, uint8_t tccr, unsigned com_shift, uint8_t ocr,
                    uint8_t ddr, uint8_t port, unsigned bit)
{
    unsigned com = ((unsigned)data[tccr] >> com_shift) & 3u;
    if (com == 2u) {
        return data[ocr];
    }
    if (com == 3u) {
        return 255 - (int)data[ocr];
    }
    return ((data[ddr] & data[port]) >> bit) & 1u ? 255 : 0;
}

void hil_duty(const hil_t *h, int16_t duty[2])
{
    const uint8_t *d = h->avr->data;
    /* left: phase D9 = OC1A (PB1, COM1A at bit 6), enable D10 = OC1B (PB2, COM1B at bit 4) */
    int lp = pin_duty(d, R_TCCR1A, 6, R_OCR1AL, R_DDRB, R_PORTB, 1);
    int le = pin_duty(d, R_TCCR1A, 4, R_OCR1BL, R_DDRB, R_PORTB, 2);
    /* right: phase D5 = OC0B (PD5, COM0B at bit 4), enable D6 = OC0A (PD6, COM0A at bit 6) */
    int rp = pin_duty(d, R_TCCR0A, 4, R_OCR0B, R_DDRD, R_PORTD, 5);
    int re = pin_duty(d, R_TCCR0A, 6, R_OCR0A, R_DDRD, R_PORTD, 6);
    duty[0] = (int16_t)(lp - le);
    duty[1] = (int16_t)(rp - re);
}

void hil_stats(const hil_t *h, hil_stats_t *out)
{
    *out = h->st;
    out->cycle = h->avr->cycle;
}

uint32_t hil_take_bursts(hil_t *h, hil_burst_t *out, uint32_t max)
{
    uint32_t n = h->burst_count < max ? h->burst_count : max;
    for (uint32_t i = 0; i < n; ++i) {
        out[i] = h->bursts[(h->burst_head + i) % BURST_CAP];
    }
    h->burst_head = (h->burst_head + n) % BURST_CAP;
    h->burst_count -= n;
    return n;
}

int hil_read_data(const hil_t *h, uint16_t addr, uint8_t *buf, uint16_t n)
{
    if ((uint32_t)addr + n > DATA_END) {
        return -1;
    }
    memcpy(buf, h->avr->data + addr, n);
    return 0;
}

int hil_cpu_state(const hil_t *h) { return h->avr->state; }
