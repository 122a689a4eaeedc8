// niw sim shoe: the shoe firmware in simavr, cycle-counted, its UART bytes to stdout, a
// file or a pseudo-terminal (docs/formats.md, the command line; seed section 5.2, Table 5.1).
#include <fcntl.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <sys/stat.h>
#include <vector>

#include "common.hpp"
#include "niw/fsr/fsr_model.hpp"
#include "niw/sim/shoe_profile.hpp"
#include "sim/shoe_simulator.hpp"
#include "verbs.hpp"

namespace niw::cli {

namespace {

using sim::ShoeSimulator;

const char* const kHelp = R"(usage: niw sim shoe --baud B --seconds S [options]

Runs the real shoe firmware (ATmega328P, 16 MHz) in simavr for S simulated seconds,
cycle-counted, and emits exactly the bytes its UART sent. Each channel's FSR voltage is
set from a force profile at the instant its ADC conversion starts, through the voltage
divider and FSR model (Interlink 400 under the heel, 402 under the toe).

  --baud B            9600, 19200, 38400, 57600 or 115200 (seed Table 5.1); selects the
                      firmware build shoe-PROTOCOL-B.elf
  --seconds S         simulated time, S > 0 (not needed with --press)
  --protocol P        binary (default; docs/formats.md, the shoes) or ascii (`v0 v1 v2 v3`)
  --profile F         `walking` (default) or a CSV t,left_heel,left_toe,right_heel,right_toe
                      (seconds, newtons; one header line; linearly interpolated, held
                      before the first and after the last row)
  --cadence N         walking: steps per minute, both feet (default 105)
  --mass KG           walking: body mass (default 70; peaks of about 31 N at the heel
                      and 27 N at the toe sensor)
  --seed N            walking: step-to-step variation (default 1); the same seed gives
                      the same bytes
  -o OUT              write the bytes to OUT (default: stdout)
  --pty               create a pseudo-terminal, print `niw sim shoe: pty /dev/pts/N` on
                      stderr, and send the bytes through it paced to real time
  --wait-reader S     with --pty: start once a reader opens the pty, waiting at most S
                      seconds (default 10; 0 starts at once)
  --linger S          with --pty: after the last byte, keep the pty open until the reader
                      has drained it, at most S seconds (default 2)
  --realtime          pace the bytes to real time whatever the output (e.g. -o one end
                      of a socat pty pair, as a real shoe would send them)
  --truth T.csv       write one row per transmitted frame: t,f0,f1,f2,f3,c0,c1,c2,c3 (t =
                      simulated start of the frame's channel-0 conversion; f = newtons
                      injected; c = the ADC code simavr produced)
  --press OUT.csv     simulate the calibration press instead of walking: each channel in
                      turn under a staircase of static forces (log-spaced from actuation
                      to within 1% of full scale of saturation), read through the
                      firmware; writes channel,force,adc rows (docs/formats.md, the shoes).
                      The bytes go to -o OUT only if -o is given.
  --press-points N    forces per channel on the press (default 60)
  --firmware ELF      the firmware to run (default: shoe-PROTOCOL-BAUD.elf from
                      $NIW_FIRMWARE_DIR, else <niw's dir>/../firmware, else
                      <niw's dir>/../share/niw/firmware)

At the end one line on stderr: bytes, frames, simulated seconds, samples/s, and the UART
set-up (UBRR, U2X, bit rate). simavr counts 11 bit-times per byte, so the samples/s it
can carry are 10/11 of a real chip's.
)";

constexpr long kBauds[] = {9600, 19200, 38400, 57600, 115200};

struct Options {
    long baud = 0;
    double seconds = -1;
    std::string protocol = "binary";
    std::string profile = "walking";
    niw::sim::GaitParams gait;
    std::string out, truth, press, firmware;
    bool pty = false;
    bool realtime = false;  // pace -o to the wall clock too (e.g. one end of a socat pty)
    double wait_reader = 10.0, linger = 2.0;
    int press_points = 60;
};

bool file_exists(const std::string& p)
{
    struct stat st;
    return ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

std::string find_firmware(const Options& o)
{
    if (!o.firmware.empty()) {
        if (!file_exists(o.firmware)) throw UsageError{"firmware '" + o.firmware + "' does not exist"};
        return o.firmware;
    }
    const std::string name = "shoe-" + o.protocol + "-" + std::to_string(o.baud) + ".elf";
    std::vector<std::string> dirs;
    if (const char* d = std::getenv("NIW_FIRMWARE_DIR"); d && *d) dirs.push_back(d);
    const std::string exe = executable_dir();
    dirs.push_back(exe + "/../firmware");
    dirs.push_back(exe + "/../share/niw/firmware");
    std::string tried;
    for (const auto& d : dirs) {
        if (file_exists(d + "/" + name)) return d + "/" + name;
        tried += (tried.empty() ? "" : ", ") + d;
    }
    throw UsageError{"no firmware " + name + " in " + tried + " (build it with `make firmware` or give --firmware)"};
}

double parse_nonnegative(std::string_view opt, const std::string& v)
{
    const double x = parse_number(opt, v);
    if (!std::isfinite(x) || x < 0) throw UsageError{std::string(opt) + " must be a number >= 0, not '" + v + "'"};
    return x;
}

Options parse(int argc, char** argv)
{
    Options o;
    bool have_seconds = false;
    for (int i = 1; i < argc; ++i) {
        std::string v;
        const std::string a = argv[i];
        if (take_option(argc, argv, i, "--baud", v)) {
            o.baud = parse_integer("--baud", v);
            if (std::find(std::begin(kBauds), std::end(kBauds), o.baud) == std::end(kBauds))
                throw UsageError{"--baud " + v + " is not one of 9600 19200 38400 57600 115200"};
        } else if (take_option(argc, argv, i, "--seconds", v)) {
            o.seconds = parse_number("--seconds", v);
            if (!std::isfinite(o.seconds) || o.seconds <= 0 || o.seconds > 1e6)
                throw UsageError{"--seconds must be in (0, 1e6], not '" + v + "'"};
            have_seconds = true;
        } else if (take_option(argc, argv, i, "--protocol", v)) {
            if (v != "binary" && v != "ascii") throw UsageError{"unknown protocol '" + v + "' (binary or ascii)"};
            o.protocol = v;
        } else if (take_option(argc, argv, i, "--profile", v)) {
            o.profile = v;
        } else if (take_option(argc, argv, i, "--cadence", v)) {
            o.gait.cadence_steps_per_min = parse_number("--cadence", v);
        } else if (take_option(argc, argv, i, "--mass", v)) {
            o.gait.body_mass_kg = parse_number("--mass", v);
        } else if (take_option(argc, argv, i, "--seed", v)) {
            const long s = parse_integer("--seed", v);
            if (s < 0) throw UsageError{"--seed must be >= 0"};
            o.gait.seed = static_cast<std::uint64_t>(s);
        } else if (take_option(argc, argv, i, "-o", v)) {
            o.out = v;
        } else if (a == "--pty") {
            o.pty = true;
        } else if (a == "--realtime") {
            o.realtime = true;
        } else if (take_option(argc, argv, i, "--wait-reader", v)) {
            o.wait_reader = parse_nonnegative("--wait-reader", v);
        } else if (take_option(argc, argv, i, "--linger", v)) {
            o.linger = parse_nonnegative("--linger", v);
        } else if (take_option(argc, argv, i, "--truth", v)) {
            o.truth = v;
        } else if (take_option(argc, argv, i, "--press", v)) {
            o.press = v;
        } else if (take_option(argc, argv, i, "--press-points", v)) {
            const long n = parse_integer("--press-points", v);
            if (n < 2 || n > 10000) throw UsageError{"--press-points must be 2..10000"};
            o.press_points = static_cast<int>(n);
        } else if (take_option(argc, argv, i, "--firmware", v)) {
            o.firmware = v;
        } else {
            throw UsageError{"unknown option '" + a + "' (niw sim shoe --help)"};
        }
    }
    if (o.baud == 0) throw UsageError{"--baud is required (9600 19200 38400 57600 115200)"};
    if (!have_seconds && o.press.empty()) throw UsageError{"--seconds is required"};
    if (o.pty && !o.out.empty()) throw UsageError{"-o and --pty exclude each other"};
    if (!o.press.empty() && o.profile != "walking") throw UsageError{"--press and --profile exclude each other"};
    return o;
}

// Sink for the byte stream: a file, stdout, or a pty master.
class ByteSink {
public:
    virtual ~ByteSink() = default;
    virtual void write(const std::uint8_t* p, std::size_t n) = 0;
};

class FdSink final : public ByteSink {
public:
    explicit FdSink(int fd) : fd_(fd) {}
    void write(const std::uint8_t* p, std::size_t n) override
    {
        while (n) {
            const ssize_t w = ::write(fd_, p, n);
            if (w < 0) {
                if (errno == EINTR) continue;
                throw std::runtime_error(std::string("write failed: ") + std::strerror(errno));
            }
            p += w;
            n -= static_cast<std::size_t>(w);
        }
    }

private:
    int fd_;
};

struct Pty {
    int master = -1;
    std::string slave;
    ~Pty()
    {
        if (master >= 0) ::close(master);
    }
};

void open_pty(Pty& p)
{
    p.master = posix_openpt(O_RDWR | O_NOCTTY);
    if (p.master < 0 || grantpt(p.master) != 0 || unlockpt(p.master) != 0)
        throw std::runtime_error(std::string("cannot create a pty: ") + std::strerror(errno));
    p.slave = ptsname(p.master);
    // Raw from the start: no echo, no line editing, no CR/LF translation, no signals from
    // bytes that happen to be ^C; a reader that sets its own mode later changes nothing.
    const int s = ::open(p.slave.c_str(), O_RDWR | O_NOCTTY);
    if (s < 0) throw std::runtime_error("cannot open " + p.slave + ": " + std::strerror(errno));
    termios t;
    tcgetattr(s, &t);
    cfmakeraw(&t);
    tcsetattr(s, TCSANOW, &t);
    ::close(s);
}

double now_s()
{
    timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

void sleep_until(double t)
{
    const double d = t - now_s();
    if (d <= 0) return;
    timespec ts{static_cast<time_t>(d), static_cast<long>((d - std::floor(d)) * 1e9)};
    nanosleep(&ts, nullptr);
}

// While no process holds the slave open, the master polls POLLHUP.
bool reader_present(int master)
{
    pollfd p{master, 0, 0};
    return ::poll(&p, 1, 0) >= 0 && !(p.revents & POLLHUP);
}

void wait_for_reader(const Pty& p, double timeout)
{
    const double end = now_s() + timeout;
    while (!reader_present(p.master) && now_s() < end) sleep_until(now_s() + 0.005);
}

// The last bytes may still be on their way from the master to the slave's input queue, so
// the queue reads empty for a moment before they land: drained means empty twice, 50 ms
// apart, with the master's own queue empty.
void linger(const Pty& p, double timeout)
{
    const double end = now_s() + timeout;
    const int s = ::open(p.slave.c_str(), O_RDONLY | O_NOCTTY | O_NONBLOCK);
    int empty_checks = 0;
    while (s >= 0 && now_s() < end && empty_checks < 2) {
        int in_slave = 0, in_master = 0;
        if (::ioctl(s, TIOCINQ, &in_slave) != 0) break;
        ::ioctl(p.master, TIOCOUTQ, &in_master);
        empty_checks = (in_slave == 0 && in_master == 0) ? empty_checks + 1 : 0;
        sleep_until(std::min(end, now_s() + 0.05));
    }
    if (s >= 0) ::close(s);
}

// A pty master that drops what its reader has no room for, as a UART does with no one
// listening, instead of stalling the simulation.
class PtySink final : public ByteSink {
public:
    explicit PtySink(int fd) : fd_(fd) { ::fcntl(fd_, F_SETFL, ::fcntl(fd_, F_GETFL) | O_NONBLOCK); }
    void write(const std::uint8_t* p, std::size_t n) override
    {
        while (n) {
            const ssize_t w = ::write(fd_, p, n);
            if (w < 0) {
                if (errno == EINTR) continue;
                if (errno == EAGAIN || errno == EIO) {  // full, or no reader
                    dropped += n;
                    return;
                }
                throw std::runtime_error(std::string("pty write failed: ") + std::strerror(errno));
            }
            p += w;
            n -= static_cast<std::size_t>(w);
        }
    }
    std::uint64_t dropped = 0;

private:
    int fd_;
};

}  // namespace

int sim_shoe(int argc, char** argv)
{
    if (help_requested(argc, argv, kHelp)) return 0;
    const Options o = parse(argc, argv);
    const std::string elf = find_firmware(o);
    const auto protocol = o.protocol == "ascii" ? ShoeSimulator::Protocol::ascii : ShoeSimulator::Protocol::binary;
    const bool ascii = protocol == ShoeSimulator::Protocol::ascii;

    // The press holds each force for 32 frames at the slowest a frame can be sent, and
    // reports the mean of that channel's dithered readings (shoe_profile.hpp).
    const double frame_s = 4.0 * (ascii ? 5.0 : 2.0) * 11.0 / static_cast<double>(o.baud);
    const double press_dwell = 32.0 * frame_s;
    std::unique_ptr<niw::sim::ShoeProfile> profile;
    const niw::sim::PressProfile* press = nullptr;
    double seconds = o.seconds;
    try {
        if (!o.press.empty()) {
            auto p = std::make_unique<niw::sim::PressProfile>(o.press_points, press_dwell, press_dwell);
            press = p.get();
            seconds = p->end_s() + press_dwell;
            profile = std::move(p);
        } else if (o.profile == "walking") {
            profile = std::make_unique<niw::sim::WalkingProfile>(o.gait, seconds + 1.0);
        } else {
            profile = std::make_unique<niw::sim::CsvProfile>(niw::sim::CsvProfile::load(o.profile));
        }
    } catch (const std::invalid_argument& e) {
        throw UsageError{std::string(o.press.empty() ? "profile: " : "press: ") + e.what()};
    }

    // simavr may print on stdout; whatever goes to stdout here (the bytes or one CSV) goes
    // through a descriptor of its own, and fd 1 points at stderr while simavr runs.
    const bool discard = !o.press.empty() && o.out.empty();
    const bool bytes_to_stdout = !o.pty && !discard && (o.out.empty() || o.out == "-");
    const int stdout_users = bytes_to_stdout + (o.truth == "-") + (o.press == "-");
    if (stdout_users > 1) throw UsageError{"only one of the bytes, --truth and --press can go to stdout"};
    std::fflush(stdout);
    const int stdout_fd = ::dup(STDOUT_FILENO);
    ::dup2(STDERR_FILENO, STDOUT_FILENO);
    auto open_csv = [&](const std::string& path, const char* header) {
        std::FILE* f = (path == "-") ? ::fdopen(::dup(stdout_fd), "w") : open_output(path);
        if (!f) throw UsageError{"cannot write '" + path + "'"};
        std::fprintf(f, "%s\n", header);
        return f;
    };
    int out_fd = -1;
    std::FILE* out_file = nullptr;
    Pty pty;
    if (o.pty) {
        open_pty(pty);
    } else if (bytes_to_stdout) {
        out_fd = stdout_fd;
    } else if (!discard) {
        out_file = open_output(o.out);
        out_fd = ::fileno(out_file);
    }
    std::FILE* truth = o.truth.empty() ? nullptr : open_csv(o.truth, "t,f0,f1,f2,f3,c0,c1,c2,c3");
    std::FILE* press_out = press ? open_csv(o.press, "channel,force,adc") : nullptr;

    ShoeSimulator simulator(elf, *profile, protocol, truth != nullptr || press != nullptr);
    const std::uint32_t hz = simulator.frequency();
    const auto end_cycle = static_cast<std::uint64_t>(std::llround(seconds * hz));

    // The firmware sets its UART up within its first few hundred cycles: check that the
    // ELF runs at the rate asked for before sending anything.
    simulator.run_until(std::min<std::uint64_t>(end_cycle, 20000));
    {
        const bool u2x_expected = !(o.baud == 57600 && hz == 16000000u);
        const unsigned ubrr_expected = static_cast<unsigned>(
            u2x_expected ? (hz / 4 / o.baud - 1) / 2 : (hz / 8 / o.baud - 1) / 2);
        if (simulator.ubrr() != ubrr_expected || simulator.u2x() != u2x_expected)
            throw UsageError{"firmware '" + elf + "' runs its UART at " + std::to_string(simulator.bit_rate()) +
                             " bit/s, not at " + std::to_string(o.baud) + " baud"};
    }

    std::unique_ptr<ByteSink> sink;
    PtySink* pty_sink = nullptr;
    if (o.pty) {
        std::fprintf(stderr, "niw sim shoe: pty %s\n", pty.slave.c_str());
        std::fflush(stderr);
        auto s = std::make_unique<PtySink>(pty.master);
        pty_sink = s.get();
        sink = std::move(s);
        if (o.wait_reader > 0) wait_for_reader(pty, o.wait_reader);
    } else if (out_fd >= 0) {
        sink = std::make_unique<FdSink>(out_fd);
    }

    struct PressReading {
        long sum = 0;
        int count = 0;
    };
    std::vector<PressReading> press_codes(press ? static_cast<std::size_t>(4 * press->points()) : 0);

    std::uint64_t frames_done = 0;
    // Frames whose four conversions were all sent and read go to the truth file (and the
    // press readings) as the run goes, so that memory stays bounded on long runs.
    auto flush_conversions = [&]() {
        const auto& conv = simulator.conversions();
        const std::uint64_t base = simulator.conversions_dropped();
        const std::uint64_t sent = simulator.samples_sent();
        std::size_t used = 0;
        for (std::size_t i = 0; i < conv.size(); ++i) {
            const sim::Conversion& c = conv[i];
            if (!c.code_known) break;
            if (c.channel != static_cast<int>((base + i) % 4))
                throw std::runtime_error("the firmware converted channel " + std::to_string(c.channel) +
                                         " out of order");
            if (press) {
                const auto seg = press->segment(static_cast<double>(c.cycle) / hz);
                if (seg.channel >= 0 && seg.channel == c.channel)
                    {
                    auto& r = press_codes[static_cast<std::size_t>(seg.channel * press->points() + seg.index)];
                    r.sum += c.code;
                    ++r.count;
                }
            }
        }
        if (truth) {
            while (true) {
                const std::uint64_t first = frames_done * 4;  // absolute index of channel 0
                if (first + 4 > sent || first < base || first - base + 4 > conv.size()) break;
                const std::size_t k = static_cast<std::size_t>(first - base);
                if (!conv[k + 3].code_known) break;
                std::fprintf(truth, "%.9f", static_cast<double>(conv[k].cycle) / hz);
                for (int j = 0; j < 4; ++j) std::fprintf(truth, ",%.6f", conv[k + j].force_n);
                for (int j = 0; j < 4; ++j) std::fprintf(truth, ",%u", conv[k + j].code);
                std::fputc('\n', truth);
                ++frames_done;
            }
            used = static_cast<std::size_t>(std::min<std::uint64_t>(frames_done * 4 - base, conv.size()));
        } else {
            // Keep only what has no code yet.
            used = conv.empty() ? 0 : conv.size() - (conv.back().code_known ? 0 : 1);
        }
        simulator.drop_conversions(used);
    };

    const bool paced = o.pty || o.realtime;
    const double chunk_s = paced ? 0.002 : 0.05;
    const auto chunk = static_cast<std::uint64_t>(chunk_s * hz);
    const double wall0 = now_s();
    const double sim0 = simulator.seconds();
    for (std::uint64_t c = simulator.cycle(); ; ) {
        auto& bytes = simulator.bytes();
        if (!bytes.empty()) {
            if (paced) sleep_until(wall0 + (simulator.seconds() - sim0));
            if (sink) sink->write(bytes.data(), bytes.size());
            bytes.clear();
        }
        flush_conversions();
        if (c >= end_cycle) break;
        c = std::min(end_cycle, c + chunk);
        simulator.run_until(c);
    }
    flush_conversions();

    if (press_out) {
        for (int ch = 0; ch < 4; ++ch)
            for (int k = 0; k < press->points(); ++k) {
                const PressReading& r = press_codes[static_cast<std::size_t>(ch * press->points() + k)];
                if (r.count < 8)
                    throw std::runtime_error("press: only " + std::to_string(r.count) + " conversions of channel " +
                                             std::to_string(ch) + " during step " + std::to_string(k));
                std::fprintf(press_out, "%d,%.6g,%.4f\n", ch, press->sweep(ch)[static_cast<std::size_t>(k)],
                             static_cast<double>(r.sum) / r.count);
            }
        close_file(press_out);
    }
    if (truth) close_file(truth);
    if (o.pty) linger(pty, o.linger);
    if (out_file) close_file(out_file);
    ::close(stdout_fd);

    const std::uint64_t samples = simulator.samples_sent();
    std::fprintf(stderr,
                 "niw sim shoe: bytes=%llu frames=%llu seconds=%.6f samples_per_s=%.2f ubrr=%u u2x=%d bit_rate=%.2f%s",
                 static_cast<unsigned long long>(simulator.bytes_sent()),
                 static_cast<unsigned long long>(samples / 4), seconds, static_cast<double>(samples) / seconds,
                 simulator.ubrr(), simulator.u2x() ? 1 : 0, simulator.bit_rate(), "");
    if (pty_sink && pty_sink->dropped)
        std::fprintf(stderr, " dropped=%llu", static_cast<unsigned long long>(pty_sink->dropped));
    std::fputc('\n', stderr);
    return 0;
}

}  // namespace niw::cli
