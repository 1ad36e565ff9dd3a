/* ATmega328P implementation of ddc_port.h; see there for the pin map. */
#if defined(__AVR_ATmega328P__)

#include "../ddc_port.h"

#include <avr/eeprom.h>
#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/sleep.h>
#include <avr/wdt.h>
#include <util/atomic.h>

/* Timer2: 16 MHz / 128 = 125 kHz; 125 counts per compare match = 1 ms. */
#define DDC_T2_TOP 124u

static volatile uint16_t encoder_left;
static volatile uint16_t encoder_right;
static volatile uint8_t tick_pending;
static volatile uint8_t tick_ms_count;
static uint8_t tick_ms_period = DDC_PORT_TICK_MS_MAX;
static uint8_t reset_by_watchdog;

ISR(INT0_vect)
{
    ++encoder_right;
}

ISR(INT1_vect)
{
    ++encoder_left;
}

ISR(TIMER2_COMPA_vect)
{
    if (++tick_ms_count >= tick_ms_period) {
        tick_ms_count = 0;
        if (tick_pending != 0xFFu) {
            ++tick_pending;
        }
    }
}

uint8_t ddc_port_init(uint8_t tick_ms)
{
    if (tick_ms < DDC_PORT_TICK_MS_MIN) {
        tick_ms = DDC_PORT_TICK_MS_MIN;
    } else if (tick_ms > DDC_PORT_TICK_MS_MAX) {
        tick_ms = DDC_PORT_TICK_MS_MAX;
    }

    cli();
    /* a watchdog reset leaves the watchdog running: stop it before anything slow */
    reset_by_watchdog = (MCUSR & _BV(WDRF)) != 0;
    MCUSR = 0;
    wdt_disable();
    /* motor pins: outputs, low (D5 PD5, D6 PD6, D9 PB1, D10 PB2) */
    PORTD &= (uint8_t) ~(_BV(PD5) | _BV(PD6));
    DDRD |= _BV(PD5) | _BV(PD6);
    PORTB &= (uint8_t) ~(_BV(PB1) | _BV(PB2));
    DDRB |= _BV(PB1) | _BV(PB2);

    /* Timer0 keeps the core's prescaler (millis); make sure it is in fast PWM mode. */
    TCCR0A = (uint8_t)((TCCR0A & (uint8_t) ~(_BV(COM0A1) | _BV(COM0A0) | _BV(COM0B1) | _BV(COM0B0)))
                       | _BV(WGM01) | _BV(WGM00));
    /* Timer1: 8-bit phase-correct PWM, clk/64 (490 Hz), outputs disconnected until used. */
    TCCR1A = _BV(WGM10);
    TCCR1B = _BV(CS11) | _BV(CS10);

    /* encoders: inputs with pull-ups, interrupt on rising edges of INT0 and INT1 */
    DDRD &= (uint8_t) ~(_BV(PD2) | _BV(PD3));
    PORTD |= _BV(PD2) | _BV(PD3);
    EICRA = _BV(ISC01) | _BV(ISC00) | _BV(ISC11) | _BV(ISC10);
    EIFR = _BV(INTF0) | _BV(INTF1);
    EIMSK |= _BV(INT0) | _BV(INT1);

    /* ADC: AVcc reference, channel 3, clk/128 = 125 kHz; A3's digital input off */
    ADMUX = _BV(REFS0) | 3u;
    ADCSRA = _BV(ADEN) | _BV(ADPS2) | _BV(ADPS1) | _BV(ADPS0);
    DIDR0 |= _BV(ADC3D);

    /* Timer2: CTC, clk/128, compare A every 1 ms */
    tick_ms_period = tick_ms;
    tick_ms_count = 0;
    tick_pending = 0;
    encoder_left = 0;
    encoder_right = 0;
    TCCR2A = _BV(WGM21);
    TCCR2B = _BV(CS22) | _BV(CS20);
    TCNT2 = 0;
    OCR2A = DDC_T2_TOP;
    TIFR2 = _BV(OCF2A);
    TIMSK2 = _BV(OCIE2A);
    wdt_enable(WDTO_500MS);
    sei();
    return tick_ms;
}

uint8_t ddc_port_watchdog_reset(void)
{
    return reset_by_watchdog;
}

uint8_t ddc_port_tick_wait(void)
{
    uint8_t n;
    set_sleep_mode(SLEEP_MODE_IDLE);
    for (;;) {
        cli();
        n = tick_pending;
        if (n != 0) {
            tick_pending = 0;
            sei();
            wdt_reset();
            return n;
        }
        /* sei() takes effect after the next instruction, so no wake-up is lost between the
         * check and the sleep */
        sleep_enable();
        sei();
        sleep_cpu();
        sleep_disable();
    }
}

void ddc_port_read_encoders(uint16_t counts[2])
{
    ATOMIC_BLOCK(ATOMIC_RESTORESTATE)
    {
        counts[0] = encoder_left;
        counts[1] = encoder_right;
        encoder_left = 0;
        encoder_right = 0;
    }
}

/* Duty on one of the four pins: 0 disconnects the compare output and holds the pin low
 * (fast PWM with a zero compare would still emit a narrow spike). */
