/* The sensing shoes' firmware: four FSR channels sampled by the ATmega328P's ADC and sent
 * over the UART, binary (docs/formats.md, the shoes) or legacy ASCII (seed section 5.2).
 * The sample rate is bound by the UART alone: two bytes of ten bit-times per sample.
 *
 * Build-time choices: F_CPU (16 MHz), BAUD (one of seed Table 5.1), NIW_ASCII (0 binary,
 * 1 the `v0 v1 v2 v3\n` lines the Arduino sketch printed with Serial.print).
 *
 * Scheduling: conversion overlaps transmission. The ADC-complete interrupt reads the
 * result, queues its bytes and starts the next channel's conversion at once if the queue
 * has room for another sample; when it has not, the ADC stops and the UART-data-register-
 * empty interrupt restarts it as soon as it frees that room. So the UART never waits for a
 * conversion (the ADC at 125 kHz converts 9615 samples/s, more than the 5882 that 115200
 * baud can carry), and every conversion is queued, hence transmitted, exactly once, in
 * channel order 0,1,2,3,0,... The simulator's ground truth relies on that order. */
#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/sleep.h>
#include <stdint.h>

#include "niw/fsr/wire.h"

#ifndef F_CPU
#error "F_CPU must be defined"
#endif
#ifndef BAUD
#error "BAUD must be defined (9600 19200 38400 57600 115200)"
#endif
#ifndef NIW_ASCII
#define NIW_ASCII 0
#endif

/* Tells simavr which part and clock this ELF is for; no effect on a real chip (the
 * section is not part of the .hex). */
#if defined(__has_include)
#if __has_include(<avr/avr_mcu_section.h>)
#include <avr/avr_mcu_section.h>
AVR_MCU(F_CPU, "atmega328p");
AVR_MCU_VOLTAGES(5000, 5000, 5000);
#endif
#endif

/* The UART set-up of the Arduino core's HardwareSerial::begin, so that a rate here is the
 * rate an Arduino sketch would get: double speed (U2X), except at 57600 baud with a 16 MHz
 * clock, which the core hard-codes to single speed for the old bootloaders. */
#if (F_CPU == 16000000UL && BAUD == 57600) || ((F_CPU / 4 / BAUD - 1) / 2) > 4095
#define NIW_U2X 0
#define NIW_UBRR ((F_CPU / 8 / BAUD - 1) / 2)
#else
#define NIW_U2X 1
#define NIW_UBRR ((F_CPU / 4 / BAUD - 1) / 2)
#endif

/* The queue is as short as keeps the UART busy: each queued byte is latency between a
 * conversion and its transmission. A conversion (13 ADC clocks, 1664 CPU cycles) started
 * when a sample's room frees up ends before the bytes still queued run out, even at
 * 115200 baud (1360 cycles a byte; 1496 in simavr). */
#if NIW_ASCII
#define SAMPLE_MAX 5u /* "1023 " or "1023\n" */
#define RING_SIZE 8u
#else
#define SAMPLE_MAX 2u
#define RING_SIZE 4u
#endif
#define RING_MASK (RING_SIZE - 1u)

/* Written by one interrupt and read by the other; interrupts do not nest here, so each
 * handler sees the other's updates whole. */
static volatile uint8_t ring[RING_SIZE];
static volatile uint8_t head, tail; /* free-running; head - tail = bytes queued */
static volatile uint8_t adc_idle;   /* 1 while the ADC waits for room */
static uint8_t channel;             /* channel being converted */

static inline uint8_t ring_free(void)
{
    return (uint8_t)(RING_SIZE - (uint8_t)(head - tail));
}

static inline void push(uint8_t b)
{
    ring[head & RING_MASK] = b;
    head++;
}

static inline void adc_start(void)
{
    ADCSRA |= _BV(ADSC);
}

/* The result must be read before ADMUX changes: simavr resolves the mux when ADCL is
 * read, and a real chip latches it at the conversion's start. */
ISR(ADC_vect)
{
    const uint16_t value = ADC;
    const uint8_t ch = channel;
    channel = (uint8_t)((ch + 1u) & (NIW_FSR_CHANNELS - 1u));
    ADMUX = (uint8_t)(_BV(REFS0) | channel);
#if NIW_ASCII
    /* Serial.print's decimal, without its division loop. */
    uint16_t v = value;
    uint8_t started = 0;
    static const uint16_t powers[3] = {1000u, 100u, 10u};
    for (uint8_t i = 0; i < 3; i++) {
        uint8_t d = 0;
        while (v >= powers[i]) {
            v -= powers[i];
            d++;
        }
        if (d || started) {
            push((uint8_t)('0' + d));
            started = 1;
        }
    }
    push((uint8_t)('0' + v));
    push(ch == NIW_FSR_CHANNELS - 1u ? '\n' : ' ');
#else
    push(niw_fsr_byte0(ch, value));
    push(niw_fsr_byte1(value));
#endif
    if (ring_free() >= SAMPLE_MAX)
        adc_start();
    else
        adc_idle = 1;
    UCSR0B |= _BV(UDRIE0);
}

ISR(USART_UDRE_vect)
{
    if (head == tail) { /* only before the first sample: the ADC is running */
        UCSR0B &= (uint8_t)~_BV(UDRIE0);
        return;
    }
    UDR0 = ring[tail & RING_MASK];
    tail++;
    if (adc_idle && ring_free() >= SAMPLE_MAX) {
        adc_idle = 0;
        adc_start();
    }
}

int main(void)
{
    /* In HardwareSerial::begin's order: the mode first, the divider last (writing UBRR0L
     * is what makes simavr take the rate, with the U2X and frame size set then). */
    UCSR0A = NIW_U2X ? _BV(U2X0) : 0;
    UCSR0C = _BV(UCSZ01) | _BV(UCSZ00); /* 8N1 */
    UBRR0H = (uint8_t)(NIW_UBRR >> 8);
    UBRR0L = (uint8_t)NIW_UBRR;
    UCSR0B = _BV(TXEN0);

    DIDR0 = 0x0F; /* ADC0..3 are analogue only: no digital input buffer current */
    channel = 0;
    ADMUX = _BV(REFS0); /* AVcc reference, channel 0 */
    /* Prescaler 128: 125 kHz ADC clock at 16 MHz, inside the 50-200 kHz the datasheet
     * asks for full 10-bit resolution; 13 clocks per conversion. */
    ADCSRA = _BV(ADEN) | _BV(ADIE) | _BV(ADPS2) | _BV(ADPS1) | _BV(ADPS0);
    adc_start();

    set_sleep_mode(SLEEP_MODE_IDLE);
    sei();
    for (;;) sleep_mode();
}
