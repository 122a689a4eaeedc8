/* The shoes' binary wire format (docs/formats.md, the shoes; seed section 5.2).
 * Plain C99 so that the AVR firmware and the C++ decoder share one definition.
 *
 * One sample = two bytes:
 *   byte 0: 1 c c c p v v v   (sync, channel 0..7, even parity, value bits 9..7)
 *   byte 1: 0 v v v v v v v   (value bits 6..0)
 * The parity bit makes the number of ones among the 3 channel bits, the 10 value
 * bits and the parity bit itself even. A frame is channels 0,1,2,3 in order. */
#ifndef NIW_FSR_WIRE_H
#define NIW_FSR_WIRE_H

#include <stdint.h>

#define NIW_FSR_CHANNELS 4
#define NIW_FSR_ADC_MAX 1023
#define NIW_FSR_SYNC_BIT 0x80u
#define NIW_FSR_ASCII_MAX_LINE 20 /* "1023 1023 1023 1023\n" */

/* 1 when the 13 bits (3 channel + 10 value) hold an odd number of ones. */
static inline uint8_t niw_fsr_parity(uint8_t channel, uint16_t value)
{
    uint16_t x = (uint16_t)(((uint16_t)(channel & 7u) << 10) | (value & 0x3FFu));
    x ^= (uint16_t)(x >> 8);
    x ^= (uint16_t)(x >> 4);
    x ^= (uint16_t)(x >> 2);
    x ^= (uint16_t)(x >> 1);
    return (uint8_t)(x & 1u);
}

static inline uint8_t niw_fsr_byte0(uint8_t channel, uint16_t value)
{
    return (uint8_t)(NIW_FSR_SYNC_BIT | ((channel & 7u) << 4) |
                     (niw_fsr_parity(channel, value) << 3) | ((value >> 7) & 7u));
}

static inline uint8_t niw_fsr_byte1(uint16_t value)
{
    return (uint8_t)(value & 0x7Fu);
}

#endif
