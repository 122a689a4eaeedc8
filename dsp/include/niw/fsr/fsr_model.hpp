// Physical model of one shoe channel: an Interlink FSR in a voltage divider read by the
// ATmega328P's 10-bit ADC (seed section 5.1, Figure 5.1). Used by the shoe simulator to
// turn forces into pin voltages, and by the default calibration to turn codes back into
// forces. The FSR's resistance follows a power law in force above its actuation force,
// bounded below by a saturation resistance; it is open (very large) below actuation.
//   R_fsr(F) = R_sat + K * (F / 1 N)^(-n)   for F >= F_act,   R_open below.
// Divider: Vcc -- FSR -- pin -- R1 -- GND, so V_pin = Vcc * R1 / (R1 + R_fsr).
#pragma once

#include <cstdint>

namespace niw::fsr {

struct FsrModel {
    double k_ohm;           // resistance at 1 N above saturation
    double exponent;        // n of the power law
    double r_sat_ohm;       // mechanical saturation: the lowest resistance reached
    double actuation_n;     // below this force the sensor is open
    double r_open_ohm;      // resistance when open

    double resistance_ohm(double force_n) const;
    // Inverse of resistance_ohm on the loaded branch; 0 for r >= R(F_act).
    double force_n(double resistance_ohm) const;
};

// Interlink FSR 400 (5 mm, under the heel: saturates early) and 402 (13 mm, toe).
FsrModel interlink_400();
FsrModel interlink_402();

struct DividerFrontEnd {
    FsrModel fsr;
    double r1_ohm = 10e3;   // divider resistor to ground
    double vcc_v = 5.0;     // divider supply
    double vref_v = 5.0;    // ADC reference (AVcc)

    double pin_voltage(double force_n) const;
    // The ADC's conversion: floor(V / Vref * 1024), clamped to 0..1023.
    uint16_t adc_code(double force_n) const;
    // Force whose pin voltage sits at the centre of `code`'s interval (0 for code 0).
    double force_for_code(double code) const;
};

// The shoe as built: channel 0 left heel (400), 1 left toe (402), 2 right heel (400),
// 3 right toe (402), each with its default divider resistor.
DividerFrontEnd default_front_end(int channel);

}  // namespace niw::fsr
