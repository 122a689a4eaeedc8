#include "shoe_simulator.hpp"

#include <simavr/avr_adc.h>
#include <simavr/avr_uart.h>
#include <simavr/sim_avr.h>
#include <simavr/sim_elf.h>
#include <simavr/sim_irq.h>

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

#include "../common.hpp"
#include "niw/fsr/fsr_model.hpp"

namespace niw::cli::sim {

namespace {

// ATmega328P data-space addresses (datasheet section 36, register summary).
constexpr unsigned kAdcl = 0x78, kAdch = 0x79;
constexpr unsigned kUcsr0a = 0xC0, kUbrr0l = 0xC4, kUbrr0h = 0xC5;
constexpr unsigned kU2x0 = 1;
constexpr std::uint32_t kMillivolts = 5000;  // Vcc = AVcc = AREF of the shoe

// simavr's own chatter (configuration traces, the UART's console echo) is not ours to
// show; its errors are.
bool g_silent = false;  // while loading: our own message says what went wrong

void quiet_logger(avr_t*, const int level, const char* format, va_list ap)
{
    if (g_silent || level > LOG_ERROR) return;
    std::fputs("simavr: ", stderr);
    std::vfprintf(stderr, format, ap);
}

// simavr paces a sleeping core to wall-clock time; the simulator counts cycles instead
// and paces itself where it must (a pty).
void no_sleep(avr_t*, avr_cycle_count_t) {}

// Checks the ELF header before simavr sees the file (it reports a bad file on stderr in
// words of its own, and accepts ELFs for other machines).
void check_avr_elf(const std::string& path)
{
    unsigned char h[20] = {};
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) throw UsageError{"cannot open firmware '" + path + "': " + std::strerror(errno)};
    const std::size_t n = std::fread(h, 1, sizeof h, f);
    std::fclose(f);
    if (n < sizeof h || std::memcmp(h, "\x7f" "ELF", 4) != 0)
        throw UsageError{"firmware '" + path + "' is not an ELF file"};
    const unsigned machine = h[5] == 2 ? (h[18] << 8 | h[19]) : (h[19] << 8 | h[18]);
    if (h[4] != 1 || machine != 83)  // ELFCLASS32, EM_AVR
        throw UsageError{"firmware '" + path + "' is an ELF file, but not for an AVR"};
}

}  // namespace

std::uint32_t simavr_adc_millivolts(double volts)
{
    if (!(volts > 0.0)) return 0;
    const double mv = std::round(volts * 1000.0 * 1024.0 / 1023.0);
    return mv > 1e6 ? 1000000u : static_cast<std::uint32_t>(mv);
}

ShoeSimulator::ShoeSimulator(const std::string& elf_path, const niw::sim::ShoeProfile& profile,
                             Protocol protocol, bool keep_conversions)
    : profile_(profile), protocol_(protocol), keep_(keep_conversions)
{
    avr_global_logger_set(quiet_logger);
    check_avr_elf(elf_path);
    elf_firmware_t fw;
    std::memset(&fw, 0, sizeof fw);
    // simavr also perror()s a file libelf cannot parse: hush stderr meanwhile.
    g_silent = true;
    std::fflush(stderr);
    const int saved_err = ::dup(STDERR_FILENO), null_fd = ::open("/dev/null", O_WRONLY);
    if (null_fd >= 0) ::dup2(null_fd, STDERR_FILENO);
    const int read = elf_read_firmware(elf_path.c_str(), &fw);
    if (saved_err >= 0) ::dup2(saved_err, STDERR_FILENO);
    for (int fd : {saved_err, null_fd})
        if (fd >= 0) ::close(fd);
    g_silent = false;
    if (read != 0 || fw.flashsize == 0)
        throw UsageError{"firmware '" + elf_path + "' has no program simavr can load"};
    if (fw.mmcu[0] && std::strcmp(fw.mmcu, "atmega328p") != 0)
        throw UsageError{"'" + elf_path + "' is built for " + fw.mmcu + ", not the shoe's atmega328p"};
    avr_ = avr_make_mcu_by_name("atmega328p");
    if (!avr_) throw std::runtime_error("simavr has no atmega328p core");
    avr_init(avr_);
    avr_->log = LOG_ERROR;
    avr_load_firmware(avr_, &fw);
    std::free(fw.flash);  // copied into the core
    std::free(fw.eeprom);
    if (fw.frequency) frequency_ = fw.frequency;
    avr_->frequency = frequency_;
    // Without these simavr's ADC assumes 3.3 V.
    avr_->vcc = avr_->avcc = avr_->aref = kMillivolts;
    avr_->sleep = no_sleep;

    std::uint32_t flags = 0;  // no console echo, no sleeping while the firmware polls
    avr_ioctl(avr_, AVR_IOCTL_UART_SET_FLAGS('0'), &flags);
    avr_irq_register_notify(avr_io_getirq(avr_, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUTPUT),
                            &ShoeSimulator::on_uart_byte, this);
    avr_irq_register_notify(avr_io_getirq(avr_, AVR_IOCTL_ADC_GETIRQ, ADC_IRQ_OUT_TRIGGER),
                            &ShoeSimulator::on_adc_trigger, this);
    for (int c = 0; c < niw::sim::kShoeChannels; ++c) {
        adc_in_[c] = avr_io_getirq(avr_, AVR_IOCTL_ADC_GETIRQ, ADC_IRQ_ADC0 + c);
        // An unloaded FSR is open: the divider holds the pin near ground.
        avr_raise_irq(adc_in_[c], simavr_adc_millivolts(niw::fsr::default_front_end(c).pin_voltage(0.0)));
    }
}

