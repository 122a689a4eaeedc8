// niw fsr decode: a shoe byte stream (file, stdin or serial device) -> CSV of frames
// (docs/formats.md, the command line; seed section 5.2). The decoding and calibration are the
// core's (niw/fsr/decoder.hpp, calibration.hpp); this file is options, I/O and CSV.
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <poll.h>
#include <stdexcept>
#include <string>
#include <sys/stat.h>
#include <termios.h>
#include <time.h>
#include <unistd.h>

#include "common.hpp"
#include "niw/fsr/calibration.hpp"
#include "niw/fsr/decoder.hpp"
#include "verbs.hpp"

namespace niw::cli {

namespace {

const char kUsage[] = R"(usage: niw fsr decode [options] IN

Decodes the shoes' byte stream (docs/formats.md, the shoes) into CSV t,ch0,ch1,ch2,ch3, one
row per frame (channels: left heel, left toe, right heel, right toe).

  IN                  a file, - for stdin, or a serial device (a tty is set raw at
                      --baud; it is read until --seconds elapse, SIGINT, or it hangs up)
  --protocol P        binary (default; 8 bytes per frame) or ascii (`v0 v1 v2 v3` lines)
  --calibration F     newtons through the monotone curves fitted from F, a CSV of
                      channel,force,adc rows; `default` for the physical model (divider
                      plus FSR power law), `none` (the default) for raw ADC codes
  --rate HZ           frames per second for the t column (t = frame index / HZ). Default:
                      the binary firmware's rate at --baud, UART-bound: 16 MHz / (8 or 16
                      x (UBRR+1)) bit/s, 10 bits a byte, 8 bytes a frame; 1470.59 at
                      115200 (117647 bit/s). Give it for ASCII streams, whose frame rate
                      depends on the values sent.
  --baud B            9600, 19200, 38400, 57600 or 115200 (default 115200): the tty's
                      speed and the default --rate
  --seconds S         stop after S seconds of wall-clock time (any input; for a tty it
                      is an error if the device hangs up before)
  -o OUT              write the CSV to OUT (default: stdout)
  --help              this text

At the end one line on stderr: frames, bytes, dropped bytes, parity errors, bad lines,
resyncs. Bad input (unknown protocol, missing file, bad calibration, no such device)
gives a one-line error and a non-zero exit.
)";

volatile std::sig_atomic_t g_interrupted = 0;
void on_sigint(int) { g_interrupted = 1; }

// The UART bit rate the firmware gets for `baud` on a 16 MHz ATmega328P, set up as
// Arduino's HardwareSerial::begin does (firmware/shoe.c): double speed (U2X) except at
// 57600, whose U2X divider Arduino avoids.
double firmware_bit_rate(long baud)
{
    constexpr long f_cpu = 16000000;
    if (baud == 57600) return f_cpu / (16.0 * ((f_cpu / 8 / baud - 1) / 2 + 1));
    return f_cpu / (8.0 * ((f_cpu / 4 / baud - 1) / 2 + 1));
}

speed_t termios_speed(long baud)
{
    switch (baud) {
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    default: throw UsageError{"--baud: " + std::to_string(baud) + " is not one of 9600, 19200, 38400, 57600, 115200"};
    }
}

double now_s()
{
    timespec ts{};
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

struct Options {
    fsr::Protocol protocol = fsr::Protocol::binary;
    std::string calibration = "none";
    double rate_hz = 0;  // 0: from the baud rate
    long baud = 115200;
    double seconds = 0;  // 0: no limit
    std::string out, in;
};

Options parse(int argc, char** argv)
{
    Options o;
    bool have_in = false;
    std::string v;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (take_option(argc, argv, i, "--protocol", v)) {
            const auto p = fsr::parse_protocol(v);
            if (!p) throw UsageError{"unknown protocol '" + v + "' (binary or ascii)"};
            o.protocol = *p;
        } else if (take_option(argc, argv, i, "--calibration", v)) {
            if (v.empty()) throw UsageError{"--calibration needs a file, default or none"};
            o.calibration = v;
        } else if (take_option(argc, argv, i, "--rate", v)) {
            o.rate_hz = parse_number("--rate", v);
            if (!(o.rate_hz > 0) || !std::isfinite(o.rate_hz))
                throw UsageError{"--rate: '" + v + "' is not a positive frame rate"};
        } else if (take_option(argc, argv, i, "--baud", v)) {
            o.baud = parse_integer("--baud", v);
            termios_speed(o.baud);  // validates
        } else if (take_option(argc, argv, i, "--seconds", v)) {
            o.seconds = parse_number("--seconds", v);
            if (!(o.seconds > 0) || !std::isfinite(o.seconds))
                throw UsageError{"--seconds: '" + v + "' is not a positive duration"};
        } else if (take_option(argc, argv, i, "-o", v)) {
            o.out = v;
        } else {
            take_input("fsr decode", a, o.in, have_in);
        }
    }
    if (!have_in) throw UsageError{"no input: give a file, - for stdin, or a serial device"};
    if (o.rate_hz == 0) o.rate_hz = firmware_bit_rate(o.baud) / 10.0 / 8.0;
    return o;
}

