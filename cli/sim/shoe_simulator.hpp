// The shoe firmware in simavr (seed section 5.2; docs/formats.md, the command line, `niw sim shoe`):
// loads the real ELF, counts cycles, injects each channel's FSR voltage from a force
// profile at the instant its conversion starts, and collects the bytes the UART sends.
// The pin voltage comes from the physical model in niw/fsr/fsr_model.hpp.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "niw/sim/shoe_profile.hpp"

struct avr_t;
struct avr_irq_t;

namespace niw::cli::sim {

// One ADC conversion: when it started, the force injected, the code simavr produced.
struct Conversion {
    std::uint64_t cycle;
    int channel;
    double force_n;
    std::uint16_t code;
    bool code_known;
};

class ShoeSimulator {
public:
    enum class Protocol { binary, ascii };

    // Throws UsageError for a file that is not an ATmega328P ELF simavr can load.
    ShoeSimulator(const std::string& elf_path, const niw::sim::ShoeProfile& profile,
                  Protocol protocol, bool keep_conversions);
    ~ShoeSimulator();
    ShoeSimulator(const ShoeSimulator&) = delete;
    ShoeSimulator& operator=(const ShoeSimulator&) = delete;

    // Runs the firmware until the cycle counter reaches `cycle` (never stops halfway
    // through an instruction, so it may run a few cycles past). Throws std::runtime_error
    // if the firmware crashes or stops.
    void run_until(std::uint64_t cycle);

    std::uint64_t cycle() const;
    std::uint32_t frequency() const { return frequency_; }
    double seconds() const { return static_cast<double>(cycle()) / frequency_; }

    // Bytes sent since the last take_bytes(); the caller clears the vector.
    std::vector<std::uint8_t>& bytes() { return bytes_; }

    std::uint64_t bytes_sent() const { return bytes_sent_; }
    std::uint64_t samples_sent() const { return samples_sent_; }
    std::uint64_t first_byte_cycle() const { return first_byte_cycle_; }
    std::uint64_t last_byte_cycle() const { return last_byte_cycle_; }

    // The UART set-up the firmware made (UBRR0, U2X0) and the bit rate that gives.
    unsigned ubrr() const;
    bool u2x() const;
    double bit_rate() const;

    // Conversions in start order, if kept: the first `samples_sent()` of them were sent.
    // drop_conversions(n) forgets the oldest n (to bound memory on long runs).
    const std::vector<Conversion>& conversions() const { return conversions_; }
    std::uint64_t conversions_dropped() const { return dropped_; }
    void drop_conversions(std::size_t n);

private:
    static void on_adc_trigger(avr_irq_t* irq, std::uint32_t value, void* self);
    static void on_uart_byte(avr_irq_t* irq, std::uint32_t value, void* self);
    void capture_last_code();

    avr_t* avr_ = nullptr;
    const niw::sim::ShoeProfile& profile_;
    Protocol protocol_;
    bool keep_;
    std::uint32_t frequency_ = 16000000;
    avr_irq_t* adc_in_[niw::sim::kShoeChannels] = {};
    std::vector<std::uint8_t> bytes_;
    std::uint64_t bytes_sent_ = 0, samples_sent_ = 0;
    std::uint64_t first_byte_cycle_ = 0, last_byte_cycle_ = 0;
    std::vector<Conversion> conversions_;
    std::uint64_t dropped_ = 0;
    bool pending_code_ = false;  // the newest conversion's code is not read yet
};

// The millivolts to hand simavr's ADC for a pin voltage so that its code is the
// ATmega328P's, floor(V * 1024 / Vref) (datasheet section 24.7), up to simavr's 1 mV input
// resolution (0.2 LSB at 5 V): simavr scales by 1023 / Vref instead.
std::uint32_t simavr_adc_millivolts(double volts);

}  // namespace niw::cli::sim