static void set_pin_duty(uint8_t pin, uint8_t duty)
{
    switch (pin) {
    case 5: /* OC0B */
        if (duty == 0) {
            TCCR0A &= (uint8_t)~_BV(COM0B1);
            PORTD &= (uint8_t)~_BV(PD5);
        } else {
            OCR0B = duty;
            TCCR0A |= _BV(COM0B1);
        }
        break;
    case 6: /* OC0A */
        if (duty == 0) {
            TCCR0A &= (uint8_t)~_BV(COM0A1);
            PORTD &= (uint8_t)~_BV(PD6);
        } else {
            OCR0A = duty;
            TCCR0A |= _BV(COM0A1);
        }
        break;
    case 9: /* OC1A */
        if (duty == 0) {
            TCCR1A &= (uint8_t)~_BV(COM1A1);
            PORTB &= (uint8_t)~_BV(PB1);
        } else {
            OCR1A = duty;
            TCCR1A |= _BV(COM1A1);
        }
        break;
    default: /* 10, OC1B */
        if (duty == 0) {
            TCCR1A &= (uint8_t)~_BV(COM1B1);
            PORTB &= (uint8_t)~_BV(PB2);
        } else {
            OCR1B = duty;
            TCCR1A |= _BV(COM1B1);
        }
        break;
    }
}

static void drive_motor(uint8_t phase_pin, uint8_t enable_pin, int16_t duty)
{
    if (duty > DDC_PORT_PWM_MAX) {
        duty = DDC_PORT_PWM_MAX;
    } else if (duty < -DDC_PORT_PWM_MAX) {
        duty = -DDC_PORT_PWM_MAX;
    }
    if (duty >= 0) {
        set_pin_duty(enable_pin, 0);
        set_pin_duty(phase_pin, (uint8_t)duty);
    } else {
        set_pin_duty(phase_pin, 0);
        set_pin_duty(enable_pin, (uint8_t)(-duty));
    }
}

void ddc_port_set_pwm(int16_t left, int16_t right)
{
    drive_motor(9, 10, left);
    drive_motor(5, 6, right);
}

/* ---- serial: interrupt-driven queues; the index each side owns is written by it alone --- */
static uint8_t tx_queue[DDC_PORT_TX_QUEUE];
static volatile uint8_t tx_head; /* written by the main program */
static volatile uint8_t tx_tail; /* written by the handler */
static uint8_t rx_queue[DDC_PORT_RX_QUEUE];
static volatile uint8_t rx_head; /* written by the handler */
static volatile uint8_t rx_tail; /* written by the main program */

#define RX_MASK (DDC_PORT_RX_QUEUE - 1u)

ISR(USART_RX_vect)
{
    uint8_t c = UDR0;
    uint8_t next = (uint8_t)((rx_head + 1u) & RX_MASK);
    if (next != rx_tail) {
        rx_queue[rx_head] = c;
        rx_head = next;
    }
}

ISR(USART_UDRE_vect)
{
    uint8_t t = tx_tail;
    if (t == tx_head) {
        UCSR0B &= (uint8_t)~_BV(UDRIE0);
        return;
    }
    UDR0 = tx_queue[t];
    tx_tail = (uint8_t)(t + 1u); /* the queue is 256 long: the index wraps by itself */
}

void ddc_port_serial_init(uint32_t baud)
{
    uint16_t ubrr = (uint16_t)((F_CPU / 4u / baud - 1u) / 2u);
    UCSR0A = _BV(U2X0);
    UBRR0H = (uint8_t)(ubrr >> 8);
    UBRR0L = (uint8_t)ubrr;
    UCSR0C = _BV(UCSZ01) | _BV(UCSZ00);
    tx_head = tx_tail = 0;
    rx_head = rx_tail = 0;
    UCSR0B = _BV(RXEN0) | _BV(TXEN0) | _BV(RXCIE0);
}

uint16_t ddc_port_serial_read(uint8_t *buf, uint16_t max)
{
    uint16_t n = 0;
    uint8_t t = rx_tail;
    while (n < max && t != rx_head) {
        buf[n++] = rx_queue[t];
        t = (uint8_t)((t + 1u) & RX_MASK);
    }
    rx_tail = t;
    return n;
}

uint16_t ddc_port_serial_room(void)
{
    return (uint16_t)(DDC_PORT_TX_QUEUE - 1u - (uint8_t)(tx_head - tx_tail));
}

void ddc_port_serial_write(const uint8_t *buf, uint16_t n)
{
    uint16_t room = ddc_port_serial_room();
    uint8_t h = tx_head;
    uint16_t i;
    if (n > room) {
        n = room;
    }
    for (i = 0; i < n; ++i) {
        tx_queue[h] = buf[i];
        h = (uint8_t)(h + 1u);
    }
    tx_head = h;
    if (n > 0) {
        ATOMIC_BLOCK(ATOMIC_RESTORESTATE)
        {
            UCSR0B |= _BV(UDRIE0);
        }
    }
}

uint8_t ddc_port_eeprom_read(uint16_t addr)
{
    return eeprom_read_byte((const uint8_t *)(uintptr_t)addr);
}

uint8_t ddc_port_eeprom_write(uint16_t addr, uint8_t value)
{
    if (!eeprom_is_ready()) {
        return 0;
    }
    eeprom_write_byte((uint8_t *)(uintptr_t)addr, value);
    return 1;
}

const ddc_link_io_t ddc_port_link_io = {ddc_port_serial_write, ddc_port_serial_room,
                                        ddc_port_eeprom_read, ddc_port_eeprom_write};

uint16_t ddc_port_read_range_adc(void)
{
    ADMUX = _BV(REFS0) | 3u;
    ADCSRA |= _BV(ADSC);
    while (ADCSRA & _BV(ADSC)) {
    }
    return ADC;
}

#else
/* Other targets: nothing to build (ISO C wants a non-empty translation unit). */
typedef int ddc_port_avr_not_built;
#endif /* __AVR_ATmega328P__ */