fsr::Calibration load_calibration(const std::string& spec, bool& newtons)
{
    newtons = spec != "none";
    if (spec == "none") return fsr::Calibration::raw_codes();
    if (spec == "default") return fsr::Calibration::physical_default();
    return fsr::Calibration::load_csv(spec);  // CalibrationError: one line, file:line
}

// The input as a file descriptor; a tty is set raw at the chosen speed and restored
// when done.
class Input {
public:
    Input(const std::string& path, long baud) : path_(path)
    {
        if (path == "-") {
            fd_ = STDIN_FILENO;
        } else {
            // O_NONBLOCK so that opening a serial line does not wait for carrier.
            fd_ = ::open(path.c_str(), O_RDONLY | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
            if (fd_ < 0) throw UsageError{"cannot open '" + path + "': " + std::strerror(errno)};
            owned_ = true;
            struct stat st {};
            if (::fstat(fd_, &st) == 0 && S_ISDIR(st.st_mode)) {
                close();
                throw UsageError{"'" + path + "' is a directory"};
            }
            ::fcntl(fd_, F_SETFL, ::fcntl(fd_, F_GETFL) & ~O_NONBLOCK);
        }
        tty_ = ::isatty(fd_);
        if (tty_) {
            if (::tcgetattr(fd_, &saved_) != 0)
                throw UsageError{"cannot read the settings of '" + path + "': " + std::strerror(errno)};
            termios t = saved_;
            ::cfmakeraw(&t);
            t.c_cflag |= CLOCAL | CREAD;
            t.c_cc[VMIN] = 1;
            t.c_cc[VTIME] = 0;
            ::cfsetispeed(&t, termios_speed(baud));
            ::cfsetospeed(&t, termios_speed(baud));
            if (::tcsetattr(fd_, TCSANOW, &t) != 0)
                throw UsageError{"cannot set '" + path + "' raw at " + std::to_string(baud) +
                                 " baud: " + std::strerror(errno)};
            restore_ = true;
        }
    }
    ~Input() { close(); }
    Input(const Input&) = delete;
    Input& operator=(const Input&) = delete;

    int fd() const { return fd_; }
    bool tty() const { return tty_; }

private:
    void close()
    {
        if (restore_) ::tcsetattr(fd_, TCSANOW, &saved_);
        restore_ = false;
        if (owned_ && fd_ >= 0) ::close(fd_);
        fd_ = -1;
    }

    std::string path_;
    int fd_ = -1;
    bool owned_ = false, tty_ = false, restore_ = false;
    termios saved_{};
};

class CsvOut {
public:
    CsvOut(std::FILE* f, double rate_hz, bool newtons) : f_(f), rate_hz_(rate_hz), newtons_(newtons)
    {
        std::fputs("t,ch0,ch1,ch2,ch3\n", f_);
    }
    void row(const fsr::Frame& frame, const fsr::Calibration& cal)
    {
        const double t = static_cast<double>(index_++) / rate_hz_;
        if (newtons_) {
            std::array<float, fsr::kChannels> n{};
            cal.apply(frame, n);
            // %.9g: the float exactly, so that the CSV and the core agree to the bit.
            std::fprintf(f_, "%.6f,%.9g,%.9g,%.9g,%.9g\n", t, n[0], n[1], n[2], n[3]);
        } else {
            std::fprintf(f_, "%.6f,%u,%u,%u,%u\n", t, frame.code[0], frame.code[1], frame.code[2],
                         frame.code[3]);
        }
    }

private:
    std::FILE* f_;
    double rate_hz_;
    bool newtons_;
    uint64_t index_ = 0;
};

struct SigintGuard {
    struct sigaction old {};
    SigintGuard()
    {
        g_interrupted = 0;
        struct sigaction sa {};
        sa.sa_handler = on_sigint;
        sigemptyset(&sa.sa_mask);
        sa.sa_flags = 0;  // no SA_RESTART: poll and read return EINTR
        ::sigaction(SIGINT, &sa, &old);
    }
    ~SigintGuard() { ::sigaction(SIGINT, &old, nullptr); }
};

}  // namespace

