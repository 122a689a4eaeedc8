// libFuzzer target for what parses shoe bytes and calibration files. The first input
// byte picks the mode:
//   0 binary, 1 ascii: the rest fed byte by byte, as one span, and in chunks; the three
//     must agree, codes stay 10-bit, and the counters stay consistent;
//   2 calibration CSV: parse and fit either succeed with finite, non-negative,
//     monotone curves or throw CalibrationError with a one-line message;
//   3 callbacks acting on the decoder mid-span (protocol switches, resync, flush) must
//     see what byte-by-byte pushing sees.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "niw/fsr/calibration.hpp"
#include "niw/fsr/decoder.hpp"

using namespace niw::fsr;

namespace {

[[noreturn]] void broken(const char* what)
{
    std::fprintf(stderr, "invariant broken: %s\n", what);
    std::abort();
}
#define CHECK(x) ((x) ? (void)0 : broken(#x))

struct Run {
    std::vector<Frame> frames;
    DecoderStats stats;
};

bool same(const DecoderStats& a, const DecoderStats& b)
{
    return a.bytes == b.bytes && a.frames == b.frames && a.dropped_bytes == b.dropped_bytes &&
           a.parity_errors == b.parity_errors && a.bad_lines == b.bad_lines && a.resyncs == b.resyncs;
}

bool same(const std::vector<Frame>& a, const std::vector<Frame>& b)
{
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
        if (a[i].code != b[i].code) return false;
    return true;
}

Run bytewise(Protocol p, const uint8_t* d, std::size_t n)
{
    StreamDecoder dec(p);
    Run r;
    Frame f;
    for (std::size_t i = 0; i < n; ++i)
        if (dec.push(d[i], f)) r.frames.push_back(f);
    if (dec.flush(f)) r.frames.push_back(f);
    r.stats = dec.stats();
    return r;
}

Run chunked(Protocol p, const uint8_t* d, std::size_t n, std::size_t chunk_seed)
{
    StreamDecoder dec(p);
    Run r;
    auto keep = [&](const Frame& f) { r.frames.push_back(f); };
    std::size_t i = 0, k = chunk_seed;
    while (i < n) {
        k = k * 1103515245u + 12345u;
        const std::size_t len = chunk_seed == 0 ? n : std::min<std::size_t>(n - i, (k >> 16) % 23);
        dec.push(std::span<const uint8_t>(d + i, len), keep);
        i += len;
    }
    Frame f;
    if (dec.flush(f)) r.frames.push_back(f);
    r.stats = dec.stats();
    return r;
}

void decode_mode(Protocol p, const uint8_t* d, std::size_t n)
{
    const Run a = bytewise(p, d, n);
    const Run b = chunked(p, d, n, 0);
    const Run c = chunked(p, d, n, 1 + n);
    CHECK(same(a.frames, b.frames) && same(a.frames, c.frames));
    CHECK(same(a.stats, b.stats) && same(a.stats, c.stats));
    const DecoderStats& s = a.stats;
    CHECK(s.bytes == n);
    CHECK(s.frames == a.frames.size());
    for (const Frame& f : a.frames)
        for (uint16_t code : f.code) CHECK(code <= kAdcMax);
    CHECK(s.frames * 8 + s.dropped_bytes <= s.bytes);
    CHECK(s.resyncs <= s.dropped_bytes);
    CHECK(s.resyncs <= s.frames + 1);  // runs of drops are separated by frames
    if (p == Protocol::binary) {
        CHECK(s.frames * 8 + s.dropped_bytes == s.bytes);  // after flush nothing is pending
        CHECK(s.parity_errors * 2 <= s.bytes);
        CHECK(s.bad_lines == 0);
        // Every delivered frame re-encodes to bytes that occur in the input.
        for (const Frame& f : a.frames) {
            uint8_t enc[8];
            for (uint8_t ch = 0; ch < 4; ++ch) {
                enc[2 * ch] = niw_fsr_byte0(ch, f.code[ch]);
                enc[2 * ch + 1] = niw_fsr_byte1(f.code[ch]);
            }
            bool found = false;
            for (std::size_t i = 0; !found && i + 8 <= n; ++i) found = std::memcmp(d + i, enc, 8) == 0;
            CHECK(found);
        }
    } else {
        CHECK(s.parity_errors == 0);
        CHECK(s.bad_lines <= s.dropped_bytes);
    }
}

void calibration_mode(const uint8_t* d, std::size_t n)
{
    const std::string text(reinterpret_cast<const char*>(d), n);
    try {
        const auto points = Calibration::parse_csv(text, "fuzz.csv");
        for (const auto& p : points) {
            CHECK(p.channel >= 0 && p.channel < kChannels);
            CHECK(std::isfinite(p.force_n) && p.force_n >= 0);
            CHECK(std::isfinite(p.adc) && p.adc >= 0 && p.adc <= kAdcMax);
        }
        const Calibration cal = Calibration::fit(points);
        for (int ch = 0; ch < kChannels; ++ch) {
            float prev = 0;
            for (int code = 0; code <= kAdcMax; ++code) {
                const float f = cal.newtons(ch, static_cast<uint16_t>(code));
                CHECK(std::isfinite(f) && f >= 0);
                CHECK(f >= prev);
                prev = f;
            }
        }
    } catch (const CalibrationError& e) {
        const std::string m = e.what();
        CHECK(!m.empty() && m.find('\n') == std::string::npos);
    }
}

// The callback's action for the k-th frame, from the input itself.
void act(StreamDecoder& dec, uint8_t how)
{
    Frame f;
    switch (how % 5) {
    case 1: dec.set_protocol(dec.protocol() == Protocol::binary ? Protocol::ascii : Protocol::binary); break;
    case 2: dec.resync(); break;
    case 3: dec.flush(f); break;
    default: break;
    }
}

void callback_mode(const uint8_t* d, std::size_t n)
{
    if (n < 2) return;
    const uint8_t* script = d;
    const std::size_t script_len = 1 + d[0] % 16;
    if (n <= script_len) return;
    d += script_len;
    n -= script_len;
    std::vector<Frame> a, b;
    std::vector<DecoderStats> sa, sb;
    StreamDecoder x, y;
    Frame f;
    for (std::size_t i = 0; i < n; ++i)
        if (x.push(d[i], f)) {
            a.push_back(f);
            sa.push_back(x.stats());
            act(x, script[a.size() % script_len]);
        }
    y.push(std::span<const uint8_t>(d, n), [&](const Frame& g) {
        b.push_back(g);
        sb.push_back(y.stats());
        act(y, script[b.size() % script_len]);
    });
    CHECK(same(a, b));
    for (std::size_t i = 0; i < sa.size(); ++i) CHECK(same(sa[i], sb[i]));
    CHECK(same(x.stats(), y.stats()));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
    if (size == 0) return 0;
    const uint8_t* d = data + 1;
    const std::size_t n = size - 1;
    switch (data[0] % 4) {
    case 0: decode_mode(Protocol::binary, d, n); break;
    case 1: decode_mode(Protocol::ascii, d, n); break;
    case 2: calibration_mode(d, n); break;
    default: callback_mode(d, n); break;
    }
    return 0;
}