ShoeSimulator::~ShoeSimulator()
{
    if (avr_) {
        avr_terminate(avr_);
        std::free(avr_);
    }
}

std::uint64_t ShoeSimulator::cycle() const { return avr_->cycle; }

void ShoeSimulator::run_until(std::uint64_t target)
{
    while (avr_->cycle < target) {
        const int state = avr_run(avr_);
        if (state == cpu_Done || state == cpu_Crashed)
            throw std::runtime_error("the firmware " + std::string(state == cpu_Done ? "stopped" : "crashed") +
                                     " at t = " + std::to_string(seconds()) + " s");
    }
}

// simavr resolves a conversion's code when the firmware reads ADCL, from the value last
// raised on the channel; the firmware reads each result before it starts the next
// conversion, so at a conversion's start the data registers hold the previous result.
void ShoeSimulator::capture_last_code()
{
    if (!pending_code_) return;
    Conversion& c = conversions_.back();
    c.code = static_cast<std::uint16_t>(avr_->data[kAdcl] | (avr_->data[kAdch] << 8));
    c.code_known = true;
    pending_code_ = false;
}

void ShoeSimulator::on_adc_trigger(avr_irq_t*, std::uint32_t value, void* param)
{
    auto* self = static_cast<ShoeSimulator*>(param);
    // simavr passes the mux descriptor through a union with a uint32_t (x86-64: the low
    // half of its storage).
    avr_adc_mux_t mux{};
    static_assert(sizeof mux >= sizeof value);
    std::memcpy(&mux, &value, sizeof value);
    if (mux.kind != ADC_MUX_SINGLE || mux.src >= niw::sim::kShoeChannels) return;
    const int ch = static_cast<int>(mux.src);
    const std::uint64_t cyc = self->avr_->cycle;
    const double t = static_cast<double>(cyc) / self->frequency_;
    const double force = self->profile_.forces(t)[ch];
    const auto front_end = niw::fsr::default_front_end(ch);
    const double dither_v = self->profile_.dither_lsb(ch, t) * front_end.vref_v / 1024.0;
    avr_raise_irq(self->adc_in_[ch], simavr_adc_millivolts(front_end.pin_voltage(force) + dither_v));
    if (!self->keep_) return;
    self->capture_last_code();
    self->conversions_.push_back({cyc, ch, force, 0, false});
    self->pending_code_ = true;
}

void ShoeSimulator::on_uart_byte(avr_irq_t*, std::uint32_t value, void* param)
{
    auto* self = static_cast<ShoeSimulator*>(param);
    const auto b = static_cast<std::uint8_t>(value);
    self->bytes_.push_back(b);
    const std::uint64_t cyc = self->avr_->cycle;
    if (self->bytes_sent_++ == 0) self->first_byte_cycle_ = cyc;
    self->last_byte_cycle_ = cyc;
    // A sample ends with its second byte (binary) or its separator (ASCII).
    const bool sample_end = self->protocol_ == Protocol::binary ? (b & 0x80u) == 0 : (b == ' ' || b == '\n');
    if (sample_end) ++self->samples_sent_;
}

void ShoeSimulator::drop_conversions(std::size_t n)
{
    n = std::min(n, conversions_.size());
    conversions_.erase(conversions_.begin(), conversions_.begin() + static_cast<std::ptrdiff_t>(n));
    dropped_ += n;
}

unsigned ShoeSimulator::ubrr() const
{
    return static_cast<unsigned>(avr_->data[kUbrr0l] | ((avr_->data[kUbrr0h] & 0x0F) << 8));
}

bool ShoeSimulator::u2x() const { return (avr_->data[kUcsr0a] >> kU2x0) & 1u; }

double ShoeSimulator::bit_rate() const
{
    return static_cast<double>(frequency_) / ((u2x() ? 8.0 : 16.0) * (ubrr() + 1));
}

}  // namespace niw::cli::sim