int fsr_decode(int argc, char** argv)
{
    if (help_requested(argc, argv, kUsage)) return 0;
    const Options o = parse(argc, argv);
    bool newtons = false;
    const fsr::Calibration cal = load_calibration(o.calibration, newtons);
    Input in(o.in, o.baud);
    std::FILE* out = open_output(o.out);
    FileCloser closer{out};

    fsr::StreamDecoder decoder(o.protocol);
    CsvOut csv(out, o.rate_hz, newtons);
    auto emit = [&](const fsr::Frame& f) { csv.row(f, cal); };

    SigintGuard sigint;
    const double start = now_s();
    std::string ended_early;  // why a tty went away before --seconds
    static uint8_t buf[1 << 16];
    for (;;) {
        if (g_interrupted) break;
        int timeout_ms = -1;
        if (o.seconds > 0) {
            const double left = o.seconds - (now_s() - start);
            if (left <= 0) break;
            timeout_ms = static_cast<int>(std::ceil(left * 1000.0));
        }
        pollfd p{in.fd(), POLLIN, 0};
        const int r = ::poll(&p, 1, timeout_ms);
        if (r < 0) {
            if (errno == EINTR) continue;
            throw std::runtime_error("'" + o.in + "': poll failed: " + std::strerror(errno));
        }
        if (r == 0) continue;  // timed out: the loop head sees the deadline
        const ssize_t n = ::read(in.fd(), buf, sizeof buf);
        if (n > 0) {
            decoder.push(std::span<const uint8_t>(buf, static_cast<std::size_t>(n)), emit);
            if (in.tty()) std::fflush(out);  // a live device: rows as they come
            continue;
        }
        if (n < 0 && (errno == EINTR || errno == EAGAIN)) continue;
        if (n < 0 && !(in.tty() && (errno == EIO || errno == ENXIO || errno == ENODEV)))
            throw std::runtime_error("'" + o.in + "': read failed: " + std::strerror(errno));
        // End of file, or a tty that hung up (pty closed, device unplugged).
        if (in.tty() && o.seconds > 0)
            ended_early = n < 0 ? std::strerror(errno) : "end of file";
        break;
    }
    fsr::Frame last;
    if (decoder.flush(last)) emit(last);
    if (std::fflush(out) != 0 || std::ferror(out))
        throw std::runtime_error("cannot write '" + (o.out.empty() ? std::string("-") : o.out) +
                                 "': " + std::strerror(errno));

    const fsr::DecoderStats& s = decoder.stats();
    std::fprintf(stderr,
                 "niw fsr decode: frames %llu, bytes %llu, dropped bytes %llu, parity errors %llu, "
                 "bad lines %llu, resyncs %llu\n",
                 static_cast<unsigned long long>(s.frames), static_cast<unsigned long long>(s.bytes),
                 static_cast<unsigned long long>(s.dropped_bytes),
                 static_cast<unsigned long long>(s.parity_errors),
                 static_cast<unsigned long long>(s.bad_lines), static_cast<unsigned long long>(s.resyncs));
    if (!ended_early.empty()) {
        char when[96];
        std::snprintf(when, sizeof when, " went away after %.1f s of %g (", now_s() - start, o.seconds);
        throw std::runtime_error("'" + o.in + "'" + when + ended_early + ")");
    }
    return 0;
}

}  // namespace niw::cli
